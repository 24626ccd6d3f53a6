// Benchmarks of uavmpc::qp::DualActiveSetSolver on the closed-loop MPC sequences of data/qp
// (see data/qp/README.md for the DAQP / qpOASES / HPIPM / OSQP anchors on this machine class).
//
// Per sequence, "time per solve = new vectors loaded + solve", warm-started from the previous
// step, cycling through the 200 steps in order:
//  * the benchmark's own time per iteration is one (load + solve), averaged by Google Benchmark;
//  * the counters median_us / worst_us are the median and maximum over the 200 steps of each
//    step's own time (each step timed with steady_clock in 101 closed-loop passes over the
//    sequence, each pass starting cold at step 0 as a closed-loop run does; the per-step figure is
//    the median over the passes, which removes interrupts). worst_raw_us is the single slowest
//    measurement seen. clock_us is the cost of one steady_clock::now() pair, included in the
//    per-step figures (they are therefore slightly pessimistic).
// Every solution is checked against the reference x (max abs error 1e-9) and the benchmark is
// aborted with SkipWithError otherwise.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <map>
#include <string>
#include <vector>

#include "qp/dual_active_set.hpp"
#include "qps_reader.hpp"

namespace {

using uavmpc::Vector;
using uavmpc::qp::DualActiveSetSolver;
using uavmpc::qp::QpStatus;

const uavmpc::test::QpsSequence& Sequence(const std::string& file) {
  static std::map<std::string, uavmpc::test::QpsSequence> cache;
  auto it = cache.find(file);
  if (it == cache.end()) {
    it = cache.emplace(file, uavmpc::test::ReadQps(std::string(UAVMPC_SOURCE_DIR) + "/data/qp/" + file)).first;
  }
  return it->second;
}

double Median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

void BM_DualActiveSet(benchmark::State& state, const std::string& file) {
  using Clock = std::chrono::steady_clock;
  const uavmpc::test::QpsSequence* seq_ptr = nullptr;
  try {
    seq_ptr = &Sequence(file);
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
    return;
  }
  const auto& seq = *seq_ptr;
  const int steps = static_cast<int>(seq.steps.size());
  DualActiveSetSolver solver(seq.H, seq.A, seq.lb, seq.ub);
  Vector f(seq.n), lbA(seq.mA), ubA(seq.mA);
  auto load = [&](int k) {
    const auto& st = seq.steps[static_cast<std::size_t>(k)];
    f = st.f;
    lbA = st.lbA;
    ubA = st.ubA;
  };

  // Correctness pass (closed-loop order, cold at step 0).
  double max_err = 0.0;
  int max_iterations = 0;
  for (int k = 0; k < steps; ++k) {
    load(k);
    if (solver.Solve(f, lbA, ubA) != QpStatus::kSolved) {
      state.SkipWithError(("step " + std::to_string(k) + " not solved").c_str());
      return;
    }
    max_err = std::max(max_err, (solver.solution() - seq.steps[k].x).cwiseAbs().maxCoeff());
    max_iterations = std::max(max_iterations, solver.iterations());
  }
  if (!(max_err <= 1e-9)) {
    state.SkipWithError(("solution off by " + std::to_string(max_err) + " > 1e-9").c_str());
    return;
  }

  // Per-step timing.
  constexpr int kPasses = 101;
  std::vector<std::vector<double>> t(static_cast<std::size_t>(steps), std::vector<double>(kPasses));
  double worst_raw = 0.0;
  for (int p = 0; p < kPasses; ++p) {
    solver.ResetWarmStart();
    for (int k = 0; k < steps; ++k) {
      const auto t0 = Clock::now();
      load(k);
      const QpStatus st = solver.Solve(f, lbA, ubA);
      benchmark::DoNotOptimize(solver.solution().data());
      const auto t1 = Clock::now();
      if (st != QpStatus::kSolved) {
        state.SkipWithError("not solved in timing pass");
        return;
      }
      const double us = std::chrono::duration<double, std::micro>(t1 - t0).count();
      t[static_cast<std::size_t>(k)][static_cast<std::size_t>(p)] = us;
      worst_raw = std::max(worst_raw, us);
    }
  }
  std::vector<double> per_step(static_cast<std::size_t>(steps));
  for (int k = 0; k < steps; ++k) per_step[static_cast<std::size_t>(k)] = Median(t[static_cast<std::size_t>(k)]);
  const double median_us = Median(per_step);
  const double worst_us = *std::max_element(per_step.begin(), per_step.end());
  std::vector<double> clock_cost(1001);
  for (double& c : clock_cost) {
    const auto a = Clock::now();
    const auto b = Clock::now();
    c = std::chrono::duration<double, std::micro>(b - a).count();
  }

  // Throughput loop: load + warm-started solve, cycling through the steps in order.
  solver.ResetWarmStart();
  int k = 0;
  long unsolved = 0;
  for (auto _ : state) {
    load(k);
    unsolved += solver.Solve(f, lbA, ubA) != QpStatus::kSolved;
    benchmark::DoNotOptimize(solver.solution().data());
    benchmark::ClobberMemory();
    if (++k == steps) k = 0;
  }
  if (unsolved > 0) {
    state.SkipWithError("unsolved QP in the timed loop");
    return;
  }
  state.counters["median_us"] = median_us;
  state.counters["worst_us"] = worst_us;
  state.counters["worst_raw_us"] = worst_raw;
  state.counters["clock_us"] = Median(clock_cost);
  state.counters["max_err"] = max_err;
  state.counters["max_iter"] = max_iterations;
  state.counters["n"] = seq.n;
  state.counters["mA"] = seq.mA;
}

BENCHMARK_CAPTURE(BM_DualActiveSet, siso_roll, std::string("siso_roll.qps"))->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_DualActiveSet, lateral, std::string("lateral.qps"))->Unit(benchmark::kMicrosecond);

}  // namespace
