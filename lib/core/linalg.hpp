#pragma once
/// Dense eigenvalue, singular-value and matrix-exponential kernels, compiled once
/// (lib/core/src/linalg.cpp). Eigen's EigenSolver, SelfAdjointEigenSolver, JacobiSVD and the
/// MatrixFunctions exponential are templates: every file that used them compiled its own copy,
/// 10–25 s of -O3 compile time per file and per solver (measured). The project calls these
/// functions instead; each is exactly the Eigen call named, so results are unchanged.
/// Sizes: A is n×n (m×n for the SVDs); the results are as documented.
#include <complex>

#include "core/types.hpp"

namespace uavmpc::linalg {

/// The n eigenvalues of a real square A (Eigen::EigenSolver(A, false): Hessenberg reduction and
/// the real Schur form, Golub & Van Loan §7.5). Unordered, as Eigen returns them. Both eigenvalue
/// functions throw NumericalError if the QR iteration does not converge.
Eigen::VectorXcd Eigenvalues(const Matrix& A);

/// Eigenvalues and the n×n (complex) eigenvectors, column j for value j (Eigen::EigenSolver(A)).
struct EigenDecomposition {
  Eigen::VectorXcd values;
  Eigen::MatrixXcd vectors;
};
EigenDecomposition EigenDecompose(const Matrix& A);

/// Eigenvalues (increasing) and orthonormal eigenvectors of a symmetric A, from its lower
/// triangle (Eigen::SelfAdjointEigenSolver(A): tridiagonalisation and implicit symmetric QR).
struct SymmetricDecomposition {
  Vector values;
  Matrix vectors;
};
SymmetricDecomposition SymmetricEigenDecompose(const Matrix& A);
/// The eigenvalues only (Eigen::SelfAdjointEigenSolver(A, EigenvaluesOnly)).
Vector SymmetricEigenvalues(const Matrix& A);

/// The min(m, n) singular values, decreasing (Eigen::JacobiSVD, two-sided Jacobi).
Vector SingularValues(const Matrix& A);
Vector SingularValues(const Eigen::MatrixXcd& A);
/// ‖A‖₂, the largest singular value (0 for an empty A).
double Norm2(const Matrix& A);

/// Singular values (decreasing) and, when asked, the full n×n right singular vectors V, by
/// Eigen's divide-and-conquer BDCSVD (faster than Jacobi for large A; Jacobi below 16 columns).
struct SingularDecomposition {
  Vector values;
  Matrix V;  ///< empty unless compute_v
};
SingularDecomposition DivideAndConquerSvd(const Matrix& A, bool compute_v);

/// e^A (Eigen's MatrixFunctions: scaling and squaring with a Padé approximant, Higham 2005).
Matrix Expm(const Matrix& A);

}  // namespace uavmpc::linalg
