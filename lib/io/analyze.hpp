#pragma once
/// The report of `uavmpc analyze` as JSON (moved from the app so that `uavmpc tune` can use the
/// loop margins as design indices): time-domain indices of the simulated run (dense output),
/// linear analysis of the unconstrained loop (margins per plant input with the MIL-F-9490D
/// requirement, closed-loop modes) and MIL-F-8785C flying-qualities levels when the scenario
/// declares its lateral states (analysis.flying_qualities). Numbers only; nothing is printed.
#include <string>
#include <vector>

#include "scenario/scenario.hpp"

namespace uavmpc::io {

/// Everything `analyze` reports, as compact JSON text. `loop_matrices` adds each broken loop's state space. The design
/// warnings of the build are stored in *warnings. Throws ScenarioError (design), NumericalError.
std::string AnalyzeScenario(const scenario::Scenario& s, const std::string& command_line, bool loop_matrices,
                            std::vector<std::string>* warnings);

}  // namespace uavmpc::io
