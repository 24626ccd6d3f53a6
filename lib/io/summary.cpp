#include "io/summary.hpp"

#include "io/src/report_json.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "analysis/step_metrics.hpp"
#include "analysis/time_domain.hpp"
#include "io/src/mission_summary.hpp"
#include "signals/turbulence.hpp"

namespace uavmpc::io {

std::string Fnv1a64(const std::string& text) {
  std::uint64_t h = 1469598103934665603ULL;
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ULL;
  }
  return fmt::format("{:016x}", h);
}

namespace {
nlohmann::json Num(double v) { return FiniteOrNull(v); }

nlohmann::json Violation(const Vector& t, const Vector& y, double limit, bool upper, bool held) {
  const auto v = analysis::ComputeLimitViolation(t, y, limit, upper, held);
  return {{"limit", limit},
          {"largest_violation", v.largest},
          {"violation_duration", v.duration},
          {"first_violation_time", Num(v.first_time)}};
}
}  // namespace

nlohmann::json StepIndicesJson(const Vector& t, const Vector& r, const Vector& y, double y_init, double y_final,
                               const analysis::StepInfoOptions& opt) {
  nlohmann::json out;
  const auto si = analysis::ComputeStepInfo(t, y, y_init, y_final, opt);
  out["rise_time"] = Num(si.rise_time);
  out["transient_time"] = Num(si.transient_time);
  out["settling_time"] = Num(si.settling_time);
  out["settling_min"] = Num(si.settling_min);
  out["settling_max"] = Num(si.settling_max);
  out["overshoot_percent"] = Num(si.overshoot);
  out["undershoot_percent"] = Num(si.undershoot);
  out["peak"] = Num(si.peak);
  out["peak_time"] = Num(si.peak_time);
  out["steady_state_error"] = Num(si.steady_state_error);
  const auto ii = analysis::ComputeIntegralIndices(t, r, y);
  out["iae"] = Num(ii.iae);
  out["ise"] = Num(ii.ise);
  out["itae"] = Num(ii.itae);
  out["itse"] = Num(ii.itse);
  return out;
}

