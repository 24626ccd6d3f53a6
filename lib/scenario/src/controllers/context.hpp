#pragma once
/// Internal to lib/scenario: what a controller's schema (its Serialize) knows of the scenario.
#include <map>
#include <string>
#include <vector>

#include "control/steady_state_target.hpp"
#include "scenario/scenario.hpp"
#include "schema.hpp"

namespace uavmpc::scenario {

struct ControllerContext {
  const Scenario& s;             ///< plant, disturbances, references, simulation (parsed before)
  detail::Node root;             ///< the scenario's root node while parsing (undefined otherwise)
  const ModelSpec& model;        ///< the design model: controller.model, else the plant's (DesignModel)
  detail::Node model_node;       ///< where it was given: controller.model, else plant (parsing only)
  std::vector<std::string> ins;  ///< the plant's input names
  std::vector<std::string> outs;
  std::vector<std::string> all;  ///< inputs, then outputs
  bool parsing() const { return root.defined(); }
  /// "model" when controller.model is given, else "plant": the word for messages at model_node.
  const char* model_word() const { return s.controller_model ? "model" : "plant"; }
  /// Dead time in the design model (a transfer function's dead_time, a state space's input_delays).
  bool model_has_dead_time() const;
};

/// The lqr, rhlq and pid controllers need a design model without dead time and no measured
/// disturbance (`who` names the controller in the message; common.cpp).
void RejectDeadTimeAndFeedForward(const ControllerContext& c, const char* who);

/// controller.target of dmc and mpc as the controllers take it: W's diagonal in the order of
/// `outputs` (common.cpp).
control::TargetSettings BuildTargetSettings(const TargetSpec& target, const std::vector<SignalInfo>& outputs);

/// The context of s (root: undefined for emitting and documenting).
ControllerContext MakeControllerContext(const Scenario& s, const detail::Node& root);

namespace schema {
/// A context for nodes made outside a parse (always empty).
const detail::Context* root_context();

/// controller.constraints of dmc, laguerre, mpc: {<input>: {min, max, <rate keys>}, <output>:
/// {min, max}}, every signal present afterwards. The rate keys of an input are move_max (|Δu| per
/// sample) or, with rate_bounds, rate_min / rate_max (u̇ [unit/s]). per_horizon: min, max and
/// move_max may vary over the horizon (a number or a list, `dmc`); otherwise one number each.
Key SignalConstraints(SignalLimitsMap* limits, const ControllerContext& c, bool per_horizon, bool rate_bounds);

/// controller.constraints of lqr, rhlq, pid: {<input>: {min, max}} (inputs only; a saturation of
/// the computed input), every input present afterwards in lo and hi (∓inf by default).
Key InputConstraints(std::map<std::string, double>* lo, std::map<std::string, double>* hi, const ControllerContext& c,
                     std::string meaning);

/// The `type` key of the controller block (read by the registry before the block; written by the
/// emitter before the spec's keys).
inline Key ControllerTypeKey(const char* type) {
  return Custom("type", [](const Node&) {}, {}).Doc("`" + std::string(type) + "`").DefaultText("(required)");
}

/// `controller.model`, common to every type: read by the loader before the block (the types'
/// checks and designs use it: ControllerContext::model); here it is emitted and documented.
/// pid, designed from no model, refuses it (loader.cpp, ParseDesignModel).
Key DesignModelKey(const Scenario& s);

/// The controller block c (its type already read) by the spec's schema: unknown keys, then
/// Serialize's keys, then `model`.
template <typename Spec>
void ParseController(const Node& c, Spec& spec, const Scenario& s, const Node& root) {
  const auto context = MakeControllerContext(s, root);
  ParseArchive::Parse(c, [&](Archive& a) {
    a.Visit(ControllerTypeKey(Spec::kType));
    Serialize(a, spec, context);
    a.Visit(DesignModelKey(s));
  });
}

/// The controller block's keys after `type`.
template <typename Spec>
void EmitController(YAML::Emitter& e, const Spec& spec, const Scenario& s) {
  const auto context = MakeControllerContext(s, Node(YAML::Node(), "", root_context(), YAML::Mark()));
  auto& mutable_spec = const_cast<Spec&>(spec);  // the archives visit mutable fields; emitting only reads
  EmitArchive::EmitKeys(e, [&](Archive& a) {
    Serialize(a, mutable_spec, context);
    a.Visit(DesignModelKey(s));
  });
}
}  // namespace schema

}  // namespace uavmpc::scenario
