#pragma once
/// Discrete state-space MPC (Wang 2009, "Model Predictive Control System Design and
/// Implementation Using MATLAB", ch. 1–4): design-time part (everything that does not depend on
/// the measurement). Sizes: nm plant states, nu inputs, ny outputs, n = nm + ny augmented states,
/// Np prediction horizon, nz decision variables.
///
/// Augmented model (Wang §1.2, embedded integrator), from the ZOH model x_m(k+1) = A_m x_m(k) + B_m u(k),
/// y(k) = C_m x_m(k) (D_m = 0):
///   x(k) = [Δx_m(k); y(k)]  (n),   A = [A_m 0; C_m A_m I]  (n×n),   B = [B_m; C_m B_m]  (n×nu),
///   C = [0 I]  (ny×n),   x(k+1) = A x(k) + B Δu(k),  y(k) = C x(k).
///
/// Parameterisation of the moves ΔU = [Δu(k); …; Δu(k+Np−1)] = T z  (Np·nu × nz):
///   classical (Wang §1.3): z = [Δu(k); …; Δu(k+Nc−1)], moves beyond Nc are zero
///     (nz = Nc·nu);
///   move blocking (the legacy cmpc/dmc blocking, docs/algorithms.md "DMC"; Wang §1.3
///     with the free moves placed at block starts): block lengths b_0, b_1, … ≥ 1 give the move
///     samples s_0 = 0, s_{b+1} = s_b + b_b; blocks starting at or beyond Np are dropped and the last
///     kept one extends (or is truncated) to Np, as in dmc. The input is held inside a block, so
///     Δu(k+j) ≠ 0 only at j = s_b: T_j = I_nu in column block b if j = s_b, T_j = 0 otherwise,
///     z = [Δu(k+s_0); Δu(k+s_1); …] (nz = Nc·nu with Nc the number of kept blocks). A scalar Nc is
///     the blocking [1, …, 1] (Nc ones, s_b = b);
///   discrete Laguerre (Wang §3.2–3.3): Δu_i(k+m) = L_i(m)ᵀ η_i per input i, with
///     L_i(m) the N_i discrete Laguerre functions of pole a_i (DiscreteLaguerreBasis), z = η
///     (nz = Σ N_i). a = 0 gives L(m) = e_{m+1}: the classical case with Nc = N.
///
/// Cost (Wang §1.3 and §1.5 with output weights; §3.3–3.4 for Laguerre; §4.4 for α):
///   J = Σ_{j=1}^{Np} α^{−2j} (x(k+j) − x_s(j))ᵀ Q̃ (x(k+j) − x_s(j)) + Σ_j α^{−2j} Δu(k+j)ᵀ R̃ Δu(k+j)
/// with x_s(j) = [0; r(k+j)] (so that for Q̃ = Cᵀ diag(q) C the first sum is Σ (y − r)ᵀ diag(q) (y − r)),
/// and the move cost written on the decision variables: classical and blocked Σ_{b<Nc} z_bᵀ R̃ z_b
/// (the scaled moves Δû(s_b) = α^{−s_b} Δu(k+s_b); the moves inside a block are zero, so this is the
/// whole second sum), Laguerre ηᵀ R_L η with R_L = blockdiag(r̃_i I_{N_i}) (Wang §3.3).
///
/// Exponential weighting (Wang ch. 4, §4.4): with α ≥ 1 the design works on the scaled
/// variables x̂(j) = α^{−j} x(k+j), Δû(j) = α^{−j} Δu(k+j) and the model Â = A/α, B̂ = B/α, which
/// has spectral radius < 1 for α > ρ(A): the prediction matrices stay bounded for long horizons.
/// Two variants:
///   kPlain  Q̃ = Q, R̃ = R: the exponentially weighted cost (it changes the closed loop; for
///           α > 1 stability is not guaranteed);
///   kStable Q̃ = α^{−2} Q + (1 − α^{−2}) P_∞, R̃ = α^{−2} R, with P_∞ the DARE solution of the
///           unweighted (A, B, Q, R) (Wang §4.4, MPC with asymptotic stability): the scaled problem's Riccati solution
///           is P_∞, so as Np, Nc → ∞ the gain is the unweighted DLQR gain and the closed loop is the same
///           (asymptotically stable). This is the default and what "exponential_weight" means.
/// For the Laguerre case Δû(j) = L(j)ᵀ η (the scaled moves are expanded, Wang §4.4), so the actual
/// move is Δu(k+j) = α^j L(j)ᵀ η.
///
/// Prediction (scaled): x̂(j) = Â^j x(k) + S_j z with S_0 = 0, S_j = Â S_{j−1} + B̂ T_{j−1} (n×nz),
/// T_m the rows of T for move m (nu×nz). Then (Wang §1.3.2 in this notation)
///   H  = Σ_j S_jᵀ Q̃ S_j + R_z                     (nz×nz)
///   G_x = Σ_j S_jᵀ Q̃ Â^j                          (nz×n)
///   G_r = [S_1ᵀ Q̃ E α^{−1}, …, S_Npᵀ Q̃ E α^{−Np}]   (nz×Np·ny),  E = [0; I_ny] (n×ny)
///   ½J = ½ zᵀ H z + zᵀ (G_x x(k) − G_r R) + const,  R = [r(k+1); …; r(k+Np)]
/// and, unconstrained, z = −H⁻¹ (G_x x − G_r R), Δu(k) = T_0 z = K_r R − K_x x (Wang §1.4:
/// K_x = K_mpc, K_r collapses to K_y when r is held over the horizon).
///
/// Constraints on the unscaled signals at the first N_con samples (Wang ch. 2, §2.4):
///   Δu(k+j) = α^j T_j z                                 j = 0 … N_con−1
///   u(k+j) = u(k−1) + Σ_{i≤j} α^i T_i z                  j = 0 … N_con−1
///   y(k+j) = C A^j x(k) + α^j C S_j z                    j = 1 … N_con
/// (classical and blocked: only the rows at the move samples j = s_b < N_con for Δu and u, since
/// T_j = 0 elsewhere: there Δu is zero and u equals its value at the block start; for scalar Nc
/// these are j < min(N_con, Nc). Laguerre: every j < N_con).
#include <vector>

