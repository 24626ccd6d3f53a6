// The rows of `controller.type: lqr` and `rhlq` (controllers/lq.hpp): their keys (the schema),
// checks and design.
#include "scenario/controllers/lq.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "control/lq/lq_controller.hpp"
#include "controllers/context.hpp"
#include "core/error.hpp"
#include "loader_detail.hpp"
#include "scenario/build.hpp"

namespace uavmpc::scenario {
namespace {
using schema::Archive;
using schema::Node;

/// The keys lqr and rhlq share (after lqr's `design`).
void SerializeLq(Archive& a, LqSpec& l, const ControllerContext& c) {
  using namespace schema;
  a.Visit(NameList("tracked_outputs", &l.tracked_outputs, c.outs, "output")
              .Unique()
              .Then([&l, &c](const Node& n) {
                if (!n.defined()) l.tracked_outputs = c.outs;
              })
              .Doc("outputs held at their references (integral action and feed-forward)")
              .DefaultText("every output"));
  a.Visit(Bool("integral_action", &l.integral_action).Doc("integrators on the tracked outputs"));
  a.Visit(Bool("reference_feedforward", &l.reference_feedforward)
              .Doc("the N_x, N_u feed-forward (an error if the tracked outputs admit no steady state)"));
  const Index n = c.parsing() ? ToLti(c.model).model.num_states() : 0;
  a.Visit(SquareMatrix("state_weight", &l.state_weight, n, "state_weight (n = plant states)")
              .Doc("Q_x on the plant states (n×n; number ·I, diagonal list or matrix, symmetric ≥ 0)")
              .DefaultText("none (0)"));
  a.Visit(PerSignal<double>("output_weight", &l.output_weight, c.outs,
                            [](const Node& v) {
                              const double w = v.AsFinite();
                              if (w < 0) v.FailGot("output weights must be >= 0");
                              return w;
                            })
              .Initial(1.0)
              .Doc("q_y ≥ 0 per output, Q_x += Cᵀ diag(q_y) C (number or map output → number)"));
  a.Visit(PerSignal<double>("integral_weight", &l.integral_weight, l.tracked_outputs,
                            [](const Node& v) {
                              const double w = v.AsFinite();
                              if (w < 0) v.FailGot("integral weights must be >= 0");
                              return w;
                            })
              .Initial(1.0)
              .Doc("q_z ≥ 0 per tracked output (the diagonal of Q on z)"));
  a.Visit(PerSignal<double>("input_weight", &l.input_weight, c.ins,
                            [](const Node& v) {
                              const double w = v.AsFinite();
                              if (!(w > 0)) v.FailGot("input weights must be > 0 (R > 0)");
                              return w;
                            })
              .Initial(1.0)
              .Doc("r_u > 0 per input, R = diag(r_u)"));
  a.Visit(InputConstraints(&l.u_min, &l.u_max, c,
                           "`min`, `max` [unit of u]: the computed input is **clipped** (saturation, not "
                           "optimisation); the integrators are frozen while an input is saturated and the error "
                           "would push it further"));
}
}  // namespace

void Serialize(Archive& a, LqrSpec& q, const ControllerContext& c) {
  using namespace schema;
  if (a.parsing()) RejectDeadTimeAndFeedForward(c, "lqr");
  a.Visit(String("design", &q.design)
              .OneOf({"discrete", "continuous"}, "must be 'discrete' (DARE) or 'continuous' (CARE)")
              .Doc("`discrete` (DARE on the ZOH-sampled augmented model, the integrator as implemented: cost Σ "
                   "ξᵀQξ + uᵀRu) or `continuous` (CARE, ∫ ξᵀQξ + uᵀRu, applied sampled)"));
  SerializeLq(a, q, c);
}

void Serialize(Archive& a, RhlqSpec& r, const ControllerContext& c) {
  using namespace schema;
  if (a.parsing()) RejectDeadTimeAndFeedForward(c, "rhlq");
  SerializeLq(a, r, c);
  a.Visit(Double("horizon", &r.horizon)
              .Required()
              .Positive("the horizon T_p must be > 0 s")
              .Check([&c](const Node& tp, const double& h) {
                if (h / c.s.simulation.sample_time > 1e6) tp.FailGot("gives more than 10^6 samples per horizon");
              })
              .Doc("T_p [s] > 0"));
  a.Visit(String("mode", &r.mode)
              .OneOf({"receding", "finite_horizon"}, "must be 'receding' or 'finite_horizon'")
              .Doc("`receding` (F(0; T_p) at every sample: constant for this LTI plant, computed once) or "
                   "`finite_horizon` (the time-varying F(t_k) over one manoeuvre of length T_p, tabulated at the "
                   "samples; the horizon restarts every T_p)"));
  const Index na = c.parsing() ? ToLti(c.model).model.num_states() +
                                     (r.integral_action ? static_cast<Index>(r.tracked_outputs.size()) : 0)
                               : 0;
  a.Visit(SquareMatrix("terminal_weight", &r.terminal_weight, na, "terminal_weight S (na = plant states + integrators)")
              .Doc("S = P(T_p) (na×na, symmetric ≥ 0)")
              .DefaultText("0"));
}

control::LqSettings BuildLqSettings(const Scenario& s) {
  const auto* lqr = std::get_if<LqrSpec>(&s.controller);
  const auto* rhlq = std::get_if<RhlqSpec>(&s.controller);
  if (!lqr && !rhlq) throw InvalidArgument("the scenario's controller is not of type lqr or rhlq");
  const LqSpec& l = lqr ? static_cast<const LqSpec&>(*lqr) : *rhlq;
  const auto plant = ToLti(DesignModel(s)).model;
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
    c.riccati_solution = d.P;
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
  return {std::make_unique<control::LqController>(BuildLqSettings(s)), {}, {}};
}
BuiltController BuildController(const RhlqSpec&, const Scenario& s) {
  return {std::make_unique<control::LqController>(BuildLqSettings(s)), {}, {}};
}

// The input limits of lqr and rhlq clip the computed input (a saturation, not a predicted
// constraint), so the summary checks none; there is no QP and the reported policy is the default.
const SignalLimitsMap* EnforcedLimits(const LqSpec&) { return nullptr; }
control::QpFallback FallbackPolicy(const LqSpec&) { return QpSpec{}.fallback; }
std::vector<std::string> DesignSummary(const LqSpec&, const control::Controller&) { return {}; }

}  // namespace uavmpc::scenario
