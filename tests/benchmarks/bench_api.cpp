// The stepping API (lib/api): the cost of uavmpc::Stepper::Step above the controller's own step
// (its argument checks and the shared sim::ControlPath), for the Python bindings' budget (issue 17
// item 4: a Python step ≤ 2 µs above the C++ step; docs/performance.md, "Python").
//   build/tests/benchmarks/uavmpc_bench --benchmark_filter=Stepper
// Each iteration is one step of a closed loop on the plant's exact ZOH (a few flops), restarted
// (Reset, outside the timing) after the scenario's samples.
#include <benchmark/benchmark.h>

#include <string>
#include <unsupported/Eigen/MatrixFunctions>

#include "uavmpc/stepper.hpp"

long UavmpcBenchAllocations();  // bench_controller.cpp

namespace {

void StepperStep(benchmark::State& state, const char* name) {
  auto ctl = uavmpc::Stepper::FromFile(std::string(UAVMPC_SOURCE_DIR) + "/configs/" + name + ".yaml");
  const auto p = ctl.Plant();
  const double dt = ctl.sample_period();
  const Eigen::Index n = p.A.rows(), m = p.B.cols(), nu = p.num_control_inputs;
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(n + m, n + m);
  M.topLeftCorner(n, n) = p.A * dt;
  M.topRightCorner(n, m) = p.B * dt;
  const Eigen::MatrixXd E = M.exp();
  const Eigen::MatrixXd Phi = E.topLeftCorner(n, n), Gamma = E.topRightCorner(n, m);
  const Eigen::MatrixXd R = ctl.ReferencePreview();  // a step held from t = 0
  Eigen::VectorXd x = p.initial_state, x_next = x, w = Eigen::VectorXd::Zero(m), y(p.C.rows());
  const Eigen::VectorXd none;
  long steps = 0, allocations = 0;
  for (auto _ : state) {
    if (ctl.next_index() == ctl.num_samples()) {
      state.PauseTiming();
      ctl.Reset();
      x = p.initial_state;
      w.setZero();
      state.ResumeTiming();
    }
    y.noalias() = p.C * x;
    y.noalias() += p.D * w;
    const long before = UavmpcBenchAllocations();
    const Eigen::VectorXd& u = ctl.Step(y, R, none, x.head(p.num_model_states));
    allocations += UavmpcBenchAllocations() - before;
    benchmark::DoNotOptimize(u.data());
    w.head(nu) = u;
    x_next.noalias() = Phi * x;
    x_next.noalias() += Gamma * w;
    x.swap(x_next);
    ++steps;
  }
  state.counters["allocations_per_step"] = static_cast<double>(allocations) / static_cast<double>(steps);
}

BENCHMARK_CAPTURE(StepperStep, paper_fig4, "paper_fig4");
BENCHMARK_CAPTURE(StepperStep, paper_fig4_constrained, "paper_fig4_constrained");
BENCHMARK_CAPTURE(StepperStep, trainer60_bank_mpc_full_state, "trainer60_bank_mpc_full_state");

}  // namespace
