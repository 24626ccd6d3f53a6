#pragma once
/// The mission geometry sidecar (issue 11): a JSON file written beside a mission's trace
/// (`run.csv` → `run.geometry.json`) that describes what the top view (`uavmpc plot --top-view`)
/// draws: the path, the keep-out regions, the intruders' tracks and, optionally, the MPC's predicted
/// positions at chosen instants. Format `"uavmpc-geometry-1"`, documented field by field in
/// docs/outputs.md ("Mission geometry sidecar").
///
/// Conventions (those of lib/guidance, docs/guidance.md): positions (north, east) [m] in the flat
/// local frame, bearings and sweeps [rad] clockwise from north, times [s]. A point list is stored as
/// two arrays of equal length, north[] and east[].
///
/// The structs are plain data (no guidance or JSON types); the builders below fill the path and
/// obstacle parts from guidance::Path and guidance::KeepOutRegion and sample what is drawn:
///  * an arc is sampled at equal steps of at most `max_arc_step` (2° by default) of its sweep, the
///    points exactly on the circle (centre + R(cos b, sin b)); the drawing error, the sagitta
///    R(1 − cos(Δ/2)), is at most 1.5e-4 R (0.15 m at R = 1 km);
///  * a straight line by its two end points (exact);
///  * the outline of a keep-out region inflated by its margin m, K ⊕ disc(m) (the region the
///    signed distance of guidance::KeepOutRegion measures): a disc of radius R + m; for a polygon
///    (clockwise) each edge moved out by m along its outward normal, joined at each vertex by the arc
///    of radius m about the vertex from the incoming edge's normal to the outgoing edge's (the
///    Minkowski sum of a convex polygon and a disc). Every outline is closed: its last point repeats
///    the first.
#include <string>
#include <vector>

#include "guidance/keep_out.hpp"
#include "guidance/path.hpp"

