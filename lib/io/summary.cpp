#include "io/summary.hpp"

#include "io/src/report_json.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <optional>

#include "analysis/maneuvers.hpp"
#include "analysis/step_metrics.hpp"
#include "analysis/time_domain.hpp"
#include "core/constants.hpp"
#include "core/error.hpp"
#include "io/src/mission_summary.hpp"
#include "io/src/record_source.hpp"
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

nlohmann::json ViolationJson(const analysis::LimitViolation& v, double limit) {
  return {{"limit", limit},
          {"largest_violation", v.largest},
          {"violation_duration", v.duration},
          {"first_violation_time", Num(v.first_time)}};
}

nlohmann::json IndicesJson(const analysis::StepInfo& si, const analysis::IntegralIndices& ii) {
  nlohmann::json out;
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
  out["iae"] = Num(ii.iae);
  out["ise"] = Num(ii.ise);
  out["itae"] = Num(ii.itae);
  out["itse"] = Num(ii.itse);
  return out;
}

/// One output's indices on one record (the dense one or the samples), fed point by point; lo, hi
/// the controller's limits on it (NaN: none).
struct OutputIndices {
  analysis::StepInfoAccumulator step;
  analysis::IntegralIndicesAccumulator integral;
  double lo, hi;
  std::optional<analysis::LimitViolationAccumulator> min, max;
  OutputIndices(double y_init, double y_final, const analysis::StepInfoOptions& opt, double lo_, double hi_)
      : step(y_init, y_final, opt), lo(lo_), hi(hi_) {
    if (std::isfinite(lo)) min.emplace(lo, false, false);
    if (std::isfinite(hi)) max.emplace(hi, true, false);
  }
  void Add(double t, double r, double y) {
    step.Add(t, y);
    integral.Add(t, r, y);
    if (min) min->Add(t, y);
    if (max) max->Add(t, y);
  }
  nlohmann::json Json() const { return IndicesJson(step.Result(), integral.Result()); }
  nlohmann::json Limits() const {
    nlohmann::json lim = nlohmann::json::object();
    if (min) lim["min"] = ViolationJson(min->Result(), lo);
    if (max) lim["max"] = ViolationJson(max->Result(), hi);
    return lim;
  }
};

/// Adds `not_defined` to out: why each null step index of info is null (never a bare NaN in a
/// report: issue 14, item 4).
void AddReasons(nlohmann::json& out, const analysis::StepInfo& info, double y_init, double y_final,
                const analysis::StepInfoOptions& opt) {
  const auto why = analysis::UndefinedStepIndices(info, y_init, y_final, opt);
  if (!why.empty()) out["not_defined"] = why;
}

/// The JSON of one output's step indices with their reasons.
nlohmann::json IndicesWithReasons(const OutputIndices& x, double y_init, double y_final,
                                  const analysis::StepInfoOptions& opt) {
  nlohmann::json out = x.Json();
  AddReasons(out, x.step.Result(), y_init, y_final, opt);
  return out;
}

/// The step keys of IndicesJson (the integral indices are defined on every record).
constexpr const char* kStepKeys[] = {"rise_time",    "transient_time",    "settling_time",      "settling_min",
                                     "settling_max", "overshoot_percent", "undershoot_percent", "peak",
                                     "peak_time",    "steady_state_error"};

/// One output's manoeuvres (analysis/maneuvers.hpp) and their indices on the record the summary
/// uses (the dense one when the run has it: sample k is dense point k·n).
struct OutputManeuvers {
  std::vector<analysis::Maneuver> list;
  std::vector<OutputIndices> indices;
  std::vector<double> y_init;
};

