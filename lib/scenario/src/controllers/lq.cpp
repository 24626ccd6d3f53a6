// The rows of `controller.type: lqr` and `rhlq` (controllers/lq.hpp): their keys, checks, emission
// and design.
#include "scenario/controllers/lq.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "control/lq/lq_controller.hpp"
#include "core/error.hpp"
#include "loader_detail.hpp"
#include "scenario/build.hpp"

namespace uavmpc::scenario {
namespace detail {
namespace {

bool Contains(const std::vector<std::string>& v, const std::string& x) {
  return std::find(v.begin(), v.end(), x) != v.end();
}

/// The keys of lqr (rhlq false) or rhlq into l; the rhlq-only keys into r.
void ParseLq(const Node& c, LqSpec& l, bool rhlq, LqrSpec* q, RhlqSpec* r, const Scenario& s, const Node& root) {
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
      q->design = d.AsString();
      if (q->design != "discrete" && q->design != "continuous")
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
  ParseInputLimits(c["constraints"], ins, l.u_min, l.u_max);
  if (rhlq) {
    const Node tp = c.Required("horizon");
    r->horizon = tp.AsFinite();
    if (!(r->horizon > 0)) tp.FailGot("the horizon T_p must be > 0 s");
    if (r->horizon / s.simulation.sample_time > 1e6) tp.FailGot("gives more than 10^6 samples per horizon");
    const Node mode = c["mode"];
    if (mode.defined()) {
      r->mode = mode.AsString();
      if (r->mode != "receding" && r->mode != "finite_horizon") mode.FailGot("must be 'receding' or 'finite_horizon'");
    }
    const Index na = n + (l.integral_action ? static_cast<Index>(l.tracked_outputs.size()) : 0);
    const Node S = c["terminal_weight"];
    if (S.defined())
      r->terminal_weight = ParseSquareMatrix(S, na, "terminal_weight S (na = plant states + integrators)");
  }
}

void EmitLq(YAML::Emitter& e, const LqSpec& l, const LqrSpec* q, const RhlqSpec* r) {
  const bool rhlq = r != nullptr;
  if (!rhlq) e << YAML::Key << "design" << YAML::Value << q->design;
  EmitNames(e, "tracked_outputs", l.tracked_outputs);
  e << YAML::Key << "integral_action" << YAML::Value << l.integral_action;
  e << YAML::Key << "reference_feedforward" << YAML::Value << l.reference_feedforward;
  if (l.state_weight.size()) {
    e << YAML::Key << "state_weight" << YAML::Value;
    EmitSquare(e, l.state_weight);
  }
  EmitPerName(e, "output_weight", l.output_weight);
  EmitPerName(e, "integral_weight", l.integral_weight);
  EmitPerName(e, "input_weight", l.input_weight);
  EmitInputLimits(e, l.u_min, l.u_max);
  if (rhlq) {
    e << YAML::Key << "horizon" << YAML::Value << Num(r->horizon);
    e << YAML::Key << "mode" << YAML::Value << r->mode;
    if (r->terminal_weight.size()) {
      e << YAML::Key << "terminal_weight" << YAML::Value;
      EmitSquare(e, r->terminal_weight);
    }
  }
}

}  // namespace

void ParseController(const Node& c, LqrSpec& spec, const Scenario& s, const Node& root) {
  ParseLq(c, spec, false, &spec, nullptr, s, root);
}
void ParseController(const Node& c, RhlqSpec& spec, const Scenario& s, const Node& root) {
  ParseLq(c, spec, true, nullptr, &spec, s, root);
}
void EmitController(YAML::Emitter& e, const LqrSpec& spec, const Scenario&) { EmitLq(e, spec, &spec, nullptr); }
void EmitController(YAML::Emitter& e, const RhlqSpec& spec, const Scenario&) { EmitLq(e, spec, nullptr, &spec); }

}  // namespace detail

control::LqSettings BuildLqSettings(const Scenario& s) {
  const auto* lqr = std::get_if<LqrSpec>(&s.controller);
  const auto* rhlq = std::get_if<RhlqSpec>(&s.controller);
  if (!lqr && !rhlq) throw InvalidArgument("the scenario's controller is not of type lqr or rhlq");
  const LqSpec& l = lqr ? static_cast<const LqSpec&>(*lqr) : *rhlq;
  const auto plant = ToLti(s.plant.model).model;
  std::vector<int> tracked;
  for (const auto& o : l.tracked_outputs) tracked.push_back(detail::SignalIndex(s.plant.outputs, o));
  control::LqSettings c;
  c.model = control::lq::MakeTrackingModel(plant, tracked, s.simulation.sample_time, l.integral_action,
                                           l.reference_feedforward);
  const auto& t = c.model;
  const Index n = t.n, na = t.na(), q = plant.num_outputs();
  // Q = blockdiag(Q_x + Cᵀ diag(q_y) C, diag(q_z)),  R = diag(r_u).
  Matrix Qx = l.state_weight.size() ? l.state_weight : Matrix::Zero(n, n);
  Vector qy(q);
  for (Index o = 0; o < q; ++o) qy(o) = l.output_weight.at(s.plant.outputs[static_cast<std::size_t>(o)].name);
  Qx += plant.C().transpose() * qy.asDiagonal() * plant.C();
  c.Q = Matrix::Zero(na, na);
  c.Q.topLeftCorner(n, n) = 0.5 * (Qx + Qx.transpose());
  for (Index i = 0; i < t.nt; ++i)
    c.Q(n + i, n + i) = l.integral_weight.at(l.tracked_outputs[static_cast<std::size_t>(i)]);
  c.R = Matrix::Zero(t.m, t.m);
  for (Index i = 0; i < t.m; ++i) c.R(i, i) = l.input_weight.at(s.plant.inputs[static_cast<std::size_t>(i)].name);
  c.kind = std::string(ControllerType(s.controller));
  if (lqr) {
    c.discrete = lqr->design == "discrete";
    const auto d = control::lq::DesignLqr(t, c.Q, c.R, c.discrete);
    c.K = d.K;
    c.riccati_residual = d.residual;
  } else {
    c.discrete = false;
    c.finite_horizon = rhlq->mode == "finite_horizon";
    c.S = rhlq->terminal_weight.size() ? rhlq->terminal_weight : Matrix::Zero(na, na);
    c.horizon = rhlq->horizon;
    const auto d = control::lq::DesignRhlq(
        t, c.Q, c.R, c.S, rhlq->horizon,
        c.finite_horizon ? control::lq::RhlqMode::kFiniteHorizon : control::lq::RhlqMode::kReceding);
    c.K = d.F0;
    c.K_t = d.F;
    c.riccati_stats = d.stats;
  }
  c.num_outputs = static_cast<int>(q);
  detail::InputLimitVectors(s, l.u_min, l.u_max, c.u_min, c.u_max);
  c.initial_input = s.plant.initial_input;
  return c;
}

BuiltController BuildController(const LqrSpec&, const Scenario& s) {
  return {std::make_unique<control::LqController>(BuildLqSettings(s)), {}};
}
BuiltController BuildController(const RhlqSpec&, const Scenario& s) {
  return {std::make_unique<control::LqController>(BuildLqSettings(s)), {}};
}

// The input limits of lqr and rhlq clip the computed input (a saturation, not a predicted
// constraint), so the summary checks none; there is no QP and the reported policy is the default.
const SignalLimitsMap* EnforcedLimits(const LqSpec&) { return nullptr; }
control::QpFallback FallbackPolicy(const LqSpec&) { return QpSpec{}.fallback; }
std::vector<std::string> DesignSummary(const LqSpec&, const control::Controller&) { return {}; }

}  // namespace uavmpc::scenario
