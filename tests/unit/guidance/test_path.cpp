// Flight paths and the path tracker (guidance/path.hpp): fly-by geometry against closed forms,
// continuity by dense sampling, the tracker's progress on open, closed and self-crossing routes,
// and every validation message.
#include <catch2/catch.hpp>
#include <cmath>
#include <string>

#include "core/constants.hpp"
#include "guidance/path.hpp"

using namespace uavmpc;
using namespace uavmpc::guidance;
using Catch::Matchers::Contains;

namespace {

Waypoint Wp(double n, double e, TurnKind turn = TurnKind::kFlyBy, double radius = 0.0) {
  return Waypoint{Vec2(n, e), turn, radius};
}

/// The route's message for a RouteError, and its waypoint index.
std::pair<int, std::string> RouteFailure(const std::vector<Waypoint>& wps, bool closed, const TurnLimits& limits = {}) {
  try {
    Path::Route(wps, closed, limits);
  } catch (const RouteError& e) {
    return {e.waypoint(), e.what()};
  }
  return {-2, ""};
}

/// Walks the path by s (step h) and checks position and course continuity and dP/ds = t: every
/// chord is h long (to O(h^3 kappa^2)), the course changes by at most h kappa_max, and the chord
/// points along the mean course (exactly on lines and arcs, to first order across a curvature jump).
void CheckContinuity(const Path& path, double max_curvature) {
  const double h = 0.01;
  double worst_length = 0.0, worst_turn = 0.0, worst_direction = 0.0;
  PathPoint prev = path.PointAt(0.0);
  for (double s = h; s <= path.length(); s += h) {
    const PathPoint p = path.PointAt(s);
    const Vec2 step = p.position - prev.position;
    worst_length = std::max(worst_length, std::abs(step.norm() - h));
    worst_turn = std::max(worst_turn, std::abs(WrapPi(p.course - prev.course)));
    worst_direction = std::max(worst_direction,
                               std::abs(WrapPi(CourseOf(step) - (prev.course + 0.5 * WrapPi(p.course - prev.course)))));
    prev = p;
  }
  CHECK(worst_length < 1e-6 * h);
  CHECK(worst_turn <= h * max_curvature + 1e-9);
  CHECK(worst_direction <= h * max_curvature + 1e-9);
}
}  // namespace

TEST_CASE("Fly-by arcs: tangent points, centre, arc length and the sign of the curvature", "[guidance]") {
  const double r = 100.0;
  SECTION("A right turn of 90 degrees") {
    const Path path = Path::Route({Wp(0, 0), Wp(1000, 0, TurnKind::kFlyBy, r), Wp(1000, 1000)}, false);
    REQUIRE(path.segments().size() == 3);
    const PathSegment& arc = path.segments()[1];
    CHECK(arc.kind == PathSegment::Kind::kArc);
    CHECK((arc.start - Vec2(900, 0)).norm() < 1e-9);
    CHECK((arc.end - Vec2(1000, 100)).norm() < 1e-9);
    CHECK((arc.centre - Vec2(900, 100)).norm() < 1e-9);
    CHECK(arc.length == Approx(0.5 * kPi * r));
    CHECK(arc.curvature() == Approx(1.0 / r));
    CHECK(path.length() == Approx(1800.0 + 0.5 * kPi * r));
    // Mid-arc: 45 degrees round, course 45 degrees.
    const PathPoint mid = path.PointAt(900.0 + 0.25 * kPi * r);
    CHECK((mid.position - (Vec2(900, 100) + r * Vec2(std::cos(-0.25 * kPi), std::sin(-0.25 * kPi)))).norm() < 1e-9);
    CHECK(mid.course == Approx(0.25 * kPi));
    CHECK(mid.curvature == Approx(1.0 / r));
  }
  SECTION("A left turn of 60 degrees: d = R tan 30 deg") {
    const Vec2 out = 1000.0 * CourseVector(-60.0 * kDeg);
    const Path path = Path::Route({Wp(0, 0), Wp(1000, 0, TurnKind::kFlyBy, r), Wp(1000 + out.x(), out.y())}, false);
    const PathSegment& arc = path.segments()[1];
    const double d = r * std::tan(30.0 * kDeg);
    CHECK((arc.start - Vec2(1000 - d, 0)).norm() < 1e-9);
    CHECK((arc.end - (Vec2(1000, 0) + d * CourseVector(-60.0 * kDeg))).norm() < 1e-9);
    CHECK((arc.centre - Vec2(1000 - d, -r)).norm() < 1e-9);
    CHECK(arc.length == Approx(r * 60.0 * kDeg));
    CHECK(arc.curvature() == Approx(-1.0 / r));
    CHECK(path.length() == Approx(2000.0 - 2.0 * d + r * 60.0 * kDeg));
  }
  SECTION("Radius 0 takes the minimum turn radius at the bank limit") {
    const TurnLimits limits{19.0, 45.0 * kDeg};
    const Path path = Path::Route({Wp(0, 0), Wp(500, 0), Wp(500, 500)}, false, limits);
    CHECK(path.segments()[1].radius == Approx(19.0 * 19.0 / kStandardGravity));
    CHECK(path.waypoints()[1].radius == Approx(19.0 * 19.0 / kStandardGravity));
  }
}

