#pragma once
/// The constrained step shared by the dmc, mpc and laguerre controllers: one condensed QP per sample,
///
///   min ½ vᵀ H v + fᵀ v   s.t.   lb ≤ v ≤ ub,   lo − s ≤ A v ≤ hi − s
///
/// with H, A, lb, ub and the row bounds lo, hi fixed at design time and the shift s moving with the
/// state. Each constraint row is one of
///   input row       u_min ≤ u(k−1) + Σ moves ≤ u_max:   s_r = u_i(k−1), i = row_input[r]
///   prediction row  y_min ≤ free response + S v ≤ y_max: s_r = the free response, written by the
///                   controller into shift() before Solve (DMC: Y_f; MPC: C A^j x; Laguerre: C e^{Aτ_j} x)
///   move/rate row   s_r = 0
/// Soft output limits add one slack variable ε ≥ 0 (index `slack` of v) to the prediction rows.
///
/// Status (StepInfo): the QP's status mapped one to one (ToStepStatus), its iterations and active
/// set size, the slack ε when solved. When the QP is not solved (infeasible, iteration limit) the
/// documented fallback replaces the first move (StepInfo.fallback = true), see FallbackPolicy.
///
/// Sizes: nv decision variables (moves or Laguerre coefficients, +1 slack), m constraint rows,
/// nu inputs.
#include <memory>
#include <vector>

#include "control/controller.hpp"
#include "qp/dual_active_set.hpp"

namespace uavmpc::control {

enum class QpFallback {
  kHold,  ///< zero move: keep the previous input (always satisfies the move limits)
  kClip,  ///< the unconstrained move, clipped to the first move's move and input limits
};
/// "hold", "clip".
const char* ToString(QpFallback fallback);

/// qp::QpStatus → StepStatus: solved → kSolved, max_iterations → kMaxIterations, infeasible → kInfeasible.
StepStatus ToStepStatus(qp::QpStatus status);

/// What replaces the first move when the QP is not solved. With the move m (nu) of the controller
/// (DMC, MPC: Δu(k); Laguerre: the rate u̇(t_i), scale Δt):
///   hold:  m = 0
///   clip:  v_i = clamp(m_i, move_min_i, move_max_i),  u_i = clamp(u_i(k−1) + scale·v_i, u_min_i, u_max_i),
///          m_i = (u_i − u_i(k−1)) / scale,   m on entry: the unconstrained move
/// and the QP's warm start is forgotten (the next sample starts cold), except after `hold` when
/// keep_warm_start_after_hold (the DMC controller's behaviour since its first version).
struct FallbackPolicy {
  QpFallback mode = QpFallback::kHold;
  Vector move_min, move_max;  ///< nu, the first move's limits (±inf: none)
  Vector u_min, u_max;        ///< nu, the first sample's input limits (±inf: none)
  double scale = 1.0;         ///< u = u(k−1) + scale·m
  bool keep_warm_start_after_hold = false;
};

/// The row bounds lo − s, hi − s of the constraint rows (also used by the Laguerre controller's
/// Hildreth solver, which stacks them).
class ShiftedRows {
 public:
  ShiftedRows() = default;
  /// lo, hi: m fixed bounds (±inf allowed); row_input: m entries, the input shifting each row or −1.
  ShiftedRows(Vector lo, Vector hi, std::vector<int> row_input);
  Index size() const { return lo_.size(); }
  const Vector& lo() const { return lo_; }
  const Vector& hi() const { return hi_; }
  /// s (m): the controller writes the prediction rows' entries; the input rows' are set by Update.
  Vector& shift() { return shift_; }
  /// s_r = u_prev(row_input[r]) on the input rows, then lower = lo − s, upper = hi − s.
  void Update(const Eigen::Ref<const Vector>& u_prev);
  const Vector& lower() const { return lower_; }
  const Vector& upper() const { return upper_; }

 private:
  Vector lo_, hi_, shift_, lower_, upper_;
  std::vector<int> row_input_;
};

class ConstrainedStep {
 public:
  /// H: nv×nv SPD, A: m×nv, lb, ub: nv (see qp::DualActiveSetSolver); rows: A's bounds; slack:
  /// index of ε in v, or −1 without soft limits. Throws as the solver's constructor.
  ConstrainedStep(const Matrix& H, const Matrix& A, const Vector& lb, const Vector& ub, ShiftedRows rows, int slack,
                  FallbackPolicy fallback, const qp::QpSettings& settings);
  ~ConstrainedStep();

  ShiftedRows& rows() { return rows_; }
  const ShiftedRows& rows() const { return rows_; }
  const FallbackPolicy& fallback() const { return fallback_; }
  const qp::DualActiveSetSolver& solver() const { return *solver_; }

  /// One sample (allocation-free): rows().Update(u_prev), the QP for f (nv), and info's status,
  /// iterations, active, slack and fallback. Returns true when solved (then solution() is v);
  /// otherwise the caller applies ApplyFallback.
  bool Solve(const Vector& f, const Eigen::Ref<const Vector>& u_prev, StepInfo& info);
  const Vector& solution() const { return solver_->solution(); }
  /// The fallback move (FallbackPolicy) into move (nu; on entry the unconstrained move for clip).
  void ApplyFallback(const Eigen::Ref<const Vector>& u_prev, Vector& move);

 private:
  ShiftedRows rows_;
  int slack_ = -1;
  FallbackPolicy fallback_;
  std::unique_ptr<qp::DualActiveSetSolver> solver_;
};

}  // namespace uavmpc::control
