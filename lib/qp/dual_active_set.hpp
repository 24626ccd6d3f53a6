#pragma once
/// Dense dual active-set QP solver for the condensed MPC problem
///
///     min ½ xᵀ H x + fᵀ x   s.t.   lb ≤ x ≤ ub,   lbA ≤ A x ≤ ubA
///
/// Sizes: n variables, mA general rows.
///   H   n×n   symmetric positive definite, fixed at construction (design time)
///   A   mA×n  fixed at construction (mA may be 0)
///   lb, ub    n    simple bounds on x, fixed at construction (±infinity allowed, lb == ub = equality)
///   f         n    linear term, new every Solve
///   lbA, ubA  mA   bounds on A x, new every Solve (±infinity allowed, lbA == ubA = equality row)
///
/// Method: the dual active-set method of Goldfarb & Idnani (1983), "A numerically stable dual
/// method for solving strictly convex quadratic programs", Math. Programming 27, in the
/// formulation of DAQP: Arnström, Bemporad & Axehill (2022), "A dual active-set solver for
/// embedded quadratic programming using recursive LDLᵀ updates", IEEE TAC 67(8):4362-4369
/// (its least-distance reformulation, its dual active-set iteration including the singular
/// (linearly dependent) branch, and its recursive LDLᵀ updates). Equations are written out at the
/// point of use in dual_active_set.cpp and tagged [GI], [DAQP], [GGMS] (Gill, Golub, Murray &
/// Saunders 1974, "Methods for modifying matrix factorizations", Math. Comp. 28, method C1).
/// With H = RᵀR (R = upper Cholesky factor) and u = R x + R⁻ᵀf the QP becomes the least-distance
/// problem  min ½‖u‖²  s.t.  each constraint i: side-signed  s_i m_iᵀu ≤ d̃_i,  m_iᵀ = a_iᵀR⁻¹
/// [DAQP]. For an active set W with signs s the stationary dual point solves
/// (M̃_W M̃_Wᵀ) λ* = −d̃_W [DAQP]; M̃_W M̃_Wᵀ = L D Lᵀ is kept factored and updated by row
/// appends and rank-one downdates when the active set changes.
///
/// Tolerances. primal_tolerance is ABSOLUTE, in the units of the constraint as written: a bound or
/// row is taken as violated when  a_iᵀx − ub_i > primal_tolerance  or  lb_i − a_iᵀx > primal_tolerance
/// (x_i for simple bounds). A solved x satisfies every constraint to within that tolerance.
/// Multipliers with |λ| below dual_tolerance of the wrong sign are accepted (they are ~1e-12).
///
/// Warm start: the active set (indices, sides and its LDLᵀ factor, which depends on H and A only)
/// is kept between solves and used as the starting working set of the next one [DAQP, warm start].
/// A member whose active side became infinite is dropped; if the warm run hits the iteration
/// limit the solve is retried once from the empty (cold) active set with a fresh budget
/// (iterations() then reports both runs; used_cold_fallback() tells). The working-set factor is
/// rebuilt from scratch after every 200 updates to bound round-off drift.
///
/// Results when not solved: solution() is the last primal iterate x(λ) of a dual-feasible λ and
/// multipliers()/active_set() are that λ and its working set (kInfeasible after an empty row
/// interval: x = −H⁻¹f, empty working set, and the warm start is forgotten).
///
/// Infeasibility: a violated constraint that is linearly dependent on the working set gives a
/// dual direction p ≥ 0 with M̃ᵀp = 0 along which the dual objective grows; if no inequality
/// multiplier blocks it the dual is unbounded and the primal is infeasible ([DAQP] singular
/// branch; [GI] step 2(c)(i)) → QpStatus::kInfeasible. Row bounds with lbA > ubA are detected
/// before iterating. Neither throws.
///
/// Solve() performs no heap allocation (all workspaces are sized in the constructor) as long as
/// f, lbA and ubA are contiguous vectors (a VectorXd or a contiguous block; otherwise Eigen::Ref
/// makes a temporary copy). It throws InvalidArgument only for wrong sizes, NaN row bounds or a
/// non-finite f, and NumericalError if the iterate became non-finite (overflowing data); never
/// for infeasibility or the iteration limit.
#include <Eigen/Dense>
#include <vector>

#include "core/types.hpp"  // uavmpc::Matrix, Vector (Eigen::MatrixXd / VectorXd), Index

namespace uavmpc::qp {

enum class QpStatus { kSolved, kMaxIterations, kInfeasible };

/// "solved", "max_iterations", "infeasible".
const char* ToString(QpStatus status);

struct QpSettings {
  int max_iterations = 200;        // active-set changes (additions + removals) per solve
  double primal_tolerance = 1e-9;  // allowed constraint violation (absolute, see the file comment)
  bool warm_start = true;
  // ---- additions beyond the original interface ----
  double dual_tolerance = 1e-12;  // λ* > −dual_tolerance counts as dual feasible
  double zero_tolerance = 1e-12;  // new LDLᵀ pivot ≤ zero_tolerance·‖m_j‖² ⇒ linearly dependent
};

/// min ½xᵀHx + fᵀx  s.t.  lb ≤ x ≤ ub (n),  lbA ≤ A x ≤ ubA (mA). H: n×n SPD, A: mA×n (mA may be 0).
class DualActiveSetSolver {
 public:
  /// Design time: Cholesky of H (throws InvalidArgument if H is not symmetric positive definite,
  /// not finite, or sizes disagree), M = A R⁻¹, H⁻¹, H⁻¹Aᵀ, ‖m_i‖², and all workspaces.
  DualActiveSetSolver(const Matrix& H, const Matrix& A, const Vector& lb, const Vector& ub, QpSettings settings = {});

