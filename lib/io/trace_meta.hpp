#pragma once
/// The trace's metadata sidecar (issue 14, item 1): beside TRACE.csv, `uavmpc run` (and every
/// run directory of `compare` and `sweep`) writes TRACE.meta.json with what a plot or a report
/// needs and the CSV cannot carry without breaking the scripts that read it (pandas, gnuplot, a
/// spreadsheet keep reading a plain one-line header):
///
///   { "format": "uavmpc trace metadata", "version": 1,
///     "scenario": {"name", "description", "file"},
///     "sample_time": Δt [s],
///     "units":   {column: unit} for every column of the trace ("" for a count or a code),
///     "signals": {column: readable label}  ("p", "p reference", "delta_a applied", …),
///     "limits":  {signal: {"min", "max"}} the controller's limits on its inputs and outputs and
///                the actuator model's position limits, whichever is tighter (±inf omitted) }
///
/// Units come from the scenario's `unit:` of each signal, for every column family of
/// sim/trace_layout.hpp: t [s]; r_, y_, ym_, yhat_ (the output's unit); u_, du_, ua_ (the input's);
/// d_ (the disturbance's; gusts m/s or rad/s); x_, xhat_ (the state's); qp_status, qp_iterations,
/// qp_active, fault_* ("": codes and counts); and the flight-path mission's columns (north, east, along_track,
/// cross_track, separation_* [m]; heading, course, heading_error [rad]; bank_command in the bank output's unit).
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "scenario/scenario.hpp"

namespace uavmpc::io {

/// One signal's limits in the sidecar (±inf: that side is not limited, and not written).
struct TraceLimit {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
};

/// The sidecar's content.
struct TraceMeta {
  bool found = false;                          ///< ReadTraceMeta: a sidecar was there (MakeTraceMeta: true)
  std::string name, description, file;         ///< the scenario's
  double sample_time = 0.0;                    ///< Δt [s] (0: not given)
  std::map<std::string, std::string> units;    ///< column → unit
  std::map<std::string, std::string> signals;  ///< column → readable label
  std::map<std::string, TraceLimit> limits;    ///< signal name → limits
};

/// TRACE.csv → TRACE.meta.json (any other name: NAME.meta.json).
std::string TraceMetaPath(const std::string& trace_path);

/// The unit of trace column `column` of scenario s; throws InvalidArgument for a column it does
/// not know (so that a new trace column cannot ship without one).
std::string ColumnUnit(const scenario::Scenario& s, const std::string& column);

/// The sidecar of a trace of s with these columns.
TraceMeta MakeTraceMeta(const scenario::Scenario& s, const std::vector<std::string>& columns);

/// The sidecar file's text: the JSON document above, indented by 2, with a final newline.
std::string TraceMetaText(const TraceMeta& meta);
inline std::string TraceMetaText(const scenario::Scenario& s, const std::vector<std::string>& columns) {
  return TraceMetaText(MakeTraceMeta(s, columns));
}

/// What a plot reads back: the sidecar of a trace if it exists (found = true), else an empty one (a
/// CSV from elsewhere, or from before the sidecar). Members of the wrong JSON type are skipped.
/// Throws IoError for a sidecar that is not valid JSON or not an object.
TraceMeta ReadTraceMeta(const std::string& trace_path);

}  // namespace uavmpc::io
