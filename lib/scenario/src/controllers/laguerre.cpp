// The row of `controller.type: laguerre` (controllers/laguerre.hpp): its keys, checks, emission and
// design.
#include "scenario/controllers/laguerre.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "control/laguerre/laguerre_controller.hpp"
#include "control/laguerre/laguerre_design.hpp"
#include "core/error.hpp"
#include "loader_detail.hpp"
#include "scenario/build.hpp"

namespace uavmpc::scenario {
namespace detail {

void ParseController(const Node& c, LaguerreSpec& l, const Scenario& s, const Node& root) {
  c.CheckKeys({"type",          "pole",
               "terms",         "horizon",
               "output_weight", "state_weight",
               "rate_weight",   "alpha",
               "beta",          "constraints",
               "lead_times",    "soft_output_limits",
               "soft_penalty",  "soft_quadratic_penalty",
               "solver",        "qp",
               "hildreth",      "state",
               "observer",      "quadrature_intervals"});
  const auto outs = Names(s.plant.outputs), ins = Names(s.plant.inputs);
  auto all = ins;
  all.insert(all.end(), outs.begin(), outs.end());
  const auto& pm = s.plant.model;
  if (pm.kind == ModelSpec::Kind::kTransferFunction
          ? pm.tf.dead_time > 0
          : std::any_of(pm.input_delays.begin(), pm.input_delays.end(), [](double d) { return d > 0; }))
    root["plant"].Fail("the Laguerre controller does not support plant dead time (use type: dmc)");
  for (std::size_t i = 0; i < s.disturbances.size(); ++i)
    if (s.disturbances[i].measured)
      root["disturbances"].at(i)["measured"].Fail(
          "the Laguerre controller has no feed-forward: measured must be false");

  const Node pole = c.Required("pole");
  PerSignal(pole, ins, [&](const std::string& name, const Node& v) {
    l.pole[name] = v.AsFinite();
    if (!(l.pole[name] > 0)) v.FailGot("the Laguerre pole p must be > 0 [1/s]");
  });
  for (const auto& i : ins)
    if (!l.pole.count(i)) pole.Fail("needs a value for input '" + i + "'");
  const Node terms = c.Required("terms");
  PerSignal(terms, ins, [&](const std::string& name, const Node& v) {
    l.terms[name] = v.AsInt();
    if (l.terms[name] < 1 || l.terms[name] > 100) v.FailGot("the number of Laguerre terms N must be between 1 and 100");
  });
  for (const auto& i : ins)
    if (!l.terms.count(i)) terms.Fail("needs a value for input '" + i + "'");
  const Node tp = c.Required("horizon");
  l.horizon = tp.AsFinite();
  if (!(l.horizon > 0)) tp.FailGot("the prediction horizon Tp must be > 0 s");
  for (const auto& o : outs) l.output_weight[o] = 1.0;
  PerSignal(c["output_weight"], outs, [&](const std::string& name, const Node& v) {
    l.output_weight[name] = v.AsFinite();
    if (l.output_weight[name] < 0) v.FailGot("output weights must be >= 0");
  });
  const auto lti = ToLti(pm).model;
  const Index n = lti.num_states() + lti.num_outputs();
  const Node sw = c["state_weight"];
  if (sw.defined()) l.state_weight = ParseSquareMatrix(sw, n, "state_weight (n = plant states + outputs)");
  for (const auto& i : ins) l.rate_weight[i] = 0.1;
  PerSignal(c["rate_weight"], ins, [&](const std::string& name, const Node& v) {
    l.rate_weight[name] = v.AsFinite();
    if (!(l.rate_weight[name] > 0)) v.FailGot("input-rate weights must be > 0 (R = 0 makes Omega singular)");
  });
  const Node alpha = c["alpha"], beta = c["beta"];
  if (alpha.defined()) l.alpha = alpha.AsFinite();
  if (l.alpha < 0) alpha.FailGot("must be >= 0 [1/s]");
  for (const auto& [name, p] : l.pole)
    if (l.alpha > 0 && !(l.alpha < p))
      alpha.Fail(fmt::format("must be smaller than every Laguerre pole (got {} >= pole {} of {})", l.alpha, p, name));
  if (beta.defined()) l.beta = beta.AsFinite();
  if (l.beta < 0) beta.FailGot("must be >= 0 [1/s]");

  ParseSignalLimits(c["constraints"], ins, all, false, true, l.constraints);
  const double dt = s.simulation.sample_time;
  const Node lead = c["lead_times"];
  if (lead.defined()) {
    l.lead_times = lead.AsDoubleList();
    for (double t : l.lead_times)
      if (!(t >= 0 && t <= l.horizon)) lead.FailGot(fmt::format("lead times must lie in [0, Tp = {}] s", l.horizon));
  } else {
    for (int k : {0, 1, 2, 3, 5, 10})
      if (k * dt <= l.horizon) l.lead_times.push_back(k * dt);
  }
  ParseSoftLimits(c, l.soft);
  const Node solver = c["solver"];
  if (solver.defined()) {
    l.solver = solver.AsString();
    if (l.solver != "active_set" && l.solver != "hildreth") solver.FailGot("must be 'active_set' or 'hildreth'");
  }
  ParseQpBlock(c["qp"], l.qp);
  const Node hild = c["hildreth"];
  hild.CheckKeys({"max_sweeps", "tolerance"});
  if (hild.defined()) {
    const Node ms = hild["max_sweeps"], tol = hild["tolerance"];
    if (ms.defined()) l.hildreth_max_sweeps = ms.AsInt();
    if (l.hildreth_max_sweeps < 1) ms.FailGot("must be >= 1");
    if (tol.defined()) l.hildreth_tolerance = tol.AsFinite();
    if (!(l.hildreth_tolerance > 0)) tol.FailGot("must be > 0");
  }
  const Node state = c["state"];
  if (state.defined()) {
    l.state = state.AsString();
    if (l.state != "measured" && l.state != "observer") state.FailGot("must be 'measured' or 'observer'");
  }
  const Node obs = c["observer"];
  obs.CheckKeys({"process_noise", "measurement_noise", "discretisation"});
  const Index q = lti.num_outputs();
  if (l.state == "observer") {
    const Node w = obs.Required("process_noise"), v = obs.Required("measurement_noise");
    l.process_noise = ParseSquareMatrix(w, n, "process_noise W (n = plant states + outputs)");
    l.measurement_noise = ParseSquareMatrix(v, q, "measurement_noise V");
    if (Eigen::LLT<Matrix>(l.measurement_noise).info() != Eigen::Success)
      v.Fail("measurement_noise V must be positive definite");
    const Node disc = obs["discretisation"];
    if (disc.defined()) {
      l.discretisation = disc.AsString();
      if (l.discretisation != "exact" && l.discretisation != "euler") disc.FailGot("must be 'exact' or 'euler'");
    }
  } else if (obs.defined()) {
    obs.Fail("is only used with state: observer");
  }
  const Node quad = c["quadrature_intervals"];
  if (quad.defined()) l.quadrature_intervals = quad.AsInt();
  if (l.quadrature_intervals < 0) quad.FailGot("must be >= 0 (0: automatic)");

  // −p_k ∈ eig(A − αI) makes the Sylvester equation of the prediction singular.
  const auto aug = control::laguerre::Augment(lti);
  std::vector<double> poles;
  for (const auto& i : ins) poles.push_back(l.pole.at(i));
  if (control::laguerre::SylvesterSeparation(aug, poles, l.alpha) < 1e-9)
    pole.Fail(
        "−p is an eigenvalue of the augmented model A − αI: the Sylvester equation is singular; choose another pole");
}

void EmitController(YAML::Emitter& e, const LaguerreSpec& l, const Scenario&) {
  EmitPerName(e, "pole", l.pole);
  EmitPerName(e, "terms", l.terms);
  e << YAML::Key << "horizon" << YAML::Value << Num(l.horizon);
  EmitPerName(e, "output_weight", l.output_weight);
  if (l.state_weight.size()) {
    e << YAML::Key << "state_weight" << YAML::Value;
    EmitSquare(e, l.state_weight);
  }
  EmitPerName(e, "rate_weight", l.rate_weight);
  e << YAML::Key << "alpha" << YAML::Value << Num(l.alpha);
  e << YAML::Key << "beta" << YAML::Value << Num(l.beta);
  e << YAML::Key << "constraints" << YAML::Value << YAML::BeginMap;
  for (const auto& [k, lim] : l.constraints) {
    const bool is_input = l.rate_weight.count(k) > 0;
    e << YAML::Key << k << YAML::Value << YAML::Flow << YAML::BeginMap;
    e << YAML::Key << "min" << YAML::Value << Num(lim.min[0]) << YAML::Key << "max" << YAML::Value << Num(lim.max[0]);
    if (is_input)
      e << YAML::Key << "rate_min" << YAML::Value << Num(lim.rate_min) << YAML::Key << "rate_max" << YAML::Value
        << Num(lim.rate_max);
    e << YAML::EndMap;
  }
  e << YAML::EndMap;
  e << YAML::Key << "lead_times" << YAML::Value;
  EmitList(e, l.lead_times);
  EmitSoft(e, l.soft);
  e << YAML::Key << "solver" << YAML::Value << l.solver;
  EmitQp(e, l.qp);
  e << YAML::Key << "hildreth" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "max_sweeps" << YAML::Value << l.hildreth_max_sweeps;
  e << YAML::Key << "tolerance" << YAML::Value << Num(l.hildreth_tolerance);
  e << YAML::EndMap;
  e << YAML::Key << "state" << YAML::Value << l.state;
  if (l.state == "observer") {
    e << YAML::Key << "observer" << YAML::Value << YAML::BeginMap;
    e << YAML::Key << "process_noise" << YAML::Value;
    EmitSquare(e, l.process_noise);
    e << YAML::Key << "measurement_noise" << YAML::Value;
    EmitSquare(e, l.measurement_noise);
    e << YAML::Key << "discretisation" << YAML::Value << l.discretisation;
    e << YAML::EndMap;
  }
  e << YAML::Key << "quadrature_intervals" << YAML::Value << l.quadrature_intervals;
}

}  // namespace detail

control::LaguerreSettings BuildLaguerreSettings(const Scenario& s) {
  const auto* spec = std::get_if<LaguerreSpec>(&s.controller);
  if (!spec) throw InvalidArgument("the scenario's controller is not of type laguerre");
  const auto& l = *spec;
  const auto& ins = s.plant.inputs;
  const auto& outs = s.plant.outputs;
  const Index m = static_cast<Index>(ins.size()), q = static_cast<Index>(outs.size());
  control::LaguerreSettings c;
  c.sample_period = s.simulation.sample_time;
  const auto plant = ToLti(s.plant.model).model;
  const Index nm = plant.num_states(), n = nm + q;
  for (const auto& i : ins) {
    c.design.poles.push_back(l.pole.at(i.name));
    c.design.terms.push_back(l.terms.at(i.name));
  }
  c.design.horizon = l.horizon;
  if (l.state_weight.size()) {
    c.design.Q = l.state_weight;
  } else {  // Q = Cᵀ diag(Q_y) C with C = [0 I]
    c.design.Q = Matrix::Zero(n, n);
    for (Index o = 0; o < q; ++o)
      c.design.Q(nm + o, nm + o) = l.output_weight.at(outs[static_cast<std::size_t>(o)].name);
  }
  c.design.rate_weight.resize(m);
  for (Index i = 0; i < m; ++i) c.design.rate_weight(i) = l.rate_weight.at(ins[static_cast<std::size_t>(i)].name);
  c.design.alpha = l.alpha;
  c.design.beta = l.beta;
  c.design.quadrature_intervals = l.quadrature_intervals;
  c.du_min.resize(m);
  c.du_max.resize(m);
  c.u_min.resize(m);
  c.u_max.resize(m);
  for (Index i = 0; i < m; ++i) {
    const auto& lim = l.constraints.at(ins[static_cast<std::size_t>(i)].name);
    c.du_min(i) = lim.rate_min;
    c.du_max(i) = lim.rate_max;
    c.u_min(i) = lim.min[0];
    c.u_max(i) = lim.max[0];
  }
  c.y_min.resize(q);
  c.y_max.resize(q);
  for (Index o = 0; o < q; ++o) {
    const auto& lim = l.constraints.at(outs[static_cast<std::size_t>(o)].name);
    c.y_min(o) = lim.min[0];
    c.y_max(o) = lim.max[0];
  }
  c.lead_times = l.lead_times;
  c.soft_output_limits = l.soft.soft_output_limits;
  c.soft_linear_penalty = l.soft.soft_penalty;
  c.soft_quadratic_penalty = l.soft.soft_quadratic_penalty;
  c.solver = l.solver == "hildreth" ? control::LaguerreSolver::kHildreth : control::LaguerreSolver::kActiveSet;
  c.qp.max_iterations = l.qp.max_iterations;
  c.qp.primal_tolerance = l.qp.tolerance;
  c.hildreth.max_sweeps = l.hildreth_max_sweeps;
  c.hildreth.tolerance = l.hildreth_tolerance;
  c.fallback = l.qp.fallback;
  c.observer = l.state == "observer";
  c.process_noise = l.process_noise;
  c.measurement_noise = l.measurement_noise;
  c.discretisation =
      l.discretisation == "euler" ? control::ObserverDiscretisation::kEuler : control::ObserverDiscretisation::kExact;
  c.initial_input = s.plant.initial_input;
  return c;
}

BuiltController BuildController(const LaguerreSpec&, const Scenario& s) {
  return {std::make_unique<control::LaguerreController>(ToLti(s.plant.model).model, BuildLaguerreSettings(s)), {}};
}

const SignalLimitsMap* EnforcedLimits(const LaguerreSpec& spec) { return &spec.constraints; }
control::QpFallback FallbackPolicy(const LaguerreSpec& spec) { return spec.qp.fallback; }
std::vector<std::string> DesignSummary(const LaguerreSpec&, const control::Controller&) { return {}; }

}  // namespace uavmpc::scenario