nlohmann::json TimeDomainSummary(const scenario::Scenario& s, const sim::SimulationResult& result) {
  using nlohmann::json;
  const auto& trace = result.trace;
  const auto& dense = result.dense;
  const Vector t = trace.Column("t");
  const bool use_dense = dense.t.size() == (t.size() - 1) * dense.subdivisions + 1 && dense.subdivisions > 1;
  json j;
  j["metrics_computed_on"] = use_dense ? "dense output" : "controller samples";
  j["dense_output"] = {{"subdivisions", use_dense ? dense.subdivisions : 1},
                       {"step", s.simulation.sample_time / (use_dense ? dense.subdivisions : 1)},
                       {"points", use_dense ? dense.t.size() : t.size()}};
  analysis::StepInfoOptions opt;
  opt.settling_threshold = s.output.settling_band;
  opt.rise_low = s.output.rise_low;
  opt.rise_high = s.output.rise_high;
  const auto& limits = scenario::ControllerLimits(s.controller);
  json outputs = json::object();
  for (std::size_t oi = 0; oi < s.plant.outputs.size(); ++oi) {
    const auto& o = s.plant.outputs[oi];
    const Vector y = trace.Column("y_" + o.name);
    const Vector r = trace.Column("r_" + o.name);
    const auto iv = s.output.initial_value.find(o.name);
    const auto fv = s.output.final_value.find(o.name);
    const double y_init = iv != s.output.initial_value.end() ? iv->second : y(0);
    const double y_final = fv != s.output.final_value.end() ? fv->second : r(r.size() - 1);
    // The dense record: y from the integrator, r the scenario's reference signal at each time.
    Vector td = t, yd = y, rd = r;
    if (use_dense) {
      td = dense.t;
      yd = dense.y.col(static_cast<Index>(oi));
      rd.resize(td.size());
      const auto ref = s.references.find(o.name);
      for (Index k = 0; k < td.size(); ++k) rd(k) = ref != s.references.end() ? ref->second.Evaluate(td(k)) : 0.0;
    }
    json out;
    out["unit"] = o.unit;
    out["initial_value"] = y_init;
    out["final_value"] = y_final;
    out["initial_value_source"] = iv != s.output.initial_value.end() ? "scenario" : "y(0)";
    out["final_value_source"] = fv != s.output.final_value.end() ? "scenario" : "reference";
    if (t.size() >= 2) {
      const json idx = StepIndicesJson(td, rd, yd, y_init, y_final, opt);
      for (auto it = idx.begin(); it != idx.end(); ++it) out[it.key()] = it.value();
      if (use_dense) out["at_samples"] = StepIndicesJson(t, r, y, y_init, y_final, opt);
      json lim = json::object();
      const auto l = limits.find(o.name);
      if (l != limits.end()) {
        if (std::isfinite(l->second.min.front())) lim["min"] = Violation(td, yd, l->second.min.front(), false, false);
        if (std::isfinite(l->second.max.front())) lim["max"] = Violation(td, yd, l->second.max.front(), true, false);
      }
      out["limits"] = lim;
    }
    out["settling_band"] = s.output.settling_band;
    outputs[o.name] = out;
  }
  j["outputs"] = outputs;

  json inputs = json::object();
  for (const auto& i : s.plant.inputs) {
    const Vector u = trace.Column("u_" + i.name);
    const Vector du = trace.Column("du_" + i.name);
    json in;
    in["unit"] = i.unit;
    in["min"] = u.minCoeff();
    in["max"] = u.maxCoeff();
    in["final_value"] = u(u.size() - 1);
    if (t.size() >= 2) in["control_effort"] = Num(analysis::ControlEffort(t, u, true));
    in["total_variation"] = Num(analysis::TotalVariation(u));
    in["largest_move"] = du.cwiseAbs().maxCoeff();
    const auto l = limits.find(i.name);
    json lim = json::object();
    in["time_in_saturation"] = nullptr;  // no limit on this input
    if (l != limits.end() && t.size() >= 2) {
      const double lo = l->second.min.front(), hi = l->second.max.front();
      if (std::isfinite(lo) || std::isfinite(hi)) in["time_in_saturation"] = analysis::TimeInSaturation(t, u, lo, hi);
      if (std::isfinite(lo)) lim["min"] = Violation(t, u, lo, false, true);
      if (std::isfinite(hi)) lim["max"] = Violation(t, u, hi, true, true);
      const double mm = l->second.move_max.front();
      if (std::isfinite(mm)) {
        const auto mv = analysis::ComputeMoveViolation(du, mm);
        lim["move_max"] = {{"limit", mm}, {"largest_violation", mv.largest}, {"violation_samples", mv.samples}};
      }
    }
    in["limits"] = lim;
    inputs[i.name] = in;
  }
  j["inputs"] = inputs;
  return j;
}

