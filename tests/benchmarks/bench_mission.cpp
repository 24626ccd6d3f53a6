// A 10-minute flight-path mission in process (issue 11, item 9; issue 16, item 1): the 4-waypoint
// route of configs/mission_route_mpc.yaml closed into a circuit and flown for 600 s at Δt = 0.02 s
// (30 001 samples) by the path MPC: load, build, simulate (CVODE), summarise, as `uavmpc run` does
// without writing the trace. Two integrator settings side by side: the scenario's default (BDF,
// rtol 1e-11, atol 1e-13: the accuracy of the golden traces) and Adams at rtol 1e-6, atol 1e-8 (the
// summary's cross-track rms after capture within 1e-6 m of the default's), to show that the
// integration is where the time goes (docs/performance.md, "Long missions").
//   build/tests/benchmarks/uavmpc_bench --benchmark_filter=Mission
#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "io/runner.hpp"
#include "scenario/loader.hpp"

namespace {

void RunLongRoute(benchmark::State& state, std::vector<std::string> overrides) {
  overrides.push_back("simulation.duration=600");
  overrides.push_back("mission.path.closed=true");
  const std::string file = std::string(UAVMPC_SOURCE_DIR) + "/configs/mission_route_mpc.yaml";
  for (auto _ : state) {
    const auto s = uavmpc::scenario::LoadScenarioFile(file, overrides);
    const auto out = uavmpc::io::RunScenario(s, "bench");
    benchmark::DoNotOptimize(out.summary_json.size());
    state.counters["samples"] = static_cast<double>(out.result.trace.num_rows());
  }
}

void BM_Mission_Route600s_Default(benchmark::State& state) { RunLongRoute(state, {}); }
void BM_Mission_Route600s_Adams1e6(benchmark::State& state) {
  RunLongRoute(state, {"simulation.integrator.method=adams", "simulation.integrator.rtol=1e-6",
                       "simulation.integrator.atol=1e-8"});
}

}  // namespace

BENCHMARK(BM_Mission_Route600s_Default)->Unit(benchmark::kMillisecond)->Iterations(2);
BENCHMARK(BM_Mission_Route600s_Adams1e6)->Unit(benchmark::kMillisecond)->Iterations(2);
