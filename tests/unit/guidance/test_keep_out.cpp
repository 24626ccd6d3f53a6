// Keep-out regions, intruders, the closest point of approach and the pass-side rule
// (guidance/keep_out.hpp) against brute force: signed distances from a densely sampled boundary on a
// grid of points, supporting half-planes against every boundary sample, CPA against a time scan.
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "core/error.hpp"
#include "guidance/keep_out.hpp"

using namespace uavmpc;
using namespace uavmpc::guidance;
using Catch::Matchers::Contains;

namespace {

/// The boundary of the region, sampled every `spacing` metres (vertices included), built from the
/// geometry here: a circle of radius R + m; a polygon's edges pushed out by m along their outward
/// normals (the side away from the vertex mean) joined by arcs of radius m about each vertex.
std::vector<Vec2> SampleBoundary(const KeepOutRegion& region, const std::vector<Vec2>& given, double spacing) {
  std::vector<Vec2> samples;
  const double m = region.margin();
  if (region.kind() == KeepOutRegion::Kind::kDisc) {
    const double r = region.radius() + m;
    const int count = static_cast<int>(2.0 * kPi * r / spacing) + 1;
    for (int i = 0; i < count; ++i) samples.push_back(region.centre() + r * CourseVector(2.0 * kPi * i / count));
    return samples;
  }
  const int n = static_cast<int>(given.size());
  Vec2 mean = Vec2::Zero();
  for (const Vec2& v : given) mean += v / n;
  std::vector<Vec2> normal(n);
  for (int i = 0; i < n; ++i) {
    const Vec2 d = (given[(i + 1) % n] - given[i]).normalized();
    normal[i] = Vec2(-d.y(), d.x());
    if (normal[i].dot(given[i] - mean) < 0.0) normal[i] = -normal[i];
  }
  for (int i = 0; i < n; ++i) {
    const Vec2 a = given[i] + m * normal[i], b = given[(i + 1) % n] + m * normal[i];
    const int count = static_cast<int>((b - a).norm() / spacing) + 1;
    for (int k = 0; k <= count; ++k) samples.push_back(a + (b - a) * (static_cast<double>(k) / count));
    if (m > 0.0) {  // the rounded corner at vertex i + 1, from normal i to normal i + 1
      const double from = CourseOf(normal[i]);
      const double turn = WrapPi(CourseOf(normal[(i + 1) % n]) - from);
      const int arc_count = static_cast<int>(std::abs(turn) * m / spacing) + 1;
      for (int k = 0; k <= arc_count; ++k) {
        samples.push_back(given[(i + 1) % n] + m * CourseVector(from + turn * k / arc_count));
      }
    }
  }
  return samples;
}

/// Ray-casting point-in-polygon test (independent of the library's half-plane test).
bool InsidePolygon(const Vec2& p, const std::vector<Vec2>& v) {
  bool inside = false;
  for (std::size_t i = 0, j = v.size() - 1; i < v.size(); j = i++) {
    if ((v[i].y() > p.y()) != (v[j].y() > p.y()) &&
        p.x() < (v[j].x() - v[i].x()) * (p.y() - v[i].y()) / (v[j].y() - v[i].y()) + v[i].x()) {
      inside = !inside;
    }
  }
  return inside;
}

double Nearest(const Vec2& p, const std::vector<Vec2>& samples) {
  double best = std::numeric_limits<double>::infinity();
  for (const Vec2& q : samples) best = std::min(best, (p - q).norm());
  return best;
}

struct Shape {
  const char* name;
  std::vector<Vec2> vertices;  // empty: the disc
  double margin;
};

KeepOutRegion Make(const Shape& shape) {
  return shape.vertices.empty() ? KeepOutRegion::Disc(Vec2(40, -30), 25.0, shape.margin)
                                : KeepOutRegion::Polygon(shape.vertices, shape.margin);
}

const std::vector<Shape>& Shapes() {
  static const std::vector<Shape> shapes = {
      {"disc", {}, 0.0},
      {"disc + 7.5 m margin", {}, 7.5},
      {"triangle (counter-clockwise)", {Vec2(0, 0), Vec2(0, 60), Vec2(50, 20)}, 0.0},
      {"pentagon (clockwise) + 7.5 m margin",
       {Vec2(0, 0), Vec2(40, -10), Vec2(70, 20), Vec2(50, 60), Vec2(5, 45)},
       7.5},
      {"pentagon (counter-clockwise) + 3 m margin",
       {Vec2(5, 45), Vec2(50, 60), Vec2(70, 20), Vec2(40, -10), Vec2(0, 0)},
       3.0},
  };
  return shapes;
}
}  // namespace