TEST_CASE("Position and course are continuous along routes and orbits (dense sampling)", "[guidance]") {
  const Path open = Path::Route({Wp(0, 0), Wp(600, 100, TurnKind::kFlyBy, 80), Wp(300, 700, TurnKind::kFlyBy, 50),
                                 Wp(900, 900, TurnKind::kFlyBy, 120), Wp(950, 100)},
                                false);
  CheckContinuity(open, 1.0 / 50.0);
  const Path closed = Path::Route({Wp(0, 0), Wp(800, 0), Wp(800, 600), Wp(0, 600)}, true, TurnLimits{19.0, 0.6});
  CheckContinuity(closed, 1.0 / closed.segments()[1].radius);
  // Closed: the end meets the start, PointAt is periodic.
  CHECK((closed.PointAt(closed.length()).position - closed.PointAt(0.0).position).norm() < 1e-9);
  CHECK((closed.PointAt(123.0 + 2.0 * closed.length()).position - closed.PointAt(123.0).position).norm() < 1e-8);
  CHECK((closed.PointAt(-10.0).position - closed.PointAt(closed.length() - 10.0).position).norm() < 1e-8);
  const Path orbit = Path::Orbit(Vec2(10, 20), 70.0, TurnDirection::kCounterClockwise);
  CheckContinuity(orbit, 1.0 / 70.0);
  CHECK(orbit.PointAt(0.0).course == Approx(-0.5 * kPi));
  CHECK(orbit.PointAt(1.0).curvature == Approx(-1.0 / 70.0));
  // Open: straight extensions before the start and past the end.
  const PathPoint before = open.PointAt(-50.0), after = open.PointAt(open.length() + 50.0);
  CHECK((before.position - (Vec2(0, 0) - 50.0 * CourseVector(CourseOf(Vec2(600, 100))))).norm() < 1e-9);
  CHECK((after.position - (Vec2(950, 100) + 50.0 * CourseVector(CourseOf(Vec2(50, -800))))).norm() < 1e-9);
  CHECK(after.curvature == 0.0);
}

TEST_CASE("Cross-track error is positive right of the path on legs, arcs and orbits", "[guidance]") {
  const Path path = Path::Route({Wp(0, 0), Wp(1000, 0, TurnKind::kFlyBy, 100), Wp(1000, 1000)}, false);
  PathTracker tracker(path);
  TrackPoint tp = tracker.Update(Vec2(200, 15));  // east of a northbound leg: right
  CHECK(tp.cross_track == Approx(15.0));
  CHECK(tp.s == Approx(200.0));
  CHECK(tp.course == Approx(0.0));
  tp = tracker.Update(Vec2(300, -7));
  CHECK(tp.cross_track == Approx(-7.0));
  // On the right-hand arc (centre (900, 100)): inside the turn is right.
  const Vec2 c(900, 100);
  const Vec2 u = CourseVector(-0.25 * kPi);
  tp = tracker.Update(c + 90.0 * u);
  REQUIRE(tp.kind == PathSegment::Kind::kArc);
  CHECK(tp.cross_track == Approx(10.0));
  CHECK(tp.s == Approx(900.0 + 0.25 * kPi * 100.0));
  CHECK(tp.curvature == Approx(0.01));
  CHECK((tp.centre - c).norm() < 1e-9);
  // A counter-clockwise orbit: outside is right.
  PathTracker orbit(Path::Orbit(Vec2(0, 0), 50.0, TurnDirection::kCounterClockwise));
  CHECK(orbit.Update(Vec2(60, 0)).cross_track == Approx(10.0));
  PathTracker cw(Path::Orbit(Vec2(0, 0), 50.0, TurnDirection::kClockwise));
  CHECK(cw.Update(Vec2(60, 0)).cross_track == Approx(-10.0));
}

