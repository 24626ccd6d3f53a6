// Controller-step benchmarks (issue: ≤ 1 µs constrained, ≤ 0.1 µs unconstrained, no allocation per
// step) and a whole in-process run of paper_fig4 (load, design, simulate, format the CSV).
//   build/tests/benchmarks/uavmpc_bench --benchmark_filter='Dmc|Run'
// Each iteration is one controller step of a closed loop on the exact ZOH plant (a few flops), so
// the QP sees the warm-start sequence of a real run; the loop restarts every 61 samples (6 s).
#include <benchmark/benchmark.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>
#include <string>
#include <vector>

#include "control/dmc/dmc_controller.hpp"
#include "io/csv.hpp"
#include "models/discretize.hpp"
#include "scenario/build.hpp"
#include "scenario/loader.hpp"
#include "sim/simulator.hpp"

// Global (not static): bench_lq.cpp reports allocations per step with the same counter.
std::atomic<long> g_allocations{0};
/// The heap allocations counted so far (for the step benchmarks in the other files of this target).
long UavmpcBenchAllocations() { return g_allocations.load(std::memory_order_relaxed); }

// Count every heap allocation (operator new) so the step benchmarks can report allocations per step.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void* operator new(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size ? size : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
#pragma GCC diagnostic pop

namespace {
using namespace uavmpc;

std::string Config(const char* name) { return std::string(UAVMPC_SOURCE_DIR) + "/configs/" + name + ".yaml"; }

void ControllerStep(benchmark::State& state, const char* name, const std::vector<std::string>& overrides = {},
                    bool fold_settled_horizon = true) {
  const auto s = scenario::LoadScenarioFile(Config(name), overrides);
  const auto model = scenario::BuildDmcModel(s);
  auto settings = scenario::BuildDmcSettings(s);
  settings.fold_settled_horizon = fold_settled_horizon;
  const auto plant = models::DiscretizeZoh(scenario::ToLti(s.plant.model).model, s.simulation.sample_time);
  auto controller = std::make_unique<control::DmcController>(model, settings);
  const int P = controller->preview_length();
  Matrix R = Matrix::Constant(1, P + 1, s.references.at(s.plant.outputs[0].name).Evaluate(0.0));
  Vector x = Vector::Zero(plant.Phi.rows()), x_next = x, y(1), none(0), u = Vector::Zero(1);
  long steps = 0, allocations = 0, qp_iterations = 0;
  int k = 0;
  for (auto _ : state) {
    if (k == 61) {  // restart the closed loop (outside the measured step would be nicer; it is rare)
      state.PauseTiming();
      controller = std::make_unique<control::DmcController>(model, settings);
      x.setZero();
      u.setZero();
      k = 0;
      state.ResumeTiming();
    }
    y.noalias() = plant.C * x;
    const long before = g_allocations.load(std::memory_order_relaxed);
    const Vector& v = controller->Step(y, R, none);
    allocations += g_allocations.load(std::memory_order_relaxed) - before;
    benchmark::DoNotOptimize(v.data());
    qp_iterations += controller->last_step().iterations;
    x_next.noalias() = plant.Phi * x;
    x_next.noalias() += plant.Gamma * v;
    x.swap(x_next);
    ++steps;
    ++k;
  }
  state.counters["allocations_per_step"] = static_cast<double>(allocations) / std::max(1L, steps);
  state.counters["qp_iterations_per_step"] = static_cast<double>(qp_iterations) / std::max(1L, steps);
  state.counters["qp_rows"] = static_cast<double>(controller->num_qp_rows());
}

void BM_DmcStep_paper_fig4_unconstrained(benchmark::State& s) { ControllerStep(s, "paper_fig4"); }
void BM_DmcStep_paper_fig4_constrained(benchmark::State& s) { ControllerStep(s, "paper_fig4_constrained"); }
void BM_DmcStep_paper_fig4_output_limit(benchmark::State& s) { ControllerStep(s, "paper_fig4_output_limit"); }
BENCHMARK(BM_DmcStep_paper_fig4_unconstrained);
BENCHMARK(BM_DmcStep_paper_fig4_constrained);
BENCHMARK(BM_DmcStep_paper_fig4_output_limit);
// Issue 16 item 4: a long horizon with the output limit on every predicted sample (500 steps, N = 60).
// The settled horizon folded (the default: 80 QP rows) against its baseline, every step its own row
// and cost column (`_unfolded`: 500 rows), in the same run.
void BM_DmcStep_output_limit_P500_M20(benchmark::State& s) {
  ControllerStep(s, "paper_fig4_output_limit", {"controller.prediction_horizon=500", "controller.control_horizon=20"});
}
void BM_DmcStep_output_limit_P500_M20_unfolded(benchmark::State& s) {
  ControllerStep(s, "paper_fig4_output_limit", {"controller.prediction_horizon=500", "controller.control_horizon=20"},
                 false);
}
void BM_DmcStep_output_limit_P100_M20(benchmark::State& s) {
  ControllerStep(s, "paper_fig4_output_limit", {"controller.prediction_horizon=100", "controller.control_horizon=20"});
}
void BM_DmcStep_output_limit_P100_M20_unfolded(benchmark::State& s) {
  ControllerStep(s, "paper_fig4_output_limit", {"controller.prediction_horizon=100", "controller.control_horizon=20"},
                 false);
}
// No settled steps to fold: the model horizon covers the prediction horizon (N = P = 500).
void BM_DmcStep_output_limit_P500_M20_N500(benchmark::State& s) {
  ControllerStep(
      s, "paper_fig4_output_limit",
      {"controller.prediction_horizon=500", "controller.control_horizon=20", "controller.model_horizon=500"});
}
BENCHMARK(BM_DmcStep_output_limit_P500_M20);
BENCHMARK(BM_DmcStep_output_limit_P500_M20_unfolded);
BENCHMARK(BM_DmcStep_output_limit_P100_M20);
BENCHMARK(BM_DmcStep_output_limit_P100_M20_unfolded);
BENCHMARK(BM_DmcStep_output_limit_P500_M20_N500);

void BM_RunInProcess_paper_fig4(benchmark::State& state) {
  for (auto _ : state) {
    const auto s = scenario::LoadScenarioFile(Config("paper_fig4"));
    auto setup = scenario::BuildRun(s);
    const auto result = sim::Simulate(setup.plant, *setup.controller, setup.references, setup.disturbances,
                                      setup.measured, setup.names, setup.settings);
    const std::string csv = io::FormatTraceCsv(result.trace);
    benchmark::DoNotOptimize(csv.data());
  }
  state.SetLabel("load + design + CVODE closed loop + CSV");
}
BENCHMARK(BM_RunInProcess_paper_fig4)->Unit(benchmark::kMillisecond);
}  // namespace