TEST_CASE("Keep-out signed distance equals a brute-force distance to the sampled boundary on a grid", "[guidance]") {
  const double spacing = 0.05;
  for (const Shape& shape : Shapes()) {
    const KeepOutRegion region = Make(shape);
    const std::vector<Vec2> boundary = SampleBoundary(region, shape.vertices, spacing);
    const std::vector<Vec2> bare =
        shape.vertices.empty() ? std::vector<Vec2>{}
                               : SampleBoundary(KeepOutRegion::Polygon(shape.vertices), shape.vertices, spacing);
    double worst = 0.0;
    int inside = 0;
    for (int i = 0; i <= 40; ++i) {
      for (int j = 0; j <= 40; ++j) {
        const Vec2 p(-25.0 + 2.5 * i, -45.0 + 2.75 * j);
        bool in;
        if (region.kind() == KeepOutRegion::Kind::kDisc) {
          in = (p - region.centre()).norm() < region.radius() + region.margin();
        } else {  // in the polygon, or within the margin of its (sampled) edges
          in = InsidePolygon(p, shape.vertices) || Nearest(p, bare) < region.margin();
        }
        const double brute = (in ? -1.0 : 1.0) * Nearest(p, boundary);
        inside += in ? 1 : 0;
        worst = std::max(worst, std::abs(region.SignedDistance(p) - brute));
      }
    }
    INFO(shape.name << ": " << inside << " grid points inside, worst difference " << worst << " m");
    CHECK(inside > 20);
    CHECK(worst < 0.5 * spacing);
  }
}

TEST_CASE("The supporting half-plane excludes the region, touches it and measures the signed distance", "[guidance]") {
  for (const Shape& shape : Shapes()) {
    const KeepOutRegion region = Make(shape);
    const std::vector<Vec2> boundary = SampleBoundary(region, shape.vertices, 0.05);
    double worst_excess = -1.0, worst_gap = 0.0, worst_distance = 0.0;
    for (int i = 0; i <= 30; ++i) {
      for (int j = 0; j <= 30; ++j) {
        const Vec2 p_bar(-40.0 + 4.0 * i, -60.0 + 4.5 * j);
        const HalfPlane h = region.SupportingHalfPlane(p_bar);
        REQUIRE(h.normal.norm() == Approx(1.0));
        double support = -std::numeric_limits<double>::infinity();
        for (const Vec2& q : boundary) support = std::max(support, h.normal.dot(q));
        worst_excess = std::max(worst_excess, support - h.offset);  // > 0: a region point on the allowed side
        worst_gap = std::max(worst_gap, h.offset - support);        // > 0: the line does not touch
        // The half-plane's signed distance at p_bar is the region's: p_bar allowed iff outside.
        worst_distance = std::max(worst_distance, std::abs(h.Distance(p_bar) - region.SignedDistance(p_bar)));
        REQUIRE(h.Contains(p_bar) == (region.SignedDistance(p_bar) >= 0.0));
      }
    }
    INFO(shape.name << ": excess " << worst_excess << ", gap " << worst_gap << ", distance " << worst_distance);
    CHECK(worst_excess < 1e-9);  // every boundary sample (hence the convex region) in n'p <= b
    CHECK(worst_gap < 1e-3);     // and the line touches the region (to the sampling of the rounded corners)
    CHECK(worst_distance < 1e-9);
  }
  // Deterministic answers inside: the disc's centre gives north, a polygon the nearest edge.
  const HalfPlane centre = KeepOutRegion::Disc(Vec2(1, 2), 5.0).SupportingHalfPlane(Vec2(1, 2));
  CHECK((centre.normal - Vec2(1, 0)).norm() == 0.0);
  CHECK(centre.offset == Approx(6.0));
  const KeepOutRegion square = KeepOutRegion::Polygon({Vec2(0, 0), Vec2(10, 0), Vec2(10, 10), Vec2(0, 10)});
  const HalfPlane near_east = square.SupportingHalfPlane(Vec2(5, 9));
  CHECK((near_east.normal - Vec2(0, 1)).norm() < 1e-12);
  CHECK(near_east.offset == Approx(10.0));
  // The exact centre of the square: four edges tie, the lowest edge index (of the stored, clockwise order) wins.
  const HalfPlane tie = square.SupportingHalfPlane(Vec2(5, 5));
  CHECK((tie.normal - Vec2(0, -1)).norm() < 1e-12);  // edge 0: (0,0) -> (10,0), the west side
  // A vertex region: the normal points from the vertex to the point.
  const HalfPlane corner = square.SupportingHalfPlane(Vec2(13, 14));
  CHECK((corner.normal - Vec2(0.6, 0.8)).norm() < 1e-12);
  CHECK(corner.offset == Approx(0.6 * 10 + 0.8 * 10));
}

