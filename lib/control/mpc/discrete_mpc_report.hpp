#pragma once
/// Design review of the discrete state-space MPC (uavmpc info): K_mpc = K_x (nu×n on [Δx_m; y]),
/// K_r0 (nu×ny, reference held), the DLQR gain of the augmented model for the same Q, R (DARE,
/// SLICOT) and ‖K_x − K_lqr‖₂/‖K_lqr‖₂, cond(H), the nominal closed-loop eigenvalues
/// eig(A − B K_x) of the augmented model (Wang §1.4.1; n of them) and warnings.
#include <complex>
#include <string>
#include <vector>

#include "control/mpc/discrete_mpc_controller.hpp"

namespace uavmpc::control::mpc {

struct DesignReport {
  Matrix K, K_r0;                                 ///< nu×n, nu×ny
  std::vector<std::complex<double>> closed_loop;  ///< eig(A − B K) (z-plane)
  double spectral_radius = 0.0;
  Matrix K_lqr;               ///< nu×n (empty if the DARE failed)
  double lqr_distance = 0.0;  ///< NaN without LQR
  double hessian_condition = 0.0;
  std::vector<std::string> warnings;
};

DesignReport ReviewDesign(const DiscreteMpcController& controller);

}  // namespace uavmpc::control::mpc