nlohmann::json BuildSummaryJson(const scenario::Scenario& s, const sim::SimulationResult& result,
                                const Provenance& provenance) {
  using nlohmann::json;
  const auto& trace = result.trace;
  const auto& stats = result.stats;
  json j;
  j["scenario"] = {{"name", s.name}, {"file", s.source}, {"hash_fnv1a64", provenance.scenario_hash}};
  j["provenance"] = {{"tool", "uavmpc"},
                     {"version", provenance.tool_version},
                     {"git_revision", provenance.git_revision},
                     {"command_line", provenance.command_line}};
  const Vector t = trace.Column("t");
  j["samples"] = trace.num_rows();
  j["sample_time"] = s.simulation.sample_time;
  // Run health (sim::RunHealth): a diverged run's indices cover its samples up to the divergence.
  const auto& health = result.health;
  j["run_status"] = health.diverged ? "diverged" : "ok";
  if (health.diverged) {
    const double v = health.value;
    j["divergence"] = {{"time", health.time},
                       {"signal", health.signal},
                       {"value", std::isfinite(v) ? json(v)
                                                  : json(std::isnan(v) ? "nan"
                                                         : v > 0       ? "inf"
                                                                       : "-inf")},
                       {"bound", health.bound},
                       {"message", health.message}};
  } else {
    j["divergence"] = nullptr;
  }
  j["seed"] = s.mission.seed;  // sensor noise and turbulence (issue 5)
  if (s.mission.turbulence) {
    const auto& tc = s.mission.turbulence->conditions;
    const auto ti = signals::Intensity(tc);
    j["turbulence"] = {{"model", signals::ToString(tc.model)},
                       {"severity", signals::ToString(tc.severity)},
                       {"noise_sample_time", s.mission.turbulence->noise_sample_time},
                       {"sigma_m_per_s", {{"u", ti.sigma_u}, {"v", ti.sigma_v}, {"w", ti.sigma_w}}},
                       {"scale_length_m", {{"u", ti.length_u}, {"v", ti.length_v}, {"w", ti.length_w}}}};
  }
  const json td = TimeDomainSummary(s, result);
  for (const char* key : {"metrics_computed_on", "dense_output", "outputs", "inputs"}) j[key] = td[key];
  if (s.flight_mission.enabled) j["mission"] = MissionSummary(s, trace);  // io/src/mission_summary.hpp

  const int steps = static_cast<int>(stats.step_time_us.size());
  j["qp"] = {{"unconstrained", stats.unconstrained},
             {"solved", stats.qp_solved},
             {"max_iterations", stats.qp_max_iterations},
             {"infeasible", stats.qp_infeasible},
             {"soft_limit_active", stats.qp_soft_active},
             {"fallbacks", stats.fallbacks},
             {"fallback_policy", control::ToString(scenario::ControllerFallback(s.controller))},
             {"iterations_total", stats.qp_iterations_total},
             {"iterations_max", stats.qp_iterations_max},
             {"iterations_mean", steps ? static_cast<double>(stats.qp_iterations_total) / steps : 0.0}};

  std::vector<double> times = stats.step_time_us;
  std::sort(times.begin(), times.end());
  const double mean = times.empty() ? 0.0 : std::accumulate(times.begin(), times.end(), 0.0) / times.size();
  const double p95 = times.empty() ? 0.0 : times[static_cast<std::size_t>(std::ceil(0.95 * times.size())) - 1];
  j["controller_step_time_us"] = {{"mean", mean},
                                  {"p95", p95},
                                  {"max", times.empty() ? 0.0 : times.back()},
                                  {"sample_period_us", s.simulation.sample_time * 1e6}};
  const auto& is = stats.integrator;
  const auto& iset = s.simulation.integrator;
  const ode::Method method = stats.integrator_method;  // as run (auto resolved)
  if (method == ode::Method::kZoh) {
    j["integrator"] = {{"library", "uavmpc exact ZOH"},
                       {"method", ode::ToString(method)},
                       {"requested", ode::ToString(iset.method)},
                       {"max_step", iset.max_step_size},
                       {"steps", is.steps},
                       {"exponentials", is.exponentials}};
    return j;
  }
  j["integrator"] = {{"library", "SUNDIALS CVODE"},
                     {"method", ode::ToString(method)},
                     {"requested", ode::ToString(iset.method)},
                     {"rtol", iset.relative_tolerance},
                     {"atol", iset.absolute_tolerance},
                     {"steps", is.steps},
                     {"rhs_evaluations", is.rhs_evaluations},
                     {"jacobian_evaluations", is.jacobian_evaluations},
                     {"linear_solver_setups", is.linear_solver_setups},
                     {"nonlinear_iterations", is.nonlinear_iterations},
                     {"nonlinear_convergence_failures", is.nonlinear_convergence_failures},
                     {"error_test_failures", is.error_test_failures},
                     {"reinitialisations", is.reinitialisations}};
  return j;
}

std::string BuildSummary(const scenario::Scenario& s, const sim::SimulationResult& result,
                         const Provenance& provenance) {
  return BuildSummaryJson(s, result, provenance).dump();
}

}  // namespace uavmpc::io
