#pragma once
/// Algebraic Riccati equations, solved by SLICOT's Schur method (SB02MD, Laub 1979) behind
/// Eigen-typed functions, each with a residual check.
///
///   CARE:  AᵀX + XA − X B R⁻¹ Bᵀ X + Q = 0,                  K = R⁻¹ Bᵀ X  (u = −K x)
///   DARE:  AᵀXA − X − AᵀXB (R + BᵀXB)⁻¹ BᵀXA + Q = 0,        K = (R + BᵀXB)⁻¹ BᵀXA
/// Sizes: A n×n, B n×m, Q n×n symmetric ≥ 0, R m×m symmetric > 0; X n×n symmetric ≥ 0, K m×n.
/// The stabilising solution is returned; NumericalError if it does not exist (e.g. (A, B) not
/// stabilisable) or if the relative residual exceeds 1e-8.
#include "core/types.hpp"

namespace uavmpc::estimation {

struct RiccatiResult {
  Matrix X;               ///< n×n stabilising solution
  Matrix K;               ///< m×n optimal gain
  double residual = 0.0;  ///< ‖equation(X)‖_F / max(1, ‖Q‖_F + ‖X‖_F ‖A‖_F)
  double rcond = 0.0;     ///< SLICOT's reciprocal condition estimate of the solution's linear system
};

RiccatiResult SolveCare(const Matrix& A, const Matrix& B, const Matrix& Q, const Matrix& R);
RiccatiResult SolveDare(const Matrix& A, const Matrix& B, const Matrix& Q, const Matrix& R);

/// The continuous LQR gain (Drake-style result): K, X of the CARE.
inline RiccatiResult LinearQuadraticRegulator(const Matrix& A, const Matrix& B, const Matrix& Q, const Matrix& R) {
  return SolveCare(A, B, Q, R);
}

/// The steady-state Kalman–Bucy gain of ẋ = A x + w, y = C x + v with intensities W (n×n), V (p×p):
/// the dual CARE AP + PAᵀ − P Cᵀ V⁻¹ C P + W = 0, L = P Cᵀ V⁻¹ (n×p). Returned as K = L, X = P.
RiccatiResult KalmanBucyGain(const Matrix& A, const Matrix& C, const Matrix& W, const Matrix& V);

}  // namespace uavmpc::estimation
