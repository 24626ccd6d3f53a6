#include "io/geometry.hpp"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "core/error.hpp"
#include "io/csv.hpp"

namespace uavmpc::io {
namespace {

using Json = nlohmann::json;
using OrderedJson = nlohmann::ordered_json;

// --- writing ------------------------------------------------------------------------------------

double Finite(double v, const std::string& where) {
  if (!std::isfinite(v)) throw InvalidArgument("geometry: " + where + ": not a finite number");
  return v;
}

OrderedJson Numbers(const std::vector<double>& v, const std::string& where) {
  OrderedJson a = OrderedJson::array();
  for (std::size_t i = 0; i < v.size(); ++i) a.push_back(Finite(v[i], where + "[" + std::to_string(i) + "]"));
  return a;
}

OrderedJson Point(const NorthEast& p, const std::string& where) {
  return {{"north", Finite(p.north, where + ".north")}, {"east", Finite(p.east, where + ".east")}};
}

OrderedJson Points(const Polyline& p, const std::string& where) {
  if (p.north.size() != p.east.size()) {
    throw InvalidArgument("geometry: " + where + ": north has " + std::to_string(p.north.size()) + " values, east " +
                          std::to_string(p.east.size()));
  }
  return {{"north", Numbers(p.north, where + ".north")}, {"east", Numbers(p.east, where + ".east")}};
}

const char* TurnName(WaypointTurn t) { return t == WaypointTurn::kFlyBy ? "fly-by" : "fly-over"; }

bool AllScalars(const OrderedJson& j) {
  for (const auto& e : j)
    if (e.is_structured()) return false;
  return true;
}

/// Objects and arrays indented by two spaces; arrays of scalars and objects of scalars (points,
/// waypoints) on one line.
void Pretty(const OrderedJson& j, int indent, std::string& out) {
  const std::string pad(indent + 2, ' ');
  if (j.is_object() && !j.empty() && AllScalars(j)) {
    out += "{";
    bool first = true;
    for (auto it = j.begin(); it != j.end(); ++it) {
      out += (first ? "" : ", ") + OrderedJson(it.key()).dump() + ": " + it.value().dump();
      first = false;
    }
    out += "}";
  } else if (j.is_object() && !j.empty()) {
    out += "{\n";
    bool first = true;
    for (auto it = j.begin(); it != j.end(); ++it) {
      out += (first ? "" : ",\n") + pad + OrderedJson(it.key()).dump() + ": ";
      Pretty(it.value(), indent + 2, out);
      first = false;
    }
    out += "\n" + std::string(indent, ' ') + "}";
  } else if (j.is_array() && !j.empty()) {
    if (AllScalars(j)) {
      out += "[";
      for (std::size_t i = 0; i < j.size(); ++i) out += (i ? ", " : "") + j[i].dump();
      out += "]";
      return;
    }
    out += "[\n";
    for (std::size_t i = 0; i < j.size(); ++i) {
      out += (i ? ",\n" : "") + pad;
      Pretty(j[i], indent + 2, out);
    }
    out += "\n" + std::string(indent, ' ') + "]";
  } else {
    out += j.dump();
  }
}

// --- reading ------------------------------------------------------------------------------------

std::string Got(const Json& j) {
  if (j.is_structured()) return std::string("an ") + j.type_name();
  std::string text = j.dump();
  if (text.size() > 40) text = text.substr(0, 37) + "...";
  return text;
}

/// Field access with the dotted path of each value, for messages "FILE: path: message (got X)".
class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void Fail(const std::string& where, const std::string& message) const {
    throw IoError(file_ + ": " + where + ": " + message);
  }
  static std::string Key(const std::string& where, const std::string& key) {
    return where.empty() ? key : where + "." + key;
  }
  static std::string At(const std::string& where, std::size_t i) { return where + "[" + std::to_string(i) + "]"; }

