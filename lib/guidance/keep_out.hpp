#pragma once
/// Obstacles and other aircraft for collision avoidance (issue 11): static keep-out regions (discs
/// and convex polygons, optionally inflated by a margin), their signed distance and the supporting
/// half-plane used by sequential convex programming, intruder tracks with their predictions, the
/// closest point of approach and the side-to-pass rule. Conventions of guidance/kinematics.hpp.
///
/// Supporting half-plane (docs/guidance.md, "Keep-out linearisation"). The non-convex constraint
/// "p outside the convex region K" is replaced about a linearisation point p̄ (the previous SCP
/// iterate, or the previous MPC solution shifted) by the half-plane {p : nᵀp ≥ b} whose boundary
/// supports K, so K ⊂ {nᵀp ≤ b} and the line touches K: for a disc (centre c, radius R)
/// n = (p̄ − c)/‖p̄ − c‖, b = nᵀc + R; for a polygon n = (p̄ − q)/‖p̄ − q‖ with q the nearest point of
/// the polygon, b = nᵀq (+ the margin). Because K is convex, p̄ − q lies in K's normal cone at q, so
/// the half-plane is the largest convex inner approximation of the free space at p̄ in that
/// direction (F. Augugliaro, A. P. Schoellig & R. D'Andrea, "Generation of collision-free
/// trajectories for a quadrocopter fleet: a sequential convex programming approach", IROS 2012;
/// C. E. Luis & A. P. Schoellig, "Trajectory generation for multiagent point-to-point transitions via
/// distributed model predictive control", IEEE RA-L 4(2), 2019). p̄ inside K (or on its boundary)
/// still gets a defined, deterministic answer: a disc uses the direction from the centre (north
/// when p̄ is the centre); a polygon the outward normal of the nearest edge (ties: the lowest edge
/// index); the half-plane then excludes p̄, pushing the next iterate out.
///
/// Margin m ≥ 0: the region is inflated to the Minkowski sum K ⊕ disc(m) (a disc of radius R + m, a
/// polygon with rounded corners), whose signed distance is exactly sd_K − m.
#include <vector>

#include "guidance/kinematics.hpp"
#include "guidance/path.hpp"

namespace uavmpc::guidance {

/// {p : nᵀp ≥ b}: the allowed side; the region lies in nᵀp ≤ b. ‖n‖ = 1.
struct HalfPlane {
  Vec2 normal = Vec2(1.0, 0.0);
  double offset = 0.0;
  bool Contains(const Vec2& p) const { return normal.dot(p) >= offset; }
  double Distance(const Vec2& p) const { return normal.dot(p) - offset; }  ///< signed, + on the allowed side
};

class KeepOutRegion {
 public:
  enum class Kind { kDisc, kPolygon };
  /// A disc; radius ≥ 0, margin ≥ 0, radius + margin > 0.
  static KeepOutRegion Disc(const Vec2& centre, double radius, double margin = 0.0);
  /// A convex polygon (at least 3 vertices, in either order; no coincident or collinear consecutive
  /// vertices; strictly convex and simple, i.e. turning the same way at every vertex by 360° in
  /// total). Stored clockwise as seen on a map with north up (the interior to the right of each
  /// edge; Σ (n_i e_{i+1} − e_i n_{i+1}) > 0). InvalidArgument names the offending vertex.
  static KeepOutRegion Polygon(std::vector<Vec2> vertices, double margin = 0.0);

  Kind kind() const { return kind_; }
  double margin() const { return margin_; }
  /// Disc: its centre; polygon: its area centroid (the reference of the pass-side rule).
  const Vec2& centre() const { return centre_; }
  double radius() const { return radius_; }                        ///< disc radius without the margin
  const std::vector<Vec2>& vertices() const { return vertices_; }  ///< normalised (clockwise) polygon

