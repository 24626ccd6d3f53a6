#pragma once
/// Scenario blocks of flight-path missions (issue 11; docs/missions.md, docs/scenario-reference.md):
/// the top-level `mission:` (airspeed, wind, initial position and heading, the bank output, the
/// path, static obstacles, intruders) and `guidance:` (the L1 outer loop). Plain structs: the
/// schema is in src/loader_flight_mission.cpp, the run's plant and hooks in src/build_flight_mission.cpp.
/// Units: metres, seconds, m/s; angles in degrees (heading, bank limit), as ArduPilot's parameters.
#include <array>
#include <string>
#include <vector>

namespace uavmpc::scenario {

using NorthEastPair = std::array<double, 2>;  ///< (north, east) [m] or (v_N, v_E) [m/s]

struct FlightPathSpec {
  enum class Kind { kRoute, kOrbit };
  enum class Turn { kFlyBy, kFlyOver };
  enum class Direction { kClockwise, kCounterClockwise };
  Kind kind = Kind::kRoute;
  // route
  std::vector<NorthEastPair> waypoints;
  Turn turn = Turn::kFlyBy;
  double turn_radius = 0.0;  ///< fly-by arc radius [m]; 0: R_min = V²/(g tan φ_max)
  bool closed = false;
  // orbit
  NorthEastPair centre{0.0, 0.0};
  double radius = 0.0;  ///< [m]
  Direction direction = Direction::kClockwise;
};

struct ObstacleSpec {
  enum class Kind { kDisc, kPolygon };
  std::string name;
  Kind kind = Kind::kDisc;
  NorthEastPair centre{0.0, 0.0};       ///< disc
  double radius = 0.0;                  ///< disc [m]
  std::vector<NorthEastPair> vertices;  ///< polygon (convex, either order)
  double margin = 0.0;                  ///< [m], the keep-out region inflated by it
};

/// Another aircraft: at constant velocity, p(t) = start + t·velocity, or along a scripted track
/// (times t_0 < t_1 < …, positions p_i; linear between the knots, holding its end positions
/// outside them: guidance::Intruder::Scripted).
struct IntruderSpec {
  std::string name;
  NorthEastPair start{0.0, 0.0};               ///< position at t = 0 [m] (constant velocity)
  NorthEastPair velocity{0.0, 0.0};            ///< [m/s] (constant velocity)
  std::vector<double> track_times;             ///< scripted track: the knot times [s] (empty: constant velocity)
  std::vector<NorthEastPair> track_positions;  ///< scripted track: (north, east) at each knot [m]
  double radius = 0.0;                         ///< protected-zone radius [m]
  double margin = 0.0;                         ///< [m]
  bool scripted() const { return !track_times.empty(); }
};

struct FlightMissionSpec {
  bool enabled = false;                      ///< `mission:` given
  double airspeed = 0.0;                     ///< V [m/s] > 0 (required)
  NorthEastPair wind{0.0, 0.0};              ///< mean wind (w_N, w_E) [m/s], where the air moves to
  NorthEastPair initial_position{0.0, 0.0};  ///< (north, east) at t = 0 [m]
  double initial_heading = 0.0;              ///< ψ(0) [deg] clockwise from north
  std::string bank;  ///< the plant output that is the bank angle φ (unit rad or deg); the kinematics use
                     ///< the plant state of the same name if there is one, else this output
  FlightPathSpec path;
  std::vector<ObstacleSpec> obstacles;
  std::vector<IntruderSpec> intruders;
};

struct GuidanceSpec {
  bool enabled = false;  ///< `guidance:` given
  std::string type = "l1";
  double period = 17.0;         ///< P [s] (ArduPilot NAVL1_PERIOD)
  double damping = 0.75;        ///< ζ (NAVL1_DAMPING)
  double xtrack_i_gain = 0.02;  ///< k_i [1/s] (NAVL1_XTRACK_I)
  double max_bank = 45.0;       ///< φ_max [deg] (ArduPlane LIM_ROLL_CD)
};

}  // namespace uavmpc::scenario
