// The mission geometry sidecar (lib/io/geometry.hpp): round trip of every field, the sampling of
// arcs and inflated outlines against the guidance layer's own geometry, and the reader's errors.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include "../guidance/flight.hpp"
#include "core/constants.hpp"
#include "core/error.hpp"
#include "guidance/keep_out.hpp"
#include "guidance/l1.hpp"
#include "guidance/path.hpp"
#include "io/csv.hpp"
#include "io/geometry.hpp"

using namespace uavmpc;
using guidance::kPi;
using guidance::Vec2;

namespace {

/// Every field set to a value that differs from its default, with numbers that do not print short.
io::MissionGeometry FullGeometry() {
  io::MissionGeometry g;
  g.path.closed = true;
  g.path.waypoints = {{{0.0, 0.0}, io::WaypointTurn::kFlyBy, 80.0},
                      {{400.25, -1.0 / 3.0}, io::WaypointTurn::kFlyOver, 0.0},
                      {{1e-7, 2.5e5}, io::WaypointTurn::kFlyBy, 120.5}};
  io::GeometrySegment line;
  line.kind = io::GeometrySegment::Kind::kLine;
  line.start = {1.0, 2.0};
  line.end = {3.0, -4.0};
  io::GeometrySegment arc;
  arc.kind = io::GeometrySegment::Kind::kArc;
  arc.centre = {-5.5, 6.25};
  arc.radius = 80.0;
  arc.start_bearing = 0.1;
  arc.sweep = -2.0 * kPi;
  g.path.segments = {line, arc};
  g.path.polyline = {{0.0, 0.1, 0.2}, {1.0, 1.0 / 7.0, -3.0}};
  io::GeometryObstacle disc;
  disc.name = "mast";
  disc.kind = io::GeometryObstacle::Kind::kDisc;
  disc.centre = {300.0, 40.0};
  disc.radius = 25.0;
  disc.margin = 10.0;
  disc.outline = {{1.0, 2.0, 3.0, 1.0}, {4.0, 5.0, 6.0, 4.0}};
  io::GeometryObstacle polygon;
  polygon.name = "building \"B\"";
  polygon.kind = io::GeometryObstacle::Kind::kPolygon;
  polygon.vertices = {{0.0, 10.0, 10.0}, {0.0, 0.0, 10.0}};
  polygon.margin = 0.0;
  polygon.outline = {{0.0, 10.0, 10.0, 0.0}, {0.0, 0.0, 10.0, 0.0}};
  g.obstacles = {disc, polygon};
  io::GeometryIntruder intruder;
  intruder.name = "cessna";
  intruder.radius = 150.0;
  intruder.margin = 12.5;
  intruder.t = {0.0, 0.1, 0.2};
  intruder.track = {{-100.0, -99.0, -98.0}, {5.0, 5.5, 6.0}};
  g.intruders = {intruder};
  g.predictions = {{1.5, {{1.0, 2.0}, {3.0, 4.0}}}, {2.5, {{5.0}, {6.0}}}};
  return g;
}

std::string TempFile(const std::string& name) { return "test_geometry_" + name + ".geometry.json"; }

void WriteText(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

/// The IoError message of reading `text` (empty if it read).
std::string ReadError(const std::string& text) {
  const std::string path = TempFile("bad");
  WriteText(path, text);
  std::string message;
  try {
    io::ReadGeometryJson(path);
  } catch (const IoError& e) {
    message = e.what();
  }
  std::remove(path.c_str());
  return message;
}

/// Replaces the first occurrence of `from` in the full geometry's JSON.
std::string Edited(const std::string& from, const std::string& to) {
  std::string text = io::GeometryJson(FullGeometry());
  const auto at = text.find(from);
  REQUIRE(at != std::string::npos);
  return text.replace(at, from.size(), to);
}

}  // namespace

TEST_CASE("Geometry sidecar: every field reads back bit for bit", "[io][geometry]") {
  const io::MissionGeometry g = FullGeometry();
  const std::string path = TempFile("roundtrip");
  io::WriteGeometryJson(g, path);
  const io::MissionGeometry back = io::ReadGeometryJson(path);
  std::remove(path.c_str());
  CHECK(back.path.closed == g.path.closed);
  CHECK(back.path.waypoints == g.path.waypoints);
  CHECK(back.path.segments == g.path.segments);
  CHECK(back.path.polyline == g.path.polyline);
  CHECK(back.obstacles == g.obstacles);
  CHECK(back.intruders == g.intruders);
  CHECK(back.predictions == g.predictions);
  CHECK(back == g);
  // the text: the format tag first, arrays of numbers on one line, the optional part omitted when empty
  const std::string text = io::GeometryJson(g);
  CHECK(text.rfind("{\n  \"format\": \"uavmpc-geometry-1\",\n", 0) == 0);
  CHECK(text.find("\"north\": [0.0, 0.1, 0.2]") != std::string::npos);
  io::MissionGeometry bare = g;
  bare.predictions.clear();
  CHECK(io::GeometryJson(bare).find("predictions") == std::string::npos);
  CHECK(io::GeometryJson(g).find("predictions") != std::string::npos);
}

TEST_CASE("Geometry sidecar: the writer refuses non-finite numbers and ragged point lists", "[io][geometry]") {
  io::MissionGeometry g = FullGeometry();
  g.obstacles[1].outline.east[2] = std::nan("");
  CHECK_THROWS_WITH(io::GeometryJson(g), Catch::Contains("obstacles[1].outline.east[2]: not a finite number"));
  g = FullGeometry();
  g.predictions[0].positions.east.pop_back();
  CHECK_THROWS_WITH(io::GeometryJson(g), Catch::Contains("predictions[0]: north has 2 values, east 1"));
  g = FullGeometry();
  g.intruders[0].t.pop_back();
  CHECK_THROWS_AS(io::GeometryJson(g), InvalidArgument);
}

TEST_CASE("Geometry sidecar: the file beside a trace", "[io][geometry]") {
  CHECK(io::GeometrySidecarPath("run.csv") == "run.geometry.json");
  CHECK(io::GeometrySidecarPath("out/mpc/trace.CSV") == "out/mpc/trace.geometry.json");
  CHECK(io::GeometrySidecarPath("a.b/run") == "a.b/run.geometry.json");
  CHECK(io::GeometrySidecarPath("run.txt") == "run.txt.geometry.json");
}

TEST_CASE("Geometry sidecar: arcs are sampled on the circle within the step bound", "[io][geometry]") {
  struct Case {
    double radius, start, sweep;
  };
  for (const Case c :
       {Case{80.0, 0.3, 1.7}, Case{1000.0, -2.0, -2.0 * kPi}, Case{0.5, 1.0, 0.01}, Case{37.0, 3.0, -0.7}}) {
    const io::NorthEast centre{1234.5, -678.25};
    const io::Polyline arc = io::SampleArc(centre, c.radius, c.start, c.sweep);
    REQUIRE(arc.size() >= 2);
    const double step = c.sweep / static_cast<double>(arc.size() - 1);
    CHECK(std::abs(step) <= io::kDefaultMaxArcStep * (1.0 + 1e-12));
    // n is the smallest count that meets the bound
    if (arc.size() > 2) CHECK(std::abs(c.sweep) / static_cast<double>(arc.size() - 2) > io::kDefaultMaxArcStep);
    for (std::size_t i = 0; i < arc.size(); ++i) {
      const double dn = arc.north[i] - centre.north, de = arc.east[i] - centre.east;
      CHECK(std::abs(std::hypot(dn, de) - c.radius) <= 1e-9);
      // the points advance by equal angles: the bearing of point i is start + i·step (clockwise from north)
      CHECK(std::abs(guidance::WrapPi(std::atan2(de, dn) - (c.start + step * static_cast<double>(i)))) <= 1e-9);
    }
    // the chord between neighbours is 2R sin(|step|/2) ≤ 2R sin(1°)
    for (std::size_t i = 1; i < arc.size(); ++i) {
      const double chord = std::hypot(arc.north[i] - arc.north[i - 1], arc.east[i] - arc.east[i - 1]);
      CHECK(chord <= 2.0 * c.radius * std::sin(0.5 * io::kDefaultMaxArcStep) + 1e-9);
    }
  }
}

TEST_CASE("Geometry sidecar: a route's polyline follows its segments", "[io][geometry]") {
  // A closed triangle with fly-by arcs at two corners and a fly-over at the third.
  const std::vector<guidance::Waypoint> wps{{Vec2(0.0, 0.0), guidance::TurnKind::kFlyBy, 60.0},
                                            {Vec2(800.0, 100.0), guidance::TurnKind::kFlyOver, 0.0},
                                            {Vec2(300.0, 700.0), guidance::TurnKind::kFlyBy, 90.0}};
  const guidance::Path path = guidance::Path::Route(wps, true);
  const io::GeometryPath g = io::PathGeometry(path);
  CHECK(g.closed);
  REQUIRE(g.waypoints.size() == 3);
  CHECK(g.waypoints[0].radius == 60.0);
  CHECK(g.waypoints[1].turn == io::WaypointTurn::kFlyOver);
  CHECK(g.waypoints[1].radius == 0.0);
  CHECK(g.waypoints[2].radius == 90.0);
  REQUIRE(g.segments.size() == path.segments().size());
  // every polyline point lies on the path (distance to its nearest segment), and the polyline closes
  for (std::size_t i = 0; i < g.polyline.size(); ++i) {
    const Vec2 p(g.polyline.north[i], g.polyline.east[i]);
    const int k = path.NearestSegment(p);
    CHECK((path.Project(k, p).closest - p).norm() <= 1e-9);
  }
  const std::size_t last = g.polyline.size() - 1;
  CHECK(std::abs(g.polyline.north[last] - g.polyline.north[0]) <= 1e-9);
  CHECK(std::abs(g.polyline.east[last] - g.polyline.east[0]) <= 1e-9);
  // no repeated points where segments meet
  for (std::size_t i = 1; i < g.polyline.size(); ++i) {
    CHECK(std::hypot(g.polyline.north[i] - g.polyline.north[i - 1], g.polyline.east[i] - g.polyline.east[i - 1]) >
          1e-6);
  }
  // an orbit: no waypoints, one full-circle arc
  const io::GeometryPath orbit =
      io::PathGeometry(guidance::Path::Orbit(Vec2(10.0, 20.0), 150.0, guidance::TurnDirection::kCounterClockwise));
  CHECK(orbit.waypoints.empty());
  REQUIRE(orbit.segments.size() == 1);
  CHECK(orbit.segments[0].sweep == Approx(-2.0 * kPi));
  CHECK(orbit.polyline.size() == 181);
}

TEST_CASE("Geometry sidecar: inflated outlines lie at the margin from the region", "[io][geometry]") {
  // A pentagon given counter-clockwise (the guidance layer stores it clockwise), margin 15 m.
  const std::vector<Vec2> pentagon{Vec2(0.0, 0.0), Vec2(0.0, 100.0), Vec2(80.0, 130.0), Vec2(150.0, 50.0),
                                   Vec2(70.0, -20.0)};
  for (const double margin : {15.0, 0.0}) {
    const auto region = guidance::KeepOutRegion::Polygon(pentagon, margin);
    const auto bare = guidance::KeepOutRegion::Polygon(pentagon, 0.0);
    const io::Polyline outline = io::InflatedOutline(region);
    REQUIRE(outline.size() >= 6);
    CHECK(outline.north.front() == outline.north.back());
    CHECK(outline.east.front() == outline.east.back());
    // the outline's points (and the midpoints of its chords, within the sagitta) are at the margin
    const double sagitta = margin * (1.0 - std::cos(0.5 * io::kDefaultMaxArcStep));
    for (std::size_t i = 0; i < outline.size(); ++i) {
      const Vec2 p(outline.north[i], outline.east[i]);
      CHECK(std::abs(bare.SignedDistance(p) - margin) <= 1e-9);
      CHECK(std::abs(region.SignedDistance(p)) <= 1e-9);
      if (i > 0) {
        const Vec2 mid = 0.5 * (p + Vec2(outline.north[i - 1], outline.east[i - 1]));
        CHECK(bare.SignedDistance(mid) >= margin - sagitta - 1e-9);
        CHECK(bare.SignedDistance(mid) <= margin + 1e-9);
      }
    }
    // the outline runs clockwise round the region, like the stored vertices: positive shoelace sum
    double area2 = 0.0;
    for (std::size_t i = 0; i + 1 < outline.size(); ++i) {
      area2 += outline.north[i] * outline.east[i + 1] - outline.east[i] * outline.north[i + 1];
    }
    CHECK(area2 > 0.0);
    // every point of the region's boundary ring at the margin is reached: sample directions
    for (int k = 0; k < 360; k += 7) {
      const Vec2 dir = guidance::CourseVector(k * kDeg);
      double best = 1e300;
      for (std::size_t i = 0; i < outline.size(); ++i)
        best = std::min(best, -dir.dot(Vec2(outline.north[i], outline.east[i])));
      // the support function of K ⊕ disc(m) in direction dir is h_K(dir) + m
      double h = -1e300;
      for (const auto& v : bare.vertices()) h = std::max(h, dir.dot(v));
      CHECK(-best == Approx(h + margin).margin(margin * (1.0 - std::cos(io::kDefaultMaxArcStep)) + 1e-9));
    }
  }
  // a disc: a circle of radius R + m
  const auto disc = guidance::KeepOutRegion::Disc(Vec2(50.0, -30.0), 20.0, 5.0);
  const io::Polyline ring = io::InflatedOutline(disc);
  CHECK(ring.size() == 181);
  for (std::size_t i = 0; i < ring.size(); ++i) {
    CHECK(std::abs(std::hypot(ring.north[i] - 50.0, ring.east[i] + 30.0) - 25.0) <= 1e-9);
  }
  const io::GeometryObstacle o = io::ObstacleGeometry("mast", disc);
  CHECK(o.kind == io::GeometryObstacle::Kind::kDisc);
  CHECK(o.radius == 20.0);
  CHECK(o.margin == 5.0);
  CHECK(o.outline == ring);
  const io::GeometryObstacle p = io::ObstacleGeometry("hangar", guidance::KeepOutRegion::Polygon(pentagon, 3.0));
  CHECK(p.kind == io::GeometryObstacle::Kind::kPolygon);
  CHECK(p.vertices.size() == 5);
}

TEST_CASE("Geometry sidecar: an intruder's track at the trace's times", "[io][geometry]") {
  const auto intruder = guidance::Intruder::ConstantVelocity(Vec2(-500.0, 200.0), Vec2(20.0, -5.0), 0.0, 150.0);
  const io::GeometryIntruder g = io::IntruderGeometry("cessna", intruder, {0.0, 0.5, 10.0}, 20.0);
  CHECK(g.radius == 150.0);
  CHECK(g.margin == 20.0);
  CHECK(g.t == std::vector<double>{0.0, 0.5, 10.0});
  CHECK(g.track.north == std::vector<double>{-500.0, -490.0, -300.0});
  CHECK(g.track.east == std::vector<double>{200.0, 197.5, 150.0});
}

TEST_CASE("Geometry sidecar: bad files name the file and the field", "[io][geometry]") {
  const std::string file = TempFile("bad");
  CHECK(ReadError("{\"format\": \"uavmpc-geometry-2\"}") ==
        file + ": format: expected \"uavmpc-geometry-1\" (got \"uavmpc-geometry-2\")");
  CHECK(ReadError("{}") == file + ": format: missing (expected \"uavmpc-geometry-1\")");
  CHECK(ReadError("[1, 2]") == file + ": (top level): expected an object (got an array)");
  CHECK(ReadError("{\"format\": ").rfind(file + ": not valid JSON: ", 0) == 0);
  CHECK(ReadError("{\"format\": \"uavmpc-geometry-1\"}") == file + ": path: missing");
  // missing fields
  CHECK(ReadError(Edited("\"closed\": true,", "")) == file + ": path.closed: missing");
  CHECK(ReadError(Edited("\"radius\": 25.0,", "")) == file + ": obstacles[0].radius: missing");
  CHECK(ReadError(Edited("\"sweep\": -6.283185307179586", "\"sweeep\": 1")) ==
        file + ": path.segments[1].sweep: missing");
  CHECK(ReadError(Edited("\"t\": [0.0, 0.1, 0.2],", "")) == file + ": intruders[0].track.t: missing");
  // wrong types
  CHECK(ReadError(Edited("\"closed\": true", "\"closed\": \"yes\"")) ==
        file + ": path.closed: expected true or false (got \"yes\")");
  CHECK(ReadError(Edited("\"radius\": 150.0", "\"radius\": null")) ==
        file + ": intruders[0].radius: expected a number (got null)");
  CHECK(ReadError(Edited("\"north\": [0.0, 0.1, 0.2]", "\"north\": [0.0, \"x\", 0.2]")) ==
        file + ": path.polyline.north[1]: expected a number (got \"x\")");
  CHECK(ReadError(Edited("\"obstacles\": [", "\"obstacles\": 3, \"x\": [")) ==
        file + ": obstacles: expected an array (got 3)");
  CHECK(ReadError(Edited("\"centre\": {", "\"centre\": [1, 2], \"x\": {")) ==
        file + ": path.segments[1].centre: expected an object (got an array)");
  // invalid values
  CHECK(ReadError(Edited("\"turn\": \"fly-over\"", "\"turn\": \"over\"")) ==
        file + ": path.waypoints[1].turn: expected \"fly-by\" or \"fly-over\" (got \"over\")");
  CHECK(ReadError(Edited("\"kind\": \"polygon\"", "\"kind\": \"square\"")) ==
        file + ": obstacles[1].kind: expected \"disc\" or \"polygon\" (got \"square\")");
  CHECK(ReadError(Edited("\"margin\": 10.0", "\"margin\": -1")) ==
        file + ": obstacles[0].margin: must not be negative (got -1.0)");
  CHECK(ReadError(Edited("\"east\": [1.0, 0.14285714285714285, -3.0]", "\"east\": [1.0]")) ==
        file + ": path.polyline.east: must have as many values as north (3) (got 1)");
  CHECK(ReadError(Edited("\"t\": [0.0, 0.1, 0.2]", "\"t\": [0.0, 0.2, 0.1]")) ==
        file + ": intruders[0].track.t[2]: the times must not decrease (got 0.1 after 0.2)");
  CHECK(ReadError(Edited("\"name\": \"cessna\"", "\"name\": \"mast\""))
            .find("intruders[0].name: the name is used twice (got \"mast\")") != std::string::npos);
  CHECK(ReadError(Edited("\"north\": [0.0, 10.0, 10.0]", "\"north\": [0.0, 10.0]"))
            .find(file + ": obstacles[1].vertices") == 0);
  // a missing file
  CHECK_THROWS_WITH(io::ReadGeometryJson("no_such_file.geometry.json"),
                    Catch::Contains("cannot read 'no_such_file.geometry.json'"));
}

// A test-only generator (hidden: it runs only when asked for by its tag, `[.topview-demo]`): flies a
// small mission with the L1 guidance of lib/guidance (the point-mass aircraft of the guidance tests)
// and writes, into the directory $UAVMPC_TOPVIEW_DEMO, two traces with the trace contract's columns
// (`l1.csv`: NAVL1_PERIOD 17 s, `l1_p12.csv`: 12 s) and the sidecar `l1.geometry.json`. The
// "predictions" are the track of the aircraft's bank held for 8 s (what a prediction looks like on
// the page, not an MPC's). tests/cli/topview_tests.sh plots them.
TEST_CASE("Geometry sidecar: demo mission for the top view", "[.topview-demo]") {
  const char* dir = std::getenv("UAVMPC_TOPVIEW_DEMO");
  REQUIRE(dir != nullptr);
  const guidance::TurnLimits limits{19.0, 40.0 * kDeg};
  const guidance::Path path = guidance::Path::Route({{Vec2(0.0, 0.0), guidance::TurnKind::kFlyBy, 0.0},
                                                     {Vec2(600.0, 0.0), guidance::TurnKind::kFlyBy, 80.0},
                                                     {Vec2(700.0, 500.0), guidance::TurnKind::kFlyOver, 0.0},
                                                     {Vec2(150.0, 650.0), guidance::TurnKind::kFlyBy, 90.0}},
                                                    true, limits);
  const std::vector<std::pair<std::string, guidance::KeepOutRegion>> regions{
      {"mast", guidance::KeepOutRegion::Disc(Vec2(320.0, 25.0), 12.0, 20.0)},
      {"hangar", guidance::KeepOutRegion::Polygon(
                     {Vec2(560.0, 300.0), Vec2(640.0, 320.0), Vec2(620.0, 400.0), Vec2(540.0, 380.0)}, 15.0)}};
  const guidance::Intruder cessna =
      guidance::Intruder::ConstantVelocity(Vec2(-150.0, 650.0), Vec2(14.0, -9.0), 0.0, 60.0);
  const double intruder_margin = 20.0, dt = 0.1, duration = 140.0;
  const guidance_test::Aircraft aircraft;

  struct Run {
    std::string file;
    double period;
  };
  io::MissionGeometry geometry;
  for (const Run& run : {Run{"l1", 17.0}, Run{"l1_p12", 12.0}}) {
    guidance::L1Parameters p;
    p.period = run.period;
    p.max_bank = limits.max_bank;
    guidance::L1Guidance l1(p);
    guidance::PathTracker tracker(path);
    std::vector<guidance::TrackPoint> track;
    const auto samples = guidance_test::Fly(aircraft, guidance_test::AircraftState(-60.0, -80.0, 0.3, 0.0), duration,
                                            dt, [&](double, const guidance_test::AircraftState& x, const Vec2& vg) {
                                              track.push_back(tracker.Update(x.head<2>()));
                                              return l1.Update(x.head<2>(), vg, track.back(), dt).bank;
                                            });
    std::vector<std::string> columns{"t", "north", "east", "heading", "course", "cross_track", "heading_error"};
    for (const auto& r : regions) columns.push_back("separation_" + r.first);
    columns.push_back("separation_cessna");
    columns.push_back("u_phi");
    sim::Trace trace(columns, static_cast<Index>(samples.size()));
    std::vector<double> times;
    for (std::size_t i = 0; i < samples.size(); ++i) {
      const auto& s = samples[i];
      const Vec2 pos = s.state.head<2>();
      const Index r = static_cast<Index>(i);
      int c = 0;
      for (const double v : {s.time, pos.x(), pos.y(), guidance::WrapPi(s.state(2)),
                             guidance::CourseOf(aircraft.GroundVelocity(s.state)), track[i].cross_track,
                             guidance::WrapPi(s.state(2) - track[i].course)})
        trace.at(r, c++) = v;
      for (const auto& reg : regions) trace.at(r, c++) = reg.second.SignedDistance(pos);
      trace.at(r, c++) = cessna.ZoneAt(s.time, intruder_margin).SignedDistance(pos);
      trace.at(r, c++) = s.bank_command;
      times.push_back(s.time);
    }
    io::WriteTraceCsv(trace, std::string(dir) + "/" + run.file + ".csv");
    if (run.file != "l1") continue;
    geometry.path = io::PathGeometry(path);
    for (const auto& reg : regions) geometry.obstacles.push_back(io::ObstacleGeometry(reg.first, reg.second));
    geometry.intruders.push_back(io::IntruderGeometry("cessna", cessna, times, intruder_margin));
    for (const double t0 : {25.0, 62.0, 100.0}) {
      const auto& s = samples[static_cast<std::size_t>(std::lround(t0 / dt))];
      io::GeometryPrediction pred;
      pred.t = s.time;
      guidance_test::AircraftState x = s.state;
      for (int k = 0; k < 40; ++k) {
        for (int sub = 0; sub < 2; ++sub)
          x = guidance_test::Rk4Step(
              x, dt, [&](const guidance_test::AircraftState& y) { return aircraft.Rates(y, s.bank_command); });
        pred.positions.Add(x(0), x(1));
      }
      geometry.predictions.push_back(pred);
    }
  }
  io::WriteGeometryJson(geometry, std::string(dir) + "/l1.geometry.json");
  SUCCEED("written to " << dir);
}
