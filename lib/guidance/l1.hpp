#pragma once
/// L1 nonlinear guidance: S. Park, J. Deyst & J. P. How, "A New Nonlinear Guidance Logic for
/// Trajectory Tracking", AIAA Guidance, Navigation and Control Conference, AIAA 2004-4900, in the
/// form ArduPilot flies it (libraries/AP_L1_Control/AP_L1_Control.cpp: period/damping
/// parameterisation, 45° capture angle, cross-track integrator, PD loiter law) and PX4's
/// ecl_l1_pos_controller shares. Conventions of guidance/kinematics.hpp (a > 0 and φ > 0: turn right).
///
/// Straight line from A to B (unit tangent t, course χ_AB), aircraft at p with ground velocity v_g
/// (ground speed V_g, course χ):
///   L1 = ζ P V_g / π,   K_L1 = 4ζ²
///   η2 = atan2(v_g × t, v_g·t) = χ_AB − χ            (velocity to path direction)
///   η1 = asin(clip(−e_y / L1, ±0.7071)) + I           (to the L1 point; capture angle ≤ 45°)
///   η  = clip(η1 + η2, ±π/2),   a_cmd = K_L1 V_g² / L1 · sin η
///   I ← clip(I + k_i η1 Δt, ±0.1) while |η1| < 5° (k_i = NAVL1_XTRACK_I; Δt clipped to 0.1 s, I reset
///   when Δt > 1 s, as in ArduPilot)
/// and ArduPilot's two special cases: more than L1 from A and behind it (along-track / distance to A
/// < −0.7071, i.e. outside a ±135° cone ahead of A) → aim at A, η = angle from v_g to the direction
/// to A; more than 3 s of ground speed beyond B → aim at B.
/// Linearised about the line with ideal bank (docs/guidance.md, "L1 on a straight line"):
///   ë_y + 2ζω ė_y + ω² e_y = 0,  ω = 2π/P — the damping ζ and the undamped period P, for any V_g.
///
/// Loiter (ArduPilot update_loiter) about centre c, radius R, direction d = +1 clockwise, −1 ccw:
/// with u = (p − c)/|p − c|, the capture law aims at the centre (η from v_g to −u, L1 law above),
/// the circle law is PD on the radial error plus the centripetal term,
///   a_circ = d·(ω² (|p − c| − R) + 2ζω (v_g·u) + v_t² / max(R/2, |p − c|)),  v_t = d·(u × v_g),
/// (the PD part held ≥ 0 when flying outwards the wrong way round) and the aircraft flies the capture
/// law while outside the circle and d·a_cap < d·a_circ, the circle law otherwise.
///
/// Fly-by arcs: the loiter law about the arc's centre with its radius and turn direction — what
/// ArduPilot's AP_L1_Control::follow_path does for a curved path section (it does not apply the
/// radius scaling with altitude there). Not modelled: ArduPilot's _prevent_indecision (a sign
/// latch for |η| > 0.9π when flying away from the target) and its pitch correction of the bank.
///
/// Bank command: φ_cmd = atan(a_cmd / g), clipped to ±φ_max (level flight).
/// Defaults: P = 17 s, ζ = 0.75, k_i = 0.02 — ArduPilot's NAVL1_PERIOD, NAVL1_DAMPING, NAVL1_XTRACK_I
/// (AP_L1_Control.cpp; NAVL1_PERIOD was 20 s in older releases, PX4's FW_L1_PERIOD is 20 or 25 s
/// with FW_L1_DAMPING 0.75); φ_max = 45° (ArduPlane's LIM_ROLL_CD = 4500 cdeg, HEAD_MAX in config.h).
#include "guidance/kinematics.hpp"
#include "guidance/path.hpp"

namespace uavmpc::guidance {

struct L1Parameters {
  double period = 17.0;                  ///< P [s] (NAVL1_PERIOD)
  double damping = 0.75;                 ///< ζ (NAVL1_DAMPING)
  double xtrack_i_gain = 0.02;           ///< k_i [1/s] (NAVL1_XTRACK_I); 0 disables the integrator
  double max_bank = 45.0 * kPi / 180.0;  ///< φ_max [rad] (ArduPlane LIM_ROLL_CD)
  double gravity = kStandardGravity;
};

enum class L1Mode {
  kLine,           ///< tracking the line A → B
  kToWaypoint,     ///< behind A or beyond B: aiming at the waypoint
  kLoiterCapture,  ///< outside the circle, aiming at its centre
  kLoiterCircle,   ///< on the circle (PD + centripetal)
};

struct L1Command {
  double lateral_acceleration = 0.0;    ///< a_cmd [m/s²], + right (before the bank limit)
  double bank = 0.0;                    ///< φ_cmd [rad]
  double eta = 0.0;                     ///< η [rad] (0 in circle mode)
  double l1_distance = 0.0;             ///< L1 [m]
  Vec2 reference_point = Vec2::Zero();  ///< the L1 reference point (for plots): p + L1 (cos, sin)(χ_AB + η1)
                                        ///< on a line, the aim direction otherwise; on the circle the
                                        ///< point of the circle a chord L1 ahead
  L1Mode mode = L1Mode::kLine;
};

class L1Guidance {
 public:
  explicit L1Guidance(const L1Parameters& parameters = {});
  /// Clears the cross-track integrator.
  void Reset() { integrator_ = 0.0; }
  /// Follows a path tracker's answer: a line segment by the line law from its start to its end, an
  /// arc (or orbit) by the loiter law about its centre. Δt [s] is the time since the last call
  /// (for the integrator). Allocation-free.
  L1Command Update(const Vec2& position, const Vec2& ground_velocity, const TrackPoint& track, double dt);
  /// The line law from a to b (a ≠ b; if they coincide the aircraft aims at b).
  L1Command Line(const Vec2& position, const Vec2& ground_velocity, const Vec2& a, const Vec2& b, double dt);
  /// The loiter law (radius > 0).
  L1Command Loiter(const Vec2& position, const Vec2& ground_velocity, const Vec2& centre, double radius,
                   TurnDirection direction) const;
  /// φ = clip(atan(a/g), ±φ_max).
  double Bank(double lateral_acceleration) const;
  /// L1 = ζ P V_g / π [m].
  double L1Distance(double ground_speed) const;
  double integrator() const { return integrator_; }
  const L1Parameters& parameters() const { return parameters_; }

 private:
  L1Command Finish(L1Command command) const;
  L1Parameters parameters_;
  double integrator_ = 0.0;
};

}  // namespace uavmpc::guidance
