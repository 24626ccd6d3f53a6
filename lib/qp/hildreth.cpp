#include "qp/hildreth.hpp"

#include <algorithm>

#include "core/error.hpp"

namespace uavmpc::qp {

HildrethSolver::HildrethSolver(const Matrix& H, const Matrix& M, HildrethSettings settings) : settings_(settings) {
  UAVMPC_DEMAND(H.rows() == H.cols() && H.rows() >= 1, "H must be square and non-empty");
  UAVMPC_DEMAND(M.cols() == H.rows(), "M must have one column per variable");
  UAVMPC_DEMAND(settings.max_sweeps >= 1 && settings.tolerance > 0, "max_sweeps must be >= 1 and tolerance > 0");
  Eigen::LLT<Matrix> llt(H);
  UAVMPC_DEMAND(llt.info() == Eigen::Success, "H must be symmetric positive definite");
  Hinv_ = llt.solve(Matrix::Identity(H.rows(), H.cols()));
  M_ = M;
  MHinv_ = M * Hinv_;
  P_ = MHinv_ * M.transpose();
  for (Index i = 0; i < P_.rows(); ++i) UAVMPC_DEMAND(P_(i, i) > 0, "a constraint row of M is zero");
  x_ = Vector::Zero(H.rows());
  lambda_ = Vector::Zero(M.rows());
  lambda_prev_ = Vector::Zero(M.rows());
  K_ = Vector::Zero(M.rows());
}

bool HildrethSolver::Solve(const Eigen::Ref<const Vector>& f, const Eigen::Ref<const Vector>& gamma) {
  x_.noalias() = -Hinv_ * f;
  lambda_.setZero();
  sweeps_ = 0;
  const Index m = M_.rows();
  bool feasible = true;
  for (Index i = 0; i < m && feasible; ++i) feasible = M_.row(i).dot(x_) <= gamma(i);
  if (feasible) return true;
  K_ = gamma;
  K_.noalias() += MHinv_ * f;
  bool converged = false;
  while (sweeps_ < settings_.max_sweeps) {
    ++sweeps_;
    lambda_prev_ = lambda_;
    for (Index i = 0; i < m; ++i) {
      const double w = P_.row(i).dot(lambda_) - P_(i, i) * lambda_(i) + K_(i);
      lambda_(i) = std::max(0.0, -w / P_(i, i));
    }
    if ((lambda_ - lambda_prev_).squaredNorm() < settings_.tolerance) {
      converged = true;
      break;
    }
  }
  x_.noalias() = -Hinv_ * f;
  x_.noalias() -= MHinv_.transpose() * lambda_;
  return converged;
}

int HildrethSolver::num_active() const { return static_cast<int>((lambda_.array() > 0).count()); }

}  // namespace uavmpc::qp
