#include "guidance/keep_out.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>

#include "core/error.hpp"
#include "core/text.hpp"

namespace uavmpc::guidance {

namespace {
constexpr double kCoincident = 1e-6;  // [m]
constexpr double kCollinear = 1e-9;   // |sin| of the turn at a vertex below this: collinear

std::string Num(double value) { return MessageNumber(value); }
std::string Vertex(int i) { return "keep-out polygon: vertex " + std::to_string(i) + ": "; }

/// Nearest point of the segment [a, b] to p.
Vec2 NearestOnSegment(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 d = b - a;
  const double u = std::clamp((p - a).dot(d) / d.squaredNorm(), 0.0, 1.0);
  return a + u * d;
}
}  // namespace

KeepOutRegion KeepOutRegion::Disc(const Vec2& centre, double radius, double margin) {
  UAVMPC_DEMAND(centre.allFinite(), "the keep-out disc centre is not finite");
  UAVMPC_DEMAND(radius >= 0.0 && std::isfinite(radius),
                "the keep-out disc radius must not be negative (got " + Num(radius) + ")");
  UAVMPC_DEMAND(margin >= 0.0 && std::isfinite(margin),
                "the keep-out margin must not be negative (got " + Num(margin) + ")");
  UAVMPC_DEMAND(radius + margin > 0.0, "the keep-out disc has zero size (radius and margin are 0)");
  KeepOutRegion region;
  region.kind_ = Kind::kDisc;
  region.centre_ = centre;
  region.radius_ = radius;
  region.margin_ = margin;
  return region;
}

KeepOutRegion KeepOutRegion::Polygon(std::vector<Vec2> vertices, double margin) {
  const int n = static_cast<int>(vertices.size());
  if (n < 3) {
    throw InvalidArgument("keep-out polygon: at least 3 vertices are needed (got " + std::to_string(n) + ")");
  }
  UAVMPC_DEMAND(margin >= 0.0 && std::isfinite(margin),
                "the keep-out margin must not be negative (got " + Num(margin) + ")");
  for (int i = 0; i < n; ++i) {
    if (!vertices[i].allFinite()) throw InvalidArgument(Vertex(i) + "the position is not finite");
  }
  for (int i = 0; i < n; ++i) {
    const int next = (i + 1) % n;
    const double d = (vertices[next] - vertices[i]).norm();
    if (d < kCoincident) {
      throw InvalidArgument(Vertex(next) + "coincides with vertex " + std::to_string(i) + " (distance " + Num(d) +
                            " m)");
    }
  }
  double area2 = 0.0;  // twice the signed area, > 0 clockwise on the map
  for (int i = 0; i < n; ++i) area2 += Cross(vertices[i], vertices[(i + 1) % n]);
  // Convexity: the same turn direction at every vertex, none collinear, 360° of turning in total.
  double orientation = 0.0, turning = 0.0;
  for (int i = 0; i < n; ++i) {
    const Vec2 in = vertices[i] - vertices[(i - 1 + n) % n];
    const Vec2 out = vertices[(i + 1) % n] - vertices[i];
    const double s = Cross(in, out) / (in.norm() * out.norm());
    if (std::abs(s) < kCollinear) {
      throw InvalidArgument(Vertex(i) + "collinear with its neighbours (a degenerate vertex): remove it");
    }
    if (orientation == 0.0) orientation = s > 0.0 ? 1.0 : -1.0;
    if (s * orientation < 0.0) throw InvalidArgument(Vertex(i) + "the polygon is not convex there");
    turning += std::abs(std::atan2(Cross(in, out), in.dot(out)));
  }
  if (turning > 2.0 * kPi + 1e-6) {
    throw InvalidArgument("keep-out polygon: the boundary winds " + Num(turning / (2.0 * kPi)) +
                          " times round (it crosses itself): not a simple convex polygon");
  }
  KeepOutRegion region;
  region.kind_ = Kind::kPolygon;
  region.margin_ = margin;
  if (area2 < 0.0) {
    std::reverse(vertices.begin(), vertices.end());
    area2 = -area2;
  }
  Vec2 centroid = Vec2::Zero();
  for (int i = 0; i < n; ++i) {
    const Vec2& a = vertices[i];
    const Vec2& b = vertices[(i + 1) % n];
    centroid += (a + b) * Cross(a, b);
  }
  region.centre_ = centroid / (3.0 * area2);
  region.normals_.resize(n);
  for (int i = 0; i < n; ++i) {
    const Vec2 d = (vertices[(i + 1) % n] - vertices[i]).normalized();
    region.normals_[i] = Vec2(d.y(), -d.x());  // the left normal: outward for a clockwise boundary
  }
  region.vertices_ = std::move(vertices);
  return region;
}

double KeepOutRegion::PolygonSignedDistance(const Vec2& p, Vec2* nearest, int* nearest_edge) const {
  const int n = static_cast<int>(vertices_.size());
  double max_s = -std::numeric_limits<double>::infinity();
  int max_edge = 0;
  for (int i = 0; i < n; ++i) {
    const double s = normals_[i].dot(p - vertices_[i]);
    if (s > max_s) {
      max_s = s;
      max_edge = i;
    }
  }
  if (max_s <= 0.0) {  // inside: the nearest edge line's foot lies on that edge
    *nearest = p - max_s * normals_[max_edge];
    *nearest_edge = max_edge;
    return max_s;
  }
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i < n; ++i) {
    const Vec2 q = NearestOnSegment(p, vertices_[i], vertices_[(i + 1) % n]);
    const double d = (p - q).norm();
    if (d < best) {
      best = d;
      *nearest = q;
      *nearest_edge = i;
    }
  }
  return best;
}

