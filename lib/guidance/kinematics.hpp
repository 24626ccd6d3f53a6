#pragma once
/// Horizontal kinematics of a fixed-wing aircraft in a coordinated turn, and the path-relative
/// (Frenet) error dynamics the MPC path follower linearises. Exact: no small-angle shortcuts; the
/// forms hold for any |φ| < 90° (the tests cover 5° … 60°).
///
/// Conventions of the whole guidance layer (docs/guidance.md, "Conventions"):
///  * positions p = (north, east) [m] in a flat local frame (a 2-vector, index 0 north, 1 east);
///  * headings ψ, courses χ and bearings are clockwise from north [rad] (χ = atan2(ė, ṅ));
///  * bank φ > 0 is right wing down; it turns the aircraft right (ψ̇ > 0, clockwise);
///  * lateral acceleration a > 0 points to the right of the velocity;
///  * a path's right normal at course χ_p is n_R = (−sin χ_p, cos χ_p); the cross-track error
///    e_y = (p − p_path)·n_R is positive to the right of the path direction; the curvature κ is
///    positive for a path turning right (clockwise seen from above, north up);
///  * wind w = (w_N, w_E) is the velocity of the air mass over the ground (the direction it blows TO).
///  * g = 9.80665 m/s² (standard gravity) unless the caller gives another value.
///
/// Sources: R. W. Beard & T. W. McLain, Small Unmanned Aircraft: Theory and Practice, Princeton
/// University Press, 2012 — ch. 9 (the coordinated-turn condition ψ̇ = (g/V_a) tan φ of the
/// guidance design models), ch. 2 (airspeed, ground speed, course and the wind triangle), ch. 10
/// (straight-line and orbit following); the Frenet-frame error dynamics of a unicycle about a path of
/// curvature κ: C. Samson, "Path following and time-varying feedback stabilization of a wheeled
/// mobile robot", ICARCV 1992, and A. Micaelli & C. Samson, INRIA report RR-2097, 1993 (with the
/// wind terms added here as the air-mass drift).
#include <Eigen/Dense>
#include <cmath>

#include "core/constants.hpp"