TEST_CASE("Along a flown route s increases, the distance to go falls to 0 and the route completes", "[guidance]") {
  const Path path = Path::Route({Wp(0, 0), Wp(600, 100, TurnKind::kFlyBy, 80), Wp(300, 700, TurnKind::kFlyBy, 50),
                                 Wp(900, 900, TurnKind::kFlyBy, 120), Wp(950, 100)},
                                false);
  PathTracker tracker(path);
  double last_to_go = path.length() + 1.0, last_s = -1.0;
  // A wavy flight about the path: the point at s offset by e(s) (|e| < every radius) along the right normal.
  for (double s = 0.0; s <= path.length() + 30.0; s += 0.5) {
    const PathPoint p = path.PointAt(s);
    const double offset = 25.0 * std::sin(s / 97.0);
    const TrackPoint tp = tracker.Update(p.position + offset * RightNormal(p.course));
    INFO("s = " << s);
    REQUIRE(tp.distance_to_go <= last_to_go + 1e-9);
    REQUIRE(tp.s >= last_s - 1e-9);
    if (s < path.length()) {
      REQUIRE(tp.segment == path.SegmentAt(s));
      REQUIRE(tp.s == Approx(s).margin(1e-6));
      REQUIRE(tp.distance_to_go == Approx(path.length() - s).margin(1e-6));
      REQUIRE(tp.cross_track == Approx(offset).margin(1e-6));
      REQUIRE(WrapPi(tp.course - p.course) == Approx(0.0).margin(1e-9));
      REQUIRE(tp.curvature == p.curvature);
      REQUIRE_FALSE(tp.complete);
    }
    last_to_go = tp.distance_to_go;
    last_s = tp.s;
  }
  CHECK(tracker.last().complete);
  CHECK(tracker.last().distance_to_go == 0.0);
  CHECK(tracker.last().s == Approx(path.length()));
  // Preview: the path ahead of the last answer.
  CHECK((tracker.Preview(10.0).position - path.PointAt(path.length() + 10.0).position).norm() < 1e-9);
}

TEST_CASE("Fly-over switches at the finish line through the waypoint, or within the acceptance radius", "[guidance]") {
  const Path path = Path::Route({Wp(0, 0), Wp(1000, 0, TurnKind::kFlyOver), Wp(1000, 1000)}, false);
  REQUIRE(path.segments().size() == 2);
  CHECK(path.segments()[0].ends_at_waypoint);
  PathTracker plain(path);
  CHECK(plain.Update(Vec2(999.9, 30.0)).segment == 0);
  CHECK(plain.Update(Vec2(1000.1, 30.0)).segment == 1);  // crossed n = 1000
  PathTracker early(path, TrackerOptions{90.0});
  CHECK(early.Update(Vec2(900.0, 0.0)).segment == 0);
  const TrackPoint tp = early.Update(Vec2(915.0, -15.0));  // 86.3 m from the waypoint
  CHECK(tp.segment == 1);
  CHECK(tp.cross_track == Approx(85.0));  // south of an eastbound leg is right
  CHECK(tp.s == Approx(1000.0));          // behind the start of leg 1: clamped
  CHECK(tp.along == Approx(-15.0));
  CHECK((tp.closest - Vec2(1000.0, 0.0)).norm() < 1e-12);
}

