#pragma once
/// Controller design by time- and frequency-domain indices (`uavmpc tune`): minimise one metric of
/// a scenario's run over numeric scenario parameters, subject to requirements on other metrics,
/// with a derivative-free NLopt algorithm (batch/optimize.hpp). Each evaluation is one in-process
/// run (io::RunScenario) of the scenario text with the parameters as `--set` overrides, after the
/// fixed overrides; deterministic.
///
/// Parameter spec:  KEY=LO:HI[:log][@X0]
///  * KEY a scenario key path as for `--set`, whose value in the effective scenario (every default
///    filled in) is a number; LO < HI numbers; `:log` optimises log10 of the value (needs LO > 0);
///  * X0 the start (within [LO, HI]); default: the scenario's current value clipped into the bounds.
///  * A key the loader reads as a whole number (e.g. controller.prediction_horizon) is ROUNDED to the
///    nearest integer at each evaluation (the optimiser then sees a piecewise-constant function; a
///    sweep is usually the better tool for integers); the report marks it `integer`.
/// Requirement spec:  METRIC<=V  or  METRIC>=V  (V a number).
/// Metrics: the KPIs of the run summary as FlattenSummary names them (p.iae, p.overshoot_percent,
/// delta_a.control_effort, …) and, computed only when a requested metric needs them, the loop
/// margins of the `uavmpc analyze` report (io::AnalyzeScenario): per plant input I
///   margins.I.gain_margin_db, margins.I.phase_margin_deg, margins.I.delay_margin_s,
///   margins.I.disk_gain_margin_db, margins.I.disk_phase_margin_deg, margins.I.sensitivity_peak_db,
///   margins.I.complementary_sensitivity_peak
/// and the same names without I (margins.gain_margin_db, …): the worst over the inputs (the
/// smallest margin, the largest peak); plus margins.spectral_radius and margins.closed_loop_stable
/// (1/0). A margin without a crossing is +inf (meets any ≥ requirement).
/// A point is infeasible when its run fails (ScenarioError, NumericalError) or the objective or a
/// requirement's metric is undefined (NaN, e.g. a settling time of a run that never settles) or the
/// objective is infinite; NLopt then sees a large finite penalty (OptimizeOptions::penalty).
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "batch/montecarlo.hpp"
#include "batch/optimize.hpp"
#include "batch/table.hpp"

namespace uavmpc::batch {

struct TuneParameter {
  std::string key;
  double lower = 0.0, upper = 0.0;
  bool log = false;
  std::optional<double> start;  ///< X0 as given
  std::string spec;             ///< as given
};
/// Parses KEY=LO:HI[:log][@X0]. Throws UsageError quoting the spec.
TuneParameter ParseTuneParameter(const std::string& spec);

/// The optimiser's variable of a parameter value: log10(value) for a log scale, else the value.
double ToOptimizer(const TuneParameter& p, double value);
/// The parameter value of an optimiser variable (10^x for a log scale), clipped into [LO, HI]
/// (10^log10(HI) may round above HI). Whole-number keys are rounded after this (RunTune).
double FromOptimizer(const TuneParameter& p, double x);

struct Requirement {
  std::string metric;
  bool at_most = true;  ///< METRIC<=V (else METRIC>=V)
  double bound = 0.0;
  std::string spec;
  /// Whether `value` meets it; a value that is not defined (NaN) never does.
  bool Met(double value) const { return !std::isnan(value) && (at_most ? value <= bound : value >= bound); }
};
/// Parses METRIC<=V or METRIC>=V. Throws UsageError quoting the spec.
Requirement ParseRequirement(const std::string& spec);

struct TuneOptions {
  std::string scenario_path;
  std::vector<std::string> fixed_overrides;  ///< `--set`, before the parameters
  /// `--seeds`: each evaluation runs once per seed (with `uncertain` drawn per seed) and the
  /// metrics are statistics over the runs, named KPI:STAT (EvaluateCampaignMetrics); empty: one run.
  std::vector<std::uint64_t> seeds;
  std::vector<UncertainParameter> uncertain;
  std::vector<TuneParameter> parameters;
  std::string objective;  ///< metric to minimise (or maximise)
  bool maximize = false;  ///< maximise the objective (NLopt minimises its negative)
  std::vector<Requirement> requirements;
  Algorithm algorithm = Algorithm::kCobyla;
  int max_evals = 60;
  double xtol = 1e-6;
  std::string command_line;
};

/// The metrics of one scenario run (see above); with_margins adds the margins.* names (nothing if
/// the controller has no linear model). Throws what RunScenario / AnalyzeScenario throw. A run that
/// diverged (sim::RunHealth) sets *diverged to its message when given (its metrics cover the run up
/// to the divergence only: never a result to optimise).
Kpis EvaluateMetrics(const std::string& scenario_text, const std::string& source,
                     const std::vector<std::string>& overrides, bool with_margins, std::string* diverged = nullptr);

/// The statistics of a campaign evaluation: for every KPI of EvaluateMetrics, KPI:mean, KPI:std,
/// KPI:min, KPI:p5, KPI:p50, KPI:p95, KPI:max over one run per seed (scenario key `seed` set to
/// it, each uncertain parameter drawn for it as in `sweep --seeds --uncertain`). A run that fails
/// or diverges makes the evaluation fail: *error names the seed (then the result is empty).
Kpis EvaluateCampaignMetrics(const std::string& scenario_text, const std::string& source,
                             const std::vector<std::string>& overrides, const std::vector<std::uint64_t>& seeds,
                             const std::vector<UncertainParameter>& uncertain, bool with_margins, std::string* error);

/// Whether a metric name needs the analysis (margins.*).
bool IsMarginMetric(const std::string& name);

struct TuneResult {
  std::string report_json;  ///< the --report JSON (compact text)
  std::string tuned_yaml;   ///< the best point's effective scenario (empty if no point ran)
  std::string history_csv;  ///< the --history CSV
  bool feasible = false;    ///< the best point meets every requirement
  std::vector<std::string> best_overrides;
};

/// Validates everything first (file, parameters, metrics, algorithm; UsageError / ScenarioError /
/// IoError, nothing run), then optimises. Files are the caller's business.
TuneResult RunTune(const TuneOptions& options);

}  // namespace uavmpc::batch
