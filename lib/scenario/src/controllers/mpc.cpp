// The row of `controller.type: mpc` (controllers/mpc.hpp; discrete state-space MPC, Wang 2009
// ch. 1–4): its keys, checks, emission and design.
#include "scenario/controllers/mpc.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>

#include "control/mpc/discrete_mpc_controller.hpp"
#include "controllers/context.hpp"
#include "core/error.hpp"
#include "scenario/build.hpp"
#include "schema_blocks.hpp"

namespace uavmpc::scenario {
namespace {
using schema::Archive;
using schema::Node;

/// --print-config of control_horizon: Nc, or the list of block lengths.
void EmitControlHorizon(YAML::Emitter& e, const MpcSpec& m) {
  if (m.move_blocks.empty()) return void(e << m.control_horizon);
  e << YAML::Flow << YAML::BeginSeq;
  for (const int b : m.move_blocks) e << b;
  e << YAML::EndSeq;
}

int PositiveInt(const Node& n, int fallback, int min, const char* what) {
  if (!n.defined()) return fallback;
  const int v = n.AsInt();
  if (v < min) n.FailGot(fmt::format("{} must be >= {}", what, min));
  return v;
}

/// What the augmented [Δx; y] model needs: no direct feedthrough, no dead time, no feed-forward.
void CheckMpcPlant(const ControllerContext& c) {
  const auto& s = c.s;
  const auto lti = ToLti(c.model).model;
  if (!lti.D().isZero(0.0))
    c.model_node.Fail(
        fmt::format("the discrete state-space MPC (type: mpc) needs a strictly proper {} (D = 0)", c.model_word()));
  if (c.model_has_dead_time())
    c.model_node.Fail(fmt::format(
        "the discrete state-space MPC (type: mpc) does not support {} dead time (use type: dmc)", c.model_word()));
  for (std::size_t i = 0; i < s.disturbances.size(); ++i)
    if (s.disturbances[i].measured)
      c.root["disturbances"].at(i)["measured"].Fail(
          "the discrete state-space MPC has no feed-forward: measured must be false");
}
}  // namespace

void Serialize(Archive& a, MpcSpec& m, const ControllerContext& c) {
  using namespace schema;
  if (a.parsing()) CheckMpcPlant(c);
  const Node block = a.node();
  a.Visit(Custom(
              "prediction_horizon",
              [&m](const Node& np) {
                m.prediction_horizon = PositiveInt(np, m.prediction_horizon, 1, "the prediction horizon Np");
                if (m.prediction_horizon > 5000) np.FailGot("the prediction horizon Np must be <= 5000 samples");
              },
              [&m](YAML::Emitter& e) { e << m.prediction_horizon; })
              .Doc("Np [samples], 1–5000")
              .DefaultText("`10`"));
  // Classical (control_horizon: Nc or block lengths) or discrete Laguerre moves (laguerre_pole,
  // terms); which one is decided here, before either is read.
  a.Visit(Custom(
              "control_horizon",
              [&m, block](const Node& nc) {
                const Node pole = block["laguerre_pole"], terms = block["terms"];
                if (pole.defined() != terms.defined())
                  (pole.defined() ? pole : terms)
                      .Fail("laguerre_pole and terms go together (discrete Laguerre moves, Wang ch. 3)");
                if (pole.defined()) {
                  if (nc.defined()) nc.Fail("is not used with Laguerre moves (laguerre_pole, terms); remove it");
                } else if (nc.is_sequence() && nc.size() != 1) {  // move blocking: block lengths, as dmc's list form
                  m.move_blocks = nc.AsIntList();
                  if (m.move_blocks.empty()) nc.Fail("must be a number Nc or a non-empty list of block lengths");
                  for (std::size_t b = 0; b < m.move_blocks.size(); ++b)
                    if (m.move_blocks[b] < 1) nc.at(b).FailGot("block lengths must be >= 1");
                } else {  // a number, or a one-element list [Nc] read as Nc (as for dmc)
                  m.control_horizon =
                      PositiveInt(nc.is_sequence() ? nc.at(0) : nc, m.control_horizon, 1, "the control horizon Nc");
                  if (m.control_horizon > m.prediction_horizon)
                    nc.Fail(fmt::format("must not exceed the prediction horizon {} (got {})", m.prediction_horizon,
                                        m.control_horizon));
                }
              },
              [&m](YAML::Emitter& e) { EmitControlHorizon(e, m); })
              .EmitIf(m.laguerre_pole.empty())
              .Doc("Nc [samples], 1 ≤ Nc ≤ Np: free moves Δu(k) … Δu(k+Nc−1), later moves zero (Wang ch. 1); or a "
                   "list of block lengths [b₁, b₂, …] (integers ≥ 1, move blocking as for `dmc`): the input is held "
                   "inside each block, blocks starting at or beyond Np are dropped and the last kept block extends "
                   "(or is truncated) to Np; a one-element list [Nc] means Nc. Not with Laguerre moves")
              .DefaultText("`3`"));
  a.Visit(PerSignal<double>("laguerre_pole", &m.laguerre_pole, c.ins,
                            [](const Node& v) {
                              const double p = v.AsFinite();
                              if (!(p >= 0 && p < 1)) v.FailGot("the discrete Laguerre pole a must lie in [0, 1)");
                              return p;
                            })
              .EmitIf(!m.laguerre_pole.empty())
              .Doc("discrete Laguerre moves (Wang ch. 3, §3.2): pole a ∈ [0, 1), a number for every input or a map "
                   "input → number; Δu_i(k+m) = L_i(m)ᵀη_i over the whole horizon")
              .DefaultText("none (classical)"));
  a.Visit(PerSignal<int>("terms", &m.terms, c.ins,
                         [&m](const Node& v) {
                           const int n = v.AsInt();
                           if (n < 1 || n > m.prediction_horizon)
                             v.FailGot(fmt::format("the number of Laguerre terms N must lie in [1, Np = {}]",
                                                   m.prediction_horizon));
                           return n;
                         })
              .EmitIf(!m.laguerre_pole.empty())
              .Then([&m, block, ins = c.ins](const Node& terms) {
                if (!block["laguerre_pole"].defined()) return;
                for (const auto& i : ins) {
                  if (!m.laguerre_pole.count(i)) block["laguerre_pole"].Fail("needs a value for input '" + i + "'");
                  if (!m.terms.count(i)) terms.Fail("needs a value for input '" + i + "'");
                }
              })
              .Doc("N ∈ [1, Np] Laguerre terms per input (with `laguerre_pole`)")
              .DefaultText("none"));
  a.Visit(PerSignal<double>("output_weight", &m.output_weight, c.outs,
                            [](const Node& v) {
                              const double w = v.AsFinite();
                              if (w < 0) v.FailGot("output weights must be >= 0");
                              return w;
                            })
              .Initial(1.0)
              .Then([&m](const Node& n) {
                bool any_positive = false;
                for (const auto& [name, w] : m.output_weight) any_positive = any_positive || w > 0;
                if (!any_positive) n.FailGot("at least one output weight must be > 0");
              })
              .Doc("q ≥ 0 per output (number or map); Q = Cᵀ diag(q) C on [Δx_m; y]"));
  a.Visit(PerSignal<double>("move_weight", &m.move_weight, c.ins,
                            [](const Node& v) {
                              const double w = v.AsFinite();
                              if (!(w >= 0))
                                v.FailGot(
                                    "move weights must be >= 0 (0 only where the Hessian stays positive definite)");
                              return w;
                            })
              .Initial(0.1)
              .Doc("r ≥ 0 per input [1/unit²]: Σ r Δu² (classical), r ηᵀη (Laguerre, Wang's R_L = r I_N); 0 (Wang's "
                   "Example 1.2, r_w = 0) is accepted where the Hessian ΦᵀQΦ stays numerically positive definite "
                   "(condition number ≤ 1e12, else a design error names it), with exponential_weighting: plain when "
                   "exponential_weight > 1"));
  a.Visit(
      Double("exponential_weight", &m.exponential_weight)
          .Check([](const double& v) { return v >= 1 && v <= 10; }, "the exponential weight alpha must lie in [1, 10]")
          .Doc("α ∈ [1, 10]: the cost on α^{−j}-scaled variables (Wang ch. 4, §4.4), designed on A/α, B/α "
               "(bounded predictions for long horizons); 1: none"));
  a.Visit(
      String("exponential_weighting", &m.exponential_weighting)
          .OneOf({"stable", "plain"}, "must be 'stable' (Wang's modified weights: the DLQR limit is kept) or 'plain'")
          .Doc("`stable`: Q_α = α^{−2}Q + (1 − α^{−2})P_∞, R_α = α^{−2}R with P_∞ the DARE solution of (A, B, "
               "Q, R) (Wang §4.4): the same DLQR limit and closed loop as α = 1; `plain`: Q, R unchanged (a "
               "different, possibly unstable, loop)"));
  a.Visit(SignalConstraints(&m.constraints, c, false, false));
  a.Visit(Custom(
              "constraint_horizon",
              [&m](const Node& ncon) {
                m.constraint_horizon = PositiveInt(ncon, m.constraint_horizon, 0, "the constraint horizon");
                if (m.constraint_horizon > m.prediction_horizon)
                  ncon.Fail(fmt::format("must not exceed the prediction horizon {} (got {})", m.prediction_horizon,
                                        m.constraint_horizon));
              },
              [&m](YAML::Emitter& e) { e << m.constraint_horizon; })
              .Doc("N_con: limits imposed on Δu(k+j), u(k+j), j < N_con, and y(k+j), 1 ≤ j ≤ N_con (Wang ch. 2, "
                   "§2.3); 0: Np")
              .DefaultText("`0`"));
  Serialize(a, m.soft);
  a.Visit(
      Bool("preview", &m.preview).Doc("use the future references r(k+1) … r(k+Np); otherwise r(k) over the horizon"));
  Serialize(a, m.target, c.outs);
  a.Visit(Map("qp", [&](Archive& b) { Serialize(b, m.qp); }));
}

control::DiscreteMpcSettings BuildDiscreteMpcSettings(const Scenario& s) {
  const auto* spec = std::get_if<MpcSpec>(&s.controller);
  if (!spec) throw InvalidArgument("the scenario's controller is not of type mpc");
  const auto& m = *spec;
  const auto& ins = s.plant.inputs;
  const auto& outs = s.plant.outputs;
  const Index nu = static_cast<Index>(ins.size()), ny = static_cast<Index>(outs.size());
  const auto plant = ToLti(DesignModel(s)).model;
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
  c.target = BuildTargetSettings(m.target, outs);
  c.qp.max_iterations = m.qp.max_iterations;
  c.qp.primal_tolerance = m.qp.tolerance;
  c.fallback = m.qp.fallback;
  c.initial_input = s.plant.initial_input;
  return c;
}

BuiltController BuildController(const MpcSpec& spec, const Scenario& s) {
  BuiltController built{
      std::make_unique<control::DiscreteMpcController>(ToLti(DesignModel(s)).model, BuildDiscreteMpcSettings(s)),
      {},
      {}};
  built.trace_target = spec.target.enabled;
  return built;
}

const SignalLimitsMap* EnforcedLimits(const MpcSpec& spec) { return &spec.constraints; }
control::QpFallback FallbackPolicy(const MpcSpec& spec) { return spec.qp.fallback; }
std::vector<std::string> DesignSummary(const MpcSpec&, const control::Controller&) { return {}; }

}  // namespace uavmpc::scenario
