/// Dual active-set QP solver. See dual_active_set.hpp for the problem, sizes and references.
///
/// References (tags used below):
///  [GI]   D. Goldfarb, A. Idnani (1983), "A numerically stable dual method for solving strictly
///         convex quadratic programs", Math. Programming 27:1-33.
///  [DAQP] D. Arnström, A. Bemporad, D. Axehill (2022), "A dual active-set solver for embedded
///         quadratic programming using recursive LDLᵀ updates", IEEE TAC 67(8):4362-4369.
///  [GGMS] P. E. Gill, G. H. Golub, W. Murray, M. A. Saunders (1974), "Methods for modifying
///         matrix factorizations", Math. Comp. 28:505-535, method C1 (rank-one LDLᵀ update).
///
/// Notation (all in the least-distance form of [DAQP]):
///   H = RᵀR, R upper triangular (R = Lhᵀ from the Cholesky H = Lh Lhᵀ).
///   Constraint c (c < n: bound on x_c, a_c = e_c; c ≥ n: row c−n of A):  lo_c ≤ a_cᵀx ≤ up_c.
///   m_cᵀ = a_cᵀR⁻¹ (rows of M = [I; A] R⁻¹),   g_c = H⁻¹a_c,   x_u = −H⁻¹f.
///   With u = R x + R⁻ᵀ f:  ½xᵀHx + fᵀx = ½‖u‖² − ½‖R⁻ᵀf‖²  and  a_cᵀx = m_cᵀu + a_cᵀx_u,
///   so a working-set member c with side s ∈ {−1, +1} (bound b = up_c if s = +1, lo_c if −1) reads
///       s m_cᵀ u ≤ d̃_c,   d̃_c = s (b − a_cᵀ x_u).                                   [DAQP, LDP]
///   For a working set W, M̃_W = diag(s) M_W. KKT of the LDP restricted to W (active as equalities):
///       u = −M̃_Wᵀ λ,   M̃_W M̃_Wᵀ λ* = −d̃_W                                           [DAQP]
///   and back in x:  x = x_u − Σ_{c∈W} s_c λ_c g_c,  H x + f + Σ s_c λ_c a_c = 0 (signed multipliers).
///   The primal slack of constraint c equals that of the original QP: s(b − a_cᵀx).
#include "qp/dual_active_set.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/constants.hpp"
#include "core/error.hpp"

