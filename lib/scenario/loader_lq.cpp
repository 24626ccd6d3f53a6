// Parsing of controller.type lqr | rhlq | pid and of the top-level estimator: block.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "scenario/build.hpp"
#include "scenario/loader.hpp"
#include "scenario/loader_detail.hpp"

namespace uavmpc::scenario::detail {
namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

bool Contains(const std::vector<std::string>& v, const std::string& x) {
  return std::find(v.begin(), v.end(), x) != v.end();
}

std::vector<std::string> Names(const std::vector<SignalInfo>& v) {
  std::vector<std::string> out;
  for (const auto& x : v) out.push_back(x.name);
  return out;
}

void RejectDeadTimeAndFeedForward(const Scenario& s, const Node& root, const char* who) {
  const auto& pm = s.plant.model;
  if (pm.kind == ModelSpec::Kind::kTransferFunction
          ? pm.tf.dead_time > 0
          : std::any_of(pm.input_delays.begin(), pm.input_delays.end(), [](double d) { return d > 0; }))
    root["plant"].Fail(fmt::format("the {} controller does not support plant dead time (use type: dmc)", who));
  for (std::size_t i = 0; i < s.disturbances.size(); ++i)
    if (s.disturbances[i].measured)
      root["disturbances"].at(i)["measured"].Fail(
          fmt::format("the {} controller has no feed-forward: measured must be false", who));
}

/// constraints: {<input>: {min, max}} (inputs only).
void InputLimits(const Node& cons, const std::vector<std::string>& ins, std::map<std::string, double>& lo,
                 std::map<std::string, double>& hi) {
  for (const auto& i : ins) lo[i] = -kInf, hi[i] = kInf;
  cons.RequireMap();
  for (const auto& key : cons.keys()) {
    const Node v = cons[key];
    if (!Contains(ins, key)) v.Fail("unknown input (these controllers limit inputs only)" + SuggestName(key, ins));
    v.CheckKeys({"min", "max"});
    if (v["min"].defined()) lo[key] = v["min"].AsDouble();
    if (v["max"].defined()) hi[key] = v["max"].AsDouble();
    if (lo[key] > hi[key]) v.Fail(fmt::format("min must not exceed max (got min {} > max {})", lo[key], hi[key]));
    if (lo[key] == kInf || hi[key] == -kInf) v.Fail("min cannot be +inf and max cannot be -inf");
  }
}

}  // namespace

void ParseLq(const Node& c, Scenario& s, const Node& root) {
  auto& l = s.controller.lq;
  const bool rhlq = s.controller.type == "rhlq";
  if (rhlq)
    c.CheckKeys({"type", "tracked_outputs", "integral_action", "reference_feedforward", "state_weight", "output_weight",
                 "integral_weight", "input_weight", "constraints", "horizon", "mode", "terminal_weight"});
  else
    c.CheckKeys({"type", "design", "tracked_outputs", "integral_action", "reference_feedforward", "state_weight",
                 "output_weight", "integral_weight", "input_weight", "constraints"});
  RejectDeadTimeAndFeedForward(s, root, rhlq ? "rhlq" : "lqr");
  const auto outs = Names(s.plant.outputs), ins = Names(s.plant.inputs);
  const Index n = ToLti(s.plant.model).model.num_states();
  if (!rhlq) {
    const Node d = c["design"];
    if (d.defined()) {
      l.design = d.AsString();
      if (l.design != "discrete" && l.design != "continuous")
        d.FailGot("must be 'discrete' (DARE) or 'continuous' (CARE)");
    }
  }
  const Node tr = c["tracked_outputs"];
  if (tr.defined()) {
    tr.RequireSequence();
    for (std::size_t i = 0; i < tr.size(); ++i) {
      const std::string name = tr.at(i).AsString();
      if (!Contains(outs, name)) tr.at(i).Fail("unknown output '" + name + "'" + SuggestName(name, outs));
      if (Contains(l.tracked_outputs, name)) tr.at(i).FailGot("is listed twice");
      l.tracked_outputs.push_back(name);
    }
  } else {
    l.tracked_outputs = outs;
  }
  l.integral_action = c.Bool("integral_action", true);
  l.reference_feedforward = c.Bool("reference_feedforward", true);
  const Node sw = c["state_weight"];
  if (sw.defined()) l.state_weight = ParseSquareMatrix(sw, n, "state_weight (n = plant states)");
  for (const auto& o : outs) l.output_weight[o] = 1.0;
  ForEachSignal(c["output_weight"], outs, [&](const std::string& name, const Node& v) {
    l.output_weight[name] = v.AsFinite();
    if (l.output_weight[name] < 0) v.FailGot("output weights must be >= 0");
  });
  for (const auto& o : l.tracked_outputs) l.integral_weight[o] = 1.0;
  ForEachSignal(c["integral_weight"], l.tracked_outputs, [&](const std::string& name, const Node& v) {
    l.integral_weight[name] = v.AsFinite();
    if (l.integral_weight[name] < 0) v.FailGot("integral weights must be >= 0");
  });
  for (const auto& i : ins) l.input_weight[i] = 1.0;
  ForEachSignal(c["input_weight"], ins, [&](const std::string& name, const Node& v) {
    l.input_weight[name] = v.AsFinite();
    if (!(l.input_weight[name] > 0)) v.FailGot("input weights must be > 0 (R > 0)");
  });
  InputLimits(c["constraints"], ins, l.u_min, l.u_max);
  if (rhlq) {
    const Node tp = c.Required("horizon");
    l.horizon = tp.AsFinite();
    if (!(l.horizon > 0)) tp.FailGot("the horizon T_p must be > 0 s");
    if (l.horizon / s.simulation.sample_time > 1e6) tp.FailGot("gives more than 10^6 samples per horizon");
    const Node mode = c["mode"];
    if (mode.defined()) {
      l.mode = mode.AsString();
      if (l.mode != "receding" && l.mode != "finite_horizon") mode.FailGot("must be 'receding' or 'finite_horizon'");
    }
    const Index na = n + (l.integral_action ? static_cast<Index>(l.tracked_outputs.size()) : 0);
    const Node S = c["terminal_weight"];
    if (S.defined())
      l.terminal_weight = ParseSquareMatrix(S, na, "terminal_weight S (na = plant states + integrators)");
  }
}

