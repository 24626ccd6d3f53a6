// What the controllers' schemas share: the context and the predictive controllers' constraints.
#include <fmt/format.h>

#include <algorithm>
#include <limits>
#include <memory>

#include "controllers/context.hpp"
#include "core/constants.hpp"
#include "loader_detail.hpp"
#include "scenario/build.hpp"

namespace uavmpc::scenario {

control::TargetSettings BuildTargetSettings(const TargetSpec& target, const std::vector<SignalInfo>& outputs) {
  control::TargetSettings t;
  t.enabled = target.enabled;
  t.output_weight.resize(static_cast<Index>(outputs.size()));
  for (std::size_t o = 0; o < outputs.size(); ++o)
    t.output_weight(static_cast<Index>(o)) = target.output_weight.at(outputs[o].name);
  return t;
}

ControllerContext MakeControllerContext(const Scenario& s, const detail::Node& root) {
  const detail::Node at = !root.defined() ? root : s.controller_model ? root["controller"]["model"] : root["plant"];
  ControllerContext c{s, root, DesignModel(s), at, detail::Names(s.plant.inputs), detail::Names(s.plant.outputs), {}};
  c.all = c.ins;
  c.all.insert(c.all.end(), c.outs.begin(), c.outs.end());
  return c;
}

bool ControllerContext::model_has_dead_time() const {
  const auto& delays = model.channels ? model.channels->input_delays : model.input_delays;  // every channel's
  return model.kind == ModelSpec::Kind::kTransferFunction
             ? model.tf.dead_time > 0
             : std::any_of(delays.begin(), delays.end(), [](double d) { return d > 0; });
}

void RejectDeadTimeAndFeedForward(const ControllerContext& c, const char* who) {
  if (c.model_has_dead_time())
    c.model_node.Fail(
        fmt::format("the {} controller does not support {} dead time (use type: dmc)", who, c.model_word()));
  for (std::size_t i = 0; i < c.s.disturbances.size(); ++i)
    if (c.s.disturbances[i].measured)
      c.root["disturbances"].at(i)["measured"].Fail(
          fmt::format("the {} controller has no feed-forward: measured must be false", who));
}

namespace schema {
const detail::Context* root_context() {
  static const detail::Context none;
  return &none;
}

Key DesignModelKey(const Scenario& s) {
  return Custom(
             "model", [](const Node&) {},  // read before the block: loader.cpp, ParseDesignModel
             [&s](YAML::Emitter& e) {
               e << YAML::BeginMap;
               detail::EmitModel(e, *s.controller_model);
               e << YAML::EndMap;
             })
      .EmitIf(s.controller_model.has_value())
      .Doc(
          "the design model (`transfer_function` or `state_space`) if it differs from the plant: the controller "
          "and the top-level `estimator` are designed on it, the plant is simulated (docs/robustness.md)")
      .DefaultText("the plant's model");
}

namespace {

/// min, max or move_max: a number, or (per_horizon) a list over the horizon.
Key Limit(const char* name, HorizonValues* field, bool per_horizon, std::function<void(const Node&)> check,
          std::string meaning, const char* default_text) {
  return Custom(
             name,
             [=](const Node& n) {
               if (!n.defined()) return;
               *field = per_horizon ? detail::ParseHorizon(n, true) : HorizonValues{n.AsDouble()};
               if (check) check(n);
             },
             [field](YAML::Emitter& e) { detail::EmitHorizon(e, *field); })
      .Doc(std::move(meaning))
      .DefaultText(default_text);
}

void Serialize(Archive& a, SignalLimits& lim, bool is_input, bool per_horizon, bool rate_bounds) {
  const char* over = per_horizon ? (is_input ? "; a number or a list over the moves"
                                             : "; a number or a list over the prediction steps")
                                 : "";
  a.Visit(Limit("min", &lim.min, per_horizon, {},
                std::string(is_input ? "lower limit on u [unit]" : "lower limit on the predicted y") + over,
                "`-.inf`"));
  a.Visit(Limit("max", &lim.max, per_horizon, {},
                std::string(is_input ? "upper limit on u [unit]" : "upper limit on the predicted y") + over, "`.inf`"));
  if (!is_input) return;
  if (rate_bounds) {
    a.Visit(Double("rate_min", &lim.rate_min).AllowInf().Doc("lower limit on u̇ [unit/s]"));
    a.Visit(Double("rate_max", &lim.rate_max).AllowInf().Doc("upper limit on u̇ [unit/s]"));
  } else {
    a.Visit(Limit(
        "move_max", &lim.move_max, per_horizon,
        [&lim](const Node& n) {
          for (double x : lim.move_max)
            if (!(x > 0)) n.FailGot("must be > 0 (|Δu| per sample; omit it for no limit)");
        },
        std::string("|Δu| per sample, > 0") + over, "`.inf`"));
  }
}
}  // namespace

Key SignalConstraints(SignalLimitsMap* limits, const ControllerContext& c, bool per_horizon, bool rate_bounds) {
  const auto ins = c.ins;
  return NamedMaps<SignalLimits>(
             "constraints", limits, c.all,
             [ins, per_horizon, rate_bounds](Archive& a, SignalLimits& lim, const std::string& name) {
               const bool is_input = std::find(ins.begin(), ins.end(), name) != ins.end() || name == "<input>";
               Serialize(a, lim, is_input, per_horizon, rate_bounds);
             })
      .Unknown("unknown signal (constraints are keyed by input or output name)")
      .EveryName()
      .Check([](const Node& v, SignalLimits& lim, const std::string&) {
        if (lim.rate_min > lim.rate_max)
          v.Fail(fmt::format("rate_min must not exceed rate_max (got {} > {})", lim.rate_min, lim.rate_max));
        const std::size_t rows = std::max(lim.min.size(), lim.max.size());
        for (std::size_t r = 0; r < rows; ++r) {
          const double lo = lim.min[std::min(r, lim.min.size() - 1)], hi = lim.max[std::min(r, lim.max.size() - 1)];
          if (lo > hi) v.Fail(fmt::format("min must not exceed max (got min {} > max {})", lo, hi));
          if (lo == kInf || hi == -kInf) v.Fail("min cannot be +inf and max cannot be -inf");
        }
      })
      .DocEntries({{"<input>", "<input>"}, {"<output>", "<output>"}})
      .DefaultText("none");
}

namespace {
/// One input's saturation limits (InputConstraints).
struct InputRange {
  double min = -kInf, max = kInf;
};
}  // namespace

Key InputConstraints(std::map<std::string, double>* lo, std::map<std::string, double>* hi, const ControllerContext& c,
                     std::string meaning) {
  // The spec keeps two maps (lo, hi); the block is read into and written from one map of ranges.
  auto ranges = std::make_shared<std::map<std::string, InputRange>>();
  for (const auto& [name, v] : *lo) (*ranges)[name] = {v, hi->at(name)};
  Key k = NamedMaps<InputRange>("constraints", ranges.get(), c.ins,
                                [](Archive& a, InputRange& r, const std::string&) {
                                  a.Visit(Double("min", &r.min).AllowInf().Doc("lower limit [unit of u]"));
                                  a.Visit(Double("max", &r.max).AllowInf().Doc("upper limit [unit of u]"));
                                })
              .Unknown("unknown input (these controllers limit inputs only)")
              .EveryName()
              .Check([](const Node& v, InputRange& r, const std::string&) {
                if (r.min > r.max) v.Fail(fmt::format("min must not exceed max (got min {} > max {})", r.min, r.max));
                if (r.min == kInf || r.max == -kInf) v.Fail("min cannot be +inf and max cannot be -inf");
              })
              .DocAs("constraints.<input>")
              .Doc(std::move(meaning))
              .DefaultText("none");
  const auto parse = k.parse;
  k.parse = [parse, ranges, lo, hi](const Node& n) {
    parse(n);
    for (const auto& [name, r] : *ranges) (*lo)[name] = r.min, (*hi)[name] = r.max;
  };
  const auto emit = k.emit;
  k.emit = [emit, ranges](YAML::Emitter& e) { emit(e); };  // keeps the ranges alive
  return k;
}

}  // namespace schema
}  // namespace uavmpc::scenario
