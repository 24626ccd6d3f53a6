// The row of `controller.type: laguerre` (controllers/laguerre.hpp): its keys (the schema), checks
// and design.
#include "scenario/controllers/laguerre.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <optional>

#include "control/laguerre/laguerre_controller.hpp"
#include "control/laguerre/laguerre_design.hpp"
#include "controllers/context.hpp"
#include "core/error.hpp"
#include "loader_detail.hpp"
#include "scenario/build.hpp"
#include "schema_blocks.hpp"

namespace uavmpc::scenario {
namespace {
using schema::Archive;
using schema::Node;

/// No plant dead time, no feed-forward.
void CheckLaguerrePlant(const ControllerContext& c) {
  const auto& s = c.s;
  if (c.model_has_dead_time())
    c.model_node.Fail(
        fmt::format("the Laguerre controller does not support {} dead time (use type: dmc)", c.model_word()));
  for (std::size_t i = 0; i < s.disturbances.size(); ++i)
    if (s.disturbances[i].measured)
      c.root["disturbances"].at(i)["measured"].Fail(
          "the Laguerre controller has no feed-forward: measured must be false");
}
}  // namespace

void Serialize(Archive& a, LaguerreSpec& l, const ControllerContext& c) {
  using namespace schema;
  if (a.parsing()) CheckLaguerrePlant(c);
  const Node block = a.node();
  // The augmented model's sizes (parsing only: the plant is known then).
  Index n = 0, q = 0;
  std::optional<models::ContinuousLti> lti;
  if (a.parsing()) {
    lti = ToLti(c.model).model;
    n = lti->num_states() + lti->num_outputs();
    q = lti->num_outputs();
  }
  a.Visit(PerSignal<double>("pole", &l.pole, c.ins,
                            [](const Node& v) {
                              const double p = v.AsFinite();
                              if (!(p > 0)) v.FailGot("the Laguerre pole p must be > 0 [1/s]");
                              return p;
                            })
              .Form(PerSignalForm::kNumberOrList)
              .Required()
              .Complete("input")
              .Doc("Laguerre pole p_k > 0 [1/s]: a number for every input, or a map input → number"));
  a.Visit(PerSignal<int>("terms", &l.terms, c.ins,
                         [](const Node& v) {
                           const int t = v.AsInt();
                           if (t < 1 || t > 100) v.FailGot("the number of Laguerre terms N must be between 1 and 100");
                           return t;
                         })
              .Form(PerSignalForm::kNumberOrList)
              .Required()
              .Complete("input")
              .Doc("number of Laguerre terms N_k, 1–100, per input"));
  a.Visit(Double("horizon", &l.horizon)
              .Required()
              .Positive("the prediction horizon Tp must be > 0 s")
              .Doc("prediction horizon Tp [s]"));
  a.Visit(PerSignal<double>("output_weight", &l.output_weight, c.outs,
                            [](const Node& v) {
                              const double w = v.AsFinite();
                              if (w < 0) v.FailGot("output weights must be >= 0");
                              return w;
                            })
              .Form(PerSignalForm::kNumberOrList)
              .Initial(1.0)
              .Doc("Q_y ≥ 0 per output; Q = Cᵀ diag(Q_y) C on the augmented state"));
  a.Visit(SquareMatrix("state_weight", &l.state_weight, n, "state_weight (n = plant states + outputs)")
              .Doc("the full Q (n×n, n = plant states + outputs): a number (·I), a diagonal list or a matrix; "
                   "overrides `output_weight`")
              .DefaultText("none"));
  a.Visit(PerSignal<double>("rate_weight", &l.rate_weight, c.ins,
                            [](const Node& v) {
                              const double w = v.AsFinite();
                              if (!(w > 0)) v.FailGot("input-rate weights must be > 0 (R = 0 makes Omega singular)");
                              return w;
                            })
              .Form(PerSignalForm::kNumberOrList)
              .Initial(0.1)
              .Doc("r_k > 0 per input (R = diag(r_k), R_L = blockdiag(r_k I_{N_k}))"));
  a.Visit(Double("alpha", &l.alpha)
              .AtLeast(0.0, "must be >= 0 [1/s]")
              .Check([&l](const Node& v, const double& alpha) {
                for (const auto& [name, p] : l.pole)
                  if (alpha > 0 && !(alpha < p))
                    v.Fail(fmt::format("must be smaller than every Laguerre pole (got {} >= pole {} of {})", alpha, p,
                                       name));
              })
              .Doc("exponential data weighting α ≥ 0 [1/s], < every pole; designed on A − αI, with the weight of "
                   "exponential_weighting"));
  a.Visit(Double("beta", &l.beta)
              .AtLeast(0.0, "must be >= 0 [1/s]")
              .Doc("prescribed degree of stability β ≥ 0 [1/s]: Q + 2(α+β)P_β, all nominal eigenvalues Re < −β (as "
                   "N, Tp grow)"));
  a.Visit(String("exponential_weighting", &l.exponential_weighting)
              .OneOf({"stable", "plain"}, "must be 'stable' (Q + 2αP∞: the LQR limit is kept) or 'plain' (Q)")
              .Check([&l](const Node& v, const std::string& w) {
                if (w == "plain" && l.beta > 0)
                  v.Fail("'plain' applies to alpha alone: with beta > 0 the design is Q + 2(α+β)P_β (Wang ch. 8)");
              })
              .Doc("with α > 0 and β = 0: `stable` designs with Q + 2αP∞ (P∞ the CARE solution of (A, B, Q, R); the "
                   "LQR limit and its closed loop are kept as N, Tp grow, Wang §8.2); `plain` with Q itself (Wang's "
                   "exponentially weighted cost ∫e^{−2ατ}(xᵀQx + u̇ᵀRu̇)dτ: a different loop, stability not implied). "
                   "β > 0 keeps the prescribed degree of stability, Q + 2(α+β)P_β"));
  a.Visit(SignalConstraints(&l.constraints, c, false, true));
  a.Visit(DoubleList("lead_times", &l.lead_times)
              .Check([&l](const Node& lead, const std::vector<double>& times) {
                for (double t : times)
                  if (!(t >= 0 && t <= l.horizon))
                    lead.FailGot(fmt::format("lead times must lie in [0, Tp = {}] s", l.horizon));
              })
              .Then([&l, &c](const Node& lead) {
                if (lead.defined()) return;
                const double dt = c.s.simulation.sample_time;
                for (int k : {0, 1, 2, 3, 5, 10})
                  if (k * dt <= l.horizon) l.lead_times.push_back(k * dt);
              })
              .Doc("τ_j [s] in [0, Tp] at which the constraints are imposed")
              .DefaultText("0, 1, 2, 3, 5, 10 samples (within Tp)"));
  Serialize(a, l.soft);
  a.Visit(String("solver", &l.solver)
              .OneOf({"active_set", "hildreth"}, "must be 'active_set' or 'hildreth'")
              .Doc("`active_set` (the project's dual active-set QP) or `hildreth` (Wang's QPhild; a non-converged "
                   "compromise is applied and counted as `max_iterations`)"));
  a.Visit(Map("qp", [&](Archive& b) { Serialize(b, l.qp); }));
  a.Visit(Map("hildreth", [&](Archive& b) {
    b.Visit(Int("max_sweeps", &l.hildreth_max_sweeps).AtLeast(1, "must be >= 1").Doc("sweeps of QPhild (Wang's 38)"));
    b.Visit(Double("tolerance", &l.hildreth_tolerance).Positive("must be > 0").Doc("on ‖Δλ‖² (Wang's 1e-7)"));
  }));
  a.Visit(String("state", &l.state)
              .OneOf({"measured", "observer"}, "must be 'measured' or 'observer'")
              .Doc("`measured` (the plant model's states, full-state feedback) or `observer`"));
  a.Visit(Map("observer", [&](Archive& b) {
            const bool observer = l.state == "observer";
            if (b.parsing() && !observer) {
              if (b.node().defined()) b.node().Fail("is only used with state: observer");
              return;
            }
            auto w = SquareMatrix("process_noise", &l.process_noise, n, "process_noise W (n = plant states + outputs)");
            auto v = SquareMatrix("measurement_noise", &l.measurement_noise, q, "measurement_noise V");
            if (b.parsing()) w.Required(), v.Required();
            b.Visit(w.Doc("W (n×n; number, diagonal or matrix) for the dual CARE of the observer gain (paper eq. "
                          "20, 47)")
                        .DefaultText("(required with `observer`)"));
            b.Visit(v.Check([](const Node& node, const Matrix& V) {
                       if (Eigen::LLT<Matrix>(V).info() != Eigen::Success)
                         node.Fail("measurement_noise V must be positive definite");
                     })
                        .Doc("V (q×q) > 0")
                        .DefaultText("(required with `observer`)"));
            b.Visit(String("discretisation", &l.discretisation)
                        .OneOf({"exact", "euler"}, "must be 'exact' or 'euler'")
                        .Doc("`exact` (ZOH of the observer ODE over Δt) or `euler` (Wang's cssimuob)"));
          }).EmitIf(l.state == "observer"));
  a.Visit(Int("quadrature_intervals", &l.quadrature_intervals)
              .AtLeast(0, "must be >= 0 (0: automatic)")
              .AtMost(100000, "must be <= 100000")
              .Doc("Gauss–Legendre sub-intervals of [0, Tp] for Ω, Ψ; 0: automatic (h·max(ρ(A), p) ≤ 2)"));
  if (!a.parsing()) return;
  // −p_k ∈ eig(A − αI) makes the Sylvester equation of the prediction singular.
  const auto aug = control::laguerre::Augment(*lti);
  std::vector<double> poles;
  for (const auto& i : c.ins) poles.push_back(l.pole.at(i));
  if (control::laguerre::SylvesterSeparation(aug, poles, l.alpha) < 1e-9)
    block["pole"].Fail(
        "−p is an eigenvalue of the augmented model A − αI: the Sylvester equation is singular; choose another pole");
}

control::LaguerreSettings BuildLaguerreSettings(const Scenario& s) {
  const auto* spec = std::get_if<LaguerreSpec>(&s.controller);
  if (!spec) throw InvalidArgument("the scenario's controller is not of type laguerre");
  const auto& l = *spec;
  const auto& ins = s.plant.inputs;
  const auto& outs = s.plant.outputs;
  const Index m = static_cast<Index>(ins.size()), q = static_cast<Index>(outs.size());
  control::LaguerreSettings c;
  c.sample_period = s.simulation.sample_time;
  const auto plant = ToLti(DesignModel(s)).model;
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
  c.design.plain_weighting = l.exponential_weighting == "plain";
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
  return {std::make_unique<control::LaguerreController>(ToLti(DesignModel(s)).model, BuildLaguerreSettings(s)), {}, {}};
}

const SignalLimitsMap* EnforcedLimits(const LaguerreSpec& spec) { return &spec.constraints; }
control::QpFallback FallbackPolicy(const LaguerreSpec& spec) { return spec.qp.fallback; }
std::vector<std::string> DesignSummary(const LaguerreSpec&, const control::Controller&) { return {}; }

}  // namespace uavmpc::scenario
