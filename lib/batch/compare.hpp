#pragma once
/// Controller comparison (`uavmpc compare`): several scenarios that describe the same task with
/// different controllers, run one after the other, one KPI table side by side.
///
/// "The same task": every top-level section of the effective scenarios (scenario::ToYaml) except
/// `name`, `description` and `controller` must be identical text, i.e. plant, disturbances,
/// references, simulation and output options (and any section added to the schema later). The
/// first difference is reported with its key path, reconstructed from the indentation of the
/// emitted YAML (block maps and `- ` sequence items), and both values.
///
/// Output directory: DIR/<label>/{scenario.yaml, trace.csv, summary.json} per controller, and
/// DIR/compare.csv (rows = KPIs, columns = `kpi` then one per controller; rows `status`,
/// `exit_code`, `file` first), DIR/compare.json ({"controllers": [{label, file, status, exit_code,
/// error, kpis: {name: value|null}}], "kpis": [names]}). Files in DIR are replaced (like `run -o`).
/// A label is the scenario's name (a variant's own label), made unique with `-2`, `-3`, … and restricted to
/// [A-Za-z0-9_.-].
#include <string>
#include <vector>

#include "batch/table.hpp"

namespace uavmpc::batch {

/// Every difference between the tasks of two effective scenarios (their --print-config YAML; the
/// sections of Compared: not name, description, controller, guidance, faults), in document order,
/// one string each: "key.path: A vs B" for a value that differs (values in YAML flow form), "key.path:
/// only in the first (V)" / "only in the second (V)" for a key one side lacks (reported once, at the
/// highest such key). Empty: the same task.
std::vector<std::string> TaskDifferences(const std::string& yaml_a, const std::string& yaml_b);

/// A controller variant of the first scenario: its file loaded with the common overrides and then
/// these (`uavmpc compare A.yaml --variant "P10:controller.prediction_horizon=10"`).
struct CompareVariant {
  std::string label;
  std::vector<std::string> overrides;
};

/// "LABEL:key=value;key=value" → CompareVariant (overrides split at ';', so list values with
/// commas are fine). Throws UsageError (exit 64) naming the text if LABEL or an override is empty or
/// an override has no '='.
CompareVariant ParseVariant(const std::string& text);

struct CompareOptions {
  std::vector<std::string> files;
  std::vector<CompareVariant> variants;  ///< after the files, each applied to files[0]
  std::vector<std::string> overrides;    ///< applied to every scenario
  std::string dir;                       ///< empty: run and tabulate only, write nothing
  std::string command_line;
};

struct CompareEntry {
  std::string label, file;
  std::string status;  ///< ok | failed
  int exit_code = 0;
  std::string error;
  Kpis kpis;
  std::string trace_path;  ///< empty if not written
};

struct CompareResult {
  std::vector<CompareEntry> entries;
  std::vector<std::string> kpi_names;                             ///< union, in order of first appearance
  std::vector<std::pair<std::string, std::string>> signal_units;  ///< the task's inputs and outputs → unit
};

/// Loads all scenarios (ScenarioError, exit 2, on any that does not load), checks that they
/// describe the same task (ScenarioError naming the file and first difference), runs each (a run
/// that fails is recorded, the others go on) and writes DIR. Throws IoError.
CompareResult RunCompare(const CompareOptions& options);

/// Whether a KPI is one of the headline set `compare` shows by default: per output rise_time,
/// settling_time, overshoot_percent, steady_state_error, iae and each manoeuvre's rise, settling and
/// overshoot; per input time_in_saturation, control_effort, total_variation; qp.infeasible,
/// qp.fallbacks, qp.iterations_max; controller_step_time_us.max; every mission.* KPI. The rest
/// (integrator statistics, settling_min/max, ISE, ITAE, limit details, …) is behind --all.
bool IsHeadlineKpi(const std::string& name);

/// Text table: one row per KPI, one column per controller; numbers with 6 significant digits
/// (a percentage below 1e-6 % — round-off — as 0), undefined as "-". `prefixes` (may be empty)
/// keeps only KPIs starting with one of them; without prefixes, only the headline KPIs that some
/// controller has (not undefined for all) unless `all`. `hidden` (optional) receives the number of KPIs left out.
std::string FormatCompareTable(const CompareResult& r, const std::vector<std::string>& prefixes, bool all = false,
                               std::size_t* hidden = nullptr);

}  // namespace uavmpc::batch
