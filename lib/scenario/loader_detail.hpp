#pragma once
/// Internal to lib/scenario (never installed, never included outside it): what the schema files
/// share. loader.cpp holds the top level, the plant, `dmc` and `laguerre`; each further part of
/// the schema lives in its own files and is declared here:
///   loader_mpc.cpp                         controller type mpc
///   loader_lq.cpp, emit_lq.cpp             controller types lqr, rhlq, pid; the top-level estimator
///   loader_signals.cpp, loader_mission.cpp signal types beyond constant/step/sequence; seed,
///   emit_mission.cpp, build_mission.cpp    actuators, sensors, turbulence (issue 5)
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <map>
#include <string>
#include <vector>

#include "scenario/build.hpp"
#include "scenario/scenario.hpp"
#include "scenario/yaml_node.hpp"

namespace uavmpc::scenario::detail {

// ---- shared parsing helpers (defined in loader.cpp) ----

/// "; did you mean 'x'?" or "; known: a b c" (loader.cpp's Suggest).
std::string SuggestName(const std::string& name, const std::vector<std::string>& candidates);
/// A weight-like n×n matrix: a number (times I), a list (the diagonal) or a list of rows; finite,
/// symmetric, positive semidefinite (loader.cpp's ParseSquare). `what` names it in errors.
Matrix ParseSquareMatrix(const Node& n, Index size, const char* what);
/// controller.qp: {max_iterations, tolerance, fallback} (loader.cpp's ParseQp).
void ParseQpBlock(const Node& qp, int& max_iterations, double& tolerance, control::QpFallback& fallback);
/// controller.constraints: {<input>: {min, max, move_max}, <output>: {min, max}}; every name of
/// `all` present afterwards. per_horizon: values may vary over the horizon (`dmc`), otherwise one
/// number each (`mpc`). loader.cpp's ParseLimits.
void ParseSignalLimits(const Node& cons, const std::vector<std::string>& ins, const std::vector<std::string>& all,
                       bool per_horizon, std::map<std::string, SignalLimits>& limits);
/// soft_output_limits, soft_penalty, soft_quadratic_penalty (penalties > 0; the incoming values
/// are the defaults). loader.cpp's ParseSoft.
void ParseSoftLimits(const Node& c, bool& soft, double& linear_penalty, double& quadratic_penalty);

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

// ---- controller type mpc (loader_mpc.cpp) ----

/// Parse into s.controller.mpc, emit it for --print-config.
void ParseMpc(const Node& controller, Scenario& s, const Node& root);
void EmitMpc(YAML::Emitter& e, const Scenario& s);

// ---- controller types lqr, rhlq, pid and the top-level estimator (loader_lq.cpp, emit_lq.cpp) ----

/// controller.type lqr | rhlq (s.plant parsed, state space or transfer function, no dead time).
void ParseLq(const Node& c, Scenario& s, const Node& root);
/// controller.type pid.
void ParsePid(const Node& c, Scenario& s, const Node& root);
/// root["estimator"] (may be undefined: no estimator).
void ParseEstimator(const Node& e, Scenario& s, const Node& root);

void EmitLq(YAML::Emitter& e, const Scenario& s);
void EmitPid(YAML::Emitter& e, const Scenario& s);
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
