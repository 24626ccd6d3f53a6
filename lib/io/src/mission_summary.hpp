#pragma once
/// The `mission` part of the run summary (issue 11, item 5) for a flight-path mission (a scenario
/// with `mission:`), from the trace's mission columns (docs/outputs.md, docs/missions.md):
///   cross_track: rms, max_abs [m] over the whole run, and rms_after_capture, max_abs_after_capture;
///   capture_time [s]: the first sample from which |e_y| ≤ capture_band (1 m) to the end (null if never);
///   max_bank [rad]: max |φ| of the bank output;
///   separation.<name>: min [m] (signed distance to the keep-out boundary, margin included) and
///   min_time [s], time_inside [s] (samples with separation < 0, times Δt);
///   time_inside_keep_out [s]: samples inside any region, times Δt (target 0).
/// Undefined values are null.
#include <nlohmann/json.hpp>

#include "scenario/scenario.hpp"

namespace uavmpc::io {

inline constexpr double kCaptureBand = 1.0;  ///< [m]

namespace detail {
class RecordSource;
}
/// Null when the scenario has no mission: block or the trace lacks the columns. One pass over the
/// record's samples (io/src/record_source.hpp), constant memory.
nlohmann::json MissionSummary(const scenario::Scenario& s, const detail::RecordSource& record);

}  // namespace uavmpc::io
