#pragma once
/// Internal to lib/scenario: the schema of the flight-path mission blocks `mission:` and
/// `guidance:` (issue 11; src/loader_flight_mission.cpp), for the loader, `--print-config` and the
/// reference tables.
#include <string>
#include <vector>

#include "scenario/scenario.hpp"
#include "schema.hpp"

namespace uavmpc::scenario::schema {

void Serialize(Archive& a, GuidanceSpec& g);
/// outputs: the plant's outputs (mission.bank); states: the plant's states.
void Serialize(Archive& a, FlightMissionSpec& m, const std::vector<SignalInfo>& outputs);

}  // namespace uavmpc::scenario::schema

namespace uavmpc::scenario::detail {
/// Reads `guidance:` and `mission:` (both optional) and checks them against each other and the plant.
void ParseFlightMission(const Node& root, Scenario& s);
/// Writes them back (nothing when absent).
void EmitFlightMission(YAML::Emitter& e, const Scenario& s);
}  // namespace uavmpc::scenario::detail
