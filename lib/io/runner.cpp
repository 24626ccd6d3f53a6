#include "io/runner.hpp"

#include "io/summary.hpp"
#include "scenario/build.hpp"
#include "scenario/loader.hpp"
#include "uavmpc_version.hpp"

namespace uavmpc::io {

RunOutput RunScenario(const scenario::Scenario& s, const std::string& command_line) {
  RunOutput out;
  out.effective_yaml = scenario::ToYaml(s);
  auto setup = scenario::BuildRun(s);
  out.warnings = setup.warnings;
  out.result = sim::Simulate(setup.plant, *setup.controller, setup.references, setup.disturbances, setup.measured,
                             setup.names, setup.settings);
  const Provenance prov{UAVMPC_VERSION, UAVMPC_GIT_REVISION, command_line, Fnv1a64(out.effective_yaml)};
  out.summary_json = BuildSummary(s, out.result, prov);
  return out;
}

}  // namespace uavmpc::io
