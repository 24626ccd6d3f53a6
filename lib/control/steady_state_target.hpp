#pragma once
/// The steady-state target calculation: the upper layer of the paper's two-layer MPC structure
/// (its Fig. 1), shared by the dmc and mpc controllers (docs/algorithms.md, "Steady-state target").
/// For the predicted steady state y_∞ with the input held at u(k−1) and a reference r,
///
///   min_Δ  ‖W (y_s − r)‖² + ε‖Δ‖²,   y_s = y_∞ + S Δ,   u_s = u(k−1) + Δ
///   s.t.   u_lo ≤ u_s ≤ u_hi,   y_lo ≤ y_s ≤ y_hi                      (±inf: none)
///
/// with S the model's steady-state gain. When the minimum-norm least-squares step
/// Δ = (W S)⁺ W (r − y_∞) keeps every limit it is the answer (then y_s = r whenever r is
/// reachable); otherwise the QP decides, ε = 1e−10·max(1, ‖SᵀW²S‖) only breaking ties between
/// inputs. Output limits that cannot be met within the input limits are dropped (the inputs' box
/// always has a solution). The dynamic layer then tracks y_s instead of r.
///
/// Sizes: ny outputs, nu inputs; S ny × nu, W = diag(weight) ny × ny. The QP has nu variables and
/// nu + ny rows [Δ; S Δ] (the project's dual active-set solver).
#include <memory>

#include "core/types.hpp"
#include "qp/dual_active_set.hpp"

namespace uavmpc::control {

struct TargetSettings {
  bool enabled = false;
  Vector output_weight;  ///< W's diagonal (ny, > 0; empty: 1): which outputs the target favours
};

class SteadyStateTarget {
 public:
  /// Throws InvalidArgument for wrong sizes, a weight ≤ 0 or non-finite, or u_lo > u_hi / y_lo > y_hi.
  SteadyStateTarget(const Matrix& gain, const Vector& weight, Vector u_lo, Vector u_hi, Vector y_lo, Vector y_hi,
                    const qp::QpSettings& qp);
  ~SteadyStateTarget();

  /// y_s (ny) for the steady state y_inf (ny) with the input held at u_prev (nu) and the reference
  /// r (ny). Allocation-free.
  void Solve(const Eigen::Ref<const Vector>& y_inf, const Eigen::Ref<const Vector>& u_prev,
             const Eigen::Ref<const Vector>& r, Eigen::Ref<Vector> y_s);
  /// The targets of the first `columns` columns of a reference preview R (ny × ≥ columns) into T
  /// (ny × ≥ columns), each run of equal columns solved once. Allocation-free.
  void SolveColumns(const Eigen::Ref<const Vector>& y_inf, const Eigen::Ref<const Vector>& u_prev,
                    const Eigen::Ref<const Matrix>& R, int columns, Eigen::Ref<Matrix> T);
  /// rank(W S) = ny: every reference is reachable without limits (the target is then r itself).
  bool reaches_every_output() const { return reaches_all_; }

 private:
  Matrix S_;   ///< ny × nu
  Matrix ls_;  ///< nu × ny: (W S)⁺ W
  Vector w2_;  ///< ny: W²
  Vector u_lo_, u_hi_, y_lo_, y_hi_;
  bool reaches_all_ = true;
  double tolerance_ = 1e-9;
  std::unique_ptr<qp::DualActiveSetSolver> qp_;
  Vector e_, delta_, f_, row_lo_, row_hi_;  ///< per-solve storage
};

}  // namespace uavmpc::control
