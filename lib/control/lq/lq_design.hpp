#pragma once
/// Linear-quadratic state feedback with integral action on tracked outputs: the LQR (continuous
/// CARE or discrete DARE, SLICOT via lib/estimation/riccati) and the receding-horizon LQ of the
/// paper's eqs. 5–9, whose Riccati ODE is integrated by the project's CVODE wrapper.
///
/// Sizes: n plant states, m inputs, q plant outputs, nt tracked outputs (a subset of the q),
/// na = n + nt augmented states [x; z], z the integrals of the tracking errors.
///
/// Tracking model (integral action, "servo" LQ; Franklin, Powell & Emami-Naeini §7.10):
///   continuous  d/dt [x; z] = A_a [x; z] + B_a u + [0; I] r_t,
///               A_a = [A 0; −C_t 0] (na×na),  B_a = [B; −D_t] (na×m)
///   sampled     [x; z]_{k+1} = Φ_a [x; z]_k + Γ_a u_k + [0; Δt I] r_t,
///               Φ_a = [Φ 0; −Δt C_t I],  Γ_a = [Γ; −Δt D_t]  (Φ, Γ: ZOH of (A, B) at Δt)
/// The sampled model is exactly the controller as implemented: the integrator is advanced by
/// z_{k+1} = z_k + Δt (r_t(k) − y_t(k)) from the sampled measurement.
/// Control law (sampled, held):  u_k = N_u r_t − K_x (x_k − N_x r_t) − K_z z_k,  K = [K_x K_z] (m×na),
/// (N_x, N_u) the least-norm solution of [A B; C_t D_t] [N_x; N_u] = [0; I] (reference feed-forward,
/// zero if disabled).
#include <complex>
#include <vector>

#include "core/types.hpp"
#include "models/continuous_lti.hpp"
#include "ode/cvode_integrator.hpp"

namespace uavmpc::control::lq {

struct TrackingModel {
  Matrix A, B;               ///< continuous augmented (na×na, na×m)
  Matrix Phi, Gamma;         ///< sampled augmented (na×na, na×m)
  Matrix Ct, Dt;             ///< tracked rows of C, D (nt×n, nt×m)
  Matrix Nx, Nu;             ///< feed-forward (n×nt, m×nt); zero without feed-forward
  std::vector<int> tracked;  ///< indices of the tracked outputs among the plant's q
  int n = 0, m = 0, nt = 0;
  double dt = 0.0;
  int na() const { return n + nt; }
};

/// Builds the tracking model. integral = false: no z states (nt = 0 in A_a), the tracked outputs
/// are then only used by the feed-forward. Throws InvalidArgument for bad sizes or indices.
TrackingModel MakeTrackingModel(const models::ContinuousLti& plant, const std::vector<int>& tracked, double dt,
                                bool integral, bool feedforward);

struct LqrDesign {
  Matrix K;               ///< m×na
  Matrix P;               ///< na×na, the CARE or DARE solution
  double residual = 0.0;  ///< relative residual reported by SolveCare/SolveDare
  bool discrete = true;
  std::vector<std::complex<double>> sampled_eigenvalues;  ///< eig(Φ_a − Γ_a K), z-plane
};

/// discrete: DARE on (Φ_a, Γ_a) with cost Σ ξᵀQξ + uᵀRu; else CARE on (A_a, B_a) with ∫ ξᵀQξ + uᵀRu.
/// Q na×na ≥ 0, R m×m > 0. NumericalError if no stabilising solution.
LqrDesign DesignLqr(const TrackingModel& model, const Matrix& Q, const Matrix& R, bool discrete);

/// The Riccati ODE of the paper's eq. 7 in reversed time τ = T_p − t (so CVODE runs forwards):
///   dP/dτ = P A + Aᵀ P + Q − P B R⁻¹ Bᵀ P,   P(τ = 0) = S          (A n×n, B n×m, P n×n)
/// integrated with the n² entries of P as the ODE state (symmetrised at every evaluation).
/// Returns P at every τ in `taus` (non-decreasing, ≥ 0). stats (optional) receives CVODE's counters.
std::vector<Matrix> IntegrateRiccati(const Matrix& A, const Matrix& B, const Matrix& Q, const Matrix& R,
                                     const Matrix& S, const std::vector<double>& taus,
                                     const ode::IntegratorSettings& settings, ode::IntegratorStats* stats = nullptr);

/// The integrator settings the design uses: Adams (non-stiff), rtol 1e-10, atol 1e-12·max(1, ‖S‖, ‖Q‖).
ode::IntegratorSettings RiccatiIntegratorSettings();

enum class RhlqMode { kReceding, kFiniteHorizon };

struct RhlqDesign {
  RhlqMode mode = RhlqMode::kReceding;
  double horizon = 0.0;        ///< T_p [s]
  Matrix F0;                   ///< m×na: F(0; T_p) = R⁻¹ B_aᵀ P(t = 0)   (paper eq. 9)
  std::vector<Matrix> F;       ///< finite horizon: F(t_k), t_k = kΔt, k = 0 … K−1, K = round(T_p/Δt)
  Matrix P0;                   ///< P(t = 0)
  ode::IntegratorStats stats;  ///< CVODE counters of the design integration
  std::vector<std::complex<double>> sampled_eigenvalues;  ///< eig(Φ_a − Γ_a F0)
};

/// Receding-horizon LQ on the continuous tracking model (A_a, B_a): P from the Riccati ODE over
/// [0, T_p] with P(T_p) = S (na×na ≥ 0). Receding: F0 only; finite horizon: F at every sample too.
RhlqDesign DesignRhlq(const TrackingModel& model, const Matrix& Q, const Matrix& R, const Matrix& S, double horizon,
                      RhlqMode mode);

/// ‖F(0; T_p) − K_lqr‖₂ for each T_p in `horizons` (increasing), from one integration of the
/// Riccati ODE; K_lqr the continuous CARE gain for the same Q, R.
std::vector<double> GainConvergence(const TrackingModel& model, const Matrix& Q, const Matrix& R, const Matrix& S,
                                    const std::vector<double>& horizons, const Matrix& K_lqr);

std::vector<std::complex<double>> Eigenvalues(const Matrix& M);

}  // namespace uavmpc::control::lq