void ParsePid(const Node& c, Scenario& s, const Node& root) {
  auto& p = s.controller.pid;
  c.CheckKeys(
      {"type", "outer", "inner", "yaw_damper", "constraints", "anti_windup", "tracking_time", "discretisation"});
  RejectDeadTimeAndFeedForward(s, root, "pid");
  const auto outs = Names(s.plant.outputs), ins = Names(s.plant.inputs);
  auto loop = [&](const Node& n, PidLoopSpec& L, bool has_input, bool full) {
    if (!n.defined()) return;
    n.RequireMap();
    if (full && has_input)
      n.CheckKeys({"output", "input", "kp", "ki", "kd", "tf"});
    else if (full)
      n.CheckKeys({"output", "kp", "ki", "kd", "tf", "limit"});
    else
      n.CheckKeys({"output", "input", "kp", "washout"});
    L.enabled = true;
    const Node o = n.Required("output");
    L.output = o.AsString();
    if (!Contains(outs, L.output)) o.Fail("unknown output '" + L.output + "'" + SuggestName(L.output, outs));
    if (has_input) {
      const Node i = n.Required("input");
      L.input = i.AsString();
      if (!Contains(ins, L.input)) i.Fail("unknown input '" + L.input + "'" + SuggestName(L.input, ins));
    }
    L.kp = n.Double("kp", 0.0);
    if (!std::isfinite(L.kp)) n["kp"].FailGot("must be finite");
    if (!full) {
      L.washout = n.Double("washout", 0.0);
      if (!(L.washout >= 0) || !std::isfinite(L.washout))
        n["washout"].FailGot("the washout time constant must be >= 0 s");
    }
    if (full) {
      L.ki = n.Double("ki", 0.0);
      L.kd = n.Double("kd", 0.0);
      L.tf = n.Double("tf", 0.0);
      if (!std::isfinite(L.kp) || !std::isfinite(L.ki) || !std::isfinite(L.kd)) n.Fail("kp, ki, kd must be finite");
      if (!(L.tf >= 0) || !std::isfinite(L.tf)) n["tf"].FailGot("the derivative filter time constant must be >= 0 s");
      if (L.kd != 0 && L.tf == 0 && s.controller.pid.discretisation == "tustin")
        n["kd"].Fail("a derivative term needs a filter time constant tf > 0 with the Tustin discretisation");
      if (!has_input) {
        L.limit = n.Double("limit", kInf);
        if (!(L.limit > 0)) n["limit"].FailGot("must be > 0 (|rate command|)");
      }
    }
  };
  const Node disc = c["discretisation"];
  if (disc.defined()) {
    p.discretisation = disc.AsString();
    if (p.discretisation != "tustin" && p.discretisation != "backward_euler")
      disc.FailGot("must be 'tustin' or 'backward_euler'");
  }
  loop(c["outer"], p.outer, false, true);
  loop(c.Required("inner"), p.inner, true, true);
  loop(c["yaw_damper"], p.yaw_damper, true, false);
  if (p.yaw_damper.enabled && p.yaw_damper.input == p.inner.input)
    c["yaw_damper"]["input"].Fail("must differ from the inner loop's input '" + p.inner.input + "'");
  InputLimits(c["constraints"], ins, p.u_min, p.u_max);
  const Node aw = c["anti_windup"];
  if (aw.defined()) {
    p.anti_windup = aw.AsString();
    if (p.anti_windup != "clamping" && p.anti_windup != "back_calculation" && p.anti_windup != "none")
      aw.FailGot("must be 'clamping', 'back_calculation' or 'none'");
  }
  const Node tt = c["tracking_time"];
  if (tt.defined()) p.tracking_time = tt.AsFinite();
  if (p.tracking_time < 0) tt.FailGot("must be >= 0 s (0: automatic)");
}