TEST_CASE("Polygon validation: vertex count, coincident, collinear, non-convex, self-crossing, and the orientation",
          "[guidance]") {
  CHECK_THROWS_WITH(KeepOutRegion::Polygon({Vec2(0, 0), Vec2(1, 0)}),
                    "keep-out polygon: at least 3 vertices are needed (got 2)");
  CHECK_THROWS_WITH(KeepOutRegion::Polygon({Vec2(0, 0), Vec2(10, 0), Vec2(10, 0), Vec2(0, 10)}),
                    "keep-out polygon: vertex 2: coincides with vertex 1 (distance 0 m)");
  CHECK_THROWS_WITH(KeepOutRegion::Polygon({Vec2(0, 0), Vec2(5, 0), Vec2(10, 0), Vec2(10, 10)}),
                    Contains("vertex 1: collinear with its neighbours"));
  CHECK_THROWS_WITH(KeepOutRegion::Polygon({Vec2(0, 0), Vec2(10, 0), Vec2(3, 3), Vec2(0, 10)}),
                    "keep-out polygon: vertex 2: the polygon is not convex there");
  std::vector<Vec2> star;  // a pentagram: every turn the same way, twice round
  for (int k = 0; k < 5; ++k) star.push_back(10.0 * CourseVector(k * 4.0 * kPi / 5.0));
  CHECK_THROWS_WITH(KeepOutRegion::Polygon(star), Contains("winds 2 times round"));
  CHECK_THROWS_AS(KeepOutRegion::Polygon({Vec2(0, 0), Vec2(1, 0), Vec2(0, 1)}, -1.0), InvalidArgument);
  CHECK_THROWS_AS(KeepOutRegion::Disc(Vec2(0, 0), 0.0), InvalidArgument);
  CHECK_NOTHROW(KeepOutRegion::Disc(Vec2(0, 0), 0.0, 5.0));
  // Orientation: stored clockwise on the map (positive signed area in (n, e)), whatever was given.
  for (const bool reversed : {false, true}) {
    std::vector<Vec2> v = {Vec2(0, 0), Vec2(30, 0), Vec2(30, 60), Vec2(0, 60)};  // north, east, south: clockwise
    if (reversed) std::reverse(v.begin(), v.end());
    const KeepOutRegion r = KeepOutRegion::Polygon(v);
    double area2 = 0.0;
    for (std::size_t i = 0; i < r.vertices().size(); ++i) {
      area2 += Cross(r.vertices()[i], r.vertices()[(i + 1) % r.vertices().size()]);
    }
    CHECK(area2 == Approx(2.0 * 1800.0));
    CHECK((r.centre() - Vec2(15, 30)).norm() < 1e-12);
    CHECK(r.SignedDistance(Vec2(15, 30)) == Approx(-15.0));
  }
  const KeepOutRegion triangle = KeepOutRegion::Polygon({Vec2(0, 0), Vec2(0, 6), Vec2(9, 0)});
  CHECK((triangle.centre() - Vec2(3, 2)).norm() < 1e-12);
}