  const Json& Field(const Json& object, const std::string& where, const std::string& key) const {
    const auto it = object.find(key);
    if (it == object.end()) Fail(Key(where, key), "missing");
    return *it;
  }
  const Json& Object(const Json& j, const std::string& where) const {
    if (!j.is_object()) Fail(where, "expected an object (got " + Got(j) + ")");
    return j;
  }
  const Json& Array(const Json& j, const std::string& where) const {
    if (!j.is_array()) Fail(where, "expected an array (got " + Got(j) + ")");
    return j;
  }
  double Number(const Json& j, const std::string& where) const {
    if (!j.is_number()) Fail(where, "expected a number (got " + Got(j) + ")");
    return j.get<double>();
  }
  double Number(const Json& object, const std::string& where, const std::string& key) const {
    return Number(Field(object, where, key), Key(where, key));
  }
  double NonNegative(const Json& object, const std::string& where, const std::string& key) const {
    const double v = Number(object, where, key);
    if (v < 0.0) Fail(Key(where, key), "must not be negative (got " + Json(v).dump() + ")");
    return v;
  }
  std::string String(const Json& object, const std::string& where, const std::string& key) const {
    const Json& j = Field(object, where, key);
    if (!j.is_string()) Fail(Key(where, key), "expected a string (got " + Got(j) + ")");
    return j.get<std::string>();
  }
  bool Bool(const Json& object, const std::string& where, const std::string& key) const {
    const Json& j = Field(object, where, key);
    if (!j.is_boolean()) Fail(Key(where, key), "expected true or false (got " + Got(j) + ")");
    return j.get<bool>();
  }
  std::vector<double> Numbers(const Json& object, const std::string& where, const std::string& key) const {
    const std::string w = Key(where, key);
    const Json& a = Array(Field(object, where, key), w);
    std::vector<double> v;
    v.reserve(a.size());
    for (std::size_t i = 0; i < a.size(); ++i) v.push_back(Number(a[i], At(w, i)));
    return v;
  }
  NorthEast Point(const Json& object, const std::string& where, const std::string& key) const {
    const std::string w = Key(where, key);
    const Json& p = Object(Field(object, where, key), w);
    return {Number(p, w, "north"), Number(p, w, "east")};
  }
  /// {north: [...], east: [...]} with equal lengths, at least `min_points`.
  Polyline Points(const Json& object, const std::string& where, const std::string& key, std::size_t min_points) const {
    const std::string w = Key(where, key);
    const Json& p = Object(Field(object, where, key), w);
    return PointsOf(p, w, min_points);
  }
  Polyline PointsOf(const Json& p, const std::string& w, std::size_t min_points) const {
    Polyline line{Numbers(p, w, "north"), Numbers(p, w, "east")};
    if (line.north.size() != line.east.size()) {
      Fail(Key(w, "east"), "must have as many values as north (" + std::to_string(line.north.size()) + ") (got " +
                               std::to_string(line.east.size()) + ")");
    }
    if (line.size() < min_points) {
      Fail(w, "needs at least " + std::to_string(min_points) + " points (got " + std::to_string(line.size()) + ")");
    }
    return line;
  }
  /// An optional array at the top level: absent means empty.
  const Json* OptionalArray(const Json& object, const std::string& key) const {
    const auto it = object.find(key);
    if (it == object.end()) return nullptr;
    return &Array(*it, key);
  }

