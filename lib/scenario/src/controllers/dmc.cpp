// The row of `controller.type: dmc` (controllers/dmc.hpp): its keys, checks, emission and design.
#include "scenario/controllers/dmc.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "controllers/context.hpp"
#include "core/error.hpp"
#include "loader_detail.hpp"
#include "scenario/build.hpp"
#include "scenario/limits.hpp"
#include "schema_blocks.hpp"

namespace uavmpc::scenario {
namespace {
const std::string kHorizonLimit =
    "must be <= " + std::to_string(limits::kMaxHorizon) + " samples (docs/reliability.md, Limits)";
}  // namespace

void Serialize(schema::Archive& a, DmcSpec& d, const ControllerContext& c) {
  using namespace schema;
  const Node block = a.node();
  a.Visit(Int("model_horizon", &d.model_horizon)
              .Required()
              .AtLeast(1, "must be >= 1")
              .AtMost(limits::kMaxHorizon, kHorizonLimit)
              .Doc("N: step-response coefficients S_1…S_N of the model, ZOH at Δt"));
  a.Visit(Int("prediction_horizon", &d.prediction_horizon)
              .AtLeast(1, "must be >= 1")
              .AtMost(limits::kMaxHorizon, kHorizonLimit)
              .Doc("P ≥ 1"));
  a.Visit(Custom(
              "control_horizon",
              [&d](const Node& M) {
                if (M.defined()) d.control_horizon = M.AsIntList();
                if (d.control_horizon.empty()) M.Fail("must be a number or a non-empty list of block lengths");
                if (d.control_horizon.size() == 1) {
                  if (d.control_horizon[0] < 1) M.FailGot("must be >= 1");
                  if (d.control_horizon[0] > d.prediction_horizon)
                    M.Fail("must not exceed the prediction horizon " + std::to_string(d.prediction_horizon) + " (got " +
                           std::to_string(d.control_horizon[0]) + ")");
                } else {
                  for (int b : d.control_horizon)
                    if (b < 1) M.FailGot("block lengths must be >= 1");
                }
              },
              [&d](YAML::Emitter& e) {
                if (d.control_horizon.size() == 1) return void(e << d.control_horizon[0]);
                e << YAML::Flow << YAML::BeginSeq;
                for (int b : d.control_horizon) e << b;
                e << YAML::EndSeq;
              })
              .Doc("M (1 ≤ M ≤ P: free moves at the first M samples), or a list of block lengths (extended or "
                   "truncated to P)")
              .DefaultText("`2`"));
  a.Visit(PerSignal<HorizonValues>("output_weight", &d.output_weight, c.outs,
                                   [](const Node& v) {
                                     auto w = detail::ParseHorizon(v, false);
                                     for (double x : w)
                                       if (x < 0) v.FailGot("output weights must be >= 0");
                                     return w;
                                   })
              .Form(PerSignalForm::kNumberOrList)
              .Initial({1.0})
              .Block()
              .Then([&d](const Node& n) {
                bool any_positive = false;
                for (const auto& [name, w] : d.output_weight)
                  for (double x : w) any_positive = any_positive || x > 0;
                if (!any_positive) n.FailGot("at least one output weight must be > 0");
              })
              .Doc("ywt ≥ 0 (square-root weight, squared in the cost): a number for every output, or a map output → "
                   "number or list over the prediction steps (the last repeats)"));
  a.Visit(PerSignal<HorizonValues>("move_weight", &d.move_weight, c.ins,
                                   [](const Node& v) {
                                     auto w = detail::ParseHorizon(v, false);
                                     for (double x : w)
                                       if (!(x >= 0))
                                         v.FailGot(
                                             "move weights must be >= 0 (0 only where the move Hessian "
                                             "stays positive definite)");
                                     return w;
                                   })
              .Form(PerSignalForm::kNumberOrList)
              .Initial({0.1})
              .Block()
              .Doc("uwt ≥ 0, the same forms, a list over the moves; 0 (legacy r_w = 0) is accepted where the move "
                   "Hessian S_uᵀΓ²S_u stays numerically positive definite (condition number ≤ 1e12), else a "
                   "design error names it"));
  a.Visit(SignalConstraints(&d.constraints, c, true, false));
  Serialize(a, d.soft);
  auto time_constant = [](const Node& v) {
    const double tau = v.AsFinite();
    if (tau < 0) v.FailGot("must be >= 0 s");
    return tau;
  };
  a.Visit(Map("estimator", [&](Archive& est) {
    est.Visit(PerSignal<double>("noise_filter_time_constant", &d.noise_filter_time_constant, c.outs, time_constant)
                  .Form(PerSignalForm::kNumberOrList)
                  .Initial(0.0)
                  .Doc("τf [s] ≥ 0 per output (number or map); 0: no filter"));
    est.Visit(PerSignal<double>("disturbance_time_constant", &d.disturbance_time_constant, c.outs, time_constant)
                  .Form(PerSignalForm::kNumberOrList)
                  .Initial(0.0)
                  .Doc("τd [s] ≥ 0 per output; 0: a step disturbance"));
    est.Visit(Bool("trace_prediction", &d.trace_prediction)
                  .Doc("add yhat_<y> columns to the trace: ŷ(k|k−1), the model's estimate of y(k) before the "
                       "correction (the legacy cmpc's ym), to compare the estimator sample by sample"));
  }));
  a.Visit(NameList("integrating_outputs", &d.integrating_outputs, c.outs, "output")
              .Then([&d, block](const Node&) {
                if (!d.integrating_outputs.empty() && d.model_horizon < 2)  // (`[]`, as emitted: none)
                  block["model_horizon"].Fail("must be >= 2 when an output is integrating");
              })
              .Doc("outputs whose step response is extrapolated linearly beyond N")
              .DefaultText("none"));
  a.Visit(Bool("preview", &d.preview).Doc("use future reference samples r(k+j) over the horizon; otherwise r(k)"));
  Serialize(a, d.target, c.outs);
  a.Visit(Map("qp", [&](Archive& b) { Serialize(b, d.qp); }));
}

namespace {
/// Per-signal horizon values → rows × signals matrix (the last value of each list repeats).
template <typename Get>
Matrix HorizonMatrix(const std::vector<SignalInfo>& signals, Get get) {
  std::size_t rows = 1;
  for (const auto& sig : signals) rows = std::max(rows, get(sig.name).size());
  Matrix m(static_cast<Index>(rows), static_cast<Index>(signals.size()));
  for (std::size_t c = 0; c < signals.size(); ++c) {
    const auto& v = get(signals[c].name);
    for (std::size_t r = 0; r < rows; ++r)
      m(static_cast<Index>(r), static_cast<Index>(c)) = v[std::min(r, v.size() - 1)];
  }
  return m;
}

const DmcSpec& Spec(const Scenario& s) {
  const auto* d = std::get_if<DmcSpec>(&s.controller);
  if (!d) throw InvalidArgument("the scenario's controller is not of type dmc");
  return *d;
}

/// Design review: a step model that has not settled within N predicts a wrong steady state.
std::vector<std::string> ReviewStepModel(const DmcSpec& spec, const control::DmcController& dmc, const Scenario& s) {
  std::vector<std::string> warnings;
  const auto& d = dmc.design();
  const auto& S = d.S;
  for (int o = 0; o < d.ny; ++o) {
    const auto& name = s.plant.outputs[static_cast<std::size_t>(o)].name;
    if (std::find(spec.integrating_outputs.begin(), spec.integrating_outputs.end(), name) !=
        spec.integrating_outputs.end())
      continue;
    for (int i = 0; i < d.nu; ++i) {
      double largest = 0.0;
      for (int k = 1; k <= d.N; ++k) largest = std::max(largest, std::abs(S(k * d.ny + o, i)));
      if (largest == 0.0 || d.N < 2) continue;
      const double change = std::abs(S(d.N * d.ny + o, i) - S((d.N - 1) * d.ny + o, i)) / largest;
      if (change > 1e-3)
        warnings.push_back(fmt::format(
            "{}: controller.model_horizon: the step response from {} to {} has not settled at N = {} (the last "
            "coefficient still changes by {:.2g} of the largest); increase model_horizon, or list {} in "
            "controller.integrating_outputs if it integrates",
            s.source, s.plant.inputs[static_cast<std::size_t>(i)].name, name, d.N, change, name));
    }
  }
  return warnings;
}
}  // namespace

control::DmcModel BuildDmcModel(const Scenario& s) {
  (void)Spec(s);
  const auto lti = ToDelayedLti(DesignModel(s));  // over the input channels where a transfer matrix fans out
  control::DmcModel m{lti.model, lti.input_delays, {}, lti.input_sources};
  for (const auto& dist : s.disturbances)
    if (dist.measured) m.measured.push_back(detail::PlacedDisturbanceFilter(s, dist));
  return m;
}

control::DmcSettings BuildDmcSettings(const Scenario& s) {
  const auto& d = Spec(s);
  const auto& ins = s.plant.inputs;
  const auto& outs = s.plant.outputs;
  control::DmcSettings c;
  c.sample_period = s.simulation.sample_time;
  c.model_horizon = d.model_horizon;
  c.prediction_horizon = d.prediction_horizon;
  c.move_blocks = d.control_horizon.size() == 1
                      ? control::BlocksFromControlHorizon(d.control_horizon[0], d.prediction_horizon)
                      : d.control_horizon;
  c.output_weight =
      HorizonMatrix(outs, [&](const std::string& n) -> const HorizonValues& { return d.output_weight.at(n); });
  c.move_weight = HorizonMatrix(ins, [&](const std::string& n) -> const HorizonValues& { return d.move_weight.at(n); });
  c.u_min = HorizonMatrix(ins, [&](const std::string& n) -> const HorizonValues& { return d.constraints.at(n).min; });
  c.u_max = HorizonMatrix(ins, [&](const std::string& n) -> const HorizonValues& { return d.constraints.at(n).max; });
  c.du_max =
      HorizonMatrix(ins, [&](const std::string& n) -> const HorizonValues& { return d.constraints.at(n).move_max; });
  c.y_min = HorizonMatrix(outs, [&](const std::string& n) -> const HorizonValues& { return d.constraints.at(n).min; });
  c.y_max = HorizonMatrix(outs, [&](const std::string& n) -> const HorizonValues& { return d.constraints.at(n).max; });
  c.soft_output_limits = d.soft.soft_output_limits;
  c.soft_linear_penalty = d.soft.soft_penalty;
  c.soft_quadratic_penalty = d.soft.soft_quadratic_penalty;
  const Index ny = static_cast<Index>(outs.size());
  c.noise_filter_time_constant.resize(ny);
  c.disturbance_time_constant.resize(ny);
  c.integrating_outputs.assign(static_cast<std::size_t>(ny), false);
  for (Index o = 0; o < ny; ++o) {
    const auto& name = outs[static_cast<std::size_t>(o)].name;
    c.noise_filter_time_constant(o) = d.noise_filter_time_constant.at(name);
    c.disturbance_time_constant(o) = d.disturbance_time_constant.at(name);
    c.integrating_outputs[static_cast<std::size_t>(o)] =
        std::find(d.integrating_outputs.begin(), d.integrating_outputs.end(), name) != d.integrating_outputs.end();
  }
  c.preview = d.preview;
  c.target = BuildTargetSettings(d.target, outs);
  c.initial_input = s.plant.initial_input;
  const auto plant = ToLti(s.plant.model).model;
  c.initial_output = plant.C() * s.plant.initial_state + plant.D() * s.plant.initial_input;
  c.qp.max_iterations = d.qp.max_iterations;
  c.qp.primal_tolerance = d.qp.tolerance;
  c.fallback = d.qp.fallback;
  return c;
}

BuiltController BuildController(const DmcSpec& spec, const Scenario& s) {
  auto dmc = std::make_unique<control::DmcController>(BuildDmcModel(s), BuildDmcSettings(s));
  auto warnings = ReviewStepModel(spec, *dmc, s);
  BuiltController built{std::move(dmc), std::move(warnings), {}};
  built.trace_model_prediction = spec.trace_prediction;
  built.trace_target = spec.target.enabled;
  return built;
}

const SignalLimitsMap* EnforcedLimits(const DmcSpec& spec) { return &spec.constraints; }
control::QpFallback FallbackPolicy(const DmcSpec& spec) { return spec.qp.fallback; }

std::vector<std::string> DesignSummary(const DmcSpec&, const control::Controller& controller) {
  const auto& d = dynamic_cast<const control::DmcController&>(controller).design();
  return {
      fmt::format("controller dmc: N = {}, P = {}, {} free move(s) per input, {} QP variable(s), {}", d.N, d.P, d.nb,
                  d.nv, d.has_constraints ? "constrained (QP each sample)" : "unconstrained (closed-form gain)"),
      fmt::format("move Hessian condition number {:.3g}{}", d.hessian_condition,
                  d.hessian_regularised ? " (regularised)" : "")};
}

}  // namespace uavmpc::scenario
