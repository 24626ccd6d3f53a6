#pragma once
/// The controller's design report of `uavmpc info` (and of the stepping API's
/// uavmpc::Stepper::DesignReportJson): per controller type its gains, horizons, closed-loop and
/// observer eigenvalues, Riccati checks and design warnings, and the top-level estimator's.
/// JSON always; the human-readable text too when a stream is given.
#include <cstdio>
#include <string>

#include "scenario/build.hpp"
#include "scenario/scenario.hpp"

namespace uavmpc::io {

/// The report as JSON text (indented by 2). text: where the human-readable report is written as
/// it is made (nullptr: nowhere). Throws InvalidArgument if setup's controller is not the scenario's type.
std::string DesignReport(const scenario::Scenario& s, const scenario::RunSetup& setup, std::FILE* text = nullptr);

}  // namespace uavmpc::io
