#pragma once
/// Internal to lib/scenario: the schema of every block (schema.hpp), one Serialize per spec
/// struct. This list is the scenario's schema; docs/scenario-reference.md's key tables are
/// generated from it (scenario/reference.hpp).
#include <string>
#include <vector>

#include "scenario/scenario.hpp"
#include "schema.hpp"

namespace uavmpc::scenario::schema {

// Shared blocks (schema_blocks.cpp).
void Serialize(Archive& a, QpSpec& qp);
void Serialize(Archive& a, SoftLimitsSpec& soft);  ///< its keys sit in the enclosing block
/// target: of dmc and mpc; outputs: the plant's outputs (the weight per output).
void Serialize(Archive& a, TargetSpec& target, const std::vector<std::string>& outputs);

/// The scenario's top-level keys, in the order they are read and written (loader.cpp): the root of
/// the schema. Parsing it runs the cross-block checks between the keys (loader.cpp, the mission files).
void SerializeScenario(Archive& a, Scenario& s);

// The model blocks and the plant (schema_model.cpp). The model's keys `transfer_function` and
// `state_space` sit in the enclosing block (plant, a disturbance filter, controller.model); what:
// its name in the "needs exactly one" error.
void Serialize(Archive& a, ModelSpec& m, const std::string& what);
void Serialize(Archive& a, PlantSpec& p);

// The signals (schema_signals.cpp): a number, one component {type: …, …} or a list of them.
signals::Signal ParseSignal(const Node& n);
void EmitSignal(YAML::Emitter& e, const signals::Signal& s);  ///< as ParseSignal reads it back
/// One block per component type ("signal.<type>") for the reference tables.
std::vector<std::pair<std::string, Keys>> SignalTypeBlocks();

// Top-level blocks (schema_blocks.cpp).
void Serialize(Archive& a, SimulationSpec& sim);
/// outputs: the plant's output names (initial_value, final_value).
void Serialize(Archive& a, OutputSpec& out, const std::vector<std::string>& outputs);
/// states: the plant's states (flying_qualities.states).
void Serialize(Archive& a, AnalysisSpec& an, const std::vector<SignalInfo>& states);

/// disturbances[] (schema_blocks.cpp): the list of DisturbanceSpec of s, against s's plant (the
/// names of its inputs, outputs and states). names: while parsing, the signal names so far, to
/// which each disturbance adds its own (unique across inputs, outputs and disturbances); nullptr
/// when emitting or documenting.
Key DisturbancesKey(Scenario& s, std::vector<std::string>* names);
void Serialize(Archive& a, DisturbanceSpec& d, const Scenario& s, std::vector<std::string>* names);

/// The top-level estimator (schema_estimator.cpp); s: the plant.
void Serialize(Archive& a, EstimatorSpec& est, const Scenario& s);

// The mission blocks (schema_mission.cpp): seed, actuators, sensors, turbulence (keys of the root).
void Serialize(Archive& a, MissionSpec& m, const Scenario& s);
/// actuators.<input>: input names the entry (its initial input is checked against the limits).
void Serialize(Archive& a, ActuatorSpec& act, const std::string& input, const Scenario& s);
void Serialize(Archive& a, SensorSpec& sn);  ///< sensors.<output>
/// faults.<signal>: the keys of an actuator fault (signal an input) or a sensor fault (an output).
void Serialize(Archive& a, FaultSpec& f, const std::string& signal, const Scenario& s);
void Serialize(Archive& a, TurbulenceSpec& t, const Scenario& s);

}  // namespace uavmpc::scenario::schema