void ParseEstimator(const Node& e, Scenario& s, const Node&) {
  auto& est = s.estimator;
  if (!e.defined()) return;
  e.RequireMap();
  e.CheckKeys({"type", "mode", "measured", "process_noise", "measurement_noise", "output_disturbance",
               "disturbance_noise", "initial_estimate", "initial_covariance"});
  est.enabled = true;
  const Node type = e.Required("type");
  est.type = type.AsString();
  if (est.type != "kalman") type.FailGot("unknown estimator type; available: kalman");
  const Node mode = e["mode"];
  if (mode.defined()) {
    est.mode = mode.AsString();
    if (est.mode != "steady_state" && est.mode != "time_varying")
      mode.FailGot("must be 'steady_state' or 'time_varying'");
  }
  if (s.plant.model.kind != ModelSpec::Kind::kStateSpace)
    e.Fail("the Kalman filter needs a state_space plant (named states)");
  const auto outs = Names(s.plant.outputs);
  const Node meas = e["measured"];
  if (meas.defined()) {
    meas.RequireSequence();
    for (std::size_t i = 0; i < meas.size(); ++i) {
      const std::string name = meas.at(i).AsString();
      if (!Contains(outs, name)) meas.at(i).Fail("unknown output '" + name + "'" + SuggestName(name, outs));
      if (Contains(est.measured, name)) meas.at(i).FailGot("is listed twice");
      est.measured.push_back(name);
    }
    if (est.measured.empty()) meas.Fail("must name at least one output");
  } else {
    est.measured = outs;
  }
  const Index n = s.plant.model.A.rows(), p = static_cast<Index>(est.measured.size());
  est.process_noise = ParseSquareMatrix(e.Required("process_noise"), n, "process_noise W (n = plant states)");
  const Node v = e.Required("measurement_noise");
  est.measurement_noise = ParseSquareMatrix(v, p, "measurement_noise V (one row per measured output)");
  if (Eigen::LLT<Matrix>(est.measurement_noise).info() != Eigen::Success)
    v.Fail("measurement_noise V must be positive definite");
  est.output_disturbance = e.Bool("output_disturbance", false);
  for (const auto& o : est.measured) est.disturbance_noise[o] = 1e-6;
  const Node dn = e["disturbance_noise"];
  if (dn.defined() && !est.output_disturbance) dn.Fail("is only used with output_disturbance: true");
  ForEachSignal(dn, est.measured, [&](const std::string& name, const Node& x) {
    est.disturbance_noise[name] = x.AsFinite();
    if (!(est.disturbance_noise[name] > 0)) x.FailGot("must be > 0 (variance per sample)");
  });
  const Node x0 = e["initial_estimate"];
  if (x0.defined()) {
    const auto vals = x0.AsDoubleList();
    if (static_cast<Index>(vals.size()) != n)
      x0.Fail(fmt::format("must have one entry per state ({}, got {})", n, vals.size()));
    est.initial_estimate = Eigen::Map<const Vector>(vals.data(), n);
    if (!est.initial_estimate.allFinite()) x0.FailGot("must be finite");
  } else {
    est.initial_estimate = Vector::Zero(n);
  }
  const Node p0 = e["initial_covariance"];
  const Index na = n + (est.output_disturbance ? p : 0);
  if (p0.defined())
    est.initial_covariance = ParseSquareMatrix(p0, na, "initial_covariance (n = states [+ output disturbances])");
}

}  // namespace uavmpc::scenario::detail