#include "core/types.hpp"
#include "models/discretize.hpp"

namespace uavmpc::control::mpc {

/// Wang §1.2: the [Δx_m; y] model of a strictly proper discrete plant.
struct AugmentedModel {
  Matrix A, B, C;  ///< n×n, n×nu, ny×n
  int nm = 0, nu = 0, ny = 0;
  int n() const { return nm + ny; }
};
AugmentedModel Augment(const models::DiscreteLti& plant);

/// The first `length` samples of the N discrete Laguerre functions with pole a ∈ [0, 1)
/// (Wang §3.2.1, the discrete Laguerre network): row m is L(m)ᵀ, L(m+1) = A_l L(m), L(0) = √β [1, −a, a², …,
/// (−a)^{N−1}]ᵀ, β = 1 − a², A_l lower triangular with a on the diagonal and (−a)^{i−j−1} β below it. Sizes: length ×
/// N.
Matrix DiscreteLaguerreBasis(double a, int N, int length);

enum class ExponentialWeighting { kPlain, kStable };

struct DesignSettings {
  int prediction_horizon = 10;        ///< Np ≥ 1
  int control_horizon = 3;            ///< Nc, 1 ≤ Nc ≤ Np (classical only, when move_blocks is empty)
  std::vector<int> move_blocks;       ///< block lengths ≥ 1 (classical move blocking); empty: control_horizon
  std::vector<double> laguerre_pole;  ///< a_i ∈ [0, 1) per input; empty: classical parameterisation
  std::vector<int> terms;             ///< N_i ≥ 1 per input (Laguerre)
  Matrix Q;                           ///< n×n state weight on the augmented state (≥ 0), e.g. Cᵀ diag(q) C
  Vector move_weight;                 ///< R = diag(r_i), r_i ≥ 0 (nu; 0 only while H stays positive definite)
  double alpha = 1.0;                 ///< exponential weight α ≥ 1 (1: none)
  ExponentialWeighting weighting = ExponentialWeighting::kStable;
};

struct Design {
  AugmentedModel model;
  bool laguerre = false;
  bool blocked = false;           ///< classical moves given as blocks (DesignSettings::move_blocks)
  int Np = 0, Nc = 0, nz = 0;     ///< Nc: free moves per input (classical/blocked), Np for Laguerre
  std::vector<int> move_samples;  ///< classical/blocked: the samples s_b of the free moves (Nc)
  std::vector<int> move_blocks;   ///< classical/blocked: the kept block lengths, the last one to Np (sum Np)
  double alpha = 1.0;
  Matrix Q_tilde, R_tilde;  ///< n×n, nu×nu: the weights of the scaled problem
  Matrix P_inf;             ///< n×n DARE solution (kStable with α > 1 only)
  Matrix T;                 ///< Np·nu × nz, scaled moves ΔÛ = T z
  Vector Rz;                ///< nz, diagonal move cost on z
  Matrix H;                 ///< nz×nz
  Matrix Gx;                ///< nz×n
  Matrix Gr;                ///< nz×Np·ny
  Matrix Gr0;               ///< nz×ny: Σ_j of G_r's blocks (G_r R = G_r0 r for a reference constant over the horizon)
  Matrix K_x;               ///< nu×n  (K_mpc)
  Matrix K_r;               ///< nu×Np·ny (reference preview gain)
  Matrix K_r0;              ///< nu×ny: Σ_j of K_r's blocks (reference held over the horizon, Wang's K_y)
  Matrix Hinv_T0t;          ///< nz×nu: H⁻¹ T_0ᵀ (unused outside tests)
  double hessian_condition = 0;  ///< σ_max/σ_min of H
  std::vector<Matrix> S;         ///< S_1 … S_Np (n×nz each), kept for the constraint rows
  std::vector<Matrix> CA;        ///< C A^j (ny×n), j = 1 … Np (unscaled free response)
};

/// Everything above, once (throws InvalidArgument for bad settings — a zero move weight with the
/// kStable weighting and α > 1 among them —, NumericalError if the DARE of kStable fails or the
/// Hessian is not positive definite; a zero move weight (Wang's Example 1.2, r_w = 0) is accepted
/// while cond₂(H) ≤ control::kMaxZeroWeightCondition, control/conditioning.hpp).
Design DesignMpc(const models::DiscreteLti& plant, const DesignSettings& settings);

}  // namespace uavmpc::control::mpc