TEST_CASE("A closed route wraps round: laps counted, s restarts, periodic preview", "[guidance]") {
  const Path path = Path::Route({Wp(0, 0), Wp(800, 0), Wp(800, 600), Wp(0, 600)}, true, TurnLimits{19.0, 0.6});
  // s = 0 where leg 0 leaves the arc at waypoint 0; the arc at waypoint 0 is the last segment.
  CHECK(path.segments().front().from_waypoint == 0);
  CHECK(path.segments().back().kind == PathSegment::Kind::kArc);
  CHECK(path.segments().back().to_waypoint == 0);
  PathTracker tracker(path);
  int wraps = 0;
  double last_s = 0.0;
  for (double s = 0.0; s <= 2.5 * path.length(); s += 1.0) {
    const PathPoint p = path.PointAt(s);
    const TrackPoint tp = tracker.Update(p.position - 5.0 * RightNormal(p.course));
    const double lap_s = std::fmod(s, path.length());
    INFO("s = " << s);
    REQUIRE(tp.lap == static_cast<int>(s / path.length()));
    if (tp.s < last_s) ++wraps;
    if (lap_s > 1.0 && path.length() - lap_s > 1.0) REQUIRE(tp.s == Approx(lap_s).margin(1e-6));
    REQUIRE_FALSE(tp.complete);
    last_s = tp.s;
  }
  CHECK(wraps == 2);
  CHECK(tracker.last().lap == 2);
}

TEST_CASE("On a self-crossing figure-eight the tracker follows progress and never jumps legs", "[guidance]") {
  // Bow tie: the diagonals 0 -> 1 and 2 -> 3 cross at (500, 500).
  const Path path = Path::Route({Wp(0, 0), Wp(1000, 1000), Wp(1000, 0), Wp(0, 1000)}, true, TurnLimits{19.0, 0.6});
  PathTracker tracker(path);
  int global_would_jump = 0;
  for (double s = 0.0; s <= 2.0 * path.length() + 1.0; s += 0.5) {
    const PathPoint p = path.PointAt(s);
    const Vec2 q = p.position + 3.0 * std::sin(s / 40.0) * RightNormal(p.course);
    const TrackPoint tp = tracker.Update(q);
    const double lap_s = std::fmod(s, path.length());
    const int true_segment = path.SegmentAt(lap_s);
    INFO("s = " << s);
    const double from_start = lap_s - path.segments()[true_segment].s_start;
    const double to_end = path.segments()[true_segment].length - from_start;
    if (from_start > 0.5 && to_end > 0.5) {
      REQUIRE(tp.segment == true_segment);
      REQUIRE(tp.s == Approx(lap_s).margin(1e-6));
    }
    if (path.NearestSegment(q) != true_segment && from_start > 0.5 && to_end > 0.5) ++global_would_jump;
  }
  // The crossing is exercised: a nearest-segment search picks the other diagonal there.
  CHECK(global_would_jump > 0);
  CHECK(tracker.last().lap == 2);
}

TEST_CASE("An orbit: s from the north point, laps counted, never complete", "[guidance]") {
  const Path orbit = Path::Orbit(Vec2(100, 100), 80.0, TurnDirection::kClockwise, TurnLimits{19.0, 45.0 * kDeg});
  CHECK(orbit.closed());
  CHECK(orbit.length() == Approx(2.0 * kPi * 80.0));
  PathTracker tracker(orbit);
  for (int k = 0; k <= 3 * 360; ++k) {
    const double bearing = (k + 0.5) * kDeg;  // clockwise round the centre
    const TrackPoint tp = tracker.Update(Vec2(100, 100) + 85.0 * CourseVector(bearing));
    REQUIRE(tp.lap == k / 360);
    REQUIRE(tp.s == Approx(80.0 * std::fmod(bearing, 2.0 * kPi)).margin(1e-6));
    REQUIRE(tp.cross_track == Approx(-5.0));
    REQUIRE(tp.course == Approx(WrapPi(bearing + 0.5 * kPi)).margin(1e-9));
    REQUIRE_FALSE(tp.complete);
  }
}

