#include "control/steady_state_target.hpp"

#include <algorithm>

#include "core/constants.hpp"
#include "core/error.hpp"

namespace uavmpc::control {

SteadyStateTarget::SteadyStateTarget(const Matrix& gain, const Vector& weight, Vector u_lo, Vector u_hi, Vector y_lo,
                                     Vector y_hi, const qp::QpSettings& qp)
    : S_(gain),
      u_lo_(std::move(u_lo)),
      u_hi_(std::move(u_hi)),
      y_lo_(std::move(y_lo)),
      y_hi_(std::move(y_hi)),
      tolerance_(qp.primal_tolerance) {
  const Index ny = S_.rows(), nu = S_.cols();
  UAVMPC_DEMAND(ny >= 1 && nu >= 1 && S_.allFinite(), "the steady-state gain must be finite and non-empty");
  const Vector w = weight.size() ? weight : Vector::Ones(ny);
  UAVMPC_DEMAND(w.size() == ny && w.allFinite() && (w.array() > 0).all(),
                "the target's output weights must be finite and > 0, one per output");
  UAVMPC_DEMAND(u_lo_.size() == nu && u_hi_.size() == nu && y_lo_.size() == ny && y_hi_.size() == ny,
                "the target's limits need one entry per input and output");
  UAVMPC_DEMAND((u_lo_.array() <= u_hi_.array()).all() && (y_lo_.array() <= y_hi_.array()).all(),
                "the target's lower limits must not exceed the upper ones");
  w2_ = w.array().square();
  const Matrix WS = w.asDiagonal() * S_;
  const Eigen::CompleteOrthogonalDecomposition<Matrix> cod(WS);
  ls_ = cod.pseudoInverse() * w.asDiagonal();
  reaches_all_ = cod.rank() == ny;
  Matrix H = S_.transpose() * w2_.asDiagonal() * S_;
  H.diagonal().array() += 1e-10 * std::max(1.0, H.norm());  // ties between inputs only
  Matrix A(nu + ny, nu);
  A << Matrix::Identity(nu, nu), S_;
  qp_ = std::make_unique<qp::DualActiveSetSolver>(H, A, Vector::Constant(nu, -kInf), Vector::Constant(nu, kInf), qp);
  e_ = Vector::Zero(ny);
  delta_ = Vector::Zero(nu);
  f_ = Vector::Zero(nu);
  row_lo_ = Vector::Zero(nu + ny);
  row_hi_ = Vector::Zero(nu + ny);
}

SteadyStateTarget::~SteadyStateTarget() = default;

void SteadyStateTarget::Solve(const Eigen::Ref<const Vector>& y_inf, const Eigen::Ref<const Vector>& u_prev,
                              const Eigen::Ref<const Vector>& r, Eigen::Ref<Vector> y_s) {
  const Index ny = S_.rows(), nu = S_.cols();
  e_ = r - y_inf;
  delta_.noalias() = ls_ * e_;  // the minimum-norm least-squares step
  const double tol = tolerance_;
  bool within = true;
  for (Index i = 0; i < nu; ++i) {
    const double u = u_prev(i) + delta_(i);
    within = within && u >= u_lo_(i) - tol && u <= u_hi_(i) + tol;
  }
  y_s = y_inf;
  y_s.noalias() += S_ * delta_;
  for (Index o = 0; o < ny; ++o) within = within && y_s(o) >= y_lo_(o) - tol && y_s(o) <= y_hi_(o) + tol;
  if (within) return;
  // A limit binds: min ½Δᵀ(SᵀW²S + εI)Δ − (SᵀW²e)ᵀΔ over the rows [Δ; S Δ].
  e_.array() *= w2_.array();
  f_.noalias() = -S_.transpose() * e_;
  row_lo_.head(nu) = u_lo_ - u_prev;
  row_hi_.head(nu) = u_hi_ - u_prev;
  row_lo_.tail(ny) = y_lo_ - y_inf;
  row_hi_.tail(ny) = y_hi_ - y_inf;
  qp::QpStatus status = qp_->Solve(f_, row_lo_, row_hi_);
  if (status != qp::QpStatus::kSolved) {  // the output limits cannot be met: the inputs' box alone
    row_lo_.tail(ny).setConstant(-kInf);
    row_hi_.tail(ny).setConstant(kInf);
    status = qp_->Solve(f_, row_lo_, row_hi_);
  }
  if (status != qp::QpStatus::kSolved) return;  // (the box always has a solution) keep the LS step
  y_s = y_inf;
  y_s.noalias() += S_ * qp_->solution();
}

void SteadyStateTarget::SolveColumns(const Eigen::Ref<const Vector>& y_inf, const Eigen::Ref<const Vector>& u_prev,
                                     const Eigen::Ref<const Matrix>& R, int columns, Eigen::Ref<Matrix> T) {
  for (int j = 0; j < columns; ++j) {
    if (j > 0 && R.col(j) == R.col(j - 1)) {
      T.col(j) = T.col(j - 1);
      continue;
    }
    Solve(y_inf, u_prev, R.col(j), T.col(j));
  }
}

}  // namespace uavmpc::control
