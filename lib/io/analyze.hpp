#pragma once
/// The report of `uavmpc analyze` as JSON (moved from the app so that `uavmpc tune` can use the
/// loop margins as design indices): time-domain indices of the simulated run (dense output),
/// linear analysis of the unconstrained loop (margins per plant input with the MIL-F-9490D
/// requirement, closed-loop modes) and MIL-F-8785C flying-qualities levels when the scenario
/// declares its lateral states (analysis.flying_qualities). Numbers only; nothing is printed.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/types.hpp"
#include "scenario/scenario.hpp"

namespace uavmpc::io {

/// A matrix as a JSON array of rows (r × c → [[…c…] × r]), as MATLAB/Octave jsondecode reads it.
nlohmann::json MatrixRows(const Matrix& m);

/// The report's number encoding: ±inf as the strings "inf" / "-inf" (a margin without crossing),
/// NaN as null, finite values as numbers; ReportValue reads it back (booleans as 1/0, anything
/// else NaN).
nlohmann::json ReportNumber(double v);
double ReportValue(const nlohmann::json& j);

/// Everything `analyze` reports. `loop_matrices` adds each broken loop's state space. The design
/// warnings of the build are stored in *warnings. Throws ScenarioError (design), NumericalError.
nlohmann::json AnalyzeScenario(const scenario::Scenario& s, const std::string& command_line, bool loop_matrices,
                               std::vector<std::string>* warnings);

}  // namespace uavmpc::io