double KeepOutRegion::SignedDistance(const Vec2& p) const {
  if (kind_ == Kind::kDisc) return (p - centre_).norm() - radius_ - margin_;
  Vec2 q;
  int edge = 0;
  return PolygonSignedDistance(p, &q, &edge) - margin_;
}

HalfPlane KeepOutRegion::SupportingHalfPlane(const Vec2& p) const {
  HalfPlane half;
  if (kind_ == Kind::kDisc) {
    const Vec2 r = p - centre_;
    const double d = r.norm();
    half.normal = d > 0.0 ? Vec2(r / d) : Vec2(1.0, 0.0);
    half.offset = half.normal.dot(centre_) + radius_ + margin_;
    return half;
  }
  Vec2 q;
  int edge = 0;
  const double sd = PolygonSignedDistance(p, &q, &edge);
  if (sd > 0.0) {
    half.normal = (p - q) / sd;
    half.offset = half.normal.dot(q) + margin_;
  } else {  // inside, or on the polygon's own boundary: the nearest edge's outward normal
    half.normal = normals_[edge];
    half.offset = half.normal.dot(vertices_[edge]) + margin_;
  }
  return half;
}

Intruder Intruder::ConstantVelocity(const Vec2& position, const Vec2& velocity, double time, double radius) {
  UAVMPC_DEMAND(position.allFinite() && velocity.allFinite() && std::isfinite(time),
                "the intruder's position, velocity and time must be finite");
  UAVMPC_DEMAND(radius >= 0.0, "the intruder's protected radius must not be negative (got " + Num(radius) + ")");
  Intruder intruder;
  intruder.position_ = position;
  intruder.velocity_ = velocity;
  intruder.time_ = time;
  intruder.radius_ = radius;
  return intruder;
}

Intruder Intruder::Scripted(std::vector<double> times, std::vector<Vec2> positions, double radius) {
  UAVMPC_DEMAND(!times.empty(), "a scripted intruder track needs at least one point");
  UAVMPC_DEMAND(times.size() == positions.size(), "a scripted intruder track needs as many positions (" +
                                                      std::to_string(positions.size()) + ") as times (" +
                                                      std::to_string(times.size()) + ")");
  for (std::size_t j = 0; j < times.size(); ++j) {
    UAVMPC_DEMAND(std::isfinite(times[j]) && positions[j].allFinite(),
                  "point " + std::to_string(j) + " of the scripted intruder track is not finite");
    UAVMPC_DEMAND(j == 0 || times[j] > times[j - 1], "the times of the scripted intruder track must increase (point " +
                                                         std::to_string(j) + ": " + Num(times[j]) + " after " +
                                                         Num(j == 0 ? 0.0 : times[j - 1]) + ")");
  }
  UAVMPC_DEMAND(radius >= 0.0, "the intruder's protected radius must not be negative (got " + Num(radius) + ")");
  Intruder intruder;
  intruder.times_ = std::move(times);
  intruder.positions_ = std::move(positions);
  intruder.radius_ = radius;
  return intruder;
}

Vec2 Intruder::PositionAt(double t) const {
  if (times_.empty()) return position_ + (t - time_) * velocity_;
  if (t <= times_.front()) return positions_.front();
  if (t >= times_.back()) return positions_.back();
  const auto j = static_cast<std::size_t>(std::upper_bound(times_.begin(), times_.end(), t) - times_.begin());
  const double w = (t - times_[j - 1]) / (times_[j] - times_[j - 1]);
  return (1.0 - w) * positions_[j - 1] + w * positions_[j];
}

Vec2 Intruder::VelocityAt(double t) const {
  if (times_.empty()) return velocity_;
  if (t < times_.front() || t >= times_.back()) return Vec2::Zero();
  const auto j = static_cast<std::size_t>(std::upper_bound(times_.begin(), times_.end(), t) - times_.begin());
  return (positions_[j] - positions_[j - 1]) / (times_[j] - times_[j - 1]);
}

void Intruder::Predict(double t, double dt, Eigen::Ref<Eigen::Matrix2Xd> out) const {
  for (Eigen::Index j = 0; j < out.cols(); ++j) out.col(j) = PositionAt(t + static_cast<double>(j + 1) * dt);
}

KeepOutRegion Intruder::ZoneAt(double t, double margin) const {
  return KeepOutRegion::Disc(PositionAt(t), radius_, margin);
}

void PredictConstantVelocity(const Vec2& position, const Vec2& velocity, double dt, Eigen::Ref<Eigen::Matrix2Xd> out) {
  for (Eigen::Index j = 0; j < out.cols(); ++j) out.col(j) = position + static_cast<double>(j + 1) * dt * velocity;
}

ClosestApproach ClosestPointOfApproach(const Vec2& p1, const Vec2& v1, const Vec2& p2, const Vec2& v2) {
  const Vec2 r = p2 - p1;
  const Vec2 w = v2 - v1;
  const double ww = w.squaredNorm();
  ClosestApproach cpa;
  cpa.time = ww > 0.0 ? std::max(0.0, -r.dot(w) / ww) : 0.0;
  cpa.distance = (r + cpa.time * w).norm();
  return cpa;
}

PassSide PassSideForOffset(double centre_cross_track, double tolerance) {
  UAVMPC_DEMAND(tolerance >= 0.0, "the pass-side tolerance must not be negative");
  return centre_cross_track > tolerance ? PassSide::kLeft : PassSide::kRight;
}

PassSide PassSideFor(const Path& path, const KeepOutRegion& region, double tolerance) {
  const Vec2& c = region.centre();
  return PassSideForOffset(path.Project(path.NearestSegment(c), c).cross_track, tolerance);
}

}  // namespace uavmpc::guidance
