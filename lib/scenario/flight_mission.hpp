#pragma once
/// From a scenario's `mission:` and `guidance:` blocks (scenario/flight_mission_spec.hpp) to the
/// objects of a flight-path mission run (issue 11): the path, the keep-out regions and intruders,
/// the mission plant wrapping the scenario's LTI plant, and the sample hooks (L1 guidance,
/// separation recorder). src/build_flight_mission.cpp; docs/missions.md.
#include <memory>
#include <vector>

#include "guidance/path.hpp"
#include "mission/flight_plant.hpp"
#include "mission/hooks.hpp"
#include "scenario/scenario.hpp"
#include "sim/simulator.hpp"

namespace uavmpc::scenario {

/// The bank limit [rad] behind a route's default fly-by radius R_min = V²/(g tan φ_max): the
/// path_mpc controller's max_bank when it has one, else guidance.max_bank (45° by default).
double MissionBankLimit(const Scenario& s);
/// The validated path (the loader has checked it; throws guidance's InvalidArgument otherwise).
guidance::Path BuildFlightPath(const Scenario& s);
std::vector<mission::NamedRegion> BuildObstacles(const Scenario& s);
/// The intruder of a spec (constant velocity or scripted), its zone radius enlarged by extra_radius.
guidance::Intruder IntruderOf(const IntruderSpec& i, double extra_radius = 0.0);
std::vector<mission::NamedIntruder> BuildIntruders(const Scenario& s);

struct FlightMissionRun {
  std::shared_ptr<mission::FlightPlant> plant;
  Vector initial_state;                                 ///< [x_lat(0) of the LTI plant; n(0); e(0); ψ(0) [rad]]
  std::vector<std::shared_ptr<sim::SampleHook>> hooks;  ///< L1 (with `guidance:`), then separations
};

/// The mission plant around the scenario's LTI plant (BuildPlant's model, inputs [u; d], after the
/// actuators' gust couplings) and the hooks. Requires s.flight_mission.enabled.
FlightMissionRun BuildFlightMission(const Scenario& s, const sim::PlantModel& lti);

struct RunSetup;
/// run.flight = the mission plant around run.plant (same delays, actuators, initial input) and the
/// hooks appended to run.settings.hooks.
void ApplyFlightMission(const Scenario& s, RunSetup& run);

}  // namespace uavmpc::scenario
