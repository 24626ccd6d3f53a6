#pragma once
/// Flight paths (issue 11): waypoint routes of straight legs with a fly-by arc or a fly-over turn at
/// each interior waypoint, and orbit (loiter) circles; a stateful tracker that follows the progress
/// along a path. Conventions as in guidance/kinematics.hpp: p = (north, east) [m], courses clockwise
/// from north, cross-track e_y > 0 right of the path direction, curvature κ > 0 turning right.
///
/// Geometry (docs/guidance.md, "Paths"). A leg runs from waypoint a to waypoint b with course χ.
/// At an interior waypoint W the route turns by Δ = wrap(χ_out − χ_in) ∈ (−π, π] (Δ > 0: right).
///  * Fly-by (ICAO/RNAV "fly-by"; Beard & McLain 2012 §11.1, paths with fillets): an arc of radius R
///    tangent to both legs; the tangent points lie d = R tan(|Δ|/2) before and after W on the two
///    legs, the centre at distance R to the turn's side of the entry point, the arc length is R|Δ|,
///    its curvature sign(Δ)/R. R is the waypoint's radius, or R_min = V²/(g tan φ_max).
///  * Fly-over: the geometry is the two legs themselves; the tracker switches to the next leg
///    when the aircraft crosses the line through W perpendicular to the incoming leg (ArduPlane's
///    "finish line", the WP_RADIUS description in ArduPlane/Parameters.cpp), or, with an acceptance
///    radius r_acc > 0, when it comes within r_acc of W (ArduPilot's WP_RADIUS, default 90 m there;
///    here 0, i.e. a true fly-over). The turn onto the next leg is left to the guidance law.
///  * Orbit: a circle (centre, radius, clockwise = right turns, or counter-clockwise), flown
///    indefinitely; s = 0 at the point due north of the centre.
/// The path is stored as a chain of segments (lines and arcs) with their along-track start s_k.
/// Open route: s = 0 at the first waypoint, the path ends at the last. Closed route: the last
/// waypoint connects to the first and every waypoint is a turn; s = 0 where leg 0 (waypoint 0 → 1)
/// begins (the exit tangent point of a fly-by arc at waypoint 0, or waypoint 0 itself), and the arc
/// at waypoint 0, if any, is the last segment.
///
/// Validation (Path::Route), each naming the waypoint index (0-based):
///  errors (InvalidArgument): fewer than 2 waypoints (3 for a closed route) — no leg to fly;
///  a non-finite coordinate; coincident consecutive waypoints (closer than 1e-6 m) — the leg has no
///  direction; a fly-by at a reversing waypoint (|Δ| > π − 1e-6) — no arc tangent to both legs
///  exists; a fly-by radius below R_min at the bank limit — the arc needs more bank than allowed
///  everywhere on it; a fly-by without a radius and without the turn limits; fly-by arcs that do
///  not fit in a leg (d_a + d_b > leg length) — the tangent points would overlap and the path
///  would run backwards;
///  warnings (returned, for the loader to report): a fly-over at a reversing waypoint — flyable (a
///  U-turn over the waypoint), but the return leg lies on the outbound leg and the aircraft
///  overshoots it by about two turn radii.
#include <string>
#include <vector>

#include "core/error.hpp"
#include "guidance/kinematics.hpp"

namespace uavmpc::guidance {

enum class TurnKind { kFlyBy, kFlyOver };
enum class TurnDirection { kClockwise, kCounterClockwise };  ///< clockwise = right turns (κ > 0)

struct Waypoint {
  Vec2 position = Vec2::Zero();      ///< (north, east) [m]
  TurnKind turn = TurnKind::kFlyBy;  ///< the turn at this waypoint (ignored at the ends of an open route)
  double radius = 0.0;               ///< fly-by arc radius [m]; 0: R_min of the turn limits
};

/// The aircraft's turn limits, for R_min = V²/(g tan φ_max). airspeed = 0: not given (then every
/// fly-by needs an explicit radius and no radius is checked against R_min).
struct TurnLimits {
  double airspeed = 0.0;  ///< V [m/s]
  double max_bank = 0.0;  ///< φ_max ∈ (0, π/2) [rad]
  double gravity = kStandardGravity;
};

struct PathWarning {
  int waypoint = -1;
  std::string message;
};

/// A route validation error: an InvalidArgument that also carries the (0-based) index of the
/// waypoint it is about, so the scenario loader can point at that waypoint's YAML node. The message
/// reads "waypoint i: …".
class RouteError : public InvalidArgument {
 public:
  RouteError(int waypoint, const std::string& message)
      : InvalidArgument("waypoint " + std::to_string(waypoint) + ": " + message), waypoint_(waypoint) {}
  int waypoint() const { return waypoint_; }

