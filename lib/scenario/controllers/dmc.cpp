// The row of `controller.type: dmc` (controllers/dmc.hpp): its keys, checks, emission and design.
#include "scenario/controllers/dmc.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "scenario/build.hpp"
#include "scenario/loader_detail.hpp"

namespace uavmpc::scenario {
namespace detail {

void ParseController(const Node& c, DmcSpec& d, const Scenario& s, const Node&) {
  c.CheckKeys({"type", "model_horizon", "prediction_horizon", "control_horizon", "output_weight", "move_weight",
               "constraints", "soft_output_limits", "soft_penalty", "soft_quadratic_penalty", "estimator",
               "integrating_outputs", "preview", "model", "qp"});
  const auto outs = Names(s.plant.outputs), ins = Names(s.plant.inputs);
  auto all = ins;
  all.insert(all.end(), outs.begin(), outs.end());

  const Node N = c.Required("model_horizon");
  d.model_horizon = N.AsInt();
  if (d.model_horizon < 1) N.FailGot("must be >= 1");
  const Node P = c["prediction_horizon"];
  if (P.defined()) d.prediction_horizon = P.AsInt();
  if (d.prediction_horizon < 1) P.FailGot("must be >= 1");
  const Node M = c["control_horizon"];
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

  for (const auto& o : outs) d.output_weight[o] = {1.0};
  PerSignal(c["output_weight"], outs, [&](const std::string& name, const Node& v) {
    d.output_weight[name] = ParseHorizon(v, false);
    for (double w : d.output_weight[name])
      if (w < 0) v.FailGot("output weights must be >= 0");
  });
  bool any_positive = false;
  for (const auto& [name, w] : d.output_weight)
    for (double x : w) any_positive = any_positive || x > 0;
  if (!any_positive) c["output_weight"].FailGot("at least one output weight must be > 0");
  for (const auto& i : ins) d.move_weight[i] = {0.1};
  PerSignal(c["move_weight"], ins, [&](const std::string& name, const Node& v) {
    d.move_weight[name] = ParseHorizon(v, false);
    for (double w : d.move_weight[name])
      if (!(w > 0)) v.FailGot("move weights must be > 0 (they keep the QP strictly convex)");
  });

  ParseSignalLimits(c["constraints"], ins, all, true, false, d.constraints);
  ParseSoftLimits(c, d.soft);

  const Node est = c["estimator"];
  est.CheckKeys({"noise_filter_time_constant", "disturbance_time_constant"});
  for (const auto& o : outs) d.noise_filter_time_constant[o] = 0.0, d.disturbance_time_constant[o] = 0.0;
  if (est.defined()) {
    PerSignal(est["noise_filter_time_constant"], outs, [&](const std::string& name, const Node& v) {
      d.noise_filter_time_constant[name] = v.AsFinite();
      if (d.noise_filter_time_constant[name] < 0) v.FailGot("must be >= 0 s");
    });
    PerSignal(est["disturbance_time_constant"], outs, [&](const std::string& name, const Node& v) {
      d.disturbance_time_constant[name] = v.AsFinite();
      if (d.disturbance_time_constant[name] < 0) v.FailGot("must be >= 0 s");
    });
  }
  const Node integ = c["integrating_outputs"];
  if (integ.defined()) {
    integ.RequireSequence();
    for (std::size_t i = 0; i < integ.size(); ++i) {
      const std::string name = integ.at(i).AsString();
      if (std::find(outs.begin(), outs.end(), name) == outs.end())
        integ.at(i).Fail("unknown output '" + name + "'" + SuggestName(name, outs));
      d.integrating_outputs.push_back(name);
    }
    if (d.model_horizon < 2) N.Fail("must be >= 2 when an output is integrating");
  }
  d.preview = c.Bool("preview", true);
  const Node model = c["model"];
  if (model.defined()) {
    model.CheckKeys({"transfer_function", "state_space"});
    d.model = ParseModelSpec(model, "controller.model");
    if (ModelInputs(*d.model) != static_cast<Index>(ins.size()) ||
        ModelOutputs(*d.model) != static_cast<Index>(outs.size()))
      model.Fail("must have the plant's " + std::to_string(ins.size()) + " inputs and " + std::to_string(outs.size()) +
                 " outputs");
  }
  ParseQpBlock(c["qp"], d.qp);
}

void EmitController(YAML::Emitter& e, const DmcSpec& d, const Scenario&) {
  e << YAML::Key << "model_horizon" << YAML::Value << d.model_horizon;
  e << YAML::Key << "prediction_horizon" << YAML::Value << d.prediction_horizon;
  e << YAML::Key << "control_horizon" << YAML::Value;
  if (d.control_horizon.size() == 1) {
    e << d.control_horizon[0];
  } else {
    e << YAML::Flow << YAML::BeginSeq;
    for (int b : d.control_horizon) e << b;
    e << YAML::EndSeq;
  }
  e << YAML::Key << "output_weight" << YAML::Value << YAML::BeginMap;
  for (const auto& [k, v] : d.output_weight) {
    e << YAML::Key << k << YAML::Value;
    EmitHorizon(e, v);
  }
  e << YAML::EndMap;
  e << YAML::Key << "move_weight" << YAML::Value << YAML::BeginMap;
  for (const auto& [k, v] : d.move_weight) {
    e << YAML::Key << k << YAML::Value;
    EmitHorizon(e, v);
  }
  e << YAML::EndMap;
  e << YAML::Key << "constraints" << YAML::Value << YAML::BeginMap;
  for (const auto& [k, lim] : d.constraints) {
    const bool is_input = d.move_weight.count(k) > 0;
    e << YAML::Key << k << YAML::Value << YAML::Flow << YAML::BeginMap;
    e << YAML::Key << "min" << YAML::Value;
    EmitHorizon(e, lim.min);
    e << YAML::Key << "max" << YAML::Value;
    EmitHorizon(e, lim.max);
    if (is_input) {
      e << YAML::Key << "move_max" << YAML::Value;
      EmitHorizon(e, lim.move_max);
    }
    e << YAML::EndMap;
  }
  e << YAML::EndMap;
  EmitSoft(e, d.soft);
  e << YAML::Key << "estimator" << YAML::Value << YAML::BeginMap;
  EmitPerName(e, "noise_filter_time_constant", d.noise_filter_time_constant);
  EmitPerName(e, "disturbance_time_constant", d.disturbance_time_constant);
  e << YAML::EndMap;
  e << YAML::Key << "integrating_outputs" << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (const auto& o : d.integrating_outputs) e << o;
  e << YAML::EndSeq;
  e << YAML::Key << "preview" << YAML::Value << d.preview;
  if (d.model) {
    e << YAML::Key << "model" << YAML::Value << YAML::BeginMap;
    EmitModel(e, *d.model);
    e << YAML::EndMap;
  }
  EmitQp(e, d.qp);
}

}  // namespace detail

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
  const auto& d = Spec(s);
  const auto lti = ToLti(d.model ? *d.model : s.plant.model);
  control::DmcModel m{lti.model, lti.input_delays, {}};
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
  return {std::move(dmc), std::move(warnings)};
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