/// One input's effort, variation, saturation and limit indices on the samples (u held).
///  lo, hi: the controller's limits on its command u (every controller type: CommandLimits);
///  act_lo, act_hi, rate_max: the actuator model's position and rate limits, checked on the
///  applied surface position ua_ (the trace has it whenever there is an actuator model or a fault).
///  The input is saturated while the command sits at a controller limit or the surface at an
///  actuator limit; the rate limit is checked on each sample interval's mean surface rate.
struct InputIndices {
  Index u = -1, du = -1, ua = -1;
  double lo = kNaN, hi = kNaN, move_max = kInf;
  double act_lo = -kInf, act_hi = kInf, rate_max = kInf;
  double min = kInf, max = -kInf, largest_move = 0.0;
  double t_prev = 0, ua_prev = 0, rate_limited_time = 0, either_time = 0;
  Index rate_limited_intervals = 0;
  bool seen = false, prev_either = false;
  analysis::ControlEffortAccumulator effort{true};
  analysis::TotalVariationAccumulator variation;
  std::optional<analysis::SaturationAccumulator> command, surface;
  std::optional<analysis::LimitViolationAccumulator> below, above;
  std::optional<analysis::MoveViolationAccumulator> moves;
};
}  // namespace

nlohmann::json StepIndicesJson(const Vector& t, const Vector& r, const Vector& y, double y_init, double y_final,
                               const analysis::StepInfoOptions& opt) {
  const analysis::StepInfo si = analysis::ComputeStepInfo(t, y, y_init, y_final, opt);
  nlohmann::json out = IndicesJson(si, analysis::ComputeIntegralIndices(t, r, y));
  AddReasons(out, si, y_init, y_final, opt);
  return out;
}

namespace {
/// One entry of a `maneuvers` array: the manoeuvre's description and its indices `idx`.
nlohmann::json ManeuverEntry(const analysis::Maneuver& m, double start, double end, double y_init, nlohmann::json idx) {
  nlohmann::json e = {{"kind", m.kind},
                      {"start_time", start},
                      {"end_time", end},
                      {"from", m.from},
                      {"to", m.to},
                      {"initial_value", y_init},
                      {"change_end_time", m.change_end}};
  if (!m.settles) {  // no level to settle to: only the integral indices mean something
    nlohmann::json why = nlohmann::json::object();
    for (const char* key : kStepKeys) {
      idx[key] = nullptr;
      why[key] = "the reference is still changing at the end of the record";
    }
    idx["not_defined"] = why;
  }
  for (auto it = idx.begin(); it != idx.end(); ++it) e[it.key()] = it.value();
  return e;
}
}  // namespace

nlohmann::json ManeuversJson(const Vector& t, const Vector& r, const Vector& y, const analysis::StepInfoOptions& opt) {
  nlohmann::json list = nlohmann::json::array();
  for (const analysis::Maneuver& m : analysis::FindManeuvers(t, r, y)) {
    const Index n = m.last - m.first + 1;
    const Vector ts = t.segment(m.first, n), rs = r.segment(m.first, n), ys = y.segment(m.first, n);
    list.push_back(
        ManeuverEntry(m, t(m.first), t(m.last), y(m.first), StepIndicesJson(ts, rs, ys, y(m.first), m.to, opt)));
  }
  return list;
}