TEST_CASE("Intruders: constant-velocity and scripted tracks, predictions over a horizon", "[guidance]") {
  const Intruder straight = Intruder::ConstantVelocity(Vec2(1000, 0), Vec2(-50, 10), 2.0, 150.0);
  CHECK((straight.PositionAt(12.0) - Vec2(500, 100)).norm() < 1e-12);
  CHECK((straight.VelocityAt(-100.0) - Vec2(-50, 10)).norm() == 0.0);
  Eigen::Matrix2Xd horizon(2, 4);
  straight.Predict(2.0, 0.5, horizon);
  for (int j = 0; j < 4; ++j) CHECK((horizon.col(j) - (Vec2(1000, 0) + 0.5 * (j + 1) * Vec2(-50, 10))).norm() < 1e-12);
  const KeepOutRegion zone = straight.ZoneAt(12.0, 10.0);
  CHECK(zone.SignedDistance(Vec2(500, 100)) == Approx(-160.0));

  const Intruder scripted = Intruder::Scripted({0.0, 10.0, 30.0}, {Vec2(0, 0), Vec2(100, 0), Vec2(100, 200)});
  CHECK((scripted.PositionAt(-5.0) - Vec2(0, 0)).norm() == 0.0);  // held before the start
  CHECK((scripted.PositionAt(5.0) - Vec2(50, 0)).norm() < 1e-12);
  CHECK((scripted.PositionAt(20.0) - Vec2(100, 100)).norm() < 1e-12);
  CHECK((scripted.PositionAt(99.0) - Vec2(100, 200)).norm() == 0.0);  // held after the end
  CHECK((scripted.VelocityAt(5.0) - Vec2(10, 0)).norm() < 1e-12);
  CHECK((scripted.VelocityAt(10.0) - Vec2(0, 10)).norm() < 1e-12);  // at a knot: the later piece
  CHECK(scripted.VelocityAt(30.0).norm() == 0.0);
  CHECK(scripted.VelocityAt(-1.0).norm() == 0.0);
  Eigen::Matrix2Xd ahead(2, 3);
  scripted.Predict(8.0, 1.0, ahead);  // 9, 10, 11 s
  CHECK((ahead.col(0) - Vec2(90, 0)).norm() < 1e-12);
  CHECK((ahead.col(1) - Vec2(100, 0)).norm() < 1e-12);
  CHECK((ahead.col(2) - Vec2(100, 10)).norm() < 1e-12);
  PredictConstantVelocity(Vec2(1, 2), Vec2(3, -4), 0.1, ahead);
  CHECK((ahead.col(2) - Vec2(1.9, 0.8)).norm() < 1e-12);

  CHECK_THROWS_WITH(Intruder::Scripted({0.0, 5.0, 5.0}, {Vec2(0, 0), Vec2(1, 0), Vec2(2, 0)}),
                    Contains("the times of the scripted intruder track must increase (point 2: 5 after 5)"));
  CHECK_THROWS_AS(Intruder::Scripted({0.0, 1.0}, {Vec2(0, 0)}), InvalidArgument);
  CHECK_THROWS_AS(Intruder::Scripted({}, {}), InvalidArgument);
}