TEST_CASE("Route validation names the waypoint: errors and warnings", "[guidance]") {
  const TurnLimits limits{19.0, 45.0 * kDeg};  // R_min = 36.81 m
  CHECK_THROWS_WITH(Path::Route({Wp(0, 0)}, false), "a route needs at least 2 waypoints (got 1)");
  CHECK_THROWS_WITH(Path::Route({Wp(0, 0), Wp(100, 0)}, true), "a closed route needs at least 3 waypoints (got 2)");
  auto f = RouteFailure({Wp(0, 0), Wp(100, 0), Wp(100, 0), Wp(200, 0)}, false);
  CHECK(f.first == 2);
  CHECK_THAT(f.second, Contains("waypoint 2: coincides with waypoint 1"));
  f = RouteFailure({Wp(0, 0), Wp(100, 0), Wp(100, 100), Wp(0, 0)}, true);  // the closing leg 3 -> 0
  CHECK(f.first == 0);
  CHECK_THAT(f.second, Contains("waypoint 0: coincides with waypoint 3"));
  f = RouteFailure({Wp(0, 0), Wp(100, 0, TurnKind::kFlyBy, 50), Wp(0, 0)}, false);
  CHECK(f.first == 1);
  CHECK_THAT(f.second, Contains("waypoint 1: the route reverses here (turn of 180 deg): no fly-by arc"));
  f = RouteFailure({Wp(0, 0), Wp(500, 0, TurnKind::kFlyBy, 30), Wp(500, 500)}, false, limits);
  CHECK(f.first == 1);
  CHECK_THAT(f.second, Contains("waypoint 1: the fly-by radius 30 m is below the minimum turn radius 36.8118 m at the "
                                "bank limit (45 deg at 19 m/s)"));
  f = RouteFailure({Wp(0, 0), Wp(500, 0), Wp(500, 500)}, false);
  CHECK(f.first == 1);
  CHECK_THAT(f.second, Contains("waypoint 1: a fly-by needs a radius, or the airspeed and the bank limit"));
  f = RouteFailure({Wp(0, 0), Wp(100, 0, TurnKind::kFlyBy, 150), Wp(100, 500)}, false);  // d = 150 > 100
  CHECK(f.first == 1);
  CHECK_THAT(f.second, Contains("waypoint 1: the fly-by arc does not fit in leg 0 -> 1 (100 m): its tangent point "
                                "needs 150 m of it"));
  f = RouteFailure({Wp(0, 0), Wp(500, 0, TurnKind::kFlyBy, 100), Wp(500, 150, TurnKind::kFlyBy, 100), Wp(0, 150)},
                   false);
  CHECK(f.first == 2);
  CHECK_THAT(f.second, Contains("waypoint 2: the fly-by arcs at waypoints 1 and 2 do not fit in leg 1 -> 2 (150 m): "
                                "their tangent points need 100 + 100 m of it"));
  f = RouteFailure({Wp(0, 0), Wp(100, 0, TurnKind::kFlyBy, -5), Wp(100, 100)}, false);
  CHECK(f.first == 1);
  f = RouteFailure({Wp(0, 0), Wp(std::nan(""), 0), Wp(100, 100)}, false);
  CHECK(f.first == 1);
  // Arcs that exactly fill a leg are fine (no straight piece between them).
  const Path tight =
      Path::Route({Wp(0, 0), Wp(500, 0, TurnKind::kFlyBy, 75), Wp(500, 150, TurnKind::kFlyBy, 75), Wp(0, 150)}, false);
  CHECK(tight.segments().size() == 4);  // line, arc, arc, line
  // Warning: a fly-over at a reversing waypoint.
  std::vector<PathWarning> warnings;
  const Path reverse =
      Path::Route({Wp(0, 0), Wp(100, 0, TurnKind::kFlyOver), Wp(0, 0), Wp(0, 100)}, false, limits, &warnings);
  REQUIRE(warnings.size() == 1);
  CHECK(warnings[0].waypoint == 1);
  CHECK_THAT(warnings[0].message, Contains("waypoint 1: the route reverses here"));
  const double r_min = 19.0 * 19.0 / kStandardGravity;
  CHECK(reverse.length() == Approx(300.0 - 2.0 * r_min + 0.5 * kPi * r_min));
  // Turn limits themselves.
  CHECK_THROWS_WITH(Path::Route({Wp(0, 0), Wp(500, 0), Wp(500, 500)}, false, TurnLimits{19.0, 0.0}),
                    Contains("the bank limit must be within (0, pi/2) rad (got 0)"));
  CHECK_THROWS_AS(Path::Route({Wp(0, 0), Wp(500, 0), Wp(500, 500)}, false, TurnLimits{-19.0, 0.5}), InvalidArgument);
  // Orbits.
  CHECK_THROWS_WITH(Path::Orbit(Vec2(0, 0), 30.0, TurnDirection::kClockwise, limits),
                    Contains("the orbit radius 30 m is below the minimum turn radius 36.8118 m"));
  CHECK_THROWS_AS(Path::Orbit(Vec2(0, 0), 0.0, TurnDirection::kClockwise), InvalidArgument);
}
