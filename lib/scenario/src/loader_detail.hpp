#pragma once
/// Internal to lib/scenario (never installed, never included outside it): what the schema files
/// share. loader.cpp holds the top level and the plant; each controller type's row lives in
/// controllers/<type>.cpp; the further parts of the schema in their own files, declared here:
///   loader_lq.cpp, emit_lq.cpp             the top-level estimator
///   loader_signals.cpp, loader_mission.cpp signal types beyond constant/step/sequence; seed,
///   emit_mission.cpp, build_mission.cpp    actuators, sensors, turbulence (issue 5)
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <map>
#include <string>
#include <vector>

#include "scenario/build.hpp"
#include "scenario/scenario.hpp"
#include "yaml_node.hpp"

namespace uavmpc::scenario::detail {

// ---- shared parsing helpers (defined in loader.cpp) ----

/// "; did you mean 'x'?" or "; known: a b c" (loader.cpp's Suggest).
std::string SuggestName(const std::string& name, const std::vector<std::string>& candidates);
std::vector<std::string> Names(const std::vector<SignalInfo>& signals);
/// `transfer_function` or `state_space` below parent (exactly one); `what` names it in errors.
ModelSpec ParseModelSpec(const Node& parent, const char* what);
Index ModelInputs(const ModelSpec& m);
Index ModelOutputs(const ModelSpec& m);
/// A weight-like n×n matrix: a number (times I), a list (the diagonal) or a list of rows; finite,
/// symmetric, positive semidefinite (loader.cpp's ParseSquare). `what` names it in errors.
Matrix ParseSquareMatrix(const Node& n, Index size, const char* what);
/// controller.qp: {max_iterations, tolerance, fallback}; absent keys keep the incoming values.
void ParseQpBlock(const Node& qp, QpSpec& spec);
/// controller.constraints: {<input>: {min, max, <rate keys>}, <output>: {min, max}}; every name of
/// `all` present afterwards. The rate keys of an input are move_max (|Δu| per sample) or, with
/// rate_bounds, rate_min / rate_max (u̇ [unit/s]). per_horizon: values may vary over the horizon
/// (`dmc`), otherwise one number each.
void ParseSignalLimits(const Node& cons, const std::vector<std::string>& ins, const std::vector<std::string>& all,
                       bool per_horizon, bool rate_bounds, SignalLimitsMap& limits);
/// soft_output_limits, soft_penalty, soft_quadratic_penalty (penalties > 0; the incoming values
/// are the defaults).
void ParseSoftLimits(const Node& c, SoftLimitsSpec& soft);
/// A number or a list over the horizon, at least one entry; finite unless allow_inf.
HorizonValues ParseHorizon(const Node& n, bool allow_inf);

/// A per-signal value: one scalar for every name, or a map name → value (unknown names are errors).
template <typename Parse>
void ForEachSignal(const Node& n, const std::vector<std::string>& names, Parse parse) {
  if (!n.defined()) return;
  if (n.is_scalar()) {
    for (const auto& name : names) parse(name, n);
    return;
  }
  if (!n.is_map()) n.FailGot("must be a number or a map signal -> number");
  for (const auto& key : n.keys())
    if (std::find(names.begin(), names.end(), key) == names.end())
      n[key].Fail("unknown signal" + SuggestName(key, names));
  for (const auto& name : names)
    if (n[name].defined()) parse(name, n[name]);
}

/// A per-signal value that may be a list over the horizon: a scalar or a list for every name, or a
/// map name → scalar or list (unknown names are errors).
template <typename Parse>
void PerSignal(const Node& n, const std::vector<std::string>& names, Parse parse) {
  if (!n.defined()) return;
  if (n.is_scalar() || n.is_sequence()) {
    for (const auto& name : names) parse(name, n);
    return;
  }
  for (const auto& key : n.keys()) {
    const Node v = n[key];
    if (std::find(names.begin(), names.end(), key) == names.end()) v.Fail("unknown signal" + SuggestName(key, names));
  }
  for (const auto& name : names) {
    const Node v = n[name];
    if (v.defined()) parse(name, v);
  }
}

// ---- shared emission helpers (defined in emit.cpp) ----

std::string Num(double v);  ///< shortest round-trip text; ±inf as .inf / -.inf
void EmitList(YAML::Emitter& e, const std::vector<double>& v);
void EmitHorizon(YAML::Emitter& e, const std::vector<double>& v);  ///< one value as a scalar
void EmitMatrix(YAML::Emitter& e, const Matrix& m);
void EmitSquare(YAML::Emitter& e, const Matrix& m);  ///< a diagonal matrix as its diagonal
void EmitModel(YAML::Emitter& e, const ModelSpec& m);
void EmitQp(YAML::Emitter& e, const QpSpec& qp);  ///< the qp: key and its block
void EmitSoft(YAML::Emitter& e, const SoftLimitsSpec& soft);
/// key: {name: value, …} in flow style.
template <typename Map>
void EmitPerName(YAML::Emitter& e, const char* key, const Map& map) {
  e << YAML::Key << key << YAML::Value << YAML::Flow << YAML::BeginMap;
  for (const auto& [k, v] : map) e << YAML::Key << k << YAML::Value << Num(static_cast<double>(v));
  e << YAML::EndMap;
}

// ---- the controller rows' parse and emit (controllers/<type>.cpp) ----

/// Parses controller block c (its `type` already read) into spec; s holds everything parsed
/// before the controller (plant, disturbances, references, simulation).
void ParseController(const Node& c, DmcSpec& spec, const Scenario& s, const Node& root);
void ParseController(const Node& c, LaguerreSpec& spec, const Scenario& s, const Node& root);
void ParseController(const Node& c, MpcSpec& spec, const Scenario& s, const Node& root);
void ParseController(const Node& c, LqrSpec& spec, const Scenario& s, const Node& root);
void ParseController(const Node& c, RhlqSpec& spec, const Scenario& s, const Node& root);
void ParseController(const Node& c, PidSpec& spec, const Scenario& s, const Node& root);
/// The keys after `type` of the controller block.
void EmitController(YAML::Emitter& e, const DmcSpec& spec, const Scenario& s);
void EmitController(YAML::Emitter& e, const LaguerreSpec& spec, const Scenario& s);
void EmitController(YAML::Emitter& e, const MpcSpec& spec, const Scenario& s);
void EmitController(YAML::Emitter& e, const LqrSpec& spec, const Scenario& s);
void EmitController(YAML::Emitter& e, const RhlqSpec& spec, const Scenario& s);
void EmitController(YAML::Emitter& e, const PidSpec& spec, const Scenario& s);

/// The filter of disturbance d as an ny-output model, its output placed at the output it enters
/// (build.cpp).
models::ContinuousLti PlacedDisturbanceFilter(const Scenario& s, const DisturbanceSpec& d);

/// The index of name in signals; throws InvalidArgument if absent (build.cpp).
int SignalIndex(const std::vector<SignalInfo>& signals, const std::string& name);
/// Per-input limit maps → vectors in input order, ∓inf where absent (build.cpp).
void InputLimitVectors(const Scenario& s, const std::map<std::string, double>& lo,
                       const std::map<std::string, double>& hi, Vector& u_min, Vector& u_max);

/// The lqr, rhlq and pid controllers need a plant without dead time and no measured disturbance
/// (`who` names the controller in the message; loader.cpp).
void RejectDeadTimeAndFeedForward(const Scenario& s, const Node& root, const char* who);
/// controller.constraints of lqr, rhlq, pid: {<input>: {min, max}} (inputs only; loader.cpp).
void ParseInputLimits(const Node& cons, const std::vector<std::string>& ins, std::map<std::string, double>& lo,
                      std::map<std::string, double>& hi);
void EmitNames(YAML::Emitter& e, const char* key, const std::vector<std::string>& v);  ///< flow list
/// constraints: {<input>: {min, max}} (emit.cpp).
void EmitInputLimits(YAML::Emitter& e, const std::map<std::string, double>& lo,
                     const std::map<std::string, double>& hi);

// ---- the top-level estimator (loader_lq.cpp, emit_lq.cpp) ----

/// root["estimator"] (may be undefined: no estimator).
void ParseEstimator(const Node& e, Scenario& s, const Node& root);
void EmitEstimator(YAML::Emitter& e, const Scenario& s);  ///< nothing without an estimator

// ---- realistic-mission blocks (loader_signals.cpp, loader_mission.cpp, build_mission.cpp, emit_mission.cpp) ----

/// ramp, exponential, doublet, segments, table. Returns false for an unknown type. Components that
/// the signal needs besides c (an initial value) are appended to extra.
bool ParseExtraComponent(const Node& n, const std::string& type, signals::SignalComponent& c,
                         std::vector<signals::SignalComponent>& extra);

/// Reads a two-column (or named-column) CSV table t, value. Throws ScenarioError located at at.
void ReadSignalTable(const Node& at, const std::string& path, const std::string& column, std::vector<double>& times,
                     std::vector<double>& values);

/// The top-level `seed`, `actuators:`, `sensors:` and `turbulence:` blocks into s.mission.
void ParseMission(const Node& root, Scenario& s);

/// BuildPlant hook: the actuator models and the computation delays (build_mission.cpp).
void ApplyActuators(const Scenario& s, sim::PlantModel& plant);
/// BuildRun hook: sensors, seed and the extra trace columns.
void ApplyMission(const Scenario& s, RunSetup& run);

/// --print-config of the mission blocks (keys of the root map), every default filled in.
void EmitMission(YAML::Emitter& e, const Scenario& s);

}  // namespace uavmpc::scenario::detail