 private:
  std::string file_;
};

GeometryPath ReadPath(const Reader& r, const Json& root) {
  const std::string w = "path";
  const Json& p = r.Object(r.Field(root, "", w), w);
  GeometryPath path;
  path.closed = r.Bool(p, w, "closed");
  const std::string ww = Reader::Key(w, "waypoints");
  const Json& wps = r.Array(r.Field(p, w, "waypoints"), ww);
  for (std::size_t i = 0; i < wps.size(); ++i) {
    const std::string at = Reader::At(ww, i);
    const Json& j = r.Object(wps[i], at);
    GeometryWaypoint wp;
    wp.position = {r.Number(j, at, "north"), r.Number(j, at, "east")};
    const std::string turn = r.String(j, at, "turn");
    if (turn == "fly-by") {
      wp.turn = WaypointTurn::kFlyBy;
    } else if (turn == "fly-over") {
      wp.turn = WaypointTurn::kFlyOver;
    } else {
      r.Fail(Reader::Key(at, "turn"), "expected \"fly-by\" or \"fly-over\" (got " + Got(j["turn"]) + ")");
    }
    wp.radius = r.NonNegative(j, at, "radius");
    path.waypoints.push_back(wp);
  }
  const std::string ws = Reader::Key(w, "segments");
  const Json& segs = r.Array(r.Field(p, w, "segments"), ws);
  if (segs.empty()) r.Fail(ws, "needs at least one segment (got none)");
  for (std::size_t i = 0; i < segs.size(); ++i) {
    const std::string at = Reader::At(ws, i);
    const Json& j = r.Object(segs[i], at);
    GeometrySegment seg;
    const std::string kind = r.String(j, at, "kind");
    if (kind == "line") {
      seg.kind = GeometrySegment::Kind::kLine;
      seg.start = r.Point(j, at, "start");
      seg.end = r.Point(j, at, "end");
    } else if (kind == "arc") {
      seg.kind = GeometrySegment::Kind::kArc;
      seg.centre = r.Point(j, at, "centre");
      seg.radius = r.Number(j, at, "radius");
      if (!(seg.radius > 0.0))
        r.Fail(Reader::Key(at, "radius"), "must be positive (got " + Json(seg.radius).dump() + ")");
      seg.start_bearing = r.Number(j, at, "start_bearing");
      seg.sweep = r.Number(j, at, "sweep");
    } else {
      r.Fail(Reader::Key(at, "kind"), "expected \"line\" or \"arc\" (got " + Got(j["kind"]) + ")");
    }
    path.segments.push_back(seg);
  }
  path.polyline = r.Points(p, w, "polyline", 2);
  return path;
}

GeometryObstacle ReadObstacle(const Reader& r, const Json& j0, const std::string& at) {
  const Json& j = r.Object(j0, at);
  GeometryObstacle o;
  o.name = r.String(j, at, "name");
  if (o.name.empty()) r.Fail(Reader::Key(at, "name"), "must not be empty");
  const std::string kind = r.String(j, at, "kind");
  if (kind == "disc") {
    o.kind = GeometryObstacle::Kind::kDisc;
    o.centre = r.Point(j, at, "centre");
    o.radius = r.NonNegative(j, at, "radius");
  } else if (kind == "polygon") {
    o.kind = GeometryObstacle::Kind::kPolygon;
    o.vertices = r.Points(j, at, "vertices", 3);
  } else {
    r.Fail(Reader::Key(at, "kind"), "expected \"disc\" or \"polygon\" (got " + Got(j["kind"]) + ")");
  }
  o.margin = r.NonNegative(j, at, "margin");
  o.outline = r.Points(j, at, "outline", 3);
  return o;
}

GeometryIntruder ReadIntruder(const Reader& r, const Json& j0, const std::string& at) {
  const Json& j = r.Object(j0, at);
  GeometryIntruder o;
  o.name = r.String(j, at, "name");
  if (o.name.empty()) r.Fail(Reader::Key(at, "name"), "must not be empty");
  o.radius = r.NonNegative(j, at, "radius");
  o.margin = r.NonNegative(j, at, "margin");
  const std::string wt = Reader::Key(at, "track");
  const Json& track = r.Object(r.Field(j, at, "track"), wt);
  o.t = r.Numbers(track, wt, "t");
  o.track = r.PointsOf(track, wt, 1);
  if (o.t.size() != o.track.size()) {
    r.Fail(Reader::Key(wt, "t"), "must have as many values as north (" + std::to_string(o.track.size()) + ") (got " +
                                     std::to_string(o.t.size()) + ")");
  }
  for (std::size_t i = 1; i < o.t.size(); ++i) {
    if (o.t[i] < o.t[i - 1]) {
      r.Fail(Reader::At(Reader::Key(wt, "t"), i),
             "the times must not decrease (got " + Json(o.t[i]).dump() + " after " + Json(o.t[i - 1]).dump() + ")");
    }
  }
  return o;
}

}  // namespace

