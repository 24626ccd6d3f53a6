// Turbulence cost (issue 5): a 60 s run at dt = 0.01 s of the avoidance scenario with its
// turbulence, against the same run without it (the turbulence block and its coupling removed).
// Target: with ≤ 2× without. Two 60 s runs: "Run60s" stretches the 12 s scenario (one manoeuvre,
// then 50 s of level flight, which in calm air costs CVODE almost nothing), "Mission60s" flies the
// avoidance manoeuvre five times (every 12 s), so that both runs keep the plant busy. Also the bare
// generator per noise sample.
#include <benchmark/benchmark.h>

#include "scenario/build.hpp"
#include "scenario/loader.hpp"
#include "signals/turbulence.hpp"
#include "sim/simulator.hpp"

namespace {
using namespace uavmpc;

scenario::Scenario Avoidance(bool turbulence) {
  auto s = scenario::LoadScenarioFile(std::string(UAVMPC_SOURCE_DIR) + "/configs/avoidance_roll_light.yaml",
                                      {"simulation.duration=60", "output.dense_subdivisions=1"});
  if (!turbulence) s.mission.turbulence.reset();
  return s;
}

void Run60s(benchmark::State& state, bool turbulence) {
  const auto s = Avoidance(turbulence);
  for (auto _ : state) {
    auto setup = scenario::BuildRun(s);  // includes the gust generation
    const auto r = sim::Simulate(setup.plant, *setup.controller, setup.references, setup.disturbances, setup.measured,
                                 setup.names, setup.settings);
    benchmark::DoNotOptimize(r.trace.data().data());
  }
  state.SetLabel(turbulence ? "avoidance_roll_light, 60 s, dt 0.01 s, with turbulence"
                            : "avoidance_roll_light, 60 s, dt 0.01 s, turbulence removed");
}
// The avoidance bank sequence of the config (30° away in 0.4 s at 1 s, −30° in 0.8 s at 4 s, level
// in 0.4 s at 8 s) repeated every 12 s for 60 s.
void Mission60s(benchmark::State& state, bool turbulence) {
  std::string segments = "references.phi={type: segments, initial: 0, segments: [";
  for (int k = 0; k < 5; ++k) {
    const int o = 12 * k;
    segments += (k ? ", " : "") + std::string("{time: ") + std::to_string(o + 1) +
                ", type: ramp, value: 0.5236, duration: 0.4}, {time: " + std::to_string(o + 4) +
                ", type: ramp, value: -0.5236, duration: 0.8}, {time: " + std::to_string(o + 8) +
                ", type: ramp, value: 0, duration: 0.4}";
  }
  segments += "]}";
  auto s = scenario::LoadScenarioFile(std::string(UAVMPC_SOURCE_DIR) + "/configs/avoidance_roll_light.yaml",
                                      {"simulation.duration=60", "output.dense_subdivisions=1", segments});
  if (!turbulence) s.mission.turbulence.reset();
  for (auto _ : state) {
    auto setup = scenario::BuildRun(s);
    const auto r = sim::Simulate(setup.plant, *setup.controller, setup.references, setup.disturbances, setup.measured,
                                 setup.names, setup.settings);
    benchmark::DoNotOptimize(r.trace.data().data());
    state.counters["cvode_steps"] = r.stats.integrator.steps;
  }
  state.SetLabel(turbulence ? "avoidance_roll_light x5 in 60 s, with turbulence"
                            : "avoidance_roll_light x5 in 60 s, turbulence removed");
}
void BM_Mission60s_WithTurbulence(benchmark::State& s) { Mission60s(s, true); }
void BM_Mission60s_WithoutTurbulence(benchmark::State& s) { Mission60s(s, false); }
BENCHMARK(BM_Mission60s_WithTurbulence)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Mission60s_WithoutTurbulence)->Unit(benchmark::kMillisecond);

void BM_Run60s_WithTurbulence(benchmark::State& s) { Run60s(s, true); }
void BM_Run60s_WithoutTurbulence(benchmark::State& s) { Run60s(s, false); }
BENCHMARK(BM_Run60s_WithTurbulence)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Run60s_WithoutTurbulence)->Unit(benchmark::kMillisecond);

void BM_TurbulenceGeneratorSample(benchmark::State& state) {
  signals::TurbulenceConditions c;
  c.model = state.range(0) ? signals::TurbulenceModel::kVonKarman : signals::TurbulenceModel::kDryden8785C;
  c.altitude = 100;
  c.airspeed = 19;
  c.wingspan = 2;
  signals::TurbulenceGenerator gen(c, 0.01, 1);
  for (auto _ : state) {
    gen.Advance();
    benchmark::DoNotOptimize(gen.gusts().data());
  }
}
BENCHMARK(BM_TurbulenceGeneratorSample)->Arg(0)->Arg(1);
}  // namespace