  /// Signed distance of p from the (inflated) region: > 0 outside, < 0 inside, 0 on the boundary.
  double SignedDistance(const Vec2& p) const;
  /// The supporting half-plane at the linearisation point p̄ (above).
  HalfPlane SupportingHalfPlane(const Vec2& linearisation_point) const;

 private:
  double PolygonSignedDistance(const Vec2& p, Vec2* nearest, int* nearest_edge) const;
  Kind kind_ = Kind::kDisc;
  Vec2 centre_ = Vec2::Zero();
  double radius_ = 0.0;
  double margin_ = 0.0;
  std::vector<Vec2> vertices_;
  std::vector<Vec2> normals_;  // outward unit normal of edge i (vertex i → i+1)
};

/// Another aircraft: a constant-velocity track, or a scripted track (times t_j strictly increasing,
/// positions p_j; linear interpolation, held at the first / last position outside [t_0, t_end]).
/// `radius` is its protected-zone radius [m] (the keep-out disc around it; 0 if unused).
class Intruder {
 public:
  static Intruder ConstantVelocity(const Vec2& position, const Vec2& velocity, double time = 0.0, double radius = 0.0);
  static Intruder Scripted(std::vector<double> times, std::vector<Vec2> positions, double radius = 0.0);

  Vec2 PositionAt(double t) const;
  /// The velocity at t (scripted: the slope of the piece containing t, the later one at a knot;
  /// zero outside the script).
  Vec2 VelocityAt(double t) const;
  /// Predicted positions over a horizon: column j = position at t + (j+1)Δt, j = 0 … N−1, N = the
  /// number of columns of `out` (2×N), matching an MPC's predicted samples k+1 … k+N. From the
  /// track itself (the truth for a scripted track). Allocation-free.
  void Predict(double t, double dt, Eigen::Ref<Eigen::Matrix2Xd> out) const;
  /// The keep-out disc around the intruder at time t.
  KeepOutRegion ZoneAt(double t, double margin = 0.0) const;
  double radius() const { return radius_; }

 private:
  Vec2 position_ = Vec2::Zero(), velocity_ = Vec2::Zero();
  double time_ = 0.0;
  double radius_ = 0.0;
  std::vector<double> times_;
  std::vector<Vec2> positions_;
};

/// Constant-velocity extrapolation from (p, v) now: column j = p + (j+1)Δt v (the estimate-based
/// prediction an MPC makes of an intruder it only observes). Allocation-free.
void PredictConstantVelocity(const Vec2& position, const Vec2& velocity, double dt, Eigen::Ref<Eigen::Matrix2Xd> out);

/// Closest point of approach of two constant-velocity tracks from now on: relative position
/// r = p2 − p1, relative velocity w = v2 − v1, t* = max(0, −rᵀw / wᵀw) (0 when w = 0 or the tracks
/// are already separating), distance ‖r + t* w‖.
struct ClosestApproach {
  double time = 0.0;      ///< [s] from now, ≥ 0
  double distance = 0.0;  ///< [m]
};
ClosestApproach ClosestPointOfApproach(const Vec2& p1, const Vec2& v1, const Vec2& p2, const Vec2& v2);

/// The deterministic side-to-pass rule: pass on the side of the path away from the region's centre
/// (its centre right of the path → pass left, and vice versa); a centre on the path (|e_y| ≤
/// tolerance) → pass right, as the rules of the air prescribe for aircraft approaching head-on
/// (ICAO Annex 2 §3.2.2.2 and SERA.3210, approaching head-on: each alters its heading to the right).
enum class PassSide { kLeft, kRight };
/// From the signed cross-track offset of the region's centre (+ right of the path).
PassSide PassSideForOffset(double centre_cross_track, double tolerance = 1e-6);
/// For a region and a path: the offset of the centre from the globally nearest segment of the path
/// (ties: the lowest segment index; a region near a self-crossing should be given per segment
/// through PassSideForOffset instead).
PassSide PassSideFor(const Path& path, const KeepOutRegion& region, double tolerance = 1e-6);

}  // namespace uavmpc::guidance