TEST_CASE("The closest point of approach matches a brute-force time scan", "[guidance]") {
  std::mt19937 rng(20240611);
  std::uniform_real_distribution<double> pos(-2000.0, 2000.0), vel(-60.0, 60.0);
  const double step = 0.01, horizon = 400.0;
  int future = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const Vec2 p1(pos(rng), pos(rng)), v1(vel(rng), vel(rng)), p2(pos(rng), pos(rng)), v2(vel(rng), vel(rng));
    const ClosestApproach cpa = ClosestPointOfApproach(p1, v1, p2, v2);
    double best_t = 0.0, best_d = std::numeric_limits<double>::infinity();
    for (double t = 0.0; t <= horizon; t += step) {
      const double d = ((p2 + t * v2) - (p1 + t * v1)).norm();
      if (d < best_d) {
        best_d = d;
        best_t = t;
      }
    }
    if (cpa.time > horizon) continue;
    future += cpa.time > 0.0 ? 1 : 0;
    INFO("trial " << trial << ": CPA " << cpa.time << " s, " << cpa.distance << " m; scan " << best_t << " s, "
                  << best_d << " m");
    // d(t)^2 = d*^2 + |w|^2 (t - t*)^2: the scan's best sample is within half a step of t*.
    const double w = (v2 - v1).norm();
    CHECK(cpa.distance <= best_d + 1e-9);
    CHECK(best_d * best_d - cpa.distance * cpa.distance <= std::pow(0.5 * step * w, 2) + 1e-6);
    CHECK(std::abs(best_t - cpa.time) <= 0.5 * step + 1e-9);
  }
  CHECK(future > 10);
  // Parallel tracks: no relative motion, CPA now. Separating tracks: CPA now.
  const ClosestApproach parallel = ClosestPointOfApproach(Vec2(0, 0), Vec2(20, 0), Vec2(0, 300), Vec2(20, 0));
  CHECK(parallel.time == 0.0);
  CHECK(parallel.distance == Approx(300.0));
  const ClosestApproach apart = ClosestPointOfApproach(Vec2(0, 0), Vec2(-20, 0), Vec2(100, 0), Vec2(20, 0));
  CHECK(apart.time == 0.0);
  CHECK(apart.distance == Approx(100.0));
  // Head-on: 2 km apart closing at 60 m/s with a 50 m lateral offset.
  const ClosestApproach head_on = ClosestPointOfApproach(Vec2(0, 0), Vec2(20, 0), Vec2(2000, 50), Vec2(-40, 0));
  CHECK(head_on.time == Approx(2000.0 / 60.0));
  CHECK(head_on.distance == Approx(50.0));
}

TEST_CASE("Pass side: away from the region's centre, right when the centre is on the path", "[guidance]") {
  CHECK(PassSideForOffset(5.0) == PassSide::kLeft);
  CHECK(PassSideForOffset(-5.0) == PassSide::kRight);
  CHECK(PassSideForOffset(0.0) == PassSide::kRight);
  CHECK(PassSideForOffset(1e-9) == PassSide::kRight);  // within the tolerance: on the path
  const Path north = Path::Route({{Vec2(0, 0)}, {Vec2(2000, 0)}}, false);
  CHECK(PassSideFor(north, KeepOutRegion::Disc(Vec2(800, 40), 60.0)) == PassSide::kLeft);    // mast to the east
  CHECK(PassSideFor(north, KeepOutRegion::Disc(Vec2(800, -40), 60.0)) == PassSide::kRight);  // mast to the west
  CHECK(PassSideFor(north, KeepOutRegion::Disc(Vec2(800, 0), 60.0)) == PassSide::kRight);    // on the path
  CHECK(PassSideFor(north, KeepOutRegion::Polygon({Vec2(500, 10), Vec2(700, 10), Vec2(700, 200), Vec2(500, 200)})) ==
        PassSide::kLeft);
  // On a right-hand fly-by arc the inside of the turn is the right: a region there is passed on the left.
  const Path turn = Path::Route({{Vec2(0, 0)}, {Vec2(1000, 0), TurnKind::kFlyBy, 200.0}, {Vec2(1000, 1000)}}, false);
  CHECK(PassSideFor(turn, KeepOutRegion::Disc(Vec2(900, 100), 20.0)) == PassSide::kLeft);
  CHECK(PassSideFor(turn, KeepOutRegion::Disc(Vec2(1000, 0), 20.0)) == PassSide::kRight);
}
