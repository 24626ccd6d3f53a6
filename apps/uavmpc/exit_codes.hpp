#pragma once
/// The exit codes of every uavmpc command (documented in README "Exit codes").
namespace uavmpc::app {
enum ExitCode : int {
  kOk = 0,
  kScenarioError = 2,       ///< the scenario (file, YAML, schema, values, --set) is invalid
  kNumericalError = 3,      ///< a computation failed at run time (integrator failure, …)
  kIoError = 4,             ///< an output file could not be written, or an input file read
  kNoFeasiblePoint = 5,     ///< tune: no evaluated point meets every requirement (the report is still written)
  kDiverged = 6,            ///< run: the closed loop diverged (trace and summary up to then are written)
  kIncomplete = 7,          ///< collect --require-complete: some point is missing (the table is still written)
  kRequirementsNotMet = 8,  ///< report: a --require is not met (the report is still written)
  kUsageError = 64,         ///< bad command-line usage (EX_USAGE)
  kTimeLimit = 124,         ///< --timeout reached (as timeout(1)); nothing written
  kInternalError = 70,      ///< a bug: please report it (EX_SOFTWARE)
};
}  // namespace uavmpc::app
