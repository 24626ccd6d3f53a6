// The objects of a flight-path mission run (scenario/flight_mission.hpp).
#include <cmath>

#include "core/constants.hpp"
#include "core/error.hpp"
#include "scenario/flight_mission.hpp"

#include "scenario/build.hpp"

namespace uavmpc::scenario {
namespace {

Index IndexOf(const std::vector<SignalInfo>& signals, const std::string& name) {
  for (std::size_t i = 0; i < signals.size(); ++i)
    if (signals[i].name == name) return static_cast<Index>(i);
  return -1;
}
}  // namespace

double MissionBankLimit(const Scenario& s) {
  const auto* path_mpc = std::get_if<PathMpcSpec>(&s.controller);
  return (path_mpc && path_mpc->max_bank > 0 ? path_mpc->max_bank : s.guidance.max_bank) * kDeg;
}

guidance::Path BuildFlightPath(const Scenario& s) {
  const auto& m = s.flight_mission;
  const guidance::TurnLimits limits{m.airspeed, MissionBankLimit(s)};
  const auto& p = m.path;
  if (p.kind == FlightPathSpec::Kind::kOrbit)
    return guidance::Path::Orbit({p.centre[0], p.centre[1]}, p.radius,
                                 p.direction == FlightPathSpec::Direction::kClockwise
                                     ? guidance::TurnDirection::kClockwise
                                     : guidance::TurnDirection::kCounterClockwise,
                                 limits);
  std::vector<guidance::Waypoint> wps;
  for (const auto& w : p.waypoints) {
    guidance::Waypoint wp;
    wp.position = guidance::Vec2(w[0], w[1]);
    wp.turn = p.turn == FlightPathSpec::Turn::kFlyBy ? guidance::TurnKind::kFlyBy : guidance::TurnKind::kFlyOver;
    wp.radius = p.turn_radius;
    wps.push_back(wp);
  }
  return guidance::Path::Route(wps, p.closed, limits);
}

std::vector<mission::NamedRegion> BuildObstacles(const Scenario& s) {
  std::vector<mission::NamedRegion> out;
  for (const auto& o : s.flight_mission.obstacles) {
    if (o.kind == ObstacleSpec::Kind::kDisc) {
      out.push_back({o.name, guidance::KeepOutRegion::Disc({o.centre[0], o.centre[1]}, o.radius, o.margin)});
    } else {
      std::vector<guidance::Vec2> v;
      for (const auto& p : o.vertices) v.emplace_back(p[0], p[1]);
      out.push_back({o.name, guidance::KeepOutRegion::Polygon(v, o.margin)});
    }
  }
  return out;
}

guidance::Intruder IntruderOf(const IntruderSpec& i, double extra_radius) {
  const double radius = i.radius + extra_radius;
  if (!i.scripted())
    return guidance::Intruder::ConstantVelocity({i.start[0], i.start[1]}, {i.velocity[0], i.velocity[1]}, 0.0, radius);
  std::vector<guidance::Vec2> positions;
  for (const auto& p : i.track_positions) positions.emplace_back(p[0], p[1]);
  return guidance::Intruder::Scripted(i.track_times, positions, radius);
}

std::vector<mission::NamedIntruder> BuildIntruders(const Scenario& s) {
  std::vector<mission::NamedIntruder> out;
  for (const auto& i : s.flight_mission.intruders) out.push_back({i.name, IntruderOf(i), i.margin});
  return out;
}

FlightMissionRun BuildFlightMission(const Scenario& s, const sim::PlantModel& lti) {
  const auto& m = s.flight_mission;
  if (!m.enabled) throw InvalidArgument("the scenario has no mission: block");
  // The bank: the plant state named like the bank output if there is one (the true bank angle,
  // free of output disturbances), else the output itself (docs/missions.md).
  const Index out = IndexOf(s.plant.outputs, m.bank);
  const std::string& unit = s.plant.outputs[static_cast<std::size_t>(out)].unit;
  const double scale = unit == "deg" ? kDeg : 1.0;
  mission::BankSource bank{mission::BankSource::Kind::kOutput, out, scale};
  const Index state = IndexOf(s.plant.states, m.bank);
  if (state >= 0 && s.plant.model.kind == ModelSpec::Kind::kStateSpace) {
    const auto& su = s.plant.states[static_cast<std::size_t>(state)].unit;
    bank = {mission::BankSource::Kind::kState, state, su == "deg" ? kDeg : 1.0};
  }
  const mission::FlightParameters fp{m.airspeed, m.wind[0], m.wind[1], mission::kGravity};
  FlightMissionRun r;
  r.plant = std::make_shared<mission::FlightPlant>(lti.model, lti.num_control_inputs, bank, fp);
  const Index nl = lti.model.num_states();
  r.initial_state = Vector::Zero(nl + 3);
  if (lti.initial_state.size() == nl) r.initial_state.head(nl) = lti.initial_state;
  r.initial_state(nl) = m.initial_position[0];
  r.initial_state(nl + 1) = m.initial_position[1];
  r.initial_state(nl + 2) = m.initial_heading * kDeg;
  if (s.guidance.enabled) {
    mission::L1HookSettings hs;
    hs.north_index = nl;
    hs.bank_output = out;
    hs.bank_scale = scale;
    hs.airspeed = m.airspeed;
    hs.wind = guidance::Vec2(m.wind[0], m.wind[1]);
    hs.l1.period = s.guidance.period;
    hs.l1.damping = s.guidance.damping;
    hs.l1.xtrack_i_gain = s.guidance.xtrack_i_gain;
    hs.l1.max_bank = s.guidance.max_bank * kDeg;
    r.hooks.push_back(std::make_shared<mission::L1GuidanceHook>(BuildFlightPath(s), hs));
  }
  if (!m.obstacles.empty() || !m.intruders.empty())
    r.hooks.push_back(std::make_shared<mission::SeparationHook>(BuildObstacles(s), BuildIntruders(s), nl));
  return r;
}

void ApplyFlightMission(const Scenario& s, RunSetup& run) {
  FlightMissionRun f = BuildFlightMission(s, run.plant);
  run.flight.plant = f.plant;
  run.flight.num_model_states = run.plant.num_model_states;
  run.flight.input_delays = run.plant.input_delays;
  run.flight.initial_state = f.initial_state;
  run.flight.initial_input = run.plant.initial_input;
  run.flight.actuators = run.plant.actuators;
  run.flight.input_sources = run.plant.input_sources;
  for (auto& h : f.hooks) run.settings.hooks.push_back(std::move(h));
}

}  // namespace uavmpc::scenario
