// MPC path follower step (docs/path-mpc.md) on the Trainer-60 lateral model (eq. 48) with the
// coordinated-turn kinematics: V = 19 m/s, Δt = 0.02 s, Np = 300 (6 s) in 9 move blocks × 2 inputs,
// bank ≤ 45°, roll rate ≤ 1.5 rad/s, surfaces ±25° at 3.5 rad/s (tests/unit/control/path_flight.hpp).
//   build/tests/benchmarks/uavmpc_bench --benchmark_filter=PathMpc
// The closed loop is flown once with CVODE outside the timing; the benchmark replays its states
// through a fresh controller (ObservePlantState + Step), so the QP sees the warm-start sequence of
// the real run. Cases: Capture — a 60 m offset, no keep-out region (20 s); Avoidance — a disc of
// 40 m (+5 m margin) on the path and a head-on intruder (zone 40 m + 5 m) further on (40 s): the
// keep-out rows of both regions (30 samples each) are in every QP, active near the obstacles.
#include <benchmark/benchmark.h>

#include <memory>
#include <vector>

#include "../unit/control/path_flight.hpp"
#include "control/path/path_mpc_controller.hpp"

long UavmpcBenchAllocations();  // bench_controller.cpp

namespace {
using namespace uavmpc;

guidance::Path EastLine() {
  std::vector<guidance::Waypoint> w(2);
  w[0].position = {0.0, 0.0};
  w[1].position = {0.0, 3000.0};
  return guidance::Path::Route(w, false);
}

void PathMpcStep(benchmark::State& state, bool avoidance) {
  const auto lat = test_path::Trainer60Lateral();
  control::PathMpcSettings s = test_path::Eq48Settings();
  Vector x0 = Vector::Zero(7);
  x0(6) = guidance::kPi / 2;
  double duration = 20.0;
  if (avoidance) {
    s.regions = {guidance::KeepOutRegion::Disc({0.0, 300.0}, 40.0, 5.0)};
    s.intruders = {guidance::Intruder::ConstantVelocity({0.0, 1100.0}, {0.0, -19.0}, 0.0, 40.0)};
    s.intruder_margin = 5.0;
    duration = 40.0;
  } else {
    x0(4) = 60.0;
  }
  const auto path = EastLine();
  std::vector<Vector> states;
  {
    control::PathMpcController flown(lat, path, s);
    states = test_path::Fly(flown, lat, 19.0, x0, duration).states;
  }
  auto c = std::make_unique<control::PathMpcController>(lat, path, s);
  const Vector y = Vector::Zero(1), none(0);
  const Matrix r = Matrix::Zero(1, 1);
  long steps = 0, allocations = 0, iterations = 0, fallbacks = 0;
  std::size_t k = 0;
  for (auto _ : state) {
    if (k == states.size()) {
      state.PauseTiming();
      c = std::make_unique<control::PathMpcController>(lat, path, s);
      k = 0;
      state.ResumeTiming();
    }
    c->ObservePlantState(states[k]);
    const long before = UavmpcBenchAllocations();
    const Vector& u = c->Step(y, r, none);
    allocations += UavmpcBenchAllocations() - before;
    benchmark::DoNotOptimize(u.data());
    iterations += c->last_step().iterations;
    fallbacks += c->last_step().fallback ? 1 : 0;
    ++k;
    ++steps;
  }
  state.counters["variables"] = c->num_variables();
  state.counters["constraint_rows"] = c->num_constraint_rows();
  state.counters["qp_iterations_per_step"] = static_cast<double>(iterations) / std::max(1L, steps);
  state.counters["allocations_per_step"] = static_cast<double>(allocations) / std::max(1L, steps);
  state.counters["fallbacks"] = static_cast<double>(fallbacks);
}

void BM_PathMpcCapture(benchmark::State& state) { PathMpcStep(state, false); }
void BM_PathMpcAvoidance(benchmark::State& state) { PathMpcStep(state, true); }
BENCHMARK(BM_PathMpcCapture)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_PathMpcAvoidance)->Unit(benchmark::kMicrosecond);
}  // namespace