 private:
  int waypoint_;
};

/// One piece of a path. Lines run from `start` to `end` with constant `course`; arcs turn about
/// `centre` with `radius`, starting at the bearing `start_bearing` (of the start point from the
/// centre) and sweeping the signed angle `sweep` (+ clockwise; |sweep| = 2π for an orbit).
struct PathSegment {
  enum class Kind { kLine, kArc };
  Kind kind = Kind::kLine;
  Vec2 start = Vec2::Zero(), end = Vec2::Zero();
  double course = 0.0;  ///< line: course; arc: course at the start
  Vec2 centre = Vec2::Zero();
  double radius = 0.0;
  double start_bearing = 0.0;
  double sweep = 0.0;
  double length = 0.0;            ///< [m]
  double s_start = 0.0;           ///< along-track distance of `start` from the path's start [m]
  int from_waypoint = -1;         ///< line: the leg's first waypoint; arc: the waypoint it turns at
  int to_waypoint = -1;           ///< line: the leg's last waypoint; arc: the waypoint it turns at
  bool ends_at_waypoint = false;  ///< line ending exactly at its waypoint (fly-over, or the route's end)
  double curvature() const { return kind == Kind::kLine ? 0.0 : (sweep > 0.0 ? 1.0 : -1.0) / radius; }
};

/// Position, course and signed curvature of the path at an along-track distance.
struct PathPoint {
  Vec2 position = Vec2::Zero();
  double course = 0.0;
  double curvature = 0.0;
};

/// The projection of a point on one segment.
struct SegmentProjection {
  double along = 0.0;           ///< u: along-track position on the segment (not clamped) [m]
  double cross_track = 0.0;     ///< e_y: signed distance from the segment's line or circle (+ right)
  double course = 0.0;          ///< the path course at the foot point
  Vec2 foot = Vec2::Zero();     ///< the foot on the line or circle (not clamped to the segment)
  Vec2 closest = Vec2::Zero();  ///< the nearest point of the segment itself (u clamped to [0, length])
};

class Path {
 public:
  /// A waypoint route (validation above; warnings appended to `warnings` if given).
  static Path Route(const std::vector<Waypoint>& waypoints, bool closed, const TurnLimits& limits = {},
                    std::vector<PathWarning>* warnings = nullptr);
  /// An orbit. radius > 0; with turn limits, radius ≥ R_min (else InvalidArgument).
  static Path Orbit(const Vec2& centre, double radius, TurnDirection direction, const TurnLimits& limits = {});

  double length() const { return length_; }  ///< total length (one lap of a closed path) [m]
  bool closed() const { return closed_; }
  const std::vector<PathSegment>& segments() const { return segments_; }
  const std::vector<Waypoint>& waypoints() const { return waypoints_; }  ///< as given (radius resolved)

  /// The path at along-track distance s. Closed paths: s modulo the length. Open paths: before 0 and
  /// beyond the end the first / last leg is extended straight (curvature 0), so an MPC preview past
  /// the end sees a straight line. Segment boundaries belong to the following segment.
  PathPoint PointAt(double s) const;
  /// The segment containing s (the convention of PointAt).
  int SegmentAt(double s) const;
  /// Projection of p on segment k. Arcs: the along-track position is measured from the start within
  /// a window of ±π about the arc's middle (an orbit: [0, 2πR)); p at the centre gives u = 0.
  SegmentProjection Project(int segment, const Vec2& p) const;
  /// The globally nearest segment to p (distance to the segment itself; ties: the lowest index).
  /// For initialisation and one-off queries only: a tracker must follow progress instead.
  int NearestSegment(const Vec2& p) const;

 private:
  void Finish();  // s_start, length_
  std::vector<PathSegment> segments_;
  std::vector<Waypoint> waypoints_;
  double length_ = 0.0;
  bool closed_ = false;
};

/// The tracker's answer for one position.
struct TrackPoint {
  int segment = 0;  ///< active segment (index into Path::segments())
  int lap = 0;      ///< completed laps of a closed path
  PathSegment::Kind kind = PathSegment::Kind::kLine;
  Vec2 closest = Vec2::Zero();  ///< the nearest point of the active segment
  double along = 0.0;           ///< along-track position on the active segment, not clamped [m]
  double s = 0.0;               ///< along-track distance from the start (within the lap), clamped to the segment
  double cross_track = 0.0;     ///< e_y [m], + right (distance from the segment's line / circle)
  double course = 0.0;          ///< path course χ_p at the foot point [rad]
  double curvature = 0.0;       ///< κ [1/m], + right
  double distance_to_go = 0.0;  ///< length − s (to the route's end, or to the end of the lap)
  bool complete = false;        ///< open route: the final waypoint has been passed (latched)
  Vec2 segment_start = Vec2::Zero(), segment_end = Vec2::Zero();  ///< the active segment's end points
  Vec2 centre = Vec2::Zero();                                     ///< arc: centre of curvature
  double radius = 0.0;                                            ///< arc: radius
};

struct TrackerOptions {
  /// Fly-over acceptance radius r_acc [m] (ArduPilot's WP_RADIUS): a segment ending at a waypoint is
  /// also left when the aircraft comes within r_acc of that waypoint. 0: only the finish line.
  double acceptance_radius = 0.0;
};

/// Follows the progress along a path so that a self-crossing or closed route never jumps to the
/// wrong leg: only the active segment is projected on; the tracker moves on to the next segment when
/// the along-track position passes the segment's end (u ≥ length: the line through the segment's
/// end perpendicular to the path, i.e. the finish line) or, for a segment ending at a waypoint,
/// when within the acceptance radius. It never moves back. Several segments may be passed in one
/// update (at most one lap). Holds its own copy of the path. Update is allocation-free.
class PathTracker {
 public:
  explicit PathTracker(Path path, TrackerOptions options = {});
  /// Start again on segment k (lap 0, not complete).
  void Reset(int segment = 0);
  /// Start again on the globally nearest segment to p.
  void ResetToNearest(const Vec2& p);
  TrackPoint Update(const Vec2& p);
  /// The path at the last answer's s + Δs (curvature feed-forward over a horizon).
  PathPoint Preview(double ds) const { return path_.PointAt(last_.s + ds); }
  const TrackPoint& last() const { return last_; }
  const Path& path() const { return path_; }

 private:
  TrackPoint Answer(const SegmentProjection& proj) const;
  Path path_;
  TrackerOptions options_;
  int segment_ = 0;
  int lap_ = 0;
  bool complete_ = false;
  double last_orbit_s_ = -1.0;
  TrackPoint last_;
};

}  // namespace uavmpc::guidance
