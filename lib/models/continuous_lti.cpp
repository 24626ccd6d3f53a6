#include "models/continuous_lti.hpp"

#include <string>

#include "core/error.hpp"

namespace uavmpc::models {
namespace {
std::string Shape(const Matrix& m) { return std::to_string(m.rows()) + "x" + std::to_string(m.cols()); }
}  // namespace

ContinuousLti::ContinuousLti(Matrix A, Matrix B, Matrix C, Matrix D)
    : A_(std::move(A)), B_(std::move(B)), C_(std::move(C)), D_(std::move(D)) {
  UAVMPC_DEMAND(A_.rows() == A_.cols(), "A must be square, got " + Shape(A_));
  UAVMPC_DEMAND(B_.rows() == A_.rows(),
                "B must have as many rows as A (" + std::to_string(A_.rows()) + "), got " + Shape(B_));
  UAVMPC_DEMAND(C_.cols() == A_.rows(),
                "C must have as many columns as A has rows (" + std::to_string(A_.rows()) + "), got " + Shape(C_));
  UAVMPC_DEMAND(D_.rows() == C_.rows() && D_.cols() == B_.cols(),
                "D must be " + std::to_string(C_.rows()) + "x" + std::to_string(B_.cols()) + ", got " + Shape(D_));
  UAVMPC_DEMAND(A_.allFinite() && B_.allFinite() && C_.allFinite() && D_.allFinite(), "model matrices must be finite");
}

Matrix ContinuousLti::DcGain() const {
  if (num_states() == 0) return D_;
  Eigen::FullPivLU<Matrix> lu(A_);
  if (!lu.isInvertible()) {
    throw NumericalError("ContinuousLti::DcGain: A is singular (the model has a pole at s = 0)");
  }
  return D_ - C_ * lu.solve(B_);
}

ContinuousLti Series(const ContinuousLti& first, const ContinuousLti& second) {
  UAVMPC_DEMAND(first.num_outputs() == second.num_inputs(), "first has " + std::to_string(first.num_outputs()) +
                                                                " outputs but second has " +
                                                                std::to_string(second.num_inputs()) + " inputs");
  const Index n1 = first.num_states(), n2 = second.num_states();
  Matrix A = Matrix::Zero(n1 + n2, n1 + n2);
  A.topLeftCorner(n1, n1) = first.A();
  A.bottomLeftCorner(n2, n1) = second.B() * first.C();
  A.bottomRightCorner(n2, n2) = second.A();
  Matrix B(n1 + n2, first.num_inputs());
  B << first.B(), second.B() * first.D();
  Matrix C(second.num_outputs(), n1 + n2);
  C << second.D() * first.C(), second.C();
  return ContinuousLti(A, B, C, second.D() * first.D());
}

ContinuousLti Parallel(const ContinuousLti& a, const ContinuousLti& b) {
  UAVMPC_DEMAND(a.num_inputs() == b.num_inputs() && a.num_outputs() == b.num_outputs(),
                "both models must have the same numbers of inputs and outputs");
  const Index na = a.num_states(), nb = b.num_states();
  Matrix A = Matrix::Zero(na + nb, na + nb);
  A.topLeftCorner(na, na) = a.A();
  A.bottomRightCorner(nb, nb) = b.A();
  Matrix B(na + nb, a.num_inputs());
  B << a.B(), b.B();
  Matrix C(a.num_outputs(), na + nb);
  C << a.C(), b.C();
  return ContinuousLti(A, B, C, a.D() + b.D());
}

ContinuousLti Append(const ContinuousLti& a, const ContinuousLti& b) {
  const Index na = a.num_states(), nb = b.num_states();
  const Index ma = a.num_inputs(), mb = b.num_inputs();
  const Index pa = a.num_outputs(), pb = b.num_outputs();
  Matrix A = Matrix::Zero(na + nb, na + nb);
  A.topLeftCorner(na, na) = a.A();
  A.bottomRightCorner(nb, nb) = b.A();
  Matrix B = Matrix::Zero(na + nb, ma + mb);
  B.topLeftCorner(na, ma) = a.B();
  B.bottomRightCorner(nb, mb) = b.B();
  Matrix C = Matrix::Zero(pa + pb, na + nb);
  C.topLeftCorner(pa, na) = a.C();
  C.bottomRightCorner(pb, nb) = b.C();
  Matrix D = Matrix::Zero(pa + pb, ma + mb);
  D.topLeftCorner(pa, ma) = a.D();
  D.bottomRightCorner(pb, mb) = b.D();
  return ContinuousLti(A, B, C, D);
}

}  // namespace uavmpc::models