nlohmann::json TimeDomainSummary(const scenario::Scenario& s, const detail::RecordSource& rec) {
  using nlohmann::json;
  const Index K = rec.samples();
  const Index tc = rec.Find("t");
  const int n = rec.subdivisions();
  const bool use_dense = K >= 1 && rec.dense_points() == (K - 1) * n + 1 && n > 1;
  json j;
  j["metrics_computed_on"] = use_dense ? "dense output" : "controller samples";
  j["dense_output"] = {{"subdivisions", use_dense ? n : 1},
                       {"step", s.simulation.sample_time / (use_dense ? n : 1)},
                       {"points", use_dense ? rec.dense_points() : K}};
  analysis::StepInfoOptions opt;
  opt.settling_threshold = s.output.settling_band;
  opt.rise_low = s.output.rise_low;
  opt.rise_high = s.output.rise_high;
  const auto& limits = scenario::ControllerLimits(s.controller);
  auto limit_of = [&](const std::string& name, bool upper) {
    const auto l = limits.find(name);
    if (l == limits.end()) return kNaN;
    const double v = upper ? l->second.max.front() : l->second.min.front();
    return std::isfinite(v) ? v : kNaN;
  };

  // Outputs: the indices on the dense record (when the run has one) and on the samples, each from
  // y_init = y(0) and y_final = the last reference value unless the scenario gives them.
  const std::size_t ny = s.plant.outputs.size();
  std::vector<Index> ycol(ny), rcol(ny);
  std::vector<double> y_init(ny), y_final(ny);
  std::vector<std::optional<OutputIndices>> dense(ny), at_samples(ny);
  const std::vector<double>& first = rec.first_row();
  const std::vector<double>& last = rec.last_row();
  for (std::size_t oi = 0; oi < ny; ++oi) {
    const auto& o = s.plant.outputs[oi];
    ycol[oi] = rec.Find("y_" + o.name);
    rcol[oi] = rec.Find("r_" + o.name);
    UAVMPC_DEMAND(ycol[oi] >= 0 && rcol[oi] >= 0, "the trace has no y_ or r_ column for output " + o.name);
    const auto iv = s.output.initial_value.find(o.name);
    const auto fv = s.output.final_value.find(o.name);
    y_init[oi] = iv != s.output.initial_value.end() ? iv->second : first[static_cast<std::size_t>(ycol[oi])];
    y_final[oi] = fv != s.output.final_value.end() ? fv->second : last[static_cast<std::size_t>(rcol[oi])];
    if (K < 2) continue;
    const double lo = limit_of(o.name, false), hi = limit_of(o.name, true);
    at_samples[oi].emplace(y_init[oi], y_final[oi], opt, lo, hi);
    if (use_dense) dense[oi].emplace(y_init[oi], y_final[oi], opt, lo, hi);
  }
  // Manoeuvres: segmented on the controller samples (r as the controller saw it), measured on the
  // record the main indices use.
  std::vector<OutputManeuvers> maneuvers(ny);
  Vector tv;  // the sample times (K >= 2)
  if (K >= 2) {
    tv.resize(K);
    Matrix rv(K, static_cast<Index>(ny)), yv(K, static_cast<Index>(ny));
    Index k = 0;
    rec.ForEachSample([&](const double* row) {
      tv(k) = row[tc];
      for (std::size_t oi = 0; oi < ny; ++oi) {
        rv(k, static_cast<Index>(oi)) = row[rcol[oi]];
        yv(k, static_cast<Index>(oi)) = row[ycol[oi]];
      }
      ++k;
    });
    for (std::size_t oi = 0; oi < ny; ++oi) {
      const auto c = static_cast<Index>(oi);
      OutputManeuvers& om = maneuvers[oi];
      om.list = analysis::FindManeuvers(tv, rv.col(c), yv.col(c));
      for (const auto& m : om.list) {
        om.y_init.push_back(yv(m.first, c));
        om.indices.emplace_back(yv(m.first, c), m.to, opt, kNaN, kNaN);
      }
      if (!use_dense)
        for (std::size_t j = 0; j < om.list.size(); ++j)
          for (Index i = om.list[j].first; i <= om.list[j].last; ++i) om.indices[j].Add(tv(i), rv(i, c), yv(i, c));
    }
  }
  if (use_dense) {  // y from the integrator, r the scenario's reference signal at each time
    std::vector<const signals::Signal*> ref(ny, nullptr);
    for (std::size_t oi = 0; oi < ny; ++oi) {
      const auto it = s.references.find(s.plant.outputs[oi].name);
      if (it != s.references.end()) ref[oi] = &it->second;
    }
    Index point = 0;
    std::vector<std::size_t> current(ny, 0);
    rec.ForEachDense([&](double t, const double* y) {
      for (std::size_t oi = 0; oi < ny; ++oi) {
        const double r = ref[oi] ? ref[oi]->Evaluate(t) : 0.0;
        dense[oi]->Add(t, r, y[oi]);
        OutputManeuvers& om = maneuvers[oi];
        std::size_t& j = current[oi];
        while (j < om.list.size() && point > om.list[j].last * n) ++j;
        for (std::size_t m = j; m < om.list.size() && om.list[m].first * n <= point; ++m)
          if (point <= om.list[m].last * n) om.indices[m].Add(t, r, y[oi]);
      }
      ++point;
    });
  }

  // Inputs: effort, variation, saturation and limits of the held command.
  std::vector<InputIndices> in;
  for (const auto& i : s.plant.inputs) {
    InputIndices x;
    x.u = rec.Find("u_" + i.name);
    x.du = rec.Find("du_" + i.name);
    UAVMPC_DEMAND(x.u >= 0 && x.du >= 0, "the trace has no u_ or du_ column for input " + i.name);
    const scenario::InputRange command = scenario::CommandLimits(s.controller, i.name);
    x.lo = command.min;
    x.hi = command.max;
    if (const auto l = limits.find(i.name); l != limits.end()) x.move_max = l->second.move_max.front();
    if (std::isfinite(x.lo)) x.below.emplace(x.lo, false, true);
    if (std::isfinite(x.hi)) x.above.emplace(x.hi, true, true);
    if (std::isfinite(x.move_max)) x.moves.emplace(x.move_max);
    if (std::isfinite(x.lo) || std::isfinite(x.hi)) x.command.emplace(x.lo, x.hi);
    if (const auto a = s.mission.actuators.find(i.name); a != s.mission.actuators.end()) {
      x.act_lo = a->second.min;
      x.act_hi = a->second.max;
      x.rate_max = a->second.rate_max;
    }
    x.ua = rec.Find("ua_" + i.name);
    if (x.ua >= 0 && (std::isfinite(x.act_lo) || std::isfinite(x.act_hi))) x.surface.emplace(x.act_lo, x.act_hi);
    in.push_back(std::move(x));
  }
  rec.ForEachSample([&](const double* row) {
    const double t = row[tc];
    for (std::size_t oi = 0; oi < ny; ++oi)
      if (at_samples[oi]) at_samples[oi]->Add(t, row[rcol[oi]], row[ycol[oi]]);
    for (auto& x : in) {
      const double u = row[x.u], du = row[x.du];
      x.min = std::min(x.min, u);
      x.max = std::max(x.max, u);
      x.largest_move = std::max(x.largest_move, std::abs(du));
      x.variation.Add(u);
      const double a = x.ua >= 0 ? row[x.ua] : u;
      const bool either = (x.command && x.command->AtLimit(u)) || (x.surface && x.surface->AtLimit(a));
      if (x.seen) {
        const double h = t - x.t_prev;
        if (x.prev_either) x.either_time += h;  // held over [t_{k-1}, t_k)
        // The mean rate of an interval reaches the limit only if the surface moved at it throughout.
        if (std::isfinite(x.rate_max) && std::abs(a - x.ua_prev) >= (1.0 - 1e-6) * x.rate_max * h) {
          ++x.rate_limited_intervals;
          x.rate_limited_time += h;
        }
      }
      x.t_prev = t;
      x.ua_prev = a;
      x.prev_either = either;
      x.seen = true;
      if (K >= 2) {  // the indices over time need two samples
        x.effort.Add(t, u);
        if (x.command) x.command->Add(t, u);
        if (x.surface) x.surface->Add(t, a);
        if (x.below) x.below->Add(t, u);
        if (x.above) x.above->Add(t, u);
      }
      if (x.moves) x.moves->Add(du);
    }
  });

  json outputs = json::object();
  for (std::size_t oi = 0; oi < ny; ++oi) {
    const auto& o = s.plant.outputs[oi];
    const auto iv = s.output.initial_value.find(o.name);
    const auto fv = s.output.final_value.find(o.name);
    json out;
    out["unit"] = o.unit;
    out["initial_value"] = y_init[oi];
    out["final_value"] = y_final[oi];
    out["initial_value_source"] = iv != s.output.initial_value.end() ? "scenario" : "y(0)";
    out["final_value_source"] = fv != s.output.final_value.end() ? "scenario" : "reference";
    if (K >= 2) {
      const OutputIndices& main = use_dense ? *dense[oi] : *at_samples[oi];
      const json idx = IndicesWithReasons(main, y_init[oi], y_final[oi], opt);
      for (auto it = idx.begin(); it != idx.end(); ++it) out[it.key()] = it.value();
      if (use_dense) out["at_samples"] = at_samples[oi]->Json();
      out["limits"] = main.Limits();
      json list = json::array();
      const OutputManeuvers& om = maneuvers[oi];
      for (std::size_t j = 0; j < om.list.size(); ++j) {
        const analysis::Maneuver& m = om.list[j];
        list.push_back(ManeuverEntry(m, tv(m.first), tv(m.last), om.y_init[j],
                                     IndicesWithReasons(om.indices[j], om.y_init[j], m.to, opt)));
      }
      out["maneuvers"] = list;
    }
    out["settling_band"] = s.output.settling_band;
    outputs[o.name] = out;
  }
  j["outputs"] = outputs;

  const double duration = K >= 2 ? last[static_cast<std::size_t>(tc)] - first[static_cast<std::size_t>(tc)] : 0.0;
  json inputs = json::object();
  for (std::size_t ii = 0; ii < in.size(); ++ii) {
    const auto& i = s.plant.inputs[ii];
    const InputIndices& x = in[ii];
    json v;
    v["unit"] = i.unit;
    v["min"] = x.min;
    v["max"] = x.max;
    v["final_value"] = last[static_cast<std::size_t>(x.u)];
    if (K >= 2) v["control_effort"] = Num(x.effort.Result());
    v["total_variation"] = Num(x.variation.Result());
    v["largest_move"] = x.largest_move;
    json lim = json::object();
    v["time_in_saturation"] = nullptr;  // no limit on this input
    if (K >= 2) {
      if (x.command || x.surface) {
        v["time_in_saturation"] = x.either_time;
        json sat = {{"time", x.either_time}, {"fraction", x.either_time / duration}};
        auto part = [&](Index column, double lo, double hi, const analysis::SaturationAccumulator& acc) {
          return json{{"signal", rec.columns()[static_cast<std::size_t>(column)]},
                      {"min", Num(lo)},
                      {"max", Num(hi)},
                      {"time", acc.Result()},
                      {"fraction", acc.Result() / duration}};
        };
        if (x.command) sat["command"] = part(x.u, x.lo, x.hi, *x.command);
        if (x.surface) sat["surface"] = part(x.ua, x.act_lo, x.act_hi, *x.surface);
        v["saturation"] = sat;
      }
      if (std::isfinite(x.rate_max) && x.ua >= 0) {
        v["saturation"]["rate"] = {{"signal", rec.columns()[static_cast<std::size_t>(x.ua)]},
                                   {"rate_max", x.rate_max},
                                   {"time", x.rate_limited_time},
                                   {"intervals", x.rate_limited_intervals}};
      }
      if (x.below) lim["min"] = ViolationJson(x.below->Result(), x.lo);
      if (x.above) lim["max"] = ViolationJson(x.above->Result(), x.hi);
      if (x.moves) {
        const auto mv = x.moves->Result();
        lim["move_max"] = {{"limit", x.move_max}, {"largest_violation", mv.largest}, {"violation_samples", mv.samples}};
      }
    }
    v["limits"] = lim;
    inputs[i.name] = v;
  }
  j["inputs"] = inputs;
  return j;
}