  /// Solve for new f (n), lbA, ubA (mA). Warm-started from the previous active set. No allocation.
  QpStatus Solve(const Eigen::Ref<const Vector>& f, const Eigen::Ref<const Vector>& lbA,
                 const Eigen::Ref<const Vector>& ubA);

  const Vector& solution() const { return x_; }      // x (n) of the last solve (last iterate if not solved)
  int iterations() const { return iterations_; }     // active-set changes in the last solve
  int num_active() const { return num_published_; }  // size of the active set after the last solve
  /// Active-set membership of the last solve (size n + mA): index i < n is the bound on x_i,
  /// n + j is row j of A; -1 lower side active, +1 upper side, 0 inactive. For an equality
  /// (lb == ub) the side is the sign of its multiplier.
  const Eigen::VectorXi& active_set() const { return active_set_; }
  /// Lagrange multipliers (size n + mA) with H x + f + [I; A]ᵀ λ = 0:
  /// λ < 0 lower side active, λ > 0 upper side, 0 inactive (any sign for equalities).
  const Vector& multipliers() const { return multipliers_; }
  void ResetWarmStart();  // forget the active set: the next solve starts cold
  int num_variables() const { return static_cast<int>(n_); }
  int num_constraints() const { return static_cast<int>(m_); }  // mA (general rows)

  const QpSettings& settings() const { return settings_; }
  void set_settings(const QpSettings& settings);  // validated like the constructor's
  /// Whether the last solve fell back from the warm active set to a cold start.
  bool used_cold_fallback() const { return cold_fallback_; }

 private:
  using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

  QpStatus Iterate(int budget);
  void PrepareWarmStart();
  void ClearWorkingSet();
  void Refactor();
  bool TryAppend(int c, int side, double lambda_c);
  void RemoveAt(int pos);
  void ComputeLambdaStar();
  void ComputeX(const double* lambda);
  int FindMostViolated(int* side);
  double Lower(int c) const { return c < n_ ? lb_[c] : lbA_[c - n_]; }
  double Upper(int c) const { return c < n_ ? ub_[c] : ubA_[c - n_]; }
  double ConstraintValue(int c, const double* x) const;  // a_cᵀ x
  void Publish();

  QpSettings settings_;
  Index n_ = 0;  // variables
  Index m_ = 0;  // general rows (mA)

  // ---- design-time data (depends on H, A, lb, ub only) ----
  Vector lb_, ub_;    // n
  Matrix hinv_;       // n×n, H⁻¹ (column-major) for x_u = −H⁻¹ f
  Matrix a_col_;      // mA×n, A column-major, for the A x sweep
  RowMatrix a_row_;   // mA×n, A row-major, for single-row products
  RowMatrix m_rows_;  // (n+mA)×n, rows m_cᵀ = a_cᵀ R⁻¹ with a_c = e_c (c < n) or A row c−n
  RowMatrix g_rows_;  // (n+mA)×n, rows (H⁻¹ a_c)ᵀ
  Vector m_norm2_;    // n+mA, ‖m_c‖²

  // ---- per-solve inputs ----
  const double* lbA_ = nullptr;  // mA, valid during Solve
  const double* ubA_ = nullptr;

  // ---- working set (capacity n: it is kept linearly independent) ----
  int k_ = 0;                         // size
  std::vector<int> w_index_;          // n, constraint index c of each member
  std::vector<int> w_side_;           // n, ±1
  std::vector<char> w_eq_;            // n, equality (free-sign multiplier, never removed)
  std::vector<double> w_dt_;          // n, d̃ = s (b_side − a_cᵀ x_u)
  std::vector<double> lambda_;        // n, current dual iterate (≥ 0 for inequalities)
  std::vector<double> lstar_;         // n, λ* for the working set
  std::vector<double> ldl_l_;         // n×n row-major, unit lower-triangular L (strict part)
  std::vector<double> ldl_d_;         // n, D
  std::vector<double> tmp_y_;         // n, scratch
  std::vector<double> tmp_r_;         // n, scratch
  std::vector<double> tmp_xi_;        // n, scratch
  std::vector<int> tmp_idx_;          // n, scratch (refactor)
  std::vector<int> tmp_side_;         // n, scratch (refactor)
  std::vector<signed char> side_of_;  // n+mA, side in the working set (0 = not a member)
  int updates_since_factor_ = 0;

  // ---- iterates and results ----
  Vector xu_;                   // n, unconstrained minimiser −H⁻¹f
  Vector x_;                    // n
  Vector ax_;                   // mA, A x
  Eigen::VectorXi active_set_;  // n+mA
  Vector multipliers_;          // n+mA
  std::vector<int> published_;  // n, indices set in active_set_/multipliers_
  int num_published_ = 0;
  int iterations_ = 0;
  bool cold_fallback_ = false;
};

}  // namespace uavmpc::qp