namespace uavmpc::qp {

namespace {

/// Refactor the working-set LDLᵀ from scratch after this many updates (bounds round-off drift).
constexpr int kRefactorAfterUpdates = 200;

inline double Dot(const double* a, const double* b, int n) {
  double s = 0.0;
  for (int i = 0; i < n; ++i) s += a[i] * b[i];
  return s;
}

void ValidateSettings(const QpSettings& s) {
  UAVMPC_DEMAND(s.max_iterations >= 0,
                "QpSettings.max_iterations must be >= 0, got " + std::to_string(s.max_iterations));
  UAVMPC_DEMAND(std::isfinite(s.primal_tolerance) && s.primal_tolerance >= 0.0,
                "QpSettings.primal_tolerance must be finite and >= 0");
  UAVMPC_DEMAND(std::isfinite(s.dual_tolerance) && s.dual_tolerance >= 0.0,
                "QpSettings.dual_tolerance must be finite and >= 0");
  UAVMPC_DEMAND(std::isfinite(s.zero_tolerance) && s.zero_tolerance > 0.0 && s.zero_tolerance < 1.0,
                "QpSettings.zero_tolerance must be in (0, 1)");
}

}  // namespace

const char* ToString(QpStatus status) {
  switch (status) {
    case QpStatus::kSolved:
      return "solved";
    case QpStatus::kMaxIterations:
      return "max_iterations";
    case QpStatus::kInfeasible:
      return "infeasible";
  }
  return "unknown";
}

// ------------------------------------------------------------------------------------------------
// Design time
// ------------------------------------------------------------------------------------------------
DualActiveSetSolver::DualActiveSetSolver(const Matrix& H, const Matrix& A, const Vector& lb, const Vector& ub,
                                         QpSettings settings)
    : settings_(settings), n_(H.rows()), m_(A.rows()) {
  ValidateSettings(settings_);
  UAVMPC_DEMAND(n_ >= 1 && H.cols() == n_,
                "H must be square and non-empty, got " + std::to_string(H.rows()) + "x" + std::to_string(H.cols()));
  UAVMPC_DEMAND(m_ == 0 || A.cols() == n_,
                "A must have n = " + std::to_string(n_) + " columns, got " + std::to_string(A.cols()));
  UAVMPC_DEMAND(lb.size() == n_ && ub.size() == n_, "lb and ub must have n = " + std::to_string(n_) + " entries, got " +
                                                        std::to_string(lb.size()) + " and " +
                                                        std::to_string(ub.size()));
  UAVMPC_DEMAND(H.allFinite(), "H contains a non-finite entry");
  UAVMPC_DEMAND(m_ == 0 || A.allFinite(), "A contains a non-finite entry");
  const double h_scale = std::max(1.0, H.cwiseAbs().maxCoeff());
  const double asym = (H - H.transpose()).cwiseAbs().maxCoeff();
  UAVMPC_DEMAND(asym <= 1e-10 * h_scale, "H is not symmetric (max |H - H^T| = " + std::to_string(asym) + ")");
  for (Index i = 0; i < n_; ++i) {
    UAVMPC_DEMAND(!std::isnan(lb[i]) && !std::isnan(ub[i]), "lb/ub contain NaN at index " + std::to_string(i));
    UAVMPC_DEMAND(lb[i] <= ub[i] && lb[i] < kInf && ub[i] > -kInf,
                  "empty bound interval lb > ub (or lb = +inf / ub = -inf) at index " + std::to_string(i));
  }

  // Cholesky H = Lh Lhᵀ (R = Lhᵀ). Rejects indefinite / semidefinite H.
  Eigen::LLT<Matrix> llt(H);
  UAVMPC_DEMAND(llt.info() == Eigen::Success, "H is not symmetric positive definite (Cholesky factorisation failed)");
  const Matrix lh = llt.matrixL();
  const Vector diag = lh.diagonal();
  UAVMPC_DEMAND(diag.minCoeff() > 1e-8 * diag.maxCoeff(),
                "H is not symmetric positive definite (numerically singular: Cholesky pivot ratio " +
                    std::to_string(diag.minCoeff() / diag.maxCoeff()) + ")");

  // R⁻¹ = Lh⁻ᵀ (upper triangular); H⁻¹ = R⁻¹R⁻ᵀ.
  const Matrix rinv = lh.transpose().triangularView<Eigen::Upper>().solve(Matrix::Identity(n_, n_));
  hinv_ = rinv * rinv.transpose();
  hinv_ = 0.5 * (hinv_ + hinv_.transpose()).eval();

  lb_ = lb;
  ub_ = ub;
  a_col_ = (m_ > 0) ? Matrix(A) : Matrix(0, n_);
  a_row_ = a_col_;
  m_rows_.resize(n_ + m_, n_);
  g_rows_.resize(n_ + m_, n_);
  m_rows_.topRows(n_) = rinv;   // m_cᵀ = e_cᵀ R⁻¹
  g_rows_.topRows(n_) = hinv_;  // (H⁻¹e_c)ᵀ
  if (m_ > 0) {
    m_rows_.bottomRows(m_) = a_col_ * rinv;   // A R⁻¹
    g_rows_.bottomRows(m_) = a_col_ * hinv_;  // (H⁻¹Aᵀ)ᵀ
  }
  m_norm2_ = m_rows_.rowwise().squaredNorm();

  // Workspaces: the working set is kept linearly independent, so it never exceeds n members.
  const auto nn = static_cast<std::size_t>(n_);
  w_index_.assign(nn, -1);
  w_side_.assign(nn, 0);
  w_eq_.assign(nn, 0);
  w_dt_.assign(nn, 0.0);
  lambda_.assign(nn, 0.0);
  lstar_.assign(nn, 0.0);
  ldl_l_.assign(nn * nn, 0.0);
  ldl_d_.assign(nn, 0.0);
  tmp_y_.assign(nn, 0.0);
  tmp_r_.assign(nn, 0.0);
  tmp_xi_.assign(nn, 0.0);
  tmp_idx_.assign(nn, 0);
  tmp_side_.assign(nn, 0);
  side_of_.assign(static_cast<std::size_t>(n_ + m_), 0);
  published_.assign(nn, 0);
  xu_ = Vector::Zero(n_);
  x_ = Vector::Zero(n_);
  ax_ = Vector::Zero(m_);
  active_set_ = Eigen::VectorXi::Zero(n_ + m_);
  multipliers_ = Vector::Zero(n_ + m_);
}

void DualActiveSetSolver::set_settings(const QpSettings& settings) {
  ValidateSettings(settings);
  settings_ = settings;
}

void DualActiveSetSolver::ResetWarmStart() { ClearWorkingSet(); }

void DualActiveSetSolver::ClearWorkingSet() {
  for (int i = 0; i < k_; ++i) side_of_[static_cast<std::size_t>(w_index_[i])] = 0;
  k_ = 0;
  updates_since_factor_ = 0;
}

double DualActiveSetSolver::ConstraintValue(int c, const double* x) const {
  if (c < n_) return x[c];
  return Dot(a_row_.data() + static_cast<Index>(c - n_) * n_, x, static_cast<int>(n_));
}

// ------------------------------------------------------------------------------------------------
// Working-set factor M̃_W M̃_Wᵀ = L D Lᵀ
// ------------------------------------------------------------------------------------------------

/// Append constraint c with side s to the working set if it is linearly independent of it.
/// Bordered LDLᵀ [DAQP, adding a constraint]: with k_ = |W|,
///     [K  v; vᵀ  ‖m_c‖²] = [L 0; rᵀ 1] diag(D, δ) [L 0; rᵀ 1]ᵀ,   v_i = s_i s m_iᵀm_c,
///     L y = v,  r = D⁻¹y,  δ = ‖m_c‖² − yᵀD⁻¹y.
/// δ ≤ zero_tolerance·‖m_c‖² (or k_ = n) means m_c ∈ span(M_W): returns false and leaves r in
/// tmp_r_ for the singular branch (K ξ = v ⇔ Lᵀξ = r).
bool DualActiveSetSolver::TryAppend(int c, int side, double lambda_c) {
  const int n = static_cast<int>(n_);
  const int k = k_;
  const double* mc = m_rows_.data() + static_cast<Index>(c) * n_;
  double* y = tmp_y_.data();
  double* r = tmp_r_.data();
  double delta = m_norm2_[c];
  for (int i = 0; i < k; ++i) {
    const double* li = ldl_l_.data() + static_cast<std::size_t>(i) * n_;
    const double* mi = m_rows_.data() + static_cast<Index>(w_index_[i]) * n_;
    double yi = static_cast<double>(w_side_[i] * side) * Dot(mi, mc, n);
    for (int j = 0; j < i; ++j) yi -= li[j] * y[j];  // forward substitution L y = v
    y[i] = yi;
    r[i] = yi / ldl_d_[i];
    delta -= yi * r[i];
  }
  if (k >= n || !(delta > settings_.zero_tolerance * m_norm2_[c])) return false;

  double* lk = ldl_l_.data() + static_cast<std::size_t>(k) * n_;
  for (int j = 0; j < k; ++j) lk[j] = r[j];
  ldl_d_[k] = delta;
  w_index_[k] = c;
  w_side_[k] = side;
  w_eq_[k] = (Lower(c) == Upper(c)) ? 1 : 0;
  const double b = side > 0 ? Upper(c) : Lower(c);
  w_dt_[k] = side * (b - ConstraintValue(c, xu_.data()));
  lambda_[k] = lambda_c;
  side_of_[static_cast<std::size_t>(c)] = static_cast<signed char>(side);
  ++k_;
  ++updates_since_factor_;
  return true;
}

/// Remove working-set member at position p. Deleting row/column p of K = L D Lᵀ leaves
///     K' = [L11 0; L31 L33] diag(D1, D3) [..]ᵀ + d_p l_3 l_3ᵀ   (l_3 = column p of L below p),
/// so the trailing block L33 D3 L33ᵀ receives the rank-one update d_p l_3 l_3ᵀ [DAQP, removing a
/// constraint], done with [GGMS] method C1:  for j: p̄ = z_j, d̄_j = d_j + α p̄², β = p̄α/d̄_j,
/// α ← d_j α/d̄_j, and for i > j: z_i ← z_i − p̄ l_ij, l_ij ← l_ij + β z_i.
void DualActiveSetSolver::RemoveAt(int p) {
  const int k = k_;
  const std::size_t ld = static_cast<std::size_t>(n_);
  double* L = ldl_l_.data();
  double* z = tmp_y_.data();
  side_of_[static_cast<std::size_t>(w_index_[p])] = 0;
  double alpha = ldl_d_[p];
  // z = l_3, and shift rows p+1.. up by one, dropping column p.
  for (int i = p + 1; i < k; ++i) {
    double* src = L + static_cast<std::size_t>(i) * ld;
    double* dst = L + static_cast<std::size_t>(i - 1) * ld;
    z[i - 1] = src[p];
    for (int j = 0; j < p; ++j) dst[j] = src[j];
    for (int j = p + 1; j < i; ++j) dst[j - 1] = src[j];
    ldl_d_[i - 1] = ldl_d_[i];
    w_index_[i - 1] = w_index_[i];
    w_side_[i - 1] = w_side_[i];
    w_eq_[i - 1] = w_eq_[i];
    w_dt_[i - 1] = w_dt_[i];
    lambda_[i - 1] = lambda_[i];
  }
  const int k1 = k - 1;
  // Rank-one update of the trailing block rows/cols p..k1-1 with α z zᵀ [GGMS C1].
  for (int j = p; j < k1; ++j) {
    const double pj = z[j];
    const double dj = ldl_d_[j];
    const double dbar = dj + alpha * pj * pj;
    const double beta = pj * alpha / dbar;
    alpha = dj * alpha / dbar;
    ldl_d_[j] = dbar;
    for (int i = j + 1; i < k1; ++i) {
      double* li = L + static_cast<std::size_t>(i) * ld;
      z[i] -= pj * li[j];
      li[j] += beta * z[i];
    }
  }
  k_ = k1;
  ++updates_since_factor_;
}

/// Rebuild the factor of the current working set from scratch (same members and order).
void DualActiveSetSolver::Refactor() {
  const int k = k_;
  for (int i = 0; i < k; ++i) {
    tmp_idx_[i] = w_index_[i];
    tmp_side_[i] = w_side_[i];
  }
  ClearWorkingSet();
  for (int i = 0; i < k; ++i) TryAppend(tmp_idx_[i], tmp_side_[i], 0.0);  // drops dependent ones
  updates_since_factor_ = 0;
}

/// λ* from L D Lᵀ λ* = −d̃_W [DAQP]: forward, diagonal, backward substitution.
void DualActiveSetSolver::ComputeLambdaStar() {
  const int k = k_;
  const std::size_t ld = static_cast<std::size_t>(n_);
  const double* L = ldl_l_.data();
  double* ls = lstar_.data();
  for (int i = 0; i < k; ++i) {
    const double* li = L + static_cast<std::size_t>(i) * ld;
    double s = -w_dt_[i];
    for (int j = 0; j < i; ++j) s -= li[j] * ls[j];
    ls[i] = s;
  }
  for (int i = 0; i < k; ++i) ls[i] /= ldl_d_[i];
  // Lᵀ λ* = z, column-oriented (row i of L is contiguous; the updates of different j are
  // independent, so they do not form one long dependency chain).
  for (int i = k - 1; i > 0; --i) {
    const double li = ls[i];
    const double* row = L + static_cast<std::size_t>(i) * ld;
    for (int j = 0; j < i; ++j) ls[j] -= row[j] * li;
  }
}

/// x = x_u − Σ s_c λ_c H⁻¹a_c  (u = −M̃_Wᵀλ mapped back by x = R⁻¹(u − R⁻ᵀf)) [DAQP].
void DualActiveSetSolver::ComputeX(const double* lambda) {
  const int n = static_cast<int>(n_);
  double* x = x_.data();
  const double* xu = xu_.data();
  for (int i = 0; i < n; ++i) x[i] = xu[i];
  for (int w = 0; w < k_; ++w) {
    const double coef = -static_cast<double>(w_side_[w]) * lambda[w];
    const double* g = g_rows_.data() + static_cast<Index>(w_index_[w]) * n_;
    for (int i = 0; i < n; ++i) x[i] += coef * g[i];
  }
}

/// One register block of B rows of y = A x (A column-major, leading dimension lda), with the
/// largest violation max(y − up, lo − y) of the block folded into *worst when lo/up are given.
/// Fixed-size Eigen maps let Eigen emit its SIMD packets for the block.
template <int B>
inline void GemvBlock(const double* a, int r, int cols, int lda, const double* x, double* y, const double* lo,
                      const double* up, double* worst, int* worst_row) {
  using Vec = Eigen::Matrix<double, B, 1>;
  using CMap = Eigen::Map<const Vec>;
  Vec acc = CMap(a + r) * x[0];
  for (int j = 1; j < cols; ++j) acc.noalias() += CMap(a + static_cast<std::ptrdiff_t>(j) * lda + r) * x[j];
  Eigen::Map<Vec>(y + r) = acc;
  if (lo != nullptr) {
    const double w = (acc - CMap(up + r)).cwiseMax(CMap(lo + r) - acc).maxCoeff();
    if (w > *worst) {
      *worst = w;
      *worst_row = r;
    }
  }
}

/// y = A x for a column-major A (rows × cols ≥ 1, leading dimension lda), in row blocks of
/// 8 / 4 / 2 / 1 so that y is written once (a column sweep re-reads and re-writes y per column).
/// When lo/up are given, returns the largest violation max_r max(y_r − up_r, lo_r − y_r) and in
/// *block_begin/*block_end the row block that holds it (−inf and an empty block otherwise).
inline double BlockedGemv(const double* a, int rows, int cols, int lda, const double* x, double* y, const double* lo,
                          const double* up, int* block_begin, int* block_end) {
  double worst = -kInf;
  int wr = 0;
  int wb = 0;
  int r = 0;
  auto note = [&](int size, int begin, double before) {
    if (worst > before) wb = begin + size;
  };
  for (; r + 8 <= rows; r += 8) {
    const double before = worst;
    GemvBlock<8>(a, r, cols, lda, x, y, lo, up, &worst, &wr);
    note(8, r, before);
  }
  if (r + 4 <= rows) {
    const double before = worst;
    GemvBlock<4>(a, r, cols, lda, x, y, lo, up, &worst, &wr);
    note(4, r, before);
    r += 4;
  }
  if (r + 2 <= rows) {
    const double before = worst;
    GemvBlock<2>(a, r, cols, lda, x, y, lo, up, &worst, &wr);
    note(2, r, before);
    r += 2;
  }
  if (r < rows) {
    const double before = worst;
    GemvBlock<1>(a, r, cols, lda, x, y, lo, up, &worst, &wr);
    note(1, r, before);
  }
  if (block_begin != nullptr) {
    *block_begin = wr;
    *block_end = wb;
  }
  return worst;
}

/// Most violated constraint outside the working set (largest s(a_cᵀx − b) beyond
/// primal_tolerance, [GI] step 1 / [DAQP] "add the most violated constraint"). Returns −1 if x is
/// primal feasible; else the constraint index and its violated side. A branch-free pass finds the
/// largest violation over all constraints first; only if it exceeds the tolerance is the
/// constraint located (skipping working-set members, whose residual is round-off).
int DualActiveSetSolver::FindMostViolated(int* side) {
  const int n = static_cast<int>(n_);
  const int m = static_cast<int>(m_);
  const double* x = x_.data();
  const double tol = settings_.primal_tolerance;
  const double* lb = lb_.data();
  const double* ub = ub_.data();
  double worst = -kInf;
  for (int i = 0; i < n; ++i) {
    const double vu = x[i] - ub[i];
    const double vl = lb[i] - x[i];
    const double v = vu > vl ? vu : vl;
    worst = worst > v ? worst : v;
  }
  int row_begin = 0;
  int row_end = 0;
  if (m > 0) {
    const double w = BlockedGemv(a_col_.data(), m, n, m, x, ax_.data(), lbA_, ubA_, &row_begin, &row_end);
    worst = worst > w ? worst : w;
  }
  if (!(worst > tol)) return -1;

  // Locate it: the bounds, then the row block that holds the largest row violation. Only if the
  // largest violation belongs to a working-set member (round-off, possible with tolerance ~0)
  // are all rows scanned.
  double best = tol;
  int best_c = -1;
  int best_side = 0;
  auto scan = [&](int c, double vu, double vl) {
    if (side_of_[static_cast<std::size_t>(c)] != 0) return;
    if (vu > best) {
      best = vu;
      best_c = c;
      best_side = 1;
    }
    if (vl > best) {
      best = vl;
      best_c = c;
      best_side = -1;
    }
  };
  for (int i = 0; i < n; ++i) scan(i, x[i] - ub[i], lb[i] - x[i]);
  const double* ax = ax_.data();
  for (int r = row_begin; r < row_end; ++r) scan(n + r, ax[r] - ubA_[r], lbA_[r] - ax[r]);
  if (best < worst) {
    for (int r = 0; r < m; ++r) scan(n + r, ax[r] - ubA_[r], lbA_[r] - ax[r]);
  }
  *side = best_side;
  return best_c;
}

// ------------------------------------------------------------------------------------------------
// Solve
// ------------------------------------------------------------------------------------------------

/// Warm start [DAQP]: keep the previous working set and its factor (they depend on H, A only),
/// refresh what depends on this solve's data (d̃, equality flags), drop members whose active side
/// is now infinite. λ = 0 is dual feasible for any working set, so the iteration may start there.
void DualActiveSetSolver::PrepareWarmStart() {
  for (int i = 0; i < k_;) {
    const int c = w_index_[i];
    const double b = w_side_[i] > 0 ? Upper(c) : Lower(c);
    if (!std::isfinite(b)) {
      RemoveAt(i);
      continue;
    }
    ++i;
  }
  if (updates_since_factor_ > kRefactorAfterUpdates) Refactor();
  for (int i = 0; i < k_; ++i) {
    const int c = w_index_[i];
    const double b = w_side_[i] > 0 ? Upper(c) : Lower(c);
    w_eq_[i] = (Lower(c) == Upper(c)) ? 1 : 0;
    w_dt_[i] = w_side_[i] * (b - ConstraintValue(c, xu_.data()));
    lambda_[i] = 0.0;
  }
}

/// The dual active-set iteration ([GI] steps 1-3, in the form of [DAQP]):
///  1. λ* = −(M̃_W M̃_Wᵀ)⁻¹ d̃_W.
///  2. If some inequality member has λ*_i < 0: step λ ← λ + α(λ* − λ) with the largest α ∈ [0, 1]
///     keeping λ ≥ 0, α = min_{λ*_i<0} λ_i/(λ_i − λ*_i), and remove the blocking member. Go to 1.
///  3. Else λ = λ*, x = x_u − Σ s λ g. If x is primal feasible: optimal (all KKT conditions
///     hold). Else add the most violated constraint j (λ_j = 0) and go to 1.
///  Singular add (m_j ∈ span M_W, K ξ = v): move along p = [−ξ; 1] (M̃ᵀp = 0, so x is unchanged
///  and the dual objective rises by t·violation): t = min_{ξ_i>0, inequality} λ_i/ξ_i, remove
///  that member and retry the add with λ_j = t. No blocking member ⇒ dual unbounded ⇒ infeasible.
QpStatus DualActiveSetSolver::Iterate(int budget) {
  const double dual_tol = settings_.dual_tolerance;
  for (;;) {
    ComputeLambdaStar();
    int block = -1;
    double amin = kInf;
    for (int i = 0; i < k_; ++i) {
      if (w_eq_[i] || !(lstar_[i] < -dual_tol)) continue;
      const double a = lambda_[i] / (lambda_[i] - lstar_[i]);
      if (a < amin || (a == amin && lstar_[i] < lstar_[block])) {
        amin = a;
        block = i;
      }
    }
    if (block >= 0) {
      if (iterations_ >= budget) {
        ComputeX(lambda_.data());
        return QpStatus::kMaxIterations;
      }
      for (int i = 0; i < k_; ++i) lambda_[i] += amin * (lstar_[i] - lambda_[i]);
      RemoveAt(block);
      ++iterations_;
      continue;
    }
    for (int i = 0; i < k_; ++i) lambda_[i] = lstar_[i];
    ComputeX(lambda_.data());
    int side = 0;
    const int c = FindMostViolated(&side);
    if (c < 0) return QpStatus::kSolved;
    double lambda_c = 0.0;
    for (;;) {
      if (iterations_ >= budget) return QpStatus::kMaxIterations;
      if (TryAppend(c, side, lambda_c)) break;
      // Singular branch: ξ = L⁻ᵀ r (r = D⁻¹y left by TryAppend).
      const int k = k_;
      const std::size_t ld = static_cast<std::size_t>(n_);
      double* xi = tmp_xi_.data();
      for (int i = 0; i < k; ++i) xi[i] = tmp_r_[i];
      for (int i = k - 1; i > 0; --i) {
        const double xii = xi[i];
        const double* row = ldl_l_.data() + static_cast<std::size_t>(i) * ld;
        for (int j = 0; j < i; ++j) xi[j] -= row[j] * xii;
      }
      int jb = -1;
      double tmin = kInf;
      for (int i = 0; i < k; ++i) {
        if (w_eq_[i] || !(xi[i] > 0.0)) continue;
        const double t = lambda_[i] / xi[i];
        if (t < tmin) {
          tmin = t;
          jb = i;
        }
      }
      if (jb < 0) return QpStatus::kInfeasible;
      for (int i = 0; i < k; ++i) lambda_[i] -= tmin * xi[i];
      lambda_c += tmin;
      RemoveAt(jb);
      ++iterations_;
    }
    ++iterations_;
  }
}

QpStatus DualActiveSetSolver::Solve(const Eigen::Ref<const Vector>& f, const Eigen::Ref<const Vector>& lbA,
                                    const Eigen::Ref<const Vector>& ubA) {
  UAVMPC_DEMAND(f.size() == n_ && lbA.size() == m_ && ubA.size() == m_,
                "expected f of size " + std::to_string(n_) + " and lbA/ubA of size " + std::to_string(m_) + ", got " +
                    std::to_string(f.size()) + ", " + std::to_string(lbA.size()) + ", " + std::to_string(ubA.size()));
  lbA_ = lbA.data();
  ubA_ = ubA.data();
  iterations_ = 0;
  cold_fallback_ = false;

  // Row bounds: NaN is a caller error; an empty interval is an (expected) infeasible QP.
  // ubA − lbA ≥ 0 fails exactly for NaN, lbA > ubA, lbA = ubA = ±inf, lbA = +inf or ubA = −inf.
  double empty_rows = 0.0;
  const int m = static_cast<int>(m_);
  for (int r = 0; r < m; ++r) empty_rows += (ubA_[r] - lbA_[r] >= 0.0) ? 0.0 : 1.0;
  const bool empty_row = empty_rows != 0.0;
  if (empty_row) {
    for (int r = 0; r < m; ++r)
      UAVMPC_DEMAND(!std::isnan(lbA_[r]) && !std::isnan(ubA_[r]), "lbA/ubA contain NaN at row " + std::to_string(r));
  }

  // x_u = −H⁻¹f (unconstrained minimiser; H⁻¹ = R⁻¹R⁻ᵀ from the design-time Cholesky).
  {
    const int n = static_cast<int>(n_);
    double* xu = xu_.data();
    BlockedGemv(hinv_.data(), n, n, n, f.data(), xu, nullptr, nullptr, nullptr, nullptr);
    int finite = 1;
    for (int i = 0; i < n; ++i) {
      xu[i] = -xu[i];
      finite &= static_cast<int>(std::isfinite(xu[i]));
    }
    UAVMPC_DEMAND(finite != 0, "f must be finite");
  }

  QpStatus status;
  if (empty_row) {
    ClearWorkingSet();
    x_ = xu_;
    status = QpStatus::kInfeasible;
  } else {
    const bool warm = settings_.warm_start && k_ > 0;
    if (warm) {
      PrepareWarmStart();
    } else {
      ClearWorkingSet();
    }
    const bool started_warm = warm && k_ > 0;
    status = Iterate(settings_.max_iterations);
    if (status == QpStatus::kMaxIterations && started_warm) {
      // Fallback: the warm working set led nowhere within the budget; restart cold.
      const int used = iterations_;
      ClearWorkingSet();
      iterations_ = 0;
      cold_fallback_ = true;
      status = Iterate(settings_.max_iterations);
      iterations_ += used;
    }
  }
  bool finite = true;
  for (Index i = 0; i < n_; ++i) finite = finite && std::isfinite(x_[i]);
  if (!finite) {
    ClearWorkingSet();
    Publish();
    throw NumericalError("DualActiveSetSolver::Solve: non-finite iterate (overflowing data?)");
  }
  Publish();
  return status;
}

/// Write the working set into active_set_ / multipliers_ (O(|W|): only touched entries reset).
void DualActiveSetSolver::Publish() {
  for (int i = 0; i < num_published_; ++i) {
    active_set_[published_[i]] = 0;
    multipliers_[published_[i]] = 0.0;
  }
  for (int i = 0; i < k_; ++i) {
    const int c = w_index_[i];
    const double mult = w_side_[i] * lambda_[i];
    int side = w_side_[i];
    if (w_eq_[i] && mult != 0.0) side = mult > 0.0 ? 1 : -1;
    active_set_[c] = side;
    multipliers_[c] = mult;
    published_[i] = c;
  }
  num_published_ = k_;
}

}  // namespace uavmpc::qp
