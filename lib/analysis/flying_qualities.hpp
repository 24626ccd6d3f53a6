#pragma once
/// Lateral-directional flying qualities per MIL-F-8785C (Class I: small, light airplanes), Tables
/// VI–IXa (the thresholds below; also tabulated in docs/analysis.md, "Flying qualities"), and the
/// loop-margin requirement of MIL-F-9490D (gain margin ≥ 6 dB, phase margin ≥ 45°).
///
/// CAVEAT (reported with every grade): the dimensional limits (ω_n floors, τ_R, T2, time to
/// bank) were written for full-size aircraft and do not Froude-scale to small UAVs; the levels
/// are a yardstick, not a certification.
///
/// Pure numerics: no I/O. Bad arguments throw uavmpc::InvalidArgument.
#include <optional>
#include <string>
#include <vector>

#include "analysis/linear_loop.hpp"
#include "core/types.hpp"

namespace uavmpc::analysis {

/// MIL-F-8785C flight-phase category: A rapid manoeuvring, B cruise/climb/loiter, C terminal
/// (take-off, approach, landing).
enum class FlightPhase { kA, kB, kC };
const char* ToString(FlightPhase phase);

/// 1, 2, 3; 4 = "worse than Level 3"; 0 = not graded (the quantity is undefined).
using Level = int;
std::string LevelName(Level level);

/// Table VI (Dutch roll), minima (ζ, ζω_n [rad/s], ω_n [rad/s]) per level:
///   Level 1: A 0.19/0.35/1.0, B 0.08/0.15/0.4, C 0.08/0.15/1.0; Level 2: 0.02/0.05/0.4;
///   Level 3: ζ ≥ 0, ω_n ≥ 0.4 (no ζω_n floor). The ω_n²|φ/β| > 20 add-on is not applied.
Level GradeDutchRoll(FlightPhase phase, double zeta, double zeta_wn, double wn);
/// Table VII, roll-mode time constant τ_R [s] maxima: L1 A,C 1.0 / B 1.4; L2 A,C 1.4 / B 3.0; L3 10.
Level GradeRollMode(FlightPhase phase, double tau_r);
/// Table VIII, spiral time to double T2 [s] minima: L1 A,C 12 / B 20; L2 8; L3 4. A stable (or
/// neutral, T2 = +inf) spiral is Level 1.
Level GradeSpiral(FlightPhase phase, double time_to_double);
/// Table IXa (Class I): time to bank through bank_angle(phase) [s] maxima:
///   A 60°: 1.3/1.7/2.6; B 60°: 1.7/2.5/3.4; C 30°: 1.3/1.8/2.6. NaN (never reached) is Level 4.
Level GradeTimeToBank(FlightPhase phase, double time);
/// The bank angle of Table IXa for the category [deg]: 60 (A, B), 30 (C).
double TimeToBankAngle(FlightPhase phase);
/// MIL-F-9490D: gain margin ≥ 6 dB and phase margin ≥ 45°.
bool MeetsMilF9490D(double gain_margin_db, double phase_margin_deg);

/// The state indices of the lateral roles in the analysed system's state vector.
struct LateralStates {
  Index v = -1, p = -1, r = -1, phi = -1;
};

/// Modes identified from the eigenstructure of the (closed-loop) system: for eigenvalue k with
/// right/left eigenvectors v_k, w_k (W = V⁻¹), the participation of state i is
/// |w_ki v_ik| (Pérez-Arriaga, Verghese & Schweppe 1982; scale-invariant). Continuous poles
/// s_k (a discrete loop maps z by s = ln z/Δt first; poles at the origin are skipped). Only modes
/// the aircraft takes part in are candidates: normalised participation (Σ_i = 1) of the four
/// declared states ≥ 1e-3 (pure controller modes, e.g. a DMC loop's ring of z^N ≈ ε roots, are
/// ~1e-5). Eigenvalues of the plain QR that match none of Eigenvalues()' (the scattered zero
/// cluster) are skipped. For a closed loop this is a heuristic: check it against the pole table.
///   Dutch roll: the oscillatory pair with the largest participation of v + r.
///   roll mode:  the real mode with the largest participation of p;
///   spiral:     among the other real modes, the one with the largest participation of φ.
/// Not found: NaN fields and found = false (e.g. no oscillatory mode: Dutch roll not graded).
struct LateralModes {
  bool dutch_roll_found = false, roll_found = false, spiral_found = false;
  Complex dutch_roll_s, roll_s, spiral_s;
  double dutch_roll_zeta = 0, dutch_roll_wn = 0, dutch_roll_zeta_wn = 0;
  double roll_time_constant = 0;     ///< τ_R = −1/s_roll [s] (NaN if the roll root is unstable)
  double spiral_time_to_double = 0;  ///< ln 2/s_spiral if unstable, +inf if stable
};

/// A: the continuous system (n×n, continuous = true) or the discrete closed-loop matrix
/// (continuous = false, sample_period > 0). roles index into A's states.
LateralModes IdentifyLateralModes(const Matrix& A, bool continuous, double sample_period, const LateralStates& roles);

struct FlyingQualities {
  FlightPhase phase = FlightPhase::kB;
  LateralModes modes;
  Level dutch_roll = 0, roll_mode = 0, spiral = 0, time_to_bank = 0;
  double time_to_bank_s = 0.0;  ///< NaN if not simulated or not reached
};
/// Grades the identified modes, and the time to bank when one was simulated (empty: not graded;
/// NaN: simulated but the bank angle was never reached, Level 4).
FlyingQualities GradeFlyingQualities(FlightPhase phase, const LateralModes& modes, std::optional<double> time_to_bank);

}  // namespace uavmpc::analysis