namespace uavmpc::guidance {

using uavmpc::kPi;  ///< (core/constants.hpp)

/// A 2-D vector (north, east). The geometry is 2-D by nature, so guidance uses fixed-size Eigen types
/// (allocation-free per step), unlike the run-time-sized state-space models of the other layers.
using Vec2 = Eigen::Vector2d;

inline constexpr double kStandardGravity = 9.80665;  ///< [m/s²]

/// The angle wrapped into (−π, π].
double WrapPi(double angle);
/// The unit vector of a course χ: (cos χ, sin χ) in (north, east).
inline Vec2 CourseVector(double course) { return {std::cos(course), std::sin(course)}; }
/// The right normal of a course χ: (−sin χ, cos χ) (the direction χ + 90°).
inline Vec2 RightNormal(double course) { return {-std::sin(course), std::cos(course)}; }
/// The course (bearing) of a vector: atan2(east, north) ∈ (−π, π]; 0 for the zero vector.
double CourseOf(const Vec2& v);
/// The z-component of the planar cross product a_N b_E − a_E b_N: > 0 when b is clockwise from a
/// (seen from above, north up). In (north, east) coordinates this is the usual x·y' − y·x'.
inline double Cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

// ---------------------------------------------------------------------------------------------
// Coordinated-turn kinematics (Beard & McLain 2012, ch. 9 and the wind triangle of ch. 2), (n, e, ψ):
//   ṅ = V cos ψ + w_N,   ė = V sin ψ + w_E,   ψ̇ = (g/V) tan φ.
// V is the airspeed (true, horizontal), ψ the heading of the air-relative velocity.
// ---------------------------------------------------------------------------------------------

/// (ṅ, ė, ψ̇). Requires V > 0 and |φ| < π/2.
Eigen::Vector3d CoordinatedTurnRates(double heading, double airspeed, double bank, const Vec2& wind = Vec2::Zero(),
                                     double gravity = kStandardGravity);
/// ψ̇ = (g/V) tan φ [rad/s], signed (+ right). Requires V > 0, |φ| < π/2.
double TurnRate(double airspeed, double bank, double gravity = kStandardGravity);
/// Still-air turn radius R = V²/(g |tan φ|) [m]; +inf for φ = 0.
double TurnRadius(double airspeed, double bank, double gravity = kStandardGravity);
/// Still-air period of a full turn T = 2πV/(g |tan φ|) [s]; +inf for φ = 0.
double TurnPeriod(double airspeed, double bank, double gravity = kStandardGravity);
/// The bank of a steady still-air turn of signed curvature κ (+ right): φ = atan(V² κ / g).
double BankForCurvature(double airspeed, double curvature, double gravity = kStandardGravity);
/// The minimum still-air turn radius at a bank limit: R_min = V²/(g tan φ_max). Requires
/// V > 0 and 0 < φ_max < π/2.
double MinimumTurnRadius(double airspeed, double max_bank, double gravity = kStandardGravity);
/// Ground velocity v_g = V (cos ψ, sin ψ) + w.
inline Vec2 GroundVelocity(double heading, double airspeed, const Vec2& wind = Vec2::Zero()) {
  return airspeed * CourseVector(heading) + wind;
}
/// Course over the ground χ = atan2(ė, ṅ) of the ground velocity (the wind triangle).
inline double GroundCourse(double heading, double airspeed, const Vec2& wind = Vec2::Zero()) {
  return CourseOf(GroundVelocity(heading, airspeed, wind));
}

// ---------------------------------------------------------------------------------------------
// Path-relative (Frenet) error dynamics. The path point at arc length s has position P(s), course
// χ_p(s) (tangent t = (cos χ_p, sin χ_p)), right normal n_R and curvature κ(s) = dχ_p/ds (+ right),
// so dt/ds = κ n_R and dn_R/ds = −κ t. The aircraft at p = P(s) + e_y n_R, with heading error
// e_ψ = ψ − χ_p, moves as (differentiate p, project on t and n_R):
//   ṡ    = (V cos e_ψ + w_t) / (1 − κ e_y)
//   ė_y  =  V sin e_ψ + w_n
//   ė_ψ  = (g/V) tan φ − κ (V cos e_ψ + w_t) / (1 − κ e_y)
// with the wind resolved in the path frame, w_t = w·t (along) and w_n = w·n_R (to the right). These
// are exact while 1 − κ e_y > 0 (the aircraft is on the path's side of its centre of curvature).
// On curved paths w_t, w_n turn with χ_p; the linearisation freezes them at the operating point.
// ---------------------------------------------------------------------------------------------

struct PathFrameWind {
  double along = 0.0;  ///< w_t = w·t [m/s] (tailwind > 0)
  double right = 0.0;  ///< w_n = w·n_R [m/s] (blowing to the right of the path > 0)
};
PathFrameWind WindInPathFrame(const Vec2& wind, double path_course);

struct PathErrorRates {
  double along_track = 0.0;    ///< ṡ [m/s]
  double cross_track = 0.0;    ///< ė_y [m/s]
  double heading_error = 0.0;  ///< ė_ψ [rad/s]
};
/// The exact rates above. Requires V > 0, |φ| < π/2 and 1 − κ e_y > 0.
PathErrorRates PathErrorDynamics(double cross_track, double heading_error, double airspeed, double bank,
                                 double curvature, const PathFrameWind& wind = {}, double gravity = kStandardGravity);

/// A point (x̄, φ̄, κ̄) at which the error dynamics are linearised, x = (e_y, e_ψ).
struct PathErrorOperatingPoint {
  double cross_track = 0.0;    ///< ē_y [m]
  double heading_error = 0.0;  ///< ē_ψ [rad]
  double bank = 0.0;           ///< φ̄ [rad]
  double curvature = 0.0;      ///< κ̄ [1/m]
  PathFrameWind wind;          ///< (w_t, w_n), frozen
};

/// Steady flight along a path of constant curvature κ (κ = 0: straight) in a frozen path-frame
/// wind: e_y = 0, ė_y = 0 gives the crab angle e_ψ = −asin(w_n/V), ė_ψ = 0 the bank
/// φ = atan(V κ (V cos e_ψ + w_t) / g). Requires |w_n| < V and a resulting |φ| < π/2.
PathErrorOperatingPoint SteadyPathFlight(double airspeed, double curvature, const PathFrameWind& wind = {},
                                         double gravity = kStandardGravity);

/// First-order model of the error dynamics about an operating point, x = (e_y, e_ψ), input φ,
/// curvature κ as a measured (previewed) disturbance:
///   ẋ ≈ A x + B φ + E κ + c,   A: 2×2, B: 2×1, E: 2×1, c: 2×1 (c = f(x̄, φ̄, κ̄) − A x̄ − B φ̄ − E κ̄).
/// With D = 1 − κ̄ ē_y and U = V cos ē_ψ + w_t:
///   A = [ 0                 V cos ē_ψ          ]   B = [ 0              ]   E = [ 0       ]
///       [ −κ̄² U / D²        κ̄ V sin ē_ψ / D    ]       [ g/(V cos² φ̄)  ]       [ −U / D² ]
/// About straight, wind-free flight (all zero) A = [0 V; 0 0], B = [0; g/V], E = [0; −V], c = 0.
/// The MPC follower appends the lateral states of eq. 48 (φ is one of them) to build its model.
struct PathErrorLinearisation {
  Eigen::Matrix2d A = Eigen::Matrix2d::Zero();
  Eigen::Vector2d B = Eigen::Vector2d::Zero();
  Eigen::Vector2d E = Eigen::Vector2d::Zero();
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
};
PathErrorLinearisation LinearisePathError(const PathErrorOperatingPoint& point, double airspeed,
                                          double gravity = kStandardGravity);

}  // namespace uavmpc::guidance
