#pragma once
/// KPI tables: the summary JSON (text, io::RunOutput::summary_json) of a run flattened to named numbers, and the CSV
/// cells of the sweep and comparison tables.
///
/// Flattening (FlattenSummary; the walk itself is io::FlattenSummary, io/summary.hpp, which a run
/// can also apply to its summary document, RunParts::summary_kpis), generic so that new summary
/// keys appear without code changes:
///  * every top-level object of the summary except `scenario` and `provenance` (metadata) is walked;
///    top-level scalars (`samples`, `sample_time`, …) are configuration, not KPIs, and are skipped;
///  * numeric leaves become columns named by their dotted path, booleans become 1/0, strings are
///    skipped, array elements are named by their index (`a.b.0`), JSON null becomes NaN;
///  * the per-signal objects drop their prefix: `outputs.p.settling_time` is `p.settling_time`,
///    `inputs.delta_a.control_effort` is `delta_a.control_effort` (signal names are unique), unless
///    the signal's name equals a top-level key of the summary (then the full path is kept);
///  * order: `outputs`, then `inputs`, then `qp`, then the other objects by name; inside an object,
///    keys by name.
///
/// CSV (RFC 4180): cells with a comma, quote, CR or LF are quoted, quotes doubled. Numbers are
/// written in the shortest form that reads back to the same double; NaN (undefined, JSON null, or
/// a KPI the row does not have) is an EMPTY cell.
#include <string>
#include <utility>
#include <vector>

namespace uavmpc::batch {

using Kpis = std::vector<std::pair<std::string, double>>;

/// Throws InvalidArgument if summary_json is not JSON (e.g. a file truncated while written).
Kpis FlattenSummary(const std::string& summary_json);

/// `outputs.p.rise_time` → `p.rise_time` for a summary whose outputs include p (what FlattenSummary
/// would name it); other names unchanged.
std::string KpiName(const std::string& summary_json, const std::string& full_path);

/// The unit of a KPI named as FlattenSummary names it, from its last component and the unit of
/// its signal (signal_units: signal name → unit, e.g. the scenario's inputs and outputs): *_time,
/// *.time, time_in_saturation, violation_duration, capture/completion times [s]; *_percent [%];
/// peak, steady_state_error, settling_min/max, min, max, final_value, largest_move, total_variation,
/// from, to, initial_value and the limits' values [the signal's unit]; iae [u·s], ise and
/// control_effort [u²·s], itae [u·s²], itse [u²·s²]; the mission's distances [m], max_bank
/// [deg], airspeed [m/s]; controller_step_time_us.* [us]; "" for counts, fractions and what it
/// cannot tell.
std::string KpiUnit(const std::string& name, const std::vector<std::pair<std::string, std::string>>& signal_units);

/// signal → unit of a run summary's `outputs` and `inputs` (each entry's `unit`), for KpiUnit.
std::vector<std::pair<std::string, std::string>> SignalUnits(const std::string& summary_json);

std::string CsvCell(const std::string& text);
std::string CsvNumber(double v);
/// One CSV record (no trailing newline) from cells (quoted as needed).
std::string CsvRow(const std::vector<std::string>& cells);
/// Splits one CSV record (RFC 4180 quoting; the record has no embedded newline).
/// Throws std::invalid_argument on an unterminated quote.
std::vector<std::string> ParseCsvRow(const std::string& line);

}  // namespace uavmpc::batch
