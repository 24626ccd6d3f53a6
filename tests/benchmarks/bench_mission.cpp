// Long runs in process (issue 11, item 9; issue 16, item 1), as `uavmpc run` does them: load,
// build, simulate with the trace streamed to its CSV and the summary read back from the spill
// (io::RunParts::stream); the *_Held pairs hold the record in memory and write the CSV after. Each 600 s case twice in
// the same run: with CVODE (BDF, rtol 1e-11, atol 1e-13: the integrator of record and of the golden traces) and with
// the integrator method zoh (docs/simulator.md, "Exact propagation"):
//   * Route600s: configs/long/mission_route_mpc_600s.yaml, the path MPC on the closed 4-waypoint
//     route past two masts, Δt = 0.02 s (30 001 samples); also Adams at rtol 1e-6 as a cheaper
//     CVODE setting;
//   * Bank600s: configs/long/trainer60_bank_mpc_600s.yaml, MPC + Kalman filter + noisy sensors on
//     eq. 48, Δt = 0.02 s (30 001 samples);
//   * PaperFig4_600s: configs/paper_fig4.yaml (DMC on the roll-rate plant) for 600 s, Δt = 0.1 s.
// docs/performance.md, "Long missions", reports the figures.
//   build/tests/benchmarks/uavmpc_bench --benchmark_filter=Long
#include <benchmark/benchmark.h>

#include <cstdio>
#include <string>
#include <vector>

#include "io/csv.hpp"
#include "io/runner.hpp"
#include "scenario/loader.hpp"

namespace {

/// stream: as `uavmpc run` (the trace written row by row, the summary from the spill); else the
/// record held in memory and the CSV written from it afterwards (the way before, for the pair).
void RunLong(benchmark::State& state, const std::string& config, std::vector<std::string> overrides,
             bool stream = true) {
  const std::string file = std::string(UAVMPC_SOURCE_DIR) + "/configs/" + config;
  const std::string csv = "/tmp/uavmpc_bench_long_" + std::to_string(state.range(0)) + ".csv";
  for (auto _ : state) {
    const auto s = uavmpc::scenario::LoadScenarioFile(file, overrides);
    uavmpc::io::StagedFile trace(csv);
    uavmpc::io::RunParts parts;
    parts.stream = stream;
    parts.trace_file = &trace;
    const auto out = uavmpc::io::RunScenario(s, "bench", parts);
    if (!stream) uavmpc::io::WriteTraceCsv(out.result.trace, trace);
    trace.Commit();
    benchmark::DoNotOptimize(out.summary_json.size());
    state.counters["samples"] = static_cast<double>(out.result.samples);
  }
  std::remove(csv.c_str());
}

const std::vector<std::string> kBdf = {"simulation.integrator.method=bdf"};

void BM_Long_Route600s_Cvode(benchmark::State& state) { RunLong(state, "long/mission_route_mpc_600s.yaml", kBdf); }
void BM_Long_Route600s_Adams1e6(benchmark::State& state) {
  RunLong(state, "long/mission_route_mpc_600s.yaml",
          {"simulation.integrator.method=adams", "simulation.integrator.rtol=1e-6", "simulation.integrator.atol=1e-8"});
}
void BM_Long_Route600s_Zoh(benchmark::State& state) { RunLong(state, "long/mission_route_mpc_600s.yaml", {}); }
void BM_Long_Route600s_Zoh_Held(benchmark::State& state) {
  RunLong(state, "long/mission_route_mpc_600s.yaml", {}, false);
}
void BM_Long_Bank600s_Zoh_Held(benchmark::State& state) {
  RunLong(state, "long/trainer60_bank_mpc_600s.yaml", {}, false);
}
void BM_Long_Bank600s_Cvode(benchmark::State& state) { RunLong(state, "long/trainer60_bank_mpc_600s.yaml", kBdf); }
void BM_Long_Bank600s_Zoh(benchmark::State& state) { RunLong(state, "long/trainer60_bank_mpc_600s.yaml", {}); }
void BM_Long_PaperFig4_600s_Cvode(benchmark::State& state) {
  RunLong(state, "paper_fig4.yaml", {"simulation.duration=600", "simulation.integrator.method=bdf"});
}
void BM_Long_PaperFig4_600s_Zoh(benchmark::State& state) {
  RunLong(state, "paper_fig4.yaml", {"simulation.duration=600", "simulation.integrator.method=zoh"});
}

}  // namespace

BENCHMARK(BM_Long_Route600s_Cvode)->Arg(1)->Unit(benchmark::kMillisecond)->Iterations(2);
BENCHMARK(BM_Long_Route600s_Adams1e6)->Arg(2)->Unit(benchmark::kMillisecond)->Iterations(2);
BENCHMARK(BM_Long_Route600s_Zoh)->Arg(3)->Unit(benchmark::kMillisecond)->Iterations(5);
BENCHMARK(BM_Long_Route600s_Zoh_Held)->Arg(8)->Unit(benchmark::kMillisecond)->Iterations(5);
BENCHMARK(BM_Long_Bank600s_Zoh_Held)->Arg(9)->Unit(benchmark::kMillisecond)->Iterations(5);
BENCHMARK(BM_Long_Bank600s_Cvode)->Arg(4)->Unit(benchmark::kMillisecond)->Iterations(2);
BENCHMARK(BM_Long_Bank600s_Zoh)->Arg(5)->Unit(benchmark::kMillisecond)->Iterations(5);
BENCHMARK(BM_Long_PaperFig4_600s_Cvode)->Arg(6)->Unit(benchmark::kMillisecond)->Iterations(5);
BENCHMARK(BM_Long_PaperFig4_600s_Zoh)->Arg(7)->Unit(benchmark::kMillisecond)->Iterations(20);
