// libFuzzer target over the scenario loader, --set parsing, emission and the controller design
// (issue 18; docs/reliability.md, "The fuzzer"). Built by -DUAVMPC_FUZZ=ON with clang and
// -fsanitize=fuzzer,address,undefined; run by tests/fuzz/run_fuzzer.sh (and .ci/run).
//
// An input is a scenario text; its leading lines "#set key=value" become --set overrides. The
// contract checked, for every input:
//   * loading either succeeds or throws ScenarioError (any other exception, a crash, a leak, a
//     sanitizer report or a hang is a finding: exit 70 is reserved for bugs);
//   * a scenario that loads is emitted (ToYaml), and the emitted text loads again to the same text
//     (the --print-config round trip);
//   * its design (BuildRun: step responses, gains, Riccati equations, Laguerre matrices, Kalman
//     filter) succeeds or throws ScenarioError;
//   * a short one (at most kMaxRunSamples samples) runs in closed loop with its summary
//     (io::RunScenario, what `uavmpc run --summary` does) and succeeds or throws ScenarioError or
//     NumericalError (exit 2 or 3), never another exception (exit 70).
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "io/runner.hpp"
#include "scenario/build.hpp"
#include "scenario/loader.hpp"

namespace {

constexpr double kMaxRunSamples = 400;  ///< longer runs are designed, not simulated (executions/s)

/// Splits the leading "#set k=v" lines off the scenario text.
std::vector<std::string> TakeOverrides(std::string& text) {
  std::vector<std::string> overrides;
  while (text.rfind("#set ", 0) == 0 && overrides.size() < 8) {
    const std::size_t end = text.find('\n');
    overrides.push_back(text.substr(5, end == std::string::npos ? std::string::npos : end - 5));
    text.erase(0, end == std::string::npos ? text.size() : end + 1);
  }
  return overrides;
}

[[noreturn]] void Finding(const char* what, const std::string& detail) {
  std::fprintf(stderr, "FINDING: %s: %s\n", what, detail.c_str());
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace uavmpc::scenario;
  std::string text(reinterpret_cast<const char*>(data), size);
  const std::vector<std::string> overrides = TakeOverrides(text);
  Scenario s;
  try {
    s = LoadScenarioText(text, "fuzz.yaml", overrides);
  } catch (const ScenarioError&) {
    return 0;  // a clear error: the expected outcome for most inputs
  }
  const std::string emitted = ToYaml(s);
  try {
    const std::string again = ToYaml(LoadScenarioText(emitted, "emitted.yaml"));
    if (again != emitted) Finding("the emitted scenario does not round-trip", emitted + "\n---\n" + again);
  } catch (const ScenarioError& e) {
    Finding("the emitted scenario does not load", std::string(e.what()) + "\n" + emitted);
  }
  try {
    (void)BuildRun(s);
  } catch (const ScenarioError&) {
    return 0;
  }
  if (s.simulation.duration / s.simulation.sample_time > kMaxRunSamples) return 0;
  try {
    (void)uavmpc::io::RunScenario(s, "fuzz");
  } catch (const ScenarioError&) {
  } catch (const uavmpc::NumericalError&) {
  }
  return 0;
}
