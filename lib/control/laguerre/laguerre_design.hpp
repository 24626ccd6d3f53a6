#pragma once
/// Continuous-time Laguerre MPC design (Wang 2009, ch. 5–8; the paper's section 6, eqs. 10–47,
/// corrected as in docs/paper.md, "Section 6", and docs/algorithms.md). Everything here is computed once per run.
///
/// Sizes: nm plant states, m inputs, q outputs, n = nm + q augmented states, N_k Laguerre terms
/// of input k, nη = Σ N_k.
#include <vector>

#include "core/types.hpp"
#include "models/continuous_lti.hpp"

namespace uavmpc::control::laguerre {

/// Laguerre basis of one input (paper eqs. 14–17): L(τ) = e^{Ap τ} L(0),
///   Ap = −p I − 2p·tril(1, −1) (N×N),  L(0) = √(2p)·[1 … 1]ᵀ (N).  Orthonormal on [0, ∞).
struct LaguerreBasis {
  double pole = 0.0;  ///< p > 0 [1/s]
  int terms = 0;      ///< N ≥ 1
  Matrix Ap;          ///< N×N
  Vector L0;          ///< N
};
LaguerreBasis MakeBasis(double pole, int terms);
/// L(τ) (N).
Vector BasisAt(const LaguerreBasis& basis, double tau);
/// ∫_0^τ e^{αγ} L(γ) dγ = (Ap + αI)⁻¹ (e^{(Ap+αI)τ} − I) L(0) (N); α ≠ p (docs/algorithms.md, Laguerre constraints and
/// α-weighting).
Vector BasisIntegral(const LaguerreBasis& basis, double tau, double alpha = 0.0);

/// Augmented model (Wang's convention), state x = [ẋm; y]:
///   ẋ = A x + B u̇,  y = C x,  A = [Am 0; Cm 0] (n×n),  B = [Bm; Dm] (n×m),  C = [0 I_q] (q×n).
/// A direct feedthrough Dm enters the y-row of B (docs/algorithms.md, the Laguerre prediction model).
struct AugmentedModel {
  Matrix A, B, C;
  int nm = 0, m = 0, q = 0;
  int n() const { return nm + q; }
};
AugmentedModel Augment(const models::ContinuousLti& plant);

struct DesignSettings {
  std::vector<double> poles;  ///< p_k per input
  std::vector<int> terms;     ///< N_k per input
  double horizon = 1.0;       ///< Tp [s]
  Matrix Q;                   ///< n×n state weight (usually Cᵀ Q_y C)
  Vector rate_weight;         ///< r_k > 0 per input (R = diag(r_k), R_L = blockdiag(r_k I_{N_k}))
  double alpha = 0.0;         ///< exponential data weighting α ≥ 0 (Wang ch. 8)
  double beta = 0.0;          ///< prescribed degree of stability β ≥ 0 (Wang ch. 8); 0: none
  /// With α > 0 and β = 0: true designs with Q itself (the plain exponentially weighted cost),
  /// false with Q + 2αP∞ (the LQR limit kept). Not with β > 0 (InvalidArgument).
  bool plain_weighting = false;
  int quadrature_intervals = 0;  ///< Gauss–Legendre sub-intervals over [0, Tp]; 0: automatic
};

struct Design {
  AugmentedModel model;
  std::vector<LaguerreBasis> basis;
  int n_eta = 0;
  std::vector<int> offsets;      ///< start of η_k in η
  Matrix A_design;               ///< A − αI (n×n): the model the cost is designed on
  Matrix Q_design;               ///< Q, Q + 2αP∞, or Q + 2(α+β)P_β (n×n)
  Matrix Omega;                  ///< nη×nη: ∫_0^Tp φ Q φᵀ dτ + R_L
  Matrix Psi;                    ///< nη×n:  ∫_0^Tp φ Q e^{Aτ} dτ
  Matrix Lzero_t;                ///< m×nη: blockdiag(L_k(0)ᵀ)
  Matrix K;                      ///< m×n: K_mpc = Lzeroᵀ Ω⁻¹ Ψ;  u̇ = −K (x − x_s)
  double omega_condition = 0.0;  ///< cond₂(Ω)
  int quadrature_nodes = 0;
  double alpha = 0.0, beta = 0.0, horizon = 0.0;
};

/// φ(τ)ᵀ = [I_1(τ) … I_m(τ)] (n×nη) for the model A_d (A − αI in a design), from the Sylvester
/// equations A_d I_k − I_k Ap_kᵀ = −B_k L_k(τ)ᵀ + e^{A_d τ} B_k L_k(0)ᵀ, solved column by column
/// (Wang's Iint.m): X(:,i) = (A_d + pI)⁻¹ (Y(:,i) − 2p Σ_{j<i} X(:,j)). Requires −p_k ∉ eig(A_d).
Matrix PhiTranspose(const Matrix& A_d, const Matrix& B, const std::vector<LaguerreBasis>& basis, double tau);

/// Ω, Ψ by Gauss–Legendre quadrature (8 nodes) on sub-intervals short enough that
/// h·max(ρ(A_d), p_k, 1) ≤ 2, so the quadrature error is ~1e-13 relative whatever p·Tp is (no Van
/// Loan exponential over the whole horizon). Throws InvalidArgument for bad settings (one sentence
/// each) and NumericalError if −p_k ∈ eig(A − αI) (singular Sylvester equation) or a Riccati
/// equation needed by α/β has no stabilising solution.
Design DesignLaguerre(const AugmentedModel& model, const DesignSettings& settings);

/// The smallest |λ + p_k| over eig(A − αI) and inputs k, relative to max(1, p_k): a design is
/// singular when it is 0 (checked by the scenario loader, with a location).
double SylvesterSeparation(const AugmentedModel& model, const std::vector<double>& poles, double alpha);

}  // namespace uavmpc::control::laguerre
