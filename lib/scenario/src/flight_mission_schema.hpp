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
/// After `mission:` and `guidance:` (both optional; the root's keys, loader.cpp): checks them against
/// each other, the controller and the plant.
void CheckFlightMission(const Node& root, const Scenario& s);
}  // namespace uavmpc::scenario::detail
