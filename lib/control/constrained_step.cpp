#include "control/constrained_step.hpp"

#include <algorithm>

#include "core/error.hpp"

namespace uavmpc::control {

const char* ToString(QpFallback fallback) {
  switch (fallback) {
    case QpFallback::kHold:
      return "hold";
    case QpFallback::kClip:
      return "clip";
  }
  return "?";
}

StepStatus ToStepStatus(qp::QpStatus status) {
  switch (status) {
    case qp::QpStatus::kSolved:
      return StepStatus::kSolved;
    case qp::QpStatus::kMaxIterations:
      return StepStatus::kMaxIterations;
    case qp::QpStatus::kInfeasible:
      return StepStatus::kInfeasible;
  }
  return StepStatus::kInfeasible;
}

ShiftedRows::ShiftedRows(Vector lo, Vector hi, std::vector<int> row_input)
    : lo_(std::move(lo)), hi_(std::move(hi)), row_input_(std::move(row_input)) {
  UAVMPC_DEMAND(hi_.size() == lo_.size() && static_cast<Index>(row_input_.size()) == lo_.size(),
                "the constraint rows need one lower bound, upper bound and input index each");
  shift_ = Vector::Zero(lo_.size());
  lower_ = lo_;
  upper_ = hi_;
}

void ShiftedRows::Update(const Eigen::Ref<const Vector>& u_prev) {
  for (std::size_t r = 0; r < row_input_.size(); ++r)
    if (row_input_[r] >= 0) shift_(static_cast<Index>(r)) = u_prev(row_input_[r]);
  lower_ = lo_ - shift_;
  upper_ = hi_ - shift_;
}

ConstrainedStep::ConstrainedStep(const Matrix& H, const Matrix& A, const Vector& lb, const Vector& ub, ShiftedRows rows,
                                 int slack, FallbackPolicy fallback, const qp::QpSettings& settings)
    : rows_(std::move(rows)), slack_(slack), fallback_(std::move(fallback)) {
  UAVMPC_DEMAND(rows_.size() == A.rows(), "the constraint rows and their bounds differ in number");
  solver_ = std::make_unique<qp::DualActiveSetSolver>(H, A, lb, ub, settings);
}

ConstrainedStep::~ConstrainedStep() = default;

bool ConstrainedStep::Solve(const Vector& f, const Eigen::Ref<const Vector>& u_prev, StepInfo& info) {
  rows_.Update(u_prev);
  const qp::QpStatus status = solver_->Solve(f, rows_.lower(), rows_.upper());
  info.iterations = solver_->iterations();
  info.active = solver_->num_active();
  info.status = ToStepStatus(status);
  if (status == qp::QpStatus::kSolved) {
    if (slack_ >= 0) info.slack = solver_->solution()(slack_);
    return true;
  }
  info.fallback = true;
  return false;
}

void ConstrainedStep::ApplyFallback(const Eigen::Ref<const Vector>& u_prev, Vector& move) {
  const auto& p = fallback_;
  if (p.mode == QpFallback::kHold) {
    move.setZero();
    if (p.keep_warm_start_after_hold) return;
  } else {
    for (Index i = 0; i < move.size(); ++i) {
      const double v = std::clamp(move(i), p.move_min(i), p.move_max(i));
      const double u = std::clamp(u_prev(i) + v * p.scale, p.u_min(i), p.u_max(i));
      move(i) = (u - u_prev(i)) / p.scale;
    }
  }
  solver_->ResetWarmStart();
}

}  // namespace uavmpc::control
