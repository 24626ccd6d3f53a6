#pragma once
/// The run summary (JSON text; io/src/report_json.hpp builds it): step indices and integral costs per output, control
/// effort per input, QP and integrator statistics, controller step timing, provenance.
#include <string>
#include <utility>
#include <vector>

#include "analysis/step_metrics.hpp"
#include "scenario/scenario.hpp"
#include "sim/simulator.hpp"

namespace uavmpc::io {

struct Provenance {
  std::string tool_version, git_revision, command_line, scenario_hash;
};

/// FNV-1a 64-bit hash of text, as 16 hex digits (used for the scenario's effective configuration).
std::string Fnv1a64(const std::string& text);

/// A summary's numbers, each named by its path (batch::FlattenSummary, batch/table.hpp, has the rules).
using SummaryKpis = std::vector<std::pair<std::string, double>>;

/// The summary JSON text flattened to named numbers (the rules: batch/table.hpp). Throws
/// InvalidArgument if the text is not JSON (e.g. a file truncated while written).
SummaryKpis FlattenSummary(const std::string& summary_json);

/// The whole run summary as compact JSON text (the `--summary` file, docs/outputs.md).
std::string BuildSummary(const scenario::Scenario& s, const sim::SimulationResult& result,
                         const Provenance& provenance);

/// Whether an index or KPI name is a percentage (ends in `_percent`).
bool IsPercent(const std::string& key);
/// The value as printed: a percentage below 1e-6 % (the round-off of an exactly damped response,
/// 1e-12 of the step) is 0, anything else unchanged (io/src/index_text.hpp prints it so).
double ShownValue(const std::string& key, double value);

}  // namespace uavmpc::io