namespace uavmpc::io {

inline constexpr const char* kGeometryFormat = "uavmpc-geometry-1";
inline constexpr double kDefaultMaxArcStep = 2.0 * guidance::kPi / 180.0;  ///< [rad]

struct NorthEast {
  double north = 0.0, east = 0.0;  ///< [m]
  bool operator==(const NorthEast& o) const { return north == o.north && east == o.east; }
};

/// A list of points: north[i], east[i] (equal sizes).
struct Polyline {
  std::vector<double> north, east;
  std::size_t size() const { return north.size(); }
  void Add(double n, double e) { north.push_back(n), east.push_back(e); }
  bool operator==(const Polyline& o) const { return north == o.north && east == o.east; }
};

enum class WaypointTurn { kFlyBy, kFlyOver };

struct GeometryWaypoint {
  NorthEast position;
  WaypointTurn turn = WaypointTurn::kFlyBy;
  double radius = 0.0;  ///< the fly-by arc radius [m] (resolved; 0 where there is no arc)
  bool operator==(const GeometryWaypoint& o) const {
    return position == o.position && turn == o.turn && radius == o.radius;
  }
};

/// A line from `start` to `end`, or an arc about `centre` of `radius`, starting at the bearing
/// `start_bearing` (of the start point seen from the centre) and sweeping the signed angle `sweep`
/// (+ clockwise, i.e. a right turn; ±2π for an orbit).
struct GeometrySegment {
  enum class Kind { kLine, kArc };
  Kind kind = Kind::kLine;
  NorthEast start, end;  ///< lines only
  NorthEast centre;      ///< arcs only
  double radius = 0.0, start_bearing = 0.0, sweep = 0.0;
  bool operator==(const GeometrySegment& o) const {
    return kind == o.kind && start == o.start && end == o.end && centre == o.centre && radius == o.radius &&
           start_bearing == o.start_bearing && sweep == o.sweep;
  }
};

struct GeometryPath {
  bool closed = false;
  std::vector<GeometryWaypoint> waypoints;  ///< empty for an orbit
  std::vector<GeometrySegment> segments;
  Polyline polyline;  ///< the segments sampled for drawing (closed path: the last point is the first)
  bool operator==(const GeometryPath& o) const {
    return closed == o.closed && waypoints == o.waypoints && segments == o.segments && polyline == o.polyline;
  }
};

/// A static keep-out region: a disc (centre, radius) or a convex polygon (vertices), with its margin
/// and the outline of the inflated region.
struct GeometryObstacle {
  enum class Kind { kDisc, kPolygon };
  std::string name;
  Kind kind = Kind::kDisc;
  NorthEast centre;   ///< disc only
  double radius = 0;  ///< disc only, without the margin [m]
  Polyline vertices;  ///< polygon only (at least 3)
  double margin = 0;  ///< [m], ≥ 0
  Polyline outline;   ///< the inflated region's boundary, closed
  bool operator==(const GeometryObstacle& o) const {
    return name == o.name && kind == o.kind && centre == o.centre && radius == o.radius && vertices == o.vertices &&
           margin == o.margin && outline == o.outline;
  }
};

/// Another aircraft: its protected-zone radius (and margin) and its track at the trace's times.
struct GeometryIntruder {
  std::string name;
  double radius = 0.0;  ///< protected-zone radius [m]
  double margin = 0.0;  ///< [m]; the keep-out disc is radius + margin
  std::vector<double> t;
  Polyline track;  ///< track.north[i], track.east[i] at t[i]
  bool operator==(const GeometryIntruder& o) const {
    return name == o.name && radius == o.radius && margin == o.margin && t == o.t && track == o.track;
  }
};

/// The MPC's predicted positions over its horizon, computed at time t (samples k+1 … k+N).
struct GeometryPrediction {
  double t = 0.0;
  Polyline positions;
  bool operator==(const GeometryPrediction& o) const { return t == o.t && positions == o.positions; }
};

struct MissionGeometry {
  GeometryPath path;
  std::vector<GeometryObstacle> obstacles;
  std::vector<GeometryIntruder> intruders;
  std::vector<GeometryPrediction> predictions;
  bool operator==(const MissionGeometry& o) const {
    return path == o.path && obstacles == o.obstacles && intruders == o.intruders && predictions == o.predictions;
  }
};

/// The sidecar beside a trace: `run.csv` → `run.geometry.json` (any other name: + `.geometry.json`).
std::string GeometrySidecarPath(const std::string& trace_path);

/// The JSON text (numbers in the shortest form that reads back to the same double; arrays of numbers
/// on one line). Throws InvalidArgument naming the field of a non-finite number or of point lists of
/// unequal lengths.
std::string GeometryJson(const MissionGeometry& geometry);
/// GeometryJson written atomically (temporary file, then rename). Throws IoError.
void WriteGeometryJson(const MissionGeometry& geometry, const std::string& path);
/// Reads and checks a sidecar. Throws IoError "FILE: field.path: message (got X)" for an unreadable
/// file, invalid JSON, a wrong format tag, a missing field, a wrong type or an invalid value.
/// Unknown fields are ignored (a later version may add some).
MissionGeometry ReadGeometryJson(const std::string& path);

// --- Builders from the guidance types ---------------------------------------------------------

/// Points of the arc about `centre` (radius > 0) from `start_bearing` sweeping `sweep`, at
/// n = max(1, ⌈|sweep| / max_step⌉) equal steps: n + 1 points, both ends included.
Polyline SampleArc(const NorthEast& centre, double radius, double start_bearing, double sweep,
                   double max_step = kDefaultMaxArcStep);
/// The path: closed flag, waypoints (turn kind, resolved radius), segments and the polyline (lines
/// by their end points, arcs by SampleArc; a point shared by two segments appears once).
GeometryPath PathGeometry(const guidance::Path& path, double max_arc_step = kDefaultMaxArcStep);
/// The boundary of the region inflated by its margin (header comment), closed.
Polyline InflatedOutline(const guidance::KeepOutRegion& region, double max_arc_step = kDefaultMaxArcStep);
GeometryObstacle ObstacleGeometry(const std::string& name, const guidance::KeepOutRegion& region,
                                  double max_arc_step = kDefaultMaxArcStep);
/// The intruder's track sampled at `times` (guidance::Intruder::PositionAt), its radius, the margin.
GeometryIntruder IntruderGeometry(const std::string& name, const guidance::Intruder& intruder,
                                  const std::vector<double>& times, double margin = 0.0);

}  // namespace uavmpc::io
