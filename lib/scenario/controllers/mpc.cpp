// The row of `controller.type: mpc` (controllers/mpc.hpp; discrete state-space MPC, Wang 2009
// ch. 1–4): its keys, checks, emission and design.
#include "scenario/controllers/mpc.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>

#include "control/mpc/discrete_mpc_controller.hpp"
#include "core/error.hpp"
#include "scenario/build.hpp"
#include "scenario/loader_detail.hpp"

namespace uavmpc::scenario {
namespace detail {
namespace {
int PositiveInt(const Node& n, int fallback, int min, const char* what) {
  if (!n.defined()) return fallback;
  const int v = n.AsInt();
  if (v < min) n.FailGot(fmt::format("{} must be >= {}", what, min));
  return v;
}
}  // namespace

void ParseController(const Node& c, MpcSpec& m, const Scenario& s, const Node& root) {
  c.CheckKeys({"type", "prediction_horizon", "control_horizon", "laguerre_pole", "terms", "output_weight",
               "move_weight", "exponential_weight", "exponential_weighting", "constraints", "constraint_horizon",
               "soft_output_limits", "soft_penalty", "soft_quadratic_penalty", "preview", "qp"});
  std::vector<std::string> outs, ins, all;
  for (const auto& o : s.plant.outputs) outs.push_back(o.name);
  for (const auto& i : s.plant.inputs) ins.push_back(i.name);
  all = ins;
  all.insert(all.end(), outs.begin(), outs.end());

  // What the augmented [Δx; y] model needs: no direct feedthrough, no dead time, no feed-forward.
  const auto& pm = s.plant.model;
  const auto lti = ToLti(pm).model;
  if (!lti.D().isZero(0.0))
    root["plant"].Fail("the discrete state-space MPC (type: mpc) needs a strictly proper plant (D = 0)");
  if (pm.kind == ModelSpec::Kind::kTransferFunction
          ? pm.tf.dead_time > 0
          : std::any_of(pm.input_delays.begin(), pm.input_delays.end(), [](double d) { return d > 0; }))
    root["plant"].Fail("the discrete state-space MPC (type: mpc) does not support plant dead time (use type: dmc)");
  for (std::size_t i = 0; i < s.disturbances.size(); ++i)
    if (s.disturbances[i].measured)
      root["disturbances"].at(i)["measured"].Fail(
          "the discrete state-space MPC has no feed-forward: measured must be false");

  const Node np = c["prediction_horizon"];
  m.prediction_horizon = PositiveInt(np, 10, 1, "the prediction horizon Np");
  if (m.prediction_horizon > 5000) np.FailGot("the prediction horizon Np must be <= 5000 samples");
  const Node pole = c["laguerre_pole"], terms = c["terms"], nc = c["control_horizon"];
  if (pole.defined() != terms.defined())
    (pole.defined() ? pole : terms).Fail("laguerre_pole and terms go together (discrete Laguerre moves, Wang ch. 3)");
  if (pole.defined()) {
    if (nc.defined()) nc.Fail("is not used with Laguerre moves (laguerre_pole, terms); remove it");
    ForEachSignal(pole, ins, [&](const std::string& name, const Node& v) {
      m.laguerre_pole[name] = v.AsFinite();
      if (!(m.laguerre_pole[name] >= 0 && m.laguerre_pole[name] < 1))
        v.FailGot("the discrete Laguerre pole a must lie in [0, 1)");
    });
    ForEachSignal(terms, ins, [&](const std::string& name, const Node& v) {
      m.terms[name] = v.AsInt();
      if (m.terms[name] < 1 || m.terms[name] > m.prediction_horizon)
        v.FailGot(fmt::format("the number of Laguerre terms N must lie in [1, Np = {}]", m.prediction_horizon));
    });
    for (const auto& i : ins) {
      if (!m.laguerre_pole.count(i)) pole.Fail("needs a value for input '" + i + "'");
      if (!m.terms.count(i)) terms.Fail("needs a value for input '" + i + "'");
    }
  } else if (nc.is_sequence() && nc.size() != 1) {  // move blocking: block lengths, as dmc's list form
    m.move_blocks = nc.AsIntList();
    if (m.move_blocks.empty()) nc.Fail("must be a number Nc or a non-empty list of block lengths");
    for (std::size_t b = 0; b < m.move_blocks.size(); ++b)
      if (m.move_blocks[b] < 1) nc.at(b).FailGot("block lengths must be >= 1");
  } else {  // a number, or a one-element list [Nc] read as Nc (as for dmc)
    m.control_horizon = PositiveInt(nc.is_sequence() ? nc.at(0) : nc, 3, 1, "the control horizon Nc");
    if (m.control_horizon > m.prediction_horizon)
      nc.Fail(
          fmt::format("must not exceed the prediction horizon {} (got {})", m.prediction_horizon, m.control_horizon));
  }
  for (const auto& o : outs) m.output_weight[o] = 1.0;
  ForEachSignal(c["output_weight"], outs, [&](const std::string& name, const Node& v) {
    m.output_weight[name] = v.AsFinite();
    if (m.output_weight[name] < 0) v.FailGot("output weights must be >= 0");
  });
  bool any_positive = false;
  for (const auto& [name, w] : m.output_weight) any_positive = any_positive || w > 0;
  if (!any_positive) c["output_weight"].FailGot("at least one output weight must be > 0");
  for (const auto& i : ins) m.move_weight[i] = 0.1;
  ForEachSignal(c["move_weight"], ins, [&](const std::string& name, const Node& v) {
    m.move_weight[name] = v.AsFinite();
    if (!(m.move_weight[name] > 0)) v.FailGot("move weights must be > 0 (they keep the QP strictly convex)");
  });
  const Node alpha = c["exponential_weight"];
  if (alpha.defined()) m.exponential_weight = alpha.AsFinite();
  if (!(m.exponential_weight >= 1 && m.exponential_weight <= 10))
    alpha.FailGot("the exponential weight alpha must lie in [1, 10]");
  const Node mode = c["exponential_weighting"];
  if (mode.defined()) {
    m.exponential_weighting = mode.AsString();
    if (m.exponential_weighting != "stable" && m.exponential_weighting != "plain")
      mode.FailGot("must be 'stable' (Wang's modified weights: the DLQR limit is kept) or 'plain'");
  }

  ParseSignalLimits(c["constraints"], ins, all, false, false, m.constraints);
  const Node ncon = c["constraint_horizon"];
  m.constraint_horizon = PositiveInt(ncon, 0, 0, "the constraint horizon");
  if (m.constraint_horizon > m.prediction_horizon)
    ncon.Fail(
        fmt::format("must not exceed the prediction horizon {} (got {})", m.prediction_horizon, m.constraint_horizon));
  ParseSoftLimits(c, m.soft);
  m.preview = c.Bool("preview", true);
  ParseQpBlock(c["qp"], m.qp);
}

void EmitController(YAML::Emitter& e, const MpcSpec& m, const Scenario&) {
  auto per = [&](const char* key, const auto& map) { EmitPerName(e, key, map); };
  e << YAML::Key << "prediction_horizon" << YAML::Value << m.prediction_horizon;
  if (m.laguerre_pole.empty()) {
    e << YAML::Key << "control_horizon" << YAML::Value;
    if (m.move_blocks.empty()) {
      e << m.control_horizon;
    } else {
      e << YAML::Flow << YAML::BeginSeq;
      for (const int b : m.move_blocks) e << b;
      e << YAML::EndSeq;
    }
  } else {
    per("laguerre_pole", m.laguerre_pole);
    per("terms", m.terms);
  }
  per("output_weight", m.output_weight);
  per("move_weight", m.move_weight);
  e << YAML::Key << "exponential_weight" << YAML::Value << Num(m.exponential_weight);
  e << YAML::Key << "exponential_weighting" << YAML::Value << m.exponential_weighting;
  e << YAML::Key << "constraints" << YAML::Value << YAML::BeginMap;
  for (const auto& [k, lim] : m.constraints) {
    const bool is_input = m.move_weight.count(k) > 0;
    e << YAML::Key << k << YAML::Value << YAML::Flow << YAML::BeginMap;
    e << YAML::Key << "min" << YAML::Value << Num(lim.min[0]) << YAML::Key << "max" << YAML::Value << Num(lim.max[0]);
    if (is_input) e << YAML::Key << "move_max" << YAML::Value << Num(lim.move_max[0]);
    e << YAML::EndMap;
  }
  e << YAML::EndMap;
  e << YAML::Key << "constraint_horizon" << YAML::Value << m.constraint_horizon;
  EmitSoft(e, m.soft);
  e << YAML::Key << "preview" << YAML::Value << m.preview;
  EmitQp(e, m.qp);
}

}  // namespace detail

control::DiscreteMpcSettings BuildDiscreteMpcSettings(const Scenario& s) {
  const auto* spec = std::get_if<MpcSpec>(&s.controller);
  if (!spec) throw InvalidArgument("the scenario's controller is not of type mpc");
  const auto& m = *spec;
  const auto& ins = s.plant.inputs;
  const auto& outs = s.plant.outputs;
  const Index nu = static_cast<Index>(ins.size()), ny = static_cast<Index>(outs.size());
  const auto plant = ToLti(s.plant.model).model;
  const Index nm = plant.num_states(), n = nm + ny;
  control::DiscreteMpcSettings c;
  c.sample_period = s.simulation.sample_time;
  auto& d = c.design;
  d.prediction_horizon = m.prediction_horizon;
  d.control_horizon = m.control_horizon;
  d.move_blocks = m.move_blocks;
  for (const auto& i : ins) {
    if (m.laguerre_pole.empty()) break;
    d.laguerre_pole.push_back(m.laguerre_pole.at(i.name));
    d.terms.push_back(m.terms.at(i.name));
  }
  d.Q = Matrix::Zero(n, n);  // Q = Cᵀ diag(q) C on [Δx_m; y]
  for (Index o = 0; o < ny; ++o) d.Q(nm + o, nm + o) = m.output_weight.at(outs[static_cast<std::size_t>(o)].name);
  d.move_weight.resize(nu);
  for (Index i = 0; i < nu; ++i) d.move_weight(i) = m.move_weight.at(ins[static_cast<std::size_t>(i)].name);
  d.alpha = m.exponential_weight;
  d.weighting = m.exponential_weighting == "plain" ? control::mpc::ExponentialWeighting::kPlain
                                                   : control::mpc::ExponentialWeighting::kStable;
  c.du_max.resize(nu);
  c.u_min.resize(nu);
  c.u_max.resize(nu);
  for (Index i = 0; i < nu; ++i) {
    const auto& lim = m.constraints.at(ins[static_cast<std::size_t>(i)].name);
    c.du_max(i) = lim.move_max[0];
    c.u_min(i) = lim.min[0];
    c.u_max(i) = lim.max[0];
  }
  c.y_min.resize(ny);
  c.y_max.resize(ny);
  for (Index o = 0; o < ny; ++o) {
    const auto& lim = m.constraints.at(outs[static_cast<std::size_t>(o)].name);
    c.y_min(o) = lim.min[0];
    c.y_max(o) = lim.max[0];
  }
  c.constraint_horizon = m.constraint_horizon;
  c.soft_output_limits = m.soft.soft_output_limits;
  c.soft_linear_penalty = m.soft.soft_penalty;
  c.soft_quadratic_penalty = m.soft.soft_quadratic_penalty;
  c.preview = m.preview;
  c.qp.max_iterations = m.qp.max_iterations;
  c.qp.primal_tolerance = m.qp.tolerance;
  c.fallback = m.qp.fallback;
  c.initial_input = s.plant.initial_input;
  return c;
}

BuiltController BuildController(const MpcSpec&, const Scenario& s) {
  return {std::make_unique<control::DiscreteMpcController>(ToLti(s.plant.model).model, BuildDiscreteMpcSettings(s)),
          {}};
}

const SignalLimitsMap* EnforcedLimits(const MpcSpec& spec) { return &spec.constraints; }
control::QpFallback FallbackPolicy(const MpcSpec& spec) { return spec.qp.fallback; }
std::vector<std::string> DesignSummary(const MpcSpec&, const control::Controller&) { return {}; }

}  // namespace uavmpc::scenario