nlohmann::json TimeDomainSummary(const scenario::Scenario& s, const sim::SimulationResult& result) {
  return TimeDomainSummary(s, detail::MemoryRecord(result));
}

nlohmann::json BuildSummaryJson(const scenario::Scenario& s, const sim::SimulationResult& result,
                                const detail::RecordSource& record, const Provenance& provenance) {
  using nlohmann::json;
  const auto& stats = result.stats;
  json j;
  j["scenario"] = {{"name", s.name}, {"file", s.source}, {"hash_fnv1a64", provenance.scenario_hash}};
  j["provenance"] = {{"tool", "uavmpc"},
                     {"version", provenance.tool_version},
                     {"git_revision", provenance.git_revision},
                     {"command_line", provenance.command_line}};
  j["samples"] = record.samples();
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
  const json td = TimeDomainSummary(s, record);
  for (const char* key : {"metrics_computed_on", "dense_output", "outputs", "inputs"}) j[key] = td[key];
  if (s.flight_mission.enabled) j["mission"] = MissionSummary(s, record);  // io/src/mission_summary.hpp

  const auto& times = stats.step_time_us;
  const auto steps = times.count();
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
  // The p95 is read from sim::StepTimes' 1 % bins (the times themselves are not kept).
  j["controller_step_time_us"] = {{"mean", times.mean()},
                                  {"p95", times.Quantile(0.95)},
                                  {"max", times.max()},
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

nlohmann::json BuildSummaryJson(const scenario::Scenario& s, const sim::SimulationResult& result,
                                const Provenance& provenance) {
  return BuildSummaryJson(s, result, detail::MemoryRecord(result), provenance);
}

namespace {
void Walk(const nlohmann::json& node, const std::string& path, SummaryKpis& out) {
  if (node.is_object()) {
    for (auto it = node.begin(); it != node.end(); ++it) Walk(*it, path + "." + it.key(), out);
  } else if (node.is_array()) {
    for (std::size_t i = 0; i < node.size(); ++i) Walk(node[i], path + "." + std::to_string(i), out);
  } else if (node.is_number()) {
    out.emplace_back(path, node.get<double>());
  } else if (node.is_boolean()) {
    out.emplace_back(path, node.get<bool>() ? 1.0 : 0.0);
  } else if (node.is_null()) {
    out.emplace_back(path, kNaN);
  }  // strings: descriptive, not KPIs
}

bool IsMetadata(const std::string& key) {
  return key == "scenario" || key == "provenance" || key == "divergence";  // run health: the status column
}

}  // namespace

SummaryKpis FlattenSummaryDocument(const nlohmann::json& summary) {
  SummaryKpis out;
  if (!summary.is_object()) return out;
  auto signals = [&](const char* group) {
    if (!summary.contains(group) || !summary[group].is_object()) return;
    for (auto it = summary[group].begin(); it != summary[group].end(); ++it) {
      const std::string prefix = summary.contains(it.key()) ? std::string(group) + "." + it.key() : it.key();
      if (it->is_object()) {
        for (auto leaf = it->begin(); leaf != it->end(); ++leaf) Walk(*leaf, prefix + "." + leaf.key(), out);
      } else {
        Walk(*it, prefix, out);
      }
    }
  };
  signals("outputs");
  signals("inputs");
  if (summary.contains("qp") && summary["qp"].is_object()) Walk(summary["qp"], "qp", out);
  for (auto it = summary.begin(); it != summary.end(); ++it) {
    const std::string& k = it.key();
    if (k == "outputs" || k == "inputs" || k == "qp" || IsMetadata(k) || !it->is_object()) continue;
    Walk(*it, k, out);
  }
  return out;
}

SummaryKpis FlattenSummary(const std::string& summary_json) {
  nlohmann::json summary;
  try {
    summary = nlohmann::json::parse(summary_json);
  } catch (const nlohmann::json::exception& e) {
    throw InvalidArgument(std::string("the run summary is not valid JSON: ") + e.what());
  }
  return FlattenSummaryDocument(summary);
}

std::string BuildSummary(const scenario::Scenario& s, const sim::SimulationResult& result,
                         const Provenance& provenance) {
  return BuildSummaryJson(s, result, provenance).dump();
}

bool IsPercent(const std::string& key) { return key.size() > 8 && key.compare(key.size() - 8, 8, "_percent") == 0; }

double ShownValue(const std::string& key, double value) {
  return IsPercent(key) && std::abs(value) < 1e-6 ? 0.0 : value;
}

}  // namespace uavmpc::io
