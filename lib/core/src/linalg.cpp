// The kernels of core/linalg.hpp: the only file that instantiates Eigen's eigenvalue and SVD
// solvers and the matrix exponential for the project's matrices.
#include "core/linalg.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <unsupported/Eigen/MatrixFunctions>

#include "core/error.hpp"

namespace uavmpc::linalg {

Eigen::VectorXcd Eigenvalues(const Matrix& A) {
  const Eigen::EigenSolver<Matrix> es(A, false);
  if (es.info() != Eigen::Success) throw NumericalError("the eigenvalue computation did not converge");
  return es.eigenvalues();
}

EigenDecomposition EigenDecompose(const Matrix& A) {
  const Eigen::EigenSolver<Matrix> es(A, true);
  if (es.info() != Eigen::Success) throw NumericalError("the eigenvalue computation did not converge");
  return {es.eigenvalues(), es.eigenvectors()};
}

SymmetricDecomposition SymmetricEigenDecompose(const Matrix& A) {
  const Eigen::SelfAdjointEigenSolver<Matrix> es(A);
  return {es.eigenvalues(), es.eigenvectors()};
}

Vector SymmetricEigenvalues(const Matrix& A) {
  return Eigen::SelfAdjointEigenSolver<Matrix>(A, Eigen::EigenvaluesOnly).eigenvalues();
}

Vector SingularValues(const Matrix& A) { return Eigen::JacobiSVD<Matrix>(A).singularValues(); }
Vector SingularValues(const Eigen::MatrixXcd& A) { return Eigen::JacobiSVD<Eigen::MatrixXcd>(A).singularValues(); }

double Norm2(const Matrix& A) { return A.size() ? Eigen::JacobiSVD<Matrix>(A).singularValues()(0) : 0.0; }

SingularDecomposition DivideAndConquerSvd(const Matrix& A, bool compute_v) {
  const Eigen::BDCSVD<Matrix> svd(A, compute_v ? Eigen::ComputeFullV : 0);
  return {svd.singularValues(), compute_v ? Matrix(svd.matrixV()) : Matrix()};
}

Matrix Expm(const Matrix& A) { return A.exp(); }

}  // namespace uavmpc::linalg
