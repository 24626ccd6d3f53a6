// The flight-path mission blocks (issue 11): `mission:` (airspeed, wind, initial state, the bank
// output, the path, obstacles, intruders) and `guidance:` (L1) on the schema framework
// (docs/scenario-schema.md), and their cross-checks: the path geometry (guidance::Path), the
// orbit radius against the turn radius at the bank limit, obstacles and intruders against the
// start point. Reference: docs/scenario-reference.md ("mission", "guidance"); docs/missions.md.
#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <initializer_list>
#include <set>

#include "flight_mission_schema.hpp"
#include "guidance/keep_out.hpp"
#include "guidance/path.hpp"
#include "loader_detail.hpp"
#include "scenario/flight_mission.hpp"

namespace uavmpc::scenario::schema {
namespace {

NorthEastPair ReadPair(const Node& n, const char* what) {
  if (!n.is_sequence() || n.size() != 2) n.FailGot(std::string("must be ") + what);
  return {n.at(0).AsFinite(), n.at(1).AsFinite()};
}

void WritePair(YAML::Emitter& e, const NorthEastPair& p) {
  e << YAML::Flow << YAML::BeginSeq << YamlNum(p[0]) << YamlNum(p[1]) << YAML::EndSeq;
}

/// A key holding (north, east) or (v_N, v_E).
Custom Pair(const char* name, NorthEastPair* field, const char* what, bool required = false) {
  return Custom(
             name,
             [field, what, required](const Node& n) {
               if (n.defined())
                 *field = ReadPair(n, what);
               else if (required)
                 n.Fail("is required but missing");
             },
             [field](YAML::Emitter& e) { WritePair(e, *field); })
      .DefaultText(fmt::format("`[{}, {}]`", Num((*field)[0]), Num((*field)[1])));
}

/// A list of (north, east) pairs.
Custom Pairs(const char* name, std::vector<NorthEastPair>* field, const char* what) {
  return Custom(
      name,
      [field, what](const Node& n) {
        if (!n.defined()) return;
        if (!n.is_sequence()) n.FailGot(std::string("must be a list of ") + what);
        field->clear();
        for (std::size_t i = 0; i < n.size(); ++i) field->push_back(ReadPair(n.at(i), what));
      },
      [field](YAML::Emitter& e) {
        e << YAML::Flow << YAML::BeginSeq;
        for (const auto& p : *field) WritePair(e, p);
        e << YAML::EndSeq;
      });
}

Key NameKey(std::string* field) {
  return String("name", field)
      .Required()
      .Check([](const std::string& v) { return detail::IsIdentifier(v); }, "must be an identifier (letters, digits, _)")
      .Doc("unique among obstacles and intruders; the trace column is `separation_<name>`")
      .DefaultText("(required)");
}

/// Fails at `key` of `block` when it is given: "is only for <what>".
void OnlyFor(const Node& block, const char* key, const char* what) {
  if (block[key].defined()) block[key].Fail(std::string("is only for ") + what);
}

void Serialize(Archive& a, FlightPathSpec& p) {
  using K = FlightPathSpec::Kind;
  a.Visit(Choice<K>("type", &p.kind, {{"route", K::kRoute}, {"orbit", K::kOrbit}}, "must be 'route' or 'orbit'")
              .Required()
              .Doc("`route` (waypoints joined by straight legs) or `orbit` (a loiter circle)")
              .DefaultText("(required)"));
  const bool route = p.kind == K::kRoute;
  a.Visit(Pairs("waypoints", &p.waypoints, "[north, east] pairs [m]")
              .EmitIf(route)
              .Doc("route: the waypoints `[[north, east], …]` [m], at least 2 (3 when closed)")
              .DefaultText("(route: required)"));
  a.Visit(Choice<FlightPathSpec::Turn>(
              "turn", &p.turn, {{"fly-by", FlightPathSpec::Turn::kFlyBy}, {"fly-over", FlightPathSpec::Turn::kFlyOver}},
              "must be 'fly-by' or 'fly-over'")
              .EmitIf(route)
              .Doc("route: the turn at each waypoint, `fly-by` (an arc tangent to both legs) or `fly-over` "
                   "(over the waypoint, then the guidance law turns onto the next leg)"));
  a.Visit(Double("turn_radius", &p.turn_radius)
              .AtLeast(0.0, "must be >= 0 m (0: the minimum turn radius at the bank limit)")
              .EmitIf(route)
              .Doc("route, fly-by: the arc radius [m]; 0: R_min = V²/(g tan φ_max)"));
  a.Visit(Bool("closed", &p.closed).EmitIf(route).Doc("route: the last waypoint connects back to the first"));
  a.Visit(Pair("centre", &p.centre, "[north, east] [m]").EmitIf(!route).Doc("orbit: the centre `[north, east]` [m]"));
  a.Visit(Double("radius", &p.radius)
              .Positive("must be > 0 m")
              .EmitIf(!route)
              .Doc("orbit: the radius [m], at least V²/(g tan φ_max)")
              .DefaultText("(orbit: required)"));
  a.Visit(Choice<FlightPathSpec::Direction>("direction", &p.direction,
                                            {{"clockwise", FlightPathSpec::Direction::kClockwise},
                                             {"counter-clockwise", FlightPathSpec::Direction::kCounterClockwise}},
                                            "must be 'clockwise' or 'counter-clockwise'")
              .EmitIf(!route)
              .Doc("orbit: `clockwise` (right turns, seen from above with north up) or `counter-clockwise`"));
  if (a.parsing()) {
    const Node n = a.node();
    if (route) {
      for (const char* k : {"centre", "radius", "direction"}) OnlyFor(n, k, "type orbit");
      if (!n["waypoints"].defined()) n.Fail("a route needs 'waypoints'");
    } else {
      for (const char* k : {"waypoints", "turn", "turn_radius", "closed"}) OnlyFor(n, k, "type route");
      if (!n["centre"].defined()) n.Fail("an orbit needs 'centre'");
      if (!n["radius"].defined()) n.Fail("an orbit needs 'radius'");
    }
  }
}

void Serialize(Archive& a, ObstacleSpec& o) {
  using K = ObstacleSpec::Kind;
  a.Visit(NameKey(&o.name));
  a.Visit(Choice<K>("type", &o.kind, {{"disc", K::kDisc}, {"polygon", K::kPolygon}}, "must be 'disc' or 'polygon'")
              .Doc("`disc` (centre, radius) or `polygon` (convex, vertices)"));
  const bool disc = o.kind == K::kDisc;
  a.Visit(Pair("centre", &o.centre, "[north, east] [m]").EmitIf(disc).Doc("disc: the centre `[north, east]` [m]"));
  a.Visit(Double("radius", &o.radius)
              .Positive("must be > 0 m")
              .EmitIf(disc)
              .Doc("disc: the radius [m] > 0")
              .DefaultText("(disc: required)"));
  a.Visit(Pairs("vertices", &o.vertices, "[north, east] pairs [m]")
              .EmitIf(!disc)
              .Doc("polygon: the vertices `[[north, east], …]` [m], at least 3, convex, either order")
              .DefaultText("(polygon: required)"));
  a.Visit(Double("margin", &o.margin).AtLeast(0.0, "must be >= 0 m").Doc("the region inflated by this margin [m]"));
  if (a.parsing()) {
    const Node n = a.node();
    if (disc) {
      OnlyFor(n, "vertices", "type polygon");
      if (!n["centre"].defined()) n.Fail("a disc needs 'centre'");
      if (!n["radius"].defined()) n.Fail("a disc needs 'radius'");
    } else {
      for (const char* k : {"centre", "radius"}) OnlyFor(n, k, "type disc");
      if (!n["vertices"].defined()) n.Fail("a polygon needs 'vertices'");
    }
  }
}

/// Block n gives either `alternative` or all of `keys`, not both: "is not used with <what>; give one
/// or the other" at a key given beside it, "is required but missing (or give <what> instead)" at a
/// missing key.
void KeysOrAlternative(const Node& n, std::initializer_list<const char*> keys, const char* alternative,
                       const std::string& what) {
  const bool alt = n[alternative].defined();
  for (const char* k : keys) {
    if (alt && n[k].defined()) n[k].Fail("is not used with " + what + "; give one or the other");
    if (!alt && !n[k].defined()) n[k].Fail("is required but missing (or give " + what + " instead)");
  }
}

/// An intruder's scripted track: {times: [t_0, …], positions: [[n, e], …]}.
struct TrackSpec {
  std::vector<double>* times;
  std::vector<NorthEastPair>* positions;
};

/// The track of a CSV file: a header row whose first column is the time [s] and which names the
/// columns `north` and `east` [m] (other columns ignored), then one row per knot (detail::ReadSignalTable's rules:
/// increasing times, finite numbers, errors with the file's line). A relative path is relative to the scenario file.
void ReadTrackFile(const Node& n, TrackSpec& t) {
  const std::string path = detail::ScenarioRelativePath(n, n.AsString());
  std::vector<double> times_e, north, east;
  detail::ReadSignalTable(n, path, "north", *t.times, north);
  detail::ReadSignalTable(n, path, "east", times_e, east);
  if (t.times->size() < 2) n.Fail("the track file '" + path + "' needs at least two rows");
  t.positions->clear();
  for (std::size_t k = 0; k < north.size(); ++k) t.positions->push_back({north[k], east[k]});
}

void Serialize(Archive& a, TrackSpec& t) {
  a.Visit(Custom(
              "file",
              [&t](const Node& n) {
                if (n.defined()) ReadTrackFile(n, t);
              },
              [](YAML::Emitter&) {})
              .EmitIf(false)
              .Doc("a CSV file instead of `times` and `positions`: a header row (first column the time [s], columns "
                   "named `north` and `east` [m]), one row per knot; relative to the scenario file (--print-config "
                   "writes the knots inline)")
              .DefaultText("none"));
  if (a.parsing()) KeysOrAlternative(a.node(), {"times", "positions"}, "file", "a track `file`");
  a.Visit(DoubleList("times", t.times)
              .Check([](const Node& n, const std::vector<double>& v) {
                if (v.size() < 2) n.Fail("a track needs at least two knots");
                for (std::size_t k = 0; k < v.size(); ++k) {
                  if (!std::isfinite(v[k])) n.at(k).FailGot("knot times must be finite");
                  if (k > 0 && v[k] <= v[k - 1]) n.at(k).FailGot("knot times must increase strictly");
                }
              })
              .Doc("knot times t_0 < t_1 < … [s], at least two")
              .DefaultText("(required without `file`)"));
  a.Visit(Pairs("positions", t.positions, "[north, east] pairs [m]")
              .Then([&t](const Node& n) {
                if (n.defined() && t.positions->size() != t.times->size())
                  n.Fail(fmt::format("must have one [north, east] per knot time ({}, got {})", t.times->size(),
                                     t.positions->size()));
              })
              .Doc("`[[north, east], …]` [m] at the knots; linear between them, held before the first and after "
                   "the last")
              .DefaultText("(required without `file`)"));
}

void Serialize(Archive& a, IntruderSpec& i) {
  a.Visit(NameKey(&i.name));
  const bool scripted = i.scripted();
  a.Visit(Pair("start", &i.start, "[north, east] [m]")
              .EmitIf(!scripted)
              .Doc("constant velocity: the position `[north, east]` [m] at t = 0")
              .DefaultText("(required without `track`)"));
  a.Visit(Pair("velocity", &i.velocity, "[v_north, v_east] [m/s]")
              .EmitIf(!scripted)
              .Doc("constant velocity `[v_north, v_east]` [m/s]")
              .DefaultText("(required without `track`)"));
  TrackSpec track{&i.track_times, &i.track_positions};
  bool track_given = scripted;  // parsing: set by the Map; emitting: only a scripted track is written
  a.Visit(Map("track", [&track](Archive& b) { Serialize(b, track); })
              .Flow()
              .Optional(&track_given)
              .Doc("a scripted track instead of `start` and `velocity`")
              .DefaultText("none"));
  if (a.parsing()) KeysOrAlternative(a.node(), {"start", "velocity"}, "track", "a scripted `track`");
  a.Visit(Double("radius", &i.radius)
              .Positive("must be > 0 m")
              .Required()
              .Doc("protected-zone radius [m] > 0")
              .DefaultText("(required)"));
  a.Visit(Double("margin", &i.margin).AtLeast(0.0, "must be >= 0 m").Doc("added to the protected-zone radius [m]"));
}

}  // namespace

void Serialize(Archive& a, GuidanceSpec& g) {
  a.Visit(String("type", &g.type)
              .Required()
              .OneOf({"l1"}, "must be 'l1' (the only guidance law so far)")
              .Doc("`l1`: L1 nonlinear guidance (Park, Deyst & How 2004) as ArduPilot flies it")
              .DefaultText("(required)"));
  a.Visit(Double("period", &g.period)
              .Positive("must be > 0 s")
              .Doc("P [s]: the undamped period of the tracking loop (NAVL1_PERIOD)"));
  a.Visit(Double("damping", &g.damping)
              .Check([](const double& v) { return v > 0 && v <= 2; }, "must be in (0, 2]")
              .Doc("ζ: the damping ratio of the tracking loop (NAVL1_DAMPING)"));
  a.Visit(Double("xtrack_i_gain", &g.xtrack_i_gain)
              .AtLeast(0.0, "must be >= 0 1/s (0: no integrator)")
              .Doc("k_i [1/s]: cross-track integrator gain (NAVL1_XTRACK_I); 0 disables it"));
  a.Visit(Double("max_bank", &g.max_bank)
              .Check([](const double& v) { return v > 0 && v <= 80; }, "must be in (0, 80] deg")
              .Doc("φ_max [deg]: the bank-command limit (ArduPlane LIM_ROLL_CD); also sets R_min = V²/(g tan φ_max)"));
}

void Serialize(Archive& a, FlightMissionSpec& m, const std::vector<SignalInfo>& outputs) {
  std::vector<std::string> names;
  for (const auto& o : outputs) names.push_back(o.name);
  a.Visit(Double("airspeed", &m.airspeed)
              .Required()
              .Positive("must be > 0 m/s")
              .Doc("V [m/s] > 0: the true airspeed, constant")
              .DefaultText("(required)"));
  a.Visit(Pair("wind", &m.wind, "[north, east] [m/s]")
              .Doc("mean wind `[w_north, w_east]` [m/s], the direction the air moves to")
              .Then([&m](const Node& n) {
                if (n.defined() && std::hypot(m.wind[0], m.wind[1]) >= m.airspeed)
                  n.FailGot(fmt::format("must be slower than the airspeed {} m/s", Num(m.airspeed)));
              }));
  a.Visit(Map("initial", [&](Archive& b) {
            b.Visit(Double("north", &m.initial_position[0]).Doc("n(0) [m]"));
            b.Visit(Double("east", &m.initial_position[1]).Doc("e(0) [m]"));
            b.Visit(Double("heading", &m.initial_heading).Doc("ψ(0) [deg], clockwise from north"));
          }).Flow());
  a.Visit(String("bank", &m.bank)
              .Required()
              .Check([names, outputs](const Node& n, const std::string& v) {
                const auto it = std::find(names.begin(), names.end(), v);
                if (it == names.end()) n.Fail("unknown plant output '" + v + "'" + Suggest(v, names));
                const auto& unit = outputs[static_cast<std::size_t>(it - names.begin())].unit;
                if (unit != "rad" && unit != "deg")
                  n.Fail("the bank-angle output needs the unit rad or deg (got '" + unit + "')");
              })
              .Doc("the plant output that is the bank angle φ (unit rad or deg): the guidance writes its reference; "
                   "the kinematics use the plant state of that name if there is one, else the output")
              .DefaultText("(required)"));
  a.Visit(Map("path", [&](Archive& b) { Serialize(b, m.path); }).Required());
  a.Visit(ListOfMaps<ObstacleSpec>("obstacles", &m.obstacles, [](Archive& b, ObstacleSpec& o) { Serialize(b, o); })
              .ItemFlow()
              .EmitIf(!m.obstacles.empty()));
  a.Visit(ListOfMaps<IntruderSpec>("intruders", &m.intruders, [](Archive& b, IntruderSpec& i) { Serialize(b, i); })
              .ItemFlow()
              .EmitIf(!m.intruders.empty()));
}

}  // namespace uavmpc::scenario::schema

