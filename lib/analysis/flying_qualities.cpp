#include "analysis/flying_qualities.hpp"

#include <cmath>
#include <limits>

#include "core/constants.hpp"
#include "core/error.hpp"
#include "core/linalg.hpp"

namespace uavmpc::analysis {
namespace {

/// Level from "larger is better" minima (L1, L2, L3).
Level AtLeast(double x, double l1, double l2, double l3) {
  if (std::isnan(x)) return 0;
  if (x >= l1) return 1;
  if (x >= l2) return 2;
  if (x >= l3) return 3;
  return 4;
}
/// Level from "smaller is better" maxima.
Level AtMost(double x, double l1, double l2, double l3) {
  if (x <= l1) return 1;
  if (x <= l2) return 2;
  if (x <= l3) return 3;
  return 4;  // also NaN (never reached)
}
}  // namespace

const char* ToString(FlightPhase phase) {
  switch (phase) {
    case FlightPhase::kA:
      return "A";
    case FlightPhase::kB:
      return "B";
    case FlightPhase::kC:
      return "C";
  }
  return "?";
}

std::string LevelName(Level level) {
  switch (level) {
    case 1:
      return "Level 1";
    case 2:
      return "Level 2";
    case 3:
      return "Level 3";
    case 4:
      return "worse than Level 3";
    default:
      return "not graded";
  }
}

Level GradeDutchRoll(FlightPhase phase, double zeta, double zeta_wn, double wn) {
  if (std::isnan(zeta) || std::isnan(zeta_wn) || std::isnan(wn)) return 0;
  double z1 = 0.08, zw1 = 0.15, w1 = 0.4;
  if (phase == FlightPhase::kA) z1 = 0.19, zw1 = 0.35, w1 = 1.0;
  if (phase == FlightPhase::kC) w1 = 1.0;
  if (zeta >= z1 && zeta_wn >= zw1 && wn >= w1) return 1;
  if (zeta >= 0.02 && zeta_wn >= 0.05 && wn >= 0.4) return 2;
  if (zeta >= 0.0 && wn >= 0.4) return 3;
  return 4;
}

Level GradeRollMode(FlightPhase phase, double tau_r) {
  if (std::isnan(tau_r)) return 4;  // an unstable roll root
  UAVMPC_DEMAND(tau_r >= 0.0, "the roll-mode time constant must be >= 0");
  return phase == FlightPhase::kB ? AtMost(tau_r, 1.4, 3.0, 10.0) : AtMost(tau_r, 1.0, 1.4, 10.0);
}

Level GradeSpiral(FlightPhase phase, double t2) {
  if (std::isnan(t2)) return 0;
  UAVMPC_DEMAND(t2 > 0.0, "the spiral time to double must be > 0");
  return AtLeast(t2, phase == FlightPhase::kB ? 20.0 : 12.0, 8.0, 4.0);
}

double TimeToBankAngle(FlightPhase phase) { return phase == FlightPhase::kC ? 30.0 : 60.0; }

Level GradeTimeToBank(FlightPhase phase, double t) {
  switch (phase) {
    case FlightPhase::kA:
      return AtMost(t, 1.3, 1.7, 2.6);
    case FlightPhase::kB:
      return AtMost(t, 1.7, 2.5, 3.4);
    case FlightPhase::kC:
      return AtMost(t, 1.3, 1.8, 2.6);
  }
  return 0;
}

bool MeetsMilF9490D(double gm_db, double pm_deg) { return gm_db >= 6.0 && pm_deg >= 45.0; }

LateralModes IdentifyLateralModes(const Matrix& A, bool continuous, double dt, const LateralStates& roles) {
  const Index n = A.rows();
  UAVMPC_DEMAND(A.cols() == n && n >= 1, "the system matrix must be square and non-empty");
  for (Index i : {roles.v, roles.p, roles.r, roles.phi})
    UAVMPC_DEMAND(i >= 0 && i < n, "every lateral role (v, p, r, phi) needs a state index within the system");
  UAVMPC_DEMAND(continuous || dt > 0.0, "a discrete system needs a sample period > 0");
  const linalg::EigenDecomposition es = linalg::EigenDecompose(A);
  const Eigen::MatrixXcd& V = es.vectors;
  const Eigen::MatrixXcd W = V.inverse();  // rows: left eigenvectors, W V = I
  LateralModes m;
  m.dutch_roll_s = m.roll_s = m.spiral_s = Complex(kNaN, kNaN);
  double best_dr = -1, best_roll = -1;
  Index roll_k = -1;
  std::vector<Complex> s(static_cast<std::size_t>(n));
  std::vector<bool> skip(static_cast<std::size_t>(n), false);
  // Reliable eigenvalues (the zero cluster deflated, see Eigenvalues()): an eigenvalue of the
  // plain QR that matches none of them is a scattered member of that cluster and is skipped.
  const ComplexVector reliable = Eigenvalues(A);
  auto part = [&](Index i, Index k) {
    double total = 0.0;
    for (Index j = 0; j < n; ++j) total += std::abs(W(k, j) * V(j, k));
    return std::abs(W(k, i) * V(i, k)) / total;  // normalised: Σ_i = 1 per mode
  };
  for (Index k = 0; k < n; ++k) {
    const Complex z = es.values(k);
    const auto kk = static_cast<std::size_t>(k);
    double nearest = kInf;
    for (Index j = 0; j < reliable.size(); ++j) nearest = std::min(nearest, std::abs(reliable(j) - z));
    if (nearest > 1e-6 * std::max(1.0, std::abs(z))) skip[kk] = true;
    if (!continuous && std::abs(z) < 1e-10) skip[kk] = true;
    // A mode the aircraft takes part in: the declared lateral states carry at least 1e-3 of its
    // (normalised) participation; below that it is a controller mode (a DMC loop's prediction
    // states mirror the plant, so aircraft modes of the loop are shared: 0.1–0.3 is typical).
    if (part(roles.v, k) + part(roles.p, k) + part(roles.r, k) + part(roles.phi, k) < 1e-3) skip[kk] = true;
    s[kk] = continuous ? z : (std::abs(z) < 1e-10 ? Complex(-kInf, 0) : std::log(z) / dt);
  }
  auto oscillatory = [&](Index k) {
    // Continuous: Im s ≠ 0. Discrete: a complex z (a negative real z is a Nyquist-frequency
    // artefact of the sampling, not an aircraft oscillation).
    const Complex z = es.values(k);
    return std::abs(z.imag()) > 1e-9 * std::max(1.0, std::abs(z));
  };
  for (Index k = 0; k < n; ++k) {
    if (skip[static_cast<std::size_t>(k)]) continue;
    const Complex sk = s[static_cast<std::size_t>(k)];
    if (oscillatory(k)) {
      if (sk.imag() <= 0) continue;  // one of each pair
      const double pr = part(roles.v, k) + part(roles.r, k);
      if (pr > best_dr) {
        best_dr = pr;
        m.dutch_roll_found = true;
        m.dutch_roll_s = sk;
      }
    } else if (part(roles.p, k) > best_roll) {
      best_roll = part(roles.p, k);
      roll_k = k;
    }
  }
  if (roll_k >= 0) {
    m.roll_found = true;
    m.roll_s = s[static_cast<std::size_t>(roll_k)];
  }
  double best_sp = -1;
  for (Index k = 0; k < n; ++k) {
    if (skip[static_cast<std::size_t>(k)] || oscillatory(k) || k == roll_k) continue;
    if (part(roles.phi, k) > best_sp) {
      best_sp = part(roles.phi, k);
      m.spiral_found = true;
      m.spiral_s = s[static_cast<std::size_t>(k)];
    }
  }
  if (m.dutch_roll_found) {
    const Mode md = ModeOfContinuousPole(m.dutch_roll_s);
    m.dutch_roll_wn = md.natural_frequency;
    m.dutch_roll_zeta = md.damping;
    m.dutch_roll_zeta_wn = -m.dutch_roll_s.real();
  } else {
    m.dutch_roll_wn = m.dutch_roll_zeta = m.dutch_roll_zeta_wn = kNaN;
  }
  m.roll_time_constant = m.roll_found && m.roll_s.real() < 0 ? -1.0 / m.roll_s.real() : kNaN;
  // A root within 1e-9 1/s of 0 is neutral (e.g. the bank angle of a roll-rate loop): T2 = +inf.
  if (m.spiral_found)
    m.spiral_time_to_double = m.spiral_s.real() > 1e-9 ? std::log(2.0) / m.spiral_s.real() : kInf;
  else
    m.spiral_time_to_double = kNaN;
  return m;
}

FlyingQualities GradeFlyingQualities(FlightPhase phase, const LateralModes& modes, std::optional<double> ttb) {
  FlyingQualities f;
  f.phase = phase;
  f.modes = modes;
  f.dutch_roll = modes.dutch_roll_found
                     ? GradeDutchRoll(phase, modes.dutch_roll_zeta, modes.dutch_roll_zeta_wn, modes.dutch_roll_wn)
                     : 0;
  f.roll_mode = modes.roll_found ? GradeRollMode(phase, modes.roll_time_constant) : 0;
  f.spiral = modes.spiral_found ? GradeSpiral(phase, modes.spiral_time_to_double) : 0;
  f.time_to_bank_s = ttb ? *ttb : kNaN;
  f.time_to_bank = ttb ? GradeTimeToBank(phase, *ttb) : 0;
  return f;
}

}  // namespace uavmpc::analysis
