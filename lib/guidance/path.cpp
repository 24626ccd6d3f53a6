#include "guidance/path.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "core/text.hpp"

namespace uavmpc::guidance {

namespace {

constexpr double kCoincident = 1e-6;         // [m] consecutive waypoints closer than this coincide
constexpr double kReversing = 1e-6;          // [rad] |Δ| > π − this: the route reverses
constexpr double kStraight = 1e-9;           // [rad] |Δ| ≤ this: no turn, no arc
constexpr double kMinimumLine = 1e-9;        // [m] shorter straight pieces are dropped
constexpr double kRelativeTolerance = 1e-9;  // radius and fit checks

std::string Num(double value) { return MessageNumber(value); }
double Deg(double rad) { return rad * 180.0 / kPi; }

bool IsFullCircle(const PathSegment& seg) {
  return seg.kind == PathSegment::Kind::kArc && std::abs(seg.sweep) >= 2.0 * kPi - 1e-12;
}

/// Point, course and curvature of a segment at the local along-track position u (not clamped).
PathPoint SegmentPoint(const PathSegment& seg, double u) {
  PathPoint point;
  if (seg.kind == PathSegment::Kind::kLine) {
    point.position = seg.start + u * CourseVector(seg.course);
    point.course = seg.course;
    point.curvature = 0.0;
    return point;
  }
  const double sign = seg.sweep > 0.0 ? 1.0 : -1.0;
  const double bearing = seg.start_bearing + sign * u / seg.radius;
  point.position = seg.centre + seg.radius * CourseVector(bearing);
  point.course = WrapPi(bearing + sign * 0.5 * kPi);
  point.curvature = sign / seg.radius;
  return point;
}

void CheckLimits(const TurnLimits& limits) {
  if (limits.airspeed == 0.0) return;
  UAVMPC_DEMAND(limits.airspeed > 0.0 && std::isfinite(limits.airspeed),
                "the airspeed of the turn limits must be positive (got " + Num(limits.airspeed) + ")");
  UAVMPC_DEMAND(limits.max_bank > 0.0 && limits.max_bank < 0.5 * kPi,
                "the bank limit must be within (0, pi/2) rad (got " + Num(limits.max_bank) + ")");
  UAVMPC_DEMAND(limits.gravity > 0.0, "gravity must be positive (got " + Num(limits.gravity) + ")");
}

double MinimumRadius(const TurnLimits& limits) {
  return limits.airspeed == 0.0 ? 0.0 : MinimumTurnRadius(limits.airspeed, limits.max_bank, limits.gravity);
}

}  // namespace

Path Path::Route(const std::vector<Waypoint>& waypoints, bool closed, const TurnLimits& limits,
                 std::vector<PathWarning>* warnings) {
  const int n = static_cast<int>(waypoints.size());
  if (n < 2) throw InvalidArgument("a route needs at least 2 waypoints (got " + std::to_string(n) + ")");
  if (closed && n < 3) {
    throw InvalidArgument("a closed route needs at least 3 waypoints (got " + std::to_string(n) + ")");
  }
  CheckLimits(limits);
  const double r_min = MinimumRadius(limits);
  for (int j = 0; j < n; ++j) {
    if (!waypoints[j].position.allFinite()) throw RouteError(j, "the position is not finite");
    if (waypoints[j].radius < 0.0 || !std::isfinite(waypoints[j].radius)) {
      throw RouteError(j, "the fly-by radius must be positive, or 0 for the minimum turn radius (got " +
                              Num(waypoints[j].radius) + ")");
    }
  }

  // Legs i: waypoint i → i+1 (closed: n legs, the last back to waypoint 0).
  const int legs = closed ? n : n - 1;
  std::vector<double> leg_course(legs), leg_length(legs);
  for (int i = 0; i < legs; ++i) {
    const int b = (i + 1) % n;
    const Vec2 d = waypoints[b].position - waypoints[i].position;
    leg_length[i] = d.norm();
    if (leg_length[i] < kCoincident) {
      throw RouteError(b, "coincides with waypoint " + std::to_string(i) + " (distance " + Num(leg_length[i]) +
                              " m): the leg between them has no direction");
    }
    leg_course[i] = CourseOf(d);
  }

  // Turns: Δ_j, the radius and the tangent distance d_j = R tan(|Δ_j|/2) of each fly-by.
  Path path;
  path.closed_ = closed;
  path.waypoints_ = waypoints;
  std::vector<double> turn(n, 0.0), tangent(n, 0.0);
  for (int j = 0; j < n; ++j) {
    const bool interior = closed || (j > 0 && j < n - 1);
    if (!interior) continue;
    const int in = (j - 1 + legs) % legs, out = j % legs;
    turn[j] = WrapPi(leg_course[out] - leg_course[in]);
    const bool reversing = std::abs(turn[j]) > kPi - kReversing;
    Waypoint& wp = path.waypoints_[j];
    if (wp.turn == TurnKind::kFlyOver) {
      if (reversing && warnings != nullptr) {
        warnings->push_back({j, "waypoint " + std::to_string(j) +
                                    ": the route reverses here (turn of 180 deg); the aircraft flies a U-turn over "
                                    "the waypoint and overshoots the return leg by about two turn radii"});
      }
      continue;
    }
    if (reversing) {
      throw RouteError(j, "the route reverses here (turn of " + Num(Deg(std::abs(turn[j]))) +
                              " deg): no fly-by arc is tangent to both legs; fly over it or add a waypoint");
    }
    if (wp.radius == 0.0) {
      if (r_min == 0.0) {
        throw RouteError(j, "a fly-by needs a radius, or the airspeed and the bank limit for the minimum turn radius");
      }
      wp.radius = r_min;
    } else if (wp.radius < r_min * (1.0 - kRelativeTolerance)) {
      throw RouteError(j, "the fly-by radius " + Num(wp.radius) + " m is below the minimum turn radius " + Num(r_min) +
                              " m at the bank limit (" + Num(Deg(limits.max_bank)) + " deg at " + Num(limits.airspeed) +
                              " m/s)");
    }
    if (std::abs(turn[j]) > kStraight) tangent[j] = wp.radius * std::tan(0.5 * std::abs(turn[j]));
  }

  // Every leg must hold the tangent points of the arcs at both its ends.
  for (int i = 0; i < legs; ++i) {
    const int b = (i + 1) % n;
    const double need = tangent[i] + tangent[b];
    if (need <= leg_length[i] * (1.0 + kRelativeTolerance)) continue;
    const std::string leg = "leg " + std::to_string(i) + " -> " + std::to_string(b) + " (" + Num(leg_length[i]) + " m)";
    if (tangent[i] > 0.0 && tangent[b] > 0.0) {
      throw RouteError(b, "the fly-by arcs at waypoints " + std::to_string(i) + " and " + std::to_string(b) +
                              " do not fit in " + leg + ": their tangent points need " + Num(tangent[i]) + " + " +
                              Num(tangent[b]) + " m of it");
    }
    const int j = tangent[b] > 0.0 ? b : i;
    throw RouteError(
        j, "the fly-by arc does not fit in " + leg + ": its tangent point needs " + Num(tangent[j]) + " m of it");
  }

  // Segments: leg i's straight part, then the arc at its end waypoint (if any).
  for (int i = 0; i < legs; ++i) {
    const int b = (i + 1) % n;
    const Vec2 t = CourseVector(leg_course[i]);
    const double line = leg_length[i] - tangent[i] - tangent[b];
    if (line > kMinimumLine) {
      PathSegment seg;
      seg.kind = PathSegment::Kind::kLine;
      seg.start = waypoints[i].position + tangent[i] * t;
      seg.end = waypoints[b].position - tangent[b] * t;
      seg.course = leg_course[i];
      seg.length = line;
      seg.from_waypoint = i;
      seg.to_waypoint = b;
      seg.ends_at_waypoint = tangent[b] == 0.0;
      path.segments_.push_back(seg);
    }
    if (tangent[b] > 0.0) {
      const double r = path.waypoints_[b].radius;
      const double sign = turn[b] > 0.0 ? 1.0 : -1.0;
      PathSegment arc;
      arc.kind = PathSegment::Kind::kArc;
      arc.start = waypoints[b].position - tangent[b] * t;
      arc.end = waypoints[b].position + tangent[b] * CourseVector(leg_course[b % legs]);
      arc.course = leg_course[i];
      arc.centre = arc.start + sign * r * RightNormal(leg_course[i]);
      arc.radius = r;
      arc.start_bearing = CourseOf(arc.start - arc.centre);
      arc.sweep = turn[b];
      arc.length = r * std::abs(turn[b]);
      arc.from_waypoint = arc.to_waypoint = b;
      path.segments_.push_back(arc);
    }
  }
  path.Finish();
  return path;
}

Path Path::Orbit(const Vec2& centre, double radius, TurnDirection direction, const TurnLimits& limits) {
  UAVMPC_DEMAND(centre.allFinite(), "the orbit centre is not finite");
  UAVMPC_DEMAND(radius > 0.0 && std::isfinite(radius), "the orbit radius must be positive (got " + Num(radius) + ")");
  CheckLimits(limits);
  const double r_min = MinimumRadius(limits);
  UAVMPC_DEMAND(radius >= r_min * (1.0 - kRelativeTolerance),
                "the orbit radius " + Num(radius) + " m is below the minimum turn radius " + Num(r_min) +
                    " m at the bank limit (" + Num(Deg(limits.max_bank)) + " deg at " + Num(limits.airspeed) + " m/s)");
  const double sign = direction == TurnDirection::kClockwise ? 1.0 : -1.0;
  PathSegment arc;
  arc.kind = PathSegment::Kind::kArc;
  arc.centre = centre;
  arc.radius = radius;
  arc.start_bearing = 0.0;
  arc.start = arc.end = centre + Vec2(radius, 0.0);
  arc.course = sign * 0.5 * kPi;
  arc.sweep = sign * 2.0 * kPi;
  arc.length = 2.0 * kPi * radius;
  Path path;
  path.closed_ = true;
  path.segments_.push_back(arc);
  path.Finish();
  return path;
}

void Path::Finish() {
  double s = 0.0;
  for (auto& seg : segments_) {
    seg.s_start = s;
    s += seg.length;
  }
  length_ = s;
}

int Path::SegmentAt(double s) const {
  if (closed_) {
    s = std::fmod(s, length_);
    if (s < 0.0) s += length_;
  }
  const auto it = std::upper_bound(segments_.begin(), segments_.end(), s,
                                   [](double value, const PathSegment& seg) { return value < seg.s_start; });
  if (it == segments_.begin()) return 0;
  return static_cast<int>(it - segments_.begin()) - 1;
}

PathPoint Path::PointAt(double s) const {
  if (closed_) {
    s = std::fmod(s, length_);
    if (s < 0.0) s += length_;
  } else if (s < 0.0) {
    PathPoint start = SegmentPoint(segments_.front(), 0.0);
    start.position += s * CourseVector(start.course);
    start.curvature = 0.0;
    return start;
  } else if (s > length_) {
    const PathSegment& last = segments_.back();
    PathPoint end = SegmentPoint(last, last.length);
    end.position += (s - length_) * CourseVector(end.course);
    end.curvature = 0.0;
    return end;
  }
  const PathSegment& seg = segments_[SegmentAt(s)];
  return SegmentPoint(seg, std::min(s - seg.s_start, seg.length));
}

SegmentProjection Path::Project(int segment, const Vec2& p) const {
  const PathSegment& seg = segments_[segment];
  SegmentProjection proj;
  if (seg.kind == PathSegment::Kind::kLine) {
    const Vec2 r = p - seg.start;
    proj.along = r.dot(CourseVector(seg.course));
    proj.cross_track = r.dot(RightNormal(seg.course));
    proj.course = seg.course;
    proj.foot = seg.start + proj.along * CourseVector(seg.course);
    proj.closest = seg.start + std::clamp(proj.along, 0.0, seg.length) * CourseVector(seg.course);
    return proj;
  }
  const double sign = seg.sweep > 0.0 ? 1.0 : -1.0;
  const Vec2 r = p - seg.centre;
  const double distance = r.norm();
  const double bearing = distance > 1e-12 * seg.radius ? CourseOf(r) : seg.start_bearing;
  double turned = sign * (bearing - seg.start_bearing);  // angle travelled from the start
  const double sweep = std::abs(seg.sweep);
  if (IsFullCircle(seg)) {
    turned = std::fmod(turned, 2.0 * kPi);
    if (turned < 0.0) turned += 2.0 * kPi;
  } else {
    turned = 0.5 * sweep + WrapPi(turned - 0.5 * sweep);
  }
  proj.along = seg.radius * turned;
  proj.cross_track = sign * (seg.radius - distance);
  proj.course = WrapPi(bearing + sign * 0.5 * kPi);
  proj.foot = seg.centre + seg.radius * CourseVector(bearing);
  const double clamped = std::clamp(turned, 0.0, sweep);
  proj.closest = seg.centre + seg.radius * CourseVector(seg.start_bearing + sign * clamped);
  return proj;
}

int Path::NearestSegment(const Vec2& p) const {
  int best = 0;
  double best_distance = std::numeric_limits<double>::infinity();
  for (int k = 0; k < static_cast<int>(segments_.size()); ++k) {
    const double d = (p - Project(k, p).closest).norm();
    if (d < best_distance) {
      best_distance = d;
      best = k;
    }
  }
  return best;
}

PathTracker::PathTracker(Path path, TrackerOptions options) : path_(std::move(path)), options_(options) {
  UAVMPC_DEMAND(options_.acceptance_radius >= 0.0,
                "the acceptance radius must not be negative (got " + Num(options_.acceptance_radius) + ")");
  Reset(0);
}

void PathTracker::Reset(int segment) {
  UAVMPC_DEMAND(segment >= 0 && segment < static_cast<int>(path_.segments().size()),
                "segment " + std::to_string(segment) + " does not exist");
  segment_ = segment;
  lap_ = 0;
  complete_ = false;
  last_orbit_s_ = -1.0;
  last_ = TrackPoint{};
  last_.segment = segment;
}

void PathTracker::ResetToNearest(const Vec2& p) { Reset(path_.NearestSegment(p)); }

TrackPoint PathTracker::Update(const Vec2& p) {
  const auto& segments = path_.segments();
  const int count = static_cast<int>(segments.size());
  SegmentProjection proj = path_.Project(segment_, p);
  for (int guard = 0; guard < count && !complete_; ++guard) {
    const PathSegment& seg = segments[segment_];
    bool passed = !IsFullCircle(seg) && proj.along >= seg.length;
    if (!passed && options_.acceptance_radius > 0.0 && seg.ends_at_waypoint) {
      passed = (p - seg.end).norm() <= options_.acceptance_radius;
    }
    if (!passed) break;
    if (segment_ + 1 < count) {
      ++segment_;
    } else if (path_.closed()) {
      segment_ = 0;
      ++lap_;
    } else {
      complete_ = true;
      break;
    }
    proj = path_.Project(segment_, p);
  }
  TrackPoint answer = Answer(proj);
  if (IsFullCircle(segments[segment_])) {  // an orbit: count the forward crossings of s = 0
    if (last_orbit_s_ >= 0.0 && answer.s < last_orbit_s_ - 0.5 * path_.length()) ++lap_;
    last_orbit_s_ = answer.s;
    answer.lap = lap_;
  }
  last_ = answer;
  return answer;
}

TrackPoint PathTracker::Answer(const SegmentProjection& proj) const {
  const PathSegment& seg = path_.segments()[segment_];
  TrackPoint answer;
  answer.segment = segment_;
  answer.lap = lap_;
  answer.kind = seg.kind;
  answer.closest = proj.closest;
  answer.along = proj.along;
  answer.s = seg.s_start + std::clamp(proj.along, 0.0, seg.length);
  answer.cross_track = proj.cross_track;
  answer.course = proj.course;
  answer.curvature = seg.curvature();
  answer.complete = complete_;
  answer.distance_to_go = complete_ ? 0.0 : std::max(0.0, path_.length() - answer.s);
  answer.segment_start = seg.start;
  answer.segment_end = seg.end;
  answer.centre = seg.centre;
  answer.radius = seg.radius;
  return answer;
}

}  // namespace uavmpc::guidance
