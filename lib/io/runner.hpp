#pragma once
/// One run of a scenario in process: build, simulate, summarise. Thread-safe (no shared state),
/// so batch tools may call it from several threads.
#include <string>
#include <vector>

#include "scenario/scenario.hpp"
#include "sim/simulator.hpp"

namespace uavmpc::io {

struct RunOutput {
  std::string effective_yaml;         ///< the scenario as run (scenario::ToYaml)
  sim::SimulationResult result;       ///< trace and statistics
  std::string summary_json;           ///< BuildSummary(...): the run summary as compact JSON text
  std::vector<std::string> warnings;  ///< design review warnings (located)
};

/// Throws ScenarioError (design failures), NumericalError (integrator failures).
RunOutput RunScenario(const scenario::Scenario& s, const std::string& command_line);

}  // namespace uavmpc::io
