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

}  // namespace uavmpc::control
