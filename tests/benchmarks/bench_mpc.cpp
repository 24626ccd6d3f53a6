// Discrete state-space MPC step (Wang 2009 ch. 1–4) on the Trainer-60 lateral model (eq. 48),
// configs/trainer60_bank_mpc_full_state.yaml: a bank-angle step 0 → 30° on the exact ZOH plant, the loop
// restarting every 300 samples (3 s), so the QP sees the warm-start sequence of a real run.
//   build/tests/benchmarks/uavmpc_bench --benchmark_filter=Mpc
// Constrained: Nc = 5 × 2 inputs = 10 variables with |Δu| bounds (10), u rows (10) and bank and
// sideslip rows on 15 samples (30): 50 constraints. Unconstrained: the same design, no limits
// (Δu = K_r R − K_x x). Laguerre: a = 0.6, N = 6 per input (12 variables), the same limits.
#include <benchmark/benchmark.h>

#include <memory>
#include <string>
#include <vector>

#include "control/mpc/discrete_mpc_controller.hpp"
#include "models/discretize.hpp"
#include "scenario/build.hpp"
#include "scenario/loader.hpp"

long UavmpcBenchAllocations();  // bench_controller.cpp

namespace {
using namespace uavmpc;

std::string Config(const char* name) { return std::string(UAVMPC_SOURCE_DIR) + "/configs/" + name + ".yaml"; }

void MpcStep(benchmark::State& state, const char* name, const std::vector<std::string>& overrides) {
  const auto s = scenario::LoadScenarioFile(Config(name), overrides);
  const auto plant = scenario::ToLti(s.plant.model).model;
  const auto settings = scenario::BuildDiscreteMpcSettings(s);
  const auto zoh = models::DiscretizeZoh(plant, s.simulation.sample_time);
  auto c = std::make_unique<control::DiscreteMpcController>(plant, settings);
  Matrix R = Matrix::Zero(2, c->preview_length() + 1);
  R.row(0).setConstant(0.5236);
  Vector x = Vector::Zero(4), x_next = x, y(2), none(0);
  long steps = 0, allocations = 0, iterations = 0;
  int k = 0;
  for (auto _ : state) {
    if (k == 300) {
      state.PauseTiming();
      c = std::make_unique<control::DiscreteMpcController>(plant, settings);
      x.setZero();
      k = 0;
      state.ResumeTiming();
    }
    c->ObservePlantState(x);
    y.noalias() = zoh.C * x;
    const long before = UavmpcBenchAllocations();
    const Vector& u = c->Step(y, R, none);
    allocations += UavmpcBenchAllocations() - before;
    benchmark::DoNotOptimize(u.data());
    iterations += c->last_step().iterations;
    x_next.noalias() = zoh.Phi * x;
    x_next.noalias() += zoh.Gamma * u;
    x.swap(x_next);
    ++k;
    ++steps;
  }
  state.counters["variables"] = c->num_variables();
  state.counters["constraint_rows"] = c->num_constraint_rows();
  state.counters["allocations_per_step"] = static_cast<double>(allocations) / std::max(1L, steps);
  state.counters["qp_iterations_per_step"] = static_cast<double>(iterations) / std::max(1L, steps);
}

const std::vector<std::string> kFiftyConstraints = {"controller.constraints.v={min: -0.4, max: 0.4}"};

void BM_MpcStep_lateral_constrained(benchmark::State& s) {
  MpcStep(s, "trainer60_bank_mpc_full_state", kFiftyConstraints);
}
void BM_MpcStep_lateral_unconstrained(benchmark::State& s) {
  MpcStep(s, "trainer60_bank_mpc_full_state", {"controller.constraints={}"});
}
void BM_MpcStep_lateral_laguerre_constrained(benchmark::State& s) {
  MpcStep(s, "trainer60_bank_mpc_laguerre", kFiftyConstraints);
}
BENCHMARK(BM_MpcStep_lateral_constrained);
BENCHMARK(BM_MpcStep_lateral_unconstrained);
BENCHMARK(BM_MpcStep_lateral_laguerre_constrained);

void BM_MpcDesign_lateral_Np60_Nc5(benchmark::State& state) {
  const auto s = scenario::LoadScenarioFile(Config("trainer60_bank_mpc_full_state"));
  const auto plant = scenario::ToLti(s.plant.model).model;
  const auto settings = scenario::BuildDiscreteMpcSettings(s);
  for (auto _ : state) {
    control::DiscreteMpcController c(plant, settings);
    benchmark::DoNotOptimize(c.design().K_x.data());
  }
  state.SetLabel("ZOH, augmented model, H, G, gains, 25 constraint rows, QP set-up");
}
BENCHMARK(BM_MpcDesign_lateral_Np60_Nc5)->Unit(benchmark::kMicrosecond);
}  // namespace
