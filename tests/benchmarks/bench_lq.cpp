// LQ benchmarks (issue 4 §7): the receding-horizon LQ design (Riccati ODE over T_p by CVODE on the
// 6-state tracking model of eq. 48: 36 ODE states), the DARE design, and the controller steps
// (LQ, PID) and the Kalman update per sample.
//   build/tests/benchmarks/uavmpc_bench --benchmark_filter='Rhlq|Lqr|Kalman|Pid'
#include <benchmark/benchmark.h>

#include <algorithm>
#include <atomic>
#include <string>

#include "control/lq/lq_controller.hpp"
#include "control/lq/lq_design.hpp"
#include "control/pid/pid_controller.hpp"
#include "scenario/build.hpp"
#include "scenario/loader.hpp"

extern std::atomic<long> g_allocations;  // bench_controller.cpp: every operator new

namespace {
using namespace uavmpc;

long Allocations() { return g_allocations.load(std::memory_order_relaxed); }

std::string Config(const char* name) { return std::string(UAVMPC_SOURCE_DIR) + "/configs/" + name + ".yaml"; }

void BM_RhlqDesign_lateral(benchmark::State& state) {
  const auto s = scenario::LoadScenarioFile(Config("trainer60_bank_rhlq"));
  const auto c = scenario::BuildLqSettings(s);
  long steps = 0;
  for (auto _ : state) {
    const auto d = control::lq::DesignRhlq(c.model, c.Q, c.R, c.S, c.horizon, control::lq::RhlqMode::kReceding);
    benchmark::DoNotOptimize(d.F0.data());
    steps = d.stats.steps;
  }
  state.SetLabel("na = 6 (36 ODE states), T_p = 3 s, " + std::to_string(steps) + " CVODE steps");
}
BENCHMARK(BM_RhlqDesign_lateral)->Unit(benchmark::kMicrosecond);

void BM_RhlqDesign_lateral_finite_horizon(benchmark::State& state) {
  const auto s = scenario::LoadScenarioFile(Config("trainer60_bank_rhlq"));
  const auto c = scenario::BuildLqSettings(s);
  for (auto _ : state) {
    const auto d = control::lq::DesignRhlq(c.model, c.Q, c.R, c.S, c.horizon, control::lq::RhlqMode::kFiniteHorizon);
    benchmark::DoNotOptimize(d.F.back().data());
  }
  state.SetLabel("T_p = 3 s tabulated at 300 samples");
}
BENCHMARK(BM_RhlqDesign_lateral_finite_horizon)->Unit(benchmark::kMicrosecond);

void BM_LqrDesign_lateral_dare(benchmark::State& state) {
  const auto s = scenario::LoadScenarioFile(Config("trainer60_bank_lqr"));
  const auto c = scenario::BuildLqSettings(s);
  for (auto _ : state) {
    const auto d = control::lq::DesignLqr(c.model, c.Q, c.R, true);
    benchmark::DoNotOptimize(d.K.data());
  }
}
BENCHMARK(BM_LqrDesign_lateral_dare)->Unit(benchmark::kMicrosecond);

void BM_LqrStep_lateral(benchmark::State& state) {
  const auto s = scenario::LoadScenarioFile(Config("trainer60_bank_lqr"));
  control::LqController c(scenario::BuildLqSettings(s));
  Vector x = Vector::Zero(4), y = Vector::Zero(4), d(0);
  Matrix r = Matrix::Zero(4, 1);
  r(0, 0) = 0.5;
  long allocations = 0, steps = 0;
  for (auto _ : state) {
    const long before = Allocations();
    c.ObservePlantState(x);
    const auto& u = c.Step(y, r, d);
    allocations += Allocations() - before;
    ++steps;
    benchmark::DoNotOptimize(u.data());
    x(3) += 1e-4;
  }
  state.counters["allocations_per_step"] = static_cast<double>(allocations) / std::max(1L, steps);
}
BENCHMARK(BM_LqrStep_lateral);

void BM_PidStep_lateral(benchmark::State& state) {
  const auto s = scenario::LoadScenarioFile(Config("trainer60_bank_pid"));
  control::PidController c(scenario::BuildPidSettings(s));
  Vector y = Vector::Zero(4), d(0);
  Matrix r = Matrix::Zero(4, 1);
  r(0, 0) = 0.5;
  long allocations = 0, steps = 0;
  for (auto _ : state) {
    const long before = Allocations();
    const auto& u = c.Step(y, r, d);
    allocations += Allocations() - before;
    ++steps;
    benchmark::DoNotOptimize(u.data());
    y(0) += 1e-5;
  }
  state.counters["allocations_per_step"] = static_cast<double>(allocations) / std::max(1L, steps);
}
BENCHMARK(BM_PidStep_lateral);

void BM_KalmanUpdate_lateral(benchmark::State& state) {
  const auto s =
      scenario::LoadScenarioFile(Config("trainer60_bank_lqr_kalman"),
                                 {std::string("estimator.mode=") + (state.range(0) ? "time_varying" : "steady_state")});
  auto kf = scenario::BuildEstimator(s);
  Vector y = Vector::Zero(2), u = Vector::Zero(2);
  long allocations = 0, steps = 0;
  for (auto _ : state) {
    const long before = Allocations();
    const auto& x = kf->Update(y, u);
    allocations += Allocations() - before;
    ++steps;
    benchmark::DoNotOptimize(x.data());
    y(1) += 1e-6;
  }
  state.counters["allocations_per_step"] = static_cast<double>(allocations) / std::max(1L, steps);
  state.SetLabel(state.range(0) ? "time-varying (covariance recursion)" : "steady-state gain");
}
BENCHMARK(BM_KalmanUpdate_lateral)->Arg(0)->Arg(1);

}  // namespace
