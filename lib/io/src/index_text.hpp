#pragma once
/// The printed form of the summary's step indices (io/summary.hpp "outputs.<y>"), shared by
/// `uavmpc run -v`, `uavmpc metrics` and the reports: an undefined index reads "not defined
/// (<reason>)" from the summary's `not_defined` entry, never NaN, and a percentage below 1e-6 %
/// (the round-off of an exactly damped response, 1e-12 of the step) reads 0 (issue 14, items 4, 7).
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "io/summary.hpp"  // IsPercent, ShownValue

namespace uavmpc::io {

/// `indices[key]` as text with its unit ("0.8194 s", "0.44 %", "not defined (no net step …)").
/// indices: an object with the keys of io::StepIndicesJson and optionally `not_defined`.
std::string IndexText(const nlohmann::json& indices, const std::string& key, const std::string& unit);

/// One line per manoeuvre of `output` (its `maneuvers` array): kind, the change, its time, rise,
/// settling, overshoot and steady-state error. unit: the output's unit. Empty without manoeuvres.
std::vector<std::string> ManeuverLines(const nlohmann::json& output, const std::string& unit);

}  // namespace uavmpc::io