std::string GeometrySidecarPath(const std::string& trace_path) { return SidecarPath(trace_path, ".geometry.json"); }

std::string GeometryJson(const MissionGeometry& g) {
  OrderedJson root;
  root["format"] = kGeometryFormat;
  OrderedJson path;
  path["closed"] = g.path.closed;
  path["waypoints"] = OrderedJson::array();
  for (std::size_t i = 0; i < g.path.waypoints.size(); ++i) {
    const auto& wp = g.path.waypoints[i];
    const std::string at = "path.waypoints[" + std::to_string(i) + "]";
    path["waypoints"].push_back({{"north", Finite(wp.position.north, at + ".north")},
                                 {"east", Finite(wp.position.east, at + ".east")},
                                 {"turn", TurnName(wp.turn)},
                                 {"radius", Finite(wp.radius, at + ".radius")}});
  }
  path["segments"] = OrderedJson::array();
  for (std::size_t i = 0; i < g.path.segments.size(); ++i) {
    const auto& s = g.path.segments[i];
    const std::string at = "path.segments[" + std::to_string(i) + "]";
    if (s.kind == GeometrySegment::Kind::kLine) {
      path["segments"].push_back(
          {{"kind", "line"}, {"start", Point(s.start, at + ".start")}, {"end", Point(s.end, at + ".end")}});
    } else {
      path["segments"].push_back({{"kind", "arc"},
                                  {"centre", Point(s.centre, at + ".centre")},
                                  {"radius", Finite(s.radius, at + ".radius")},
                                  {"start_bearing", Finite(s.start_bearing, at + ".start_bearing")},
                                  {"sweep", Finite(s.sweep, at + ".sweep")}});
    }
  }
  path["polyline"] = Points(g.path.polyline, "path.polyline");
  root["path"] = path;
  root["obstacles"] = OrderedJson::array();
  for (std::size_t i = 0; i < g.obstacles.size(); ++i) {
    const auto& o = g.obstacles[i];
    const std::string at = "obstacles[" + std::to_string(i) + "]";
    OrderedJson j;
    j["name"] = o.name;
    if (o.kind == GeometryObstacle::Kind::kDisc) {
      j["kind"] = "disc";
      j["centre"] = Point(o.centre, at + ".centre");
      j["radius"] = Finite(o.radius, at + ".radius");
    } else {
      j["kind"] = "polygon";
      j["vertices"] = Points(o.vertices, at + ".vertices");
    }
    j["margin"] = Finite(o.margin, at + ".margin");
    j["outline"] = Points(o.outline, at + ".outline");
    root["obstacles"].push_back(j);
  }
  root["intruders"] = OrderedJson::array();
  for (std::size_t i = 0; i < g.intruders.size(); ++i) {
    const auto& o = g.intruders[i];
    const std::string at = "intruders[" + std::to_string(i) + "]";
    if (o.t.size() != o.track.size()) {
      throw InvalidArgument("geometry: " + at + ".track: t has " + std::to_string(o.t.size()) + " values, north " +
                            std::to_string(o.track.size()));
    }
    const OrderedJson points = Points(o.track, at + ".track");
    const OrderedJson track = {
        {"t", Numbers(o.t, at + ".track.t")}, {"north", points["north"]}, {"east", points["east"]}};
    root["intruders"].push_back({{"name", o.name},
                                 {"radius", Finite(o.radius, at + ".radius")},
                                 {"margin", Finite(o.margin, at + ".margin")},
                                 {"track", track}});
  }
  if (!g.predictions.empty()) {
    root["predictions"] = OrderedJson::array();
    for (std::size_t i = 0; i < g.predictions.size(); ++i) {
      const auto& p = g.predictions[i];
      const std::string at = "predictions[" + std::to_string(i) + "]";
      const OrderedJson points = Points(p.positions, at);
      root["predictions"].push_back(
          {{"t", Finite(p.t, at + ".t")}, {"north", points["north"]}, {"east", points["east"]}});
    }
  }
  std::string out;
  Pretty(root, 0, out);
  return out + "\n";
}

