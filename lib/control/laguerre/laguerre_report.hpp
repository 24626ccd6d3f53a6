#pragma once
/// The design review of a Laguerre MPC (uavmpc info): gain, nominal closed-loop eigenvalues
/// eig(A − B K_mpc) (with the observer also eig(A − K_ob C), by separation), cond(Ω), the LQR
/// gain for the same Q, R (CARE, SLICOT) and the relative distance ‖K_mpc − K_LQR‖₂/‖K_LQR‖₂,
/// and warnings. Sizes: K m×n, eigenvalues n (+ n with the observer).
#include <complex>
#include <string>
#include <vector>

#include "control/laguerre/laguerre_controller.hpp"

namespace uavmpc::control::laguerre {

struct DesignReport {
  Matrix K;                                       ///< m×n, u̇ = −K (x − x_s)
  std::vector<std::complex<double>> closed_loop;  ///< eig(A − B K)
  std::vector<std::complex<double>> observer;     ///< eig(A − K_ob C) (empty without observer)
  Matrix K_lqr;                                   ///< m×n (empty if the CARE failed)
  double lqr_distance = 0.0;                      ///< ‖K − K_lqr‖₂ / ‖K_lqr‖₂ (NaN if no LQR)
  double omega_condition = 0.0;
  double sylvester_separation = 0.0;  ///< min |λ(A − αI) + p_k| / max(1, p_k)
  std::vector<std::string> warnings;
};

DesignReport ReviewDesign(const LaguerreController& controller);

}  // namespace uavmpc::control::laguerre
