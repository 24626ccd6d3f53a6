#pragma once
/// Internal to lib/scenario (never installed, never included outside it): what the schema files
/// share. loader.cpp holds the root of the schema (SerializeScenario); each controller type's row
/// lives in controllers/<type>.cpp; the further parts of the schema in their own files (their
/// Serialize functions are declared in schema_blocks.hpp; the helpers they share here):
///   schema_model.cpp                       plant, transfer_function, state_space
///   schema_signals.cpp, loader_signals.cpp the signals, and their table files
///   schema_estimator.cpp                   the top-level estimator
///   schema_mission.cpp, build_mission.cpp  seed, actuators, sensors, turbulence, faults
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <map>
#include <string>
#include <vector>

#include "scenario/build.hpp"
#include "scenario/scenario.hpp"
#include "yaml_emit.hpp"
#include "yaml_node.hpp"

namespace uavmpc::scenario::schema {
struct Key;  // schema.hpp
}  // namespace uavmpc::scenario::schema

namespace uavmpc::scenario::detail {

// ---- shared parsing helpers (defined in loader.cpp) ----

/// "; did you mean 'x'?" or "; known: a b c" (loader.cpp's Suggest).
std::string SuggestName(const std::string& name, const std::vector<std::string>& candidates);
std::vector<std::string> Names(const std::vector<SignalInfo>& signals);
/// `transfer_function` or `state_space` below parent (exactly one; no other key: schema_model.cpp);
/// `what` names it in errors.
ModelSpec ParseModelSpec(const Node& parent, const char* what);
Index ModelInputs(const ModelSpec& m);
Index ModelOutputs(const ModelSpec& m);
/// A weight-like n×n matrix: a number (times I), a list (the diagonal) or a list of rows; finite,
/// symmetric, positive semidefinite (loader.cpp's ParseSquare). `what` names it in errors.
Matrix ParseSquareMatrix(const Node& n, Index size, const char* what);
/// A number or a list over the horizon, at least one entry; finite unless allow_inf.
HorizonValues ParseHorizon(const Node& n, bool allow_inf);

/// A signal name: letters, digits and _, not starting with a digit (loader.cpp).
bool IsIdentifier(const std::string& s);

// ---- shared emission helpers (defined in emit.cpp) ----

void EmitList(YAML::Emitter& e, const std::vector<double>& v);
void EmitHorizon(YAML::Emitter& e, const std::vector<double>& v);  ///< one value as a scalar
void EmitMatrix(YAML::Emitter& e, const Matrix& m);
void EmitSquare(YAML::Emitter& e, const Matrix& m);  ///< a diagonal matrix as its diagonal
void EmitModel(YAML::Emitter& e, const ModelSpec& m);

/// Disturbance d's path to the outputs (d → y, ny outputs): its filter placed at the output it
/// enters, or (input, state) its filter in series with the design model from there (build.cpp).
models::ContinuousLti PlacedDisturbanceFilter(const Scenario& s, const DisturbanceSpec& d);

/// The index of name in signals; throws InvalidArgument if absent (build.cpp).
int SignalIndex(const std::vector<SignalInfo>& signals, const std::string& name);
/// Per-input limit maps → vectors in input order, ∓inf where absent (build.cpp).
void InputLimitVectors(const Scenario& s, const std::map<std::string, double>& lo,
                       const std::map<std::string, double>& hi, Vector& u_min, Vector& u_max);

// ---- the top-level estimator (schema_estimator.cpp) ----

/// The top-level `estimator:` block (optional: no estimator).
schema::Key EstimatorKey(Scenario& s);

// ---- realistic-mission blocks (loader_signals.cpp, schema_mission.cpp, build_mission.cpp) ----

/// Dead times and input delays of the model read at node at: at most limits::kMaxDelaySamples
/// samples of sample_time (they are held as that many samples of history). Fails at the key.
void CheckModelDelays(const Node& at, const ModelSpec& m, double sample_time);

/// A data file named in the scenario at node n: a relative path is relative to the scenario file.
std::string ScenarioRelativePath(const Node& n, const std::string& path);

/// Reads a two-column (or named-column) CSV table t, value. Throws ScenarioError located at at.
void ReadSignalTable(const Node& at, const std::string& path, const std::string& column, std::vector<double>& times,
                     std::vector<double>& values);

/// After the top-level `seed`, `actuators:`, `sensors:`, `turbulence:` and `faults:` blocks
/// (schema::Serialize(Archive&, MissionSpec&, …)): turbulence gusts as disturbance signals need the
/// `turbulence:` block, and a reference cannot be one.
void CheckMissionSignals(const Node& root, const Scenario& s);

/// BuildPlant hook: the actuator models and the computation delays (build_mission.cpp).
void ApplyActuators(const Scenario& s, sim::PlantModel& plant);
/// BuildRun hook: sensors, seed and the extra trace columns.
void ApplyMission(const Scenario& s, RunSetup& run);
/// BuildRun hook, after the controller and the estimator: the `faults:` block (build_faults.cpp).
/// Throws ScenarioError located at faults.<signal> if a reconfigured design fails.
void ApplyFaults(const Scenario& s, RunSetup& run);

}  // namespace uavmpc::scenario::detail