void WriteGeometryJson(const MissionGeometry& geometry, const std::string& path) {
  WriteFileAtomic(path, GeometryJson(geometry));
}

MissionGeometry ReadGeometryJson(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw IoError("cannot read '" + file + "': " + std::strerror(errno));
  std::stringstream text;
  text << in.rdbuf();
  Json root;
  try {
    root = Json::parse(text.str());
  } catch (const Json::parse_error& e) {
    throw IoError(file + ": not valid JSON: " + e.what());
  }
  const Reader r(file);
  if (!root.is_object()) r.Fail("(top level)", "expected an object (got " + Got(root) + ")");
  const auto format = root.find("format");
  if (format == root.end()) r.Fail("format", std::string("missing (expected \"") + kGeometryFormat + "\")");
  if (!format->is_string() || format->get<std::string>() != kGeometryFormat) {
    r.Fail("format", std::string("expected \"") + kGeometryFormat + "\" (got " + Got(*format) + ")");
  }
  MissionGeometry g;
  g.path = ReadPath(r, root);
  std::set<std::string> names;
  auto unique = [&](const std::string& name, const std::string& at) {
    if (!names.insert(name).second) {
      r.Fail(at + ".name",
             "the name is used twice (got \"" + name + "\"): each region needs its own separation_" + name + " column");
    }
  };
  if (const Json* a = r.OptionalArray(root, "obstacles")) {
    for (std::size_t i = 0; i < a->size(); ++i) {
      g.obstacles.push_back(ReadObstacle(r, (*a)[i], Reader::At("obstacles", i)));
      unique(g.obstacles.back().name, Reader::At("obstacles", i));
    }
  }
  if (const Json* a = r.OptionalArray(root, "intruders")) {
    for (std::size_t i = 0; i < a->size(); ++i) {
      g.intruders.push_back(ReadIntruder(r, (*a)[i], Reader::At("intruders", i)));
      unique(g.intruders.back().name, Reader::At("intruders", i));
    }
  }
  if (const Json* a = r.OptionalArray(root, "predictions")) {
    for (std::size_t i = 0; i < a->size(); ++i) {
      const std::string at = Reader::At("predictions", i);
      const Json& j = r.Object((*a)[i], at);
      GeometryPrediction p;
      p.t = r.Number(j, at, "t");
      p.positions = r.PointsOf(j, at, 1);
      g.predictions.push_back(p);
    }
  }
  return g;
}

// --- builders -----------------------------------------------------------------------------------

Polyline SampleArc(const NorthEast& centre, double radius, double start_bearing, double sweep, double max_step) {
  UAVMPC_DEMAND(radius > 0.0 && std::isfinite(radius), "the radius must be positive");
  UAVMPC_DEMAND(max_step > 0.0, "the step must be positive");
  const int n = std::max(1, static_cast<int>(std::ceil(std::abs(sweep) / max_step - 1e-9)));
  Polyline line;
  line.north.reserve(n + 1), line.east.reserve(n + 1);
  for (int i = 0; i <= n; ++i) {
    const double b = start_bearing + sweep * i / n;
    line.Add(centre.north + radius * std::cos(b), centre.east + radius * std::sin(b));
  }
  return line;
}

namespace {
void Append(Polyline& to, const Polyline& from) {
  for (std::size_t i = 0; i < from.size(); ++i) {
    if (i == 0 && to.size() > 0) {
      const double tol = 1e-9 * std::max({1.0, std::abs(from.north[0]), std::abs(from.east[0])});
      if (std::abs(to.north.back() - from.north[0]) <= tol && std::abs(to.east.back() - from.east[0]) <= tol) continue;
    }
    to.Add(from.north[i], from.east[i]);
  }
}
NorthEast Ne(const guidance::Vec2& v) { return {v.x(), v.y()}; }
}  // namespace

