#pragma once
/// The run summary (JSON): step indices and integral costs per output, control effort per input,
/// QP and integrator statistics, controller step timing, provenance.
#include <nlohmann/json.hpp>
#include <string>

#include "analysis/step_metrics.hpp"
#include "scenario/scenario.hpp"
#include "sim/simulator.hpp"

namespace uavmpc::io {

struct Provenance {
  std::string tool_version, git_revision, command_line, scenario_hash;
};

/// FNV-1a 64-bit hash of text, as 16 hex digits (used for the scenario's effective configuration).
std::string Fnv1a64(const std::string& text);

/// Step indices (analysis::ComputeStepInfo: rise_time, transient_time, settling_time, settling_min,
/// settling_max, overshoot_percent, undershoot_percent, peak, peak_time, steady_state_error) and
/// integral indices (iae, ise, itae, itse against r) of one record t, r, y (sizes equal) with explicit
/// initial and final values; undefined values are null. Shared by the summary and `uavmpc metrics`.
nlohmann::json StepIndices(const Vector& t, const Vector& r, const Vector& y, double y_init, double y_final,
                           const analysis::StepInfoOptions& opt);

/// The time-domain part of the summary (also `uavmpc analyze`'s): `metrics_computed_on`,
/// `dense_output`, `outputs.<y>` (step and integral indices on the dense record when the run has
/// one, else on the samples; `at_samples`: the same on the controller samples; `limits.min/max`:
/// largest violation and its total duration for each output limit of the controller) and
/// `inputs.<u>` (control effort ∫u² of the held input, Σ|Δu|, time in saturation, limit and
/// move-limit violations). Undefined values are null.
nlohmann::json TimeDomainSummary(const scenario::Scenario& s, const sim::SimulationResult& result);

nlohmann::json BuildSummary(const scenario::Scenario& s, const sim::SimulationResult& result,
                            const Provenance& provenance);

}  // namespace uavmpc::io
