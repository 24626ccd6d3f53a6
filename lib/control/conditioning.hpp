#pragma once
/// The 2-norm condition number of a symmetric matrix from its eigenvalues.
/// For symmetric H the singular values are |λ_i(H)| (H = QΛQᵀ is an SVD up to the signs), so
///   σ_max = max_i |λ_i|,  σ_min = min_i |λ_i|,  cond₂(H) = σ_max / σ_min,
/// from a symmetric eigenvalue solve (Householder tridiagonalisation + implicit QR, eigenvalues
/// only), far cheaper than the two-sided Jacobi SVD of the same n×n matrix and equal to it within
/// rounding (both are backward stable: errors ≈ n·ε·σ_max absolute).
#include "core/types.hpp"

namespace uavmpc::control {

struct SymmetricSpectrum {
  double sigma_max = 0.0;  ///< max |λ|
  double sigma_min = 0.0;  ///< min |λ|
  /// σ_max/σ_min, +inf when σ_min = 0.
  double condition() const;
};

/// Extreme singular values of a symmetric n×n matrix (only its lower triangle is read); n ≥ 1.
SymmetricSpectrum SymmetricSingularValues(const Matrix& H);

/// A zero move weight (Wang's r_w = 0, the legacy uwt = 0) leaves the QP Hessian without its
/// regularising diagonal; `mpc` and `dmc` accept it while cond₂(H) stays at or below this.
inline constexpr double kMaxZeroWeightCondition = 1e12;

/// Throws NumericalError naming the condition number when it exceeds kMaxZeroWeightCondition (or
/// is not finite); `hessian` names the matrix in the message ("the Hessian", "the move Hessian").
void DemandDefiniteWithZeroMoveWeight(double condition, const char* hessian);

}  // namespace uavmpc::control
