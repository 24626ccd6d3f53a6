#pragma once
/// JSON helpers shared by the subcommands' reports.
#include <nlohmann/json.hpp>

#include "io/src/report_json.hpp"

namespace uavmpc::app {

/// A matrix as a JSON array of rows (io::MatrixRows, shared with the analyze report).
using io::MatrixRows;

}  // namespace uavmpc::app