namespace uavmpc::scenario::detail {

void CheckFlightMission(const Node& root, const Scenario& s) {
  const auto& g = s.guidance;
  const auto& m = s.flight_mission;
  if (g.enabled && !m.enabled) root["guidance"].Fail("needs a 'mission:' block (the path to guide along)");
  if (std::holds_alternative<PathMpcSpec>(s.controller)) {  // the path follower is its own outer loop
    if (!m.enabled)
      root["controller"]["type"].Fail("path_mpc needs a 'mission:' block (the path to follow and what to avoid)");
    if (g.enabled)
      root["guidance"].Fail(
          "is not used with controller type path_mpc (the path MPC is its own outer loop); remove it");
    if (s.estimator.enabled)
      root["estimator"].Fail("is not used by controller type path_mpc (it feeds back the true state); remove it");
  }
  if (!m.enabled) return;
  const Node mission = root["mission"];
  const Node path = mission["path"];

  // The path geometry (guidance::Path validates it; a RouteError names the waypoint).
  try {
    (void)BuildFlightPath(s);
  } catch (const guidance::RouteError& e) {
    const Node wps = path["waypoints"];
    const std::size_t i = static_cast<std::size_t>(std::max(0, e.waypoint()));
    if (i < wps.size()) wps.at(i).Fail(e.what());
    wps.Fail(e.what());
  } catch (const InvalidArgument& e) {
    if (m.path.kind == FlightPathSpec::Kind::kOrbit) path["radius"].Fail(e.what());
    path["waypoints"].Fail(e.what());
  }

  // Obstacles and intruders: unique names, valid shapes, clear of the start point.
  std::set<std::string> seen;
  const guidance::Vec2 start(m.initial_position[0], m.initial_position[1]);
  const Node obstacles = mission["obstacles"];
  for (std::size_t i = 0; i < m.obstacles.size(); ++i) {
    const auto& o = m.obstacles[i];
    const Node n = obstacles.at(i);
    if (!seen.insert(o.name).second) n["name"].FailGot("is used twice (obstacle and intruder names must be unique)");
    guidance::KeepOutRegion region = guidance::KeepOutRegion::Disc(guidance::Vec2::Zero(), 1.0);
    try {
      if (o.kind == ObstacleSpec::Kind::kDisc) {
        region = guidance::KeepOutRegion::Disc({o.centre[0], o.centre[1]}, o.radius, o.margin);
      } else {
        std::vector<guidance::Vec2> v;
        for (const auto& p : o.vertices) v.emplace_back(p[0], p[1]);
        region = guidance::KeepOutRegion::Polygon(v, o.margin);
      }
    } catch (const InvalidArgument& e) {
      n[o.kind == ObstacleSpec::Kind::kDisc ? "radius" : "vertices"].Fail(e.what());
    }
    const double d = region.SignedDistance(start);
    if (d <= 0)
      n.Fail(
          fmt::format("contains the start point [{}, {}] (mission.initial; {} m inside its boundary, margin "
                      "included)",
                      schema::Num(start.x()), schema::Num(start.y()), schema::Num(-d)));
  }
  const Node intruders = mission["intruders"];
  for (std::size_t i = 0; i < m.intruders.size(); ++i) {
    const auto& in = m.intruders[i];
    const Node n = intruders.at(i);
    if (!seen.insert(in.name).second) n["name"].FailGot("is used twice (obstacle and intruder names must be unique)");
    const double d = (start - IntruderOf(in).PositionAt(0.0)).norm() - in.radius - in.margin;
    if (d <= 0)
      n.Fail(fmt::format("its protected zone contains the start point [{}, {}] at t = 0", schema::Num(start.x()),
                         schema::Num(start.y())));
  }
}

}  // namespace uavmpc::scenario::detail