GeometryPath PathGeometry(const guidance::Path& path, double max_arc_step) {
  GeometryPath g;
  g.closed = path.closed();
  for (const auto& wp : path.waypoints()) {
    g.waypoints.push_back(
        {Ne(wp.position), wp.turn == guidance::TurnKind::kFlyBy ? WaypointTurn::kFlyBy : WaypointTurn::kFlyOver, 0.0});
  }
  for (const auto& s : path.segments()) {
    GeometrySegment seg;
    Polyline piece;
    if (s.kind == guidance::PathSegment::Kind::kLine) {
      seg.kind = GeometrySegment::Kind::kLine;
      seg.start = Ne(s.start);
      seg.end = Ne(s.end);
      piece.Add(s.start.x(), s.start.y());
      piece.Add(s.end.x(), s.end.y());
    } else {
      seg.kind = GeometrySegment::Kind::kArc;
      seg.centre = Ne(s.centre);
      seg.radius = s.radius;
      seg.start_bearing = s.start_bearing;
      seg.sweep = s.sweep;
      piece = SampleArc(seg.centre, s.radius, s.start_bearing, s.sweep, max_arc_step);
      // the radius of the arc at its waypoint (an orbit has no waypoints)
      if (s.to_waypoint >= 0 && s.to_waypoint < static_cast<int>(g.waypoints.size())) {
        g.waypoints[s.to_waypoint].radius = s.radius;
      }
    }
    g.segments.push_back(seg);
    Append(g.polyline, piece);
  }
  return g;
}

Polyline InflatedOutline(const guidance::KeepOutRegion& region, double max_arc_step) {
  const double m = region.margin();
  if (region.kind() == guidance::KeepOutRegion::Kind::kDisc) {
    Polyline line = SampleArc(Ne(region.centre()), region.radius() + m, 0.0, 2.0 * guidance::kPi, max_arc_step);
    line.north.back() = line.north.front(), line.east.back() = line.east.front();
    return line;
  }
  const auto& v = region.vertices();  // clockwise on the map: the interior right of each edge
  const int n = static_cast<int>(v.size());
  Polyline line;
  if (m == 0.0) {
    for (int i = 0; i <= n; ++i) line.Add(v[i % n].x(), v[i % n].y());
    return line;
  }
  // The outward normal of edge i (v_i → v_{i+1}) is the left normal of its direction; its bearing is
  // the edge's course − π/2. Going round clockwise, the normals turn clockwise: sweep > 0.
  auto normal_bearing = [&](int i) { return guidance::CourseOf(v[(i + 1) % n] - v[i]) - 0.5 * guidance::kPi; };
  for (int i = 0; i < n; ++i) {
    const double from = normal_bearing((i - 1 + n) % n), to = normal_bearing(i);
    double sweep = std::fmod(to - from, 2.0 * guidance::kPi);
    if (sweep < 0.0) sweep += 2.0 * guidance::kPi;
    Append(line, SampleArc(Ne(v[i]), m, from, sweep, max_arc_step));
  }
  line.Add(line.north.front(), line.east.front());
  return line;
}

GeometryObstacle ObstacleGeometry(const std::string& name, const guidance::KeepOutRegion& region, double max_arc_step) {
  GeometryObstacle o;
  o.name = name;
  o.margin = region.margin();
  if (region.kind() == guidance::KeepOutRegion::Kind::kDisc) {
    o.kind = GeometryObstacle::Kind::kDisc;
    o.centre = Ne(region.centre());
    o.radius = region.radius();
  } else {
    o.kind = GeometryObstacle::Kind::kPolygon;
    for (const auto& p : region.vertices()) o.vertices.Add(p.x(), p.y());
  }
  o.outline = InflatedOutline(region, max_arc_step);
  return o;
}

GeometryIntruder IntruderGeometry(const std::string& name, const guidance::Intruder& intruder,
                                  const std::vector<double>& times, double margin) {
  GeometryIntruder o;
  o.name = name;
  o.radius = intruder.radius();
  o.margin = margin;
  o.t = times;
  for (double t : times) {
    const guidance::Vec2 p = intruder.PositionAt(t);
    o.track.Add(p.x(), p.y());
  }
  return o;
}

}  // namespace uavmpc::io
