#pragma once
/// The JSON documents of io (run summary, analyze report) as nlohmann::json values, for the
/// implementation files of io, batch and the app. Not a public header: the public API (io/*.hpp,
/// batch/*.hpp) carries these documents as JSON text so that no third-party type but Eigen appears
/// in it (issue 12, item 6); a library user parses the text with any JSON reader.
#include <cmath>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "analysis/step_metrics.hpp"
#include "core/types.hpp"
#include "io/summary.hpp"
#include "scenario/scenario.hpp"
#include "sim/simulator.hpp"

namespace uavmpc::io {

/// A matrix as a JSON array of rows (r × c → [[…c…] × r]), as MATLAB/Octave jsondecode reads it.
nlohmann::json MatrixRows(const Matrix& m);

/// A finite number, or null (an undefined index) — the summary's encoding.
inline nlohmann::json FiniteOrNull(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

/// The report's number encoding: ±inf as the strings "inf" / "-inf" (a margin without crossing),
/// NaN as null, finite values as numbers; ReportValue reads it back (booleans as 1/0, anything
/// else NaN).
nlohmann::json ReportNumber(double v);
double ReportValue(const nlohmann::json& j);

/// Step indices (analysis::ComputeStepInfo: rise_time, transient_time, settling_time, settling_min,
/// settling_max, overshoot_percent, undershoot_percent, peak, peak_time, steady_state_error) and
/// integral indices (iae, ise, itae, itse against r) of one record t, r, y (sizes equal) with explicit
/// initial and final values; undefined values are null and `not_defined` says why
/// (analysis::UndefinedStepIndices). Shared by the summary and `uavmpc metrics`.
nlohmann::json StepIndicesJson(const Vector& t, const Vector& r, const Vector& y, double y_init, double y_final,
                               const analysis::StepInfoOptions& opt);

/// The summary's `maneuvers` array (analysis::FindManeuvers) of one record t, r, y: per manoeuvre
/// kind, start_time, end_time, from, to, initial_value, change_end_time and the StepIndicesJson of
/// its samples from y_init = y(start) to y_final = to (step indices null with a reason when the
/// reference is still changing at the record's end).
nlohmann::json ManeuversJson(const Vector& t, const Vector& r, const Vector& y, const analysis::StepInfoOptions& opt);

/// What io::BuildSummary and io::AnalyzeScenario return as text (same arguments).
nlohmann::json BuildSummaryJson(const scenario::Scenario& s, const sim::SimulationResult& result,
                                const Provenance& provenance);
nlohmann::json AnalyzeScenarioJson(const scenario::Scenario& s, const std::string& command_line, bool loop_matrices,
                                   std::vector<std::string>* warnings);

/// The time-domain part of the summary (also `uavmpc analyze`'s): `metrics_computed_on`,
/// `dense_output`, `outputs.<y>` (step and integral indices on the dense record when the run has
/// one, else on the samples; `at_samples`: the same on the controller samples; `limits.min/max`:
/// largest violation and its total duration for each output limit of the controller) and
/// `inputs.<u>` (control effort ∫u² of the held input, Σ|Δu|, time in saturation, limit and
/// move-limit violations). Undefined values are null.
nlohmann::json TimeDomainSummary(const scenario::Scenario& s, const sim::SimulationResult& result);

namespace detail {
class RecordSource;
}
/// The same from a record in memory or spilled while the run streamed (io/src/record_source.hpp);
/// stats and health from result (its trace unused).
nlohmann::json TimeDomainSummary(const scenario::Scenario& s, const detail::RecordSource& record);
nlohmann::json BuildSummaryJson(const scenario::Scenario& s, const sim::SimulationResult& result,
                                const detail::RecordSource& record, const Provenance& provenance);

/// FlattenSummary (summary.hpp) of the document itself.
SummaryKpis FlattenSummaryDocument(const nlohmann::json& summary);

}  // namespace uavmpc::io
