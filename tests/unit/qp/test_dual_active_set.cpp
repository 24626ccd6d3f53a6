// Tests of uavmpc::qp::DualActiveSetSolver: KKT conditions on random problems, agreement with a
// brute-force enumeration of active sets, the 400 reference QPs of data/qp, infeasibility and
// iteration-limit statuses, rejection of bad H, and no heap allocation inside Solve.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "allocation_counter.hpp"
#include "core/constants.hpp"
#include "core/error.hpp"
#include "qp/dual_active_set.hpp"
#include "qps_reader.hpp"

namespace {

using uavmpc::kInf;
using uavmpc::Matrix;
using uavmpc::Vector;
using uavmpc::qp::DualActiveSetSolver;
using uavmpc::qp::QpSettings;
using uavmpc::qp::QpStatus;
using uavmpc::testing::AllocationCounter;

std::string DataPath(const std::string& name) { return std::string(UAVMPC_SOURCE_DIR) + "/data/qp/" + name; }

struct Qp {
  Matrix H, A;
  Vector lb, ub, f, lbA, ubA;
  Vector x0;  // a feasible point (when generated feasible)
  int n() const { return static_cast<int>(H.rows()); }
  int m() const { return static_cast<int>(A.rows()); }
};

struct RandomOptions {
  int n = 4;
  int m = 6;
  double p_inf = 0.2;        // chance that a side is infinite
  double p_eq = 0.0;         // chance that a row is an equality (at most n-1 independent ones)
  double p_eq_bound = 0.0;   // chance that lb_i == ub_i
  double p_redundant = 0.0;  // chance that a row repeats / scales / combines earlier rows
  double p_weak = 0.0;       // chance that a row bound passes exactly through x_u (degenerate)
  bool feasible = true;      // bounds built around a feasible point (else random intervals)
  double f_scale = 5.0;
};

Matrix RandomSpd(int n, std::mt19937& rng) {
  std::normal_distribution<double> N(0.0, 1.0);
  Matrix Q(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) Q(i, j) = N(rng);
  Matrix H = Q * Q.transpose() + 0.3 * Matrix::Identity(n, n);
  return 0.5 * (H + H.transpose());
}

Qp MakeRandomQp(const RandomOptions& o, std::mt19937& rng) {
  std::normal_distribution<double> N(0.0, 1.0);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  Qp q;
  const int n = o.n;
  const int m = o.m;
  q.H = RandomSpd(n, rng);
  q.f = Vector(n);
  for (int i = 0; i < n; ++i) q.f[i] = o.f_scale * N(rng);
  Vector x0(n);
  for (int i = 0; i < n; ++i) x0[i] = 2.0 * U(rng) - 1.0;
  q.x0 = x0;
  q.lb.resize(n);
  q.ub.resize(n);
  for (int i = 0; i < n; ++i) {
    if (U(rng) < o.p_eq_bound) {
      q.lb[i] = q.ub[i] = x0[i];
      continue;
    }
    q.lb[i] = U(rng) < o.p_inf ? -kInf : x0[i] - U(rng);
    q.ub[i] = U(rng) < o.p_inf ? kInf : x0[i] + U(rng);
  }
  q.A.resize(m, n);
  q.lbA.resize(m);
  q.ubA.resize(m);
  const Vector xu = -q.H.llt().solve(q.f);
  int eq_rows = 0;
  for (int r = 0; r < m; ++r) {
    if (r > 0 && U(rng) < o.p_redundant) {
      const int src = static_cast<int>(U(rng) * r);
      const double kind = U(rng);
      if (kind < 0.4) {  // exact duplicate
        q.A.row(r) = q.A.row(src);
        q.lbA[r] = q.lbA[src];
        q.ubA[r] = q.ubA[src];
      } else if (kind < 0.7) {  // positive multiple, same set
        const double s = 0.5 + 2.0 * U(rng);
        q.A.row(r) = s * q.A.row(src);
        q.lbA[r] = s * q.lbA[src];
        q.ubA[r] = s * q.ubA[src];
      } else {  // negative multiple (sides swap)
        const double s = -(0.5 + 2.0 * U(rng));
        q.A.row(r) = s * q.A.row(src);
        q.lbA[r] = s * q.ubA[src];
        q.ubA[r] = s * q.lbA[src];
      }
      continue;
    }
    for (int j = 0; j < n; ++j) q.A(r, j) = N(rng);
    const double ax0 = q.A.row(r).dot(x0);
    if (o.feasible) {
      if (eq_rows < n - 1 && U(rng) < o.p_eq) {
        q.lbA[r] = q.ubA[r] = ax0;
        ++eq_rows;
        continue;
      }
      q.lbA[r] = U(rng) < o.p_inf ? -kInf : ax0 - U(rng);
      q.ubA[r] = U(rng) < o.p_inf ? kInf : ax0 + U(rng);
      if (U(rng) < o.p_weak) {  // row bound through x_u: active with zero multiplier
        const double axu = q.A.row(r).dot(xu);
        if (axu > ax0)
          q.ubA[r] = axu;
        else
          q.lbA[r] = axu;
      }
    } else {
      const double c = 3.0 * N(rng);
      q.lbA[r] = c - 0.3 * U(rng);
      q.ubA[r] = U(rng) < 0.15 ? q.lbA[r] : c + 0.3 * U(rng);
    }
  }
  return q;
}

double Objective(const Qp& q, const Vector& x) { return 0.5 * x.dot(q.H * x) + q.f.dot(x); }

/// Max violation of the KKT conditions of the solver's result (x, signed λ, active set).
struct KktError {
  double stationarity = 0, primal = 0, dual = 0, complementarity = 0, active_consistency = 0;
};

KktError CheckKkt(const Qp& q, const DualActiveSetSolver& s) {
  const int n = q.n();
  const int m = q.m();
  const Vector& x = s.solution();
  const Vector& lam = s.multipliers();
  KktError e;
  Vector grad = q.H * x + q.f + lam.head(n);
  if (m > 0) grad += q.A.transpose() * lam.tail(m);
  e.stationarity = grad.cwiseAbs().maxCoeff();
  for (int c = 0; c < n + m; ++c) {
    const double v = c < n ? x[c] : q.A.row(c - n).dot(x);
    const double lo = c < n ? q.lb[c] : q.lbA[c - n];
    const double up = c < n ? q.ub[c] : q.ubA[c - n];
    e.primal = std::max({e.primal, lo - v, v - up});
    const double l = lam[c];
    const bool eq = lo == up;
    if (!eq) {
      // Dual feasibility with signs is expressed as: λ > 0 only at the upper side, λ < 0 only at
      // the lower side; a positive λ at a side whose bound is infinite is a dual violation.
      if (l > 0 && !std::isfinite(up)) e.dual = std::max(e.dual, l);
      if (l < 0 && !std::isfinite(lo)) e.dual = std::max(e.dual, -l);
      if (l > 0 && std::isfinite(up)) e.complementarity = std::max(e.complementarity, l * std::abs(v - up));
      if (l < 0 && std::isfinite(lo)) e.complementarity = std::max(e.complementarity, -l * std::abs(v - lo));
    }
    const int a = s.active_set()[c];
    if (a == 0 && l != 0.0) e.active_consistency = std::max(e.active_consistency, std::abs(l));
    if (!eq && a == 1 && l < -1e-12) e.active_consistency = std::max(e.active_consistency, -l);
    if (!eq && a == -1 && l > 1e-12) e.active_consistency = std::max(e.active_consistency, l);
  }
  return e;
}

void RequireKkt(const Qp& q, const DualActiveSetSolver& s, double tol) {
  const KktError e = CheckKkt(q, s);
  const double scale = 1.0 + q.f.cwiseAbs().maxCoeff();
  INFO("stationarity " << e.stationarity << " primal " << e.primal << " dual " << e.dual << " complementarity "
                       << e.complementarity << " active " << e.active_consistency);
  CHECK(e.stationarity <= tol * scale);
  CHECK(e.primal <= tol);
  CHECK(e.dual <= tol);
  CHECK(e.complementarity <= tol * scale);
  CHECK(e.active_consistency == 0.0);
}

/// Brute force: every working set S of ≤ n constraints with sides; solve the equality-constrained
/// KKT system [H A_Sᵀ; A_S 0][x; μ] = [−f; b_S]; keep the primal-feasible point of least objective.
/// For a strictly convex QP the optimum is among these points (it has a linearly independent
/// active set of size ≤ n). Returns false if no candidate is feasible (the QP is infeasible).
bool BruteForce(const Qp& q, Vector* best_x, double feas_tol = 1e-9) {
  const int n = q.n();
  const int m = q.m();
  const int N = n + m;
  Matrix G(N, n);
  G.topRows(n).setIdentity();
  if (m > 0) G.bottomRows(m) = q.A;
  Vector lo(N), up(N);
  lo << q.lb, q.lbA;
  up << q.ub, q.ubA;
  double best = kInf;
  bool found = false;
  std::vector<int> idx, side;
  std::function<void(int)> rec = [&](int start) {
    const int k = static_cast<int>(idx.size());
    {
      Matrix K = Matrix::Zero(n + k, n + k);
      Vector rhs(n + k);
      K.topLeftCorner(n, n) = q.H;
      rhs.head(n) = -q.f;
      for (int i = 0; i < k; ++i) {
        K.block(0, n + i, n, 1) = G.row(idx[i]).transpose();
        K.block(n + i, 0, 1, n) = G.row(idx[i]);
        rhs[n + i] = side[i] > 0 ? up[idx[i]] : lo[idx[i]];
      }
      Eigen::FullPivLU<Matrix> lu(K);
      lu.setThreshold(1e-10);
      if (lu.isInvertible()) {
        const Vector z = lu.solve(rhs);
        const Vector x = z.head(n);
        const Vector gx = G * x;
        bool feas = true;
        for (int c = 0; c < N && feas; ++c) feas = gx[c] >= lo[c] - feas_tol && gx[c] <= up[c] + feas_tol;
        if (feas) {
          const double obj = Objective(q, x);
          if (obj < best) {
            best = obj;
            *best_x = x;
            found = true;
          }
        }
      }
    }
    if (k == n) return;
    for (int c = start; c < N; ++c) {
      for (int s : {-1, 1}) {
        const double b = s > 0 ? up[c] : lo[c];
        if (!std::isfinite(b)) continue;
        if (s > 0 && lo[c] == up[c]) continue;  // equality: one side suffices
        idx.push_back(c);
        side.push_back(s);
        rec(c + 1);
        idx.pop_back();
        side.pop_back();
      }
    }
  };
  rec(0);
  return found;
}

}  // namespace

// ------------------------------------------------------------------------------------------------

TEST_CASE("qp: ToString of every status", "[qp]") {
  CHECK(std::string(uavmpc::qp::ToString(QpStatus::kSolved)) == "solved");
  CHECK(std::string(uavmpc::qp::ToString(QpStatus::kMaxIterations)) == "max_iterations");
  CHECK(std::string(uavmpc::qp::ToString(QpStatus::kInfeasible)) == "infeasible");
}

TEST_CASE("qp: unconstrained and simple bound problems", "[qp]") {
  Matrix H(2, 2);
  H << 2, 0.5, 0.5, 1;
  const Matrix A(0, 2);
  const Vector lb = Vector::Constant(2, -kInf), ub = Vector::Constant(2, kInf);
  DualActiveSetSolver s(H, A, lb, ub);
  Vector f(2);
  f << 1, -1;
  const Vector none(0);
  REQUIRE(s.Solve(f, none, none) == QpStatus::kSolved);
  CHECK((s.solution() - (-H.llt().solve(f))).cwiseAbs().maxCoeff() < 1e-14);
  CHECK(s.num_active() == 0);
  CHECK(s.iterations() == 0);
  CHECK(s.num_variables() == 2);
  CHECK(s.num_constraints() == 0);

  // Box with an equality bound x1 = 0.25 and an active upper bound on x0.
  Vector lb2(2), ub2(2);
  lb2 << -1, 0.25;
  ub2 << 0.1, 0.25;
  DualActiveSetSolver b(H, Matrix(0, 0), lb2, ub2);
  f << -10, 3;
  REQUIRE(b.Solve(f, none, none) == QpStatus::kSolved);
  CHECK(b.solution()[0] == Approx(0.1).margin(1e-15));
  CHECK(b.solution()[1] == Approx(0.25).margin(1e-15));
  CHECK(b.num_active() == 2);
  CHECK(b.active_set()[0] == 1);
  CHECK(b.multipliers()[0] > 0);
  Qp q{H, Matrix(0, 2), lb2, ub2, f, none, none, Vector()};
  RequireKkt(q, b, 1e-12);
}

TEST_CASE("qp: KKT conditions on random problems", "[qp]") {
  std::mt19937 rng(12345);
  std::vector<RandomOptions> variants;
  {
    RandomOptions o;
    variants.push_back(o);  // plain
    o.p_eq = 0.25;
    o.p_eq_bound = 0.15;
    variants.push_back(o);  // equalities
    o = RandomOptions{};
    o.p_inf = 0.6;
    variants.push_back(o);  // mostly infinite sides
    o = RandomOptions{};
    o.p_redundant = 0.35;
    o.p_weak = 0.2;
    variants.push_back(o);  // degenerate / redundant
    o.p_eq = 0.2;
    o.p_eq_bound = 0.1;
    o.p_inf = 0.4;
    variants.push_back(o);  // everything
  }
  const std::vector<std::pair<int, int>> sizes = {{1, 0},  {1, 3},  {2, 5},   {3, 8},
                                                  {5, 20}, {8, 30}, {12, 60}, {20, 100}};
  int solved = 0;
  for (const auto& [n, m] : sizes) {
    for (const RandomOptions& base : variants) {
      for (int rep = 0; rep < 6; ++rep) {
        RandomOptions o = base;
        o.n = n;
        o.m = m;
        const Qp q = MakeRandomQp(o, rng);
        DualActiveSetSolver s(q.H, q.A, q.lb, q.ub);
        INFO("n " << n << " m " << m << " rep " << rep);
        const QpStatus st = s.Solve(q.f, q.lbA, q.ubA);
        REQUIRE(st == QpStatus::kSolved);
        RequireKkt(q, s, 1e-9);
        // Warm re-solve of the same data: the working set is already optimal.
        REQUIRE(s.Solve(q.f, q.lbA, q.ubA) == QpStatus::kSolved);
        CHECK(s.iterations() == 0);
        RequireKkt(q, s, 1e-9);
        ++solved;
      }
    }
  }
  CHECK(solved == static_cast<int>(sizes.size() * variants.size() * 6));
}

TEST_CASE("qp: warm-started sequences agree with cold solves", "[qp]") {
  std::mt19937 rng(777);
  for (int trial = 0; trial < 20; ++trial) {
    RandomOptions o;
    o.n = 3 + trial % 8;
    o.m = 4 * o.n;
    o.p_eq = trial % 3 == 0 ? 0.1 : 0.0;
    o.p_redundant = trial % 4 == 1 ? 0.3 : 0.0;
    Qp q = MakeRandomQp(o, rng);
    DualActiveSetSolver warm(q.H, q.A, q.lb, q.ub);
    QpSettings cs;
    cs.warm_start = false;
    DualActiveSetSolver cold(q.H, q.A, q.lb, q.ub, cs);
    std::normal_distribution<double> N(0.0, 1.0);
    for (int step = 0; step < 40; ++step) {
      for (int i = 0; i < o.n; ++i) q.f[i] += 0.7 * N(rng);
      // Row bounds move too (equalities stay equalities); sometimes a side becomes infinite.
      for (int r = 0; r < o.m; ++r) {
        const double d = 0.05 * N(rng);
        if (q.lbA[r] == q.ubA[r]) continue;
        // keep x0 feasible so that every QP of the sequence is feasible
        if (std::isfinite(q.ubA[r])) q.ubA[r] = std::max(q.ubA[r] + d, q.A.row(r).dot(q.x0));
        if (step % 13 == 5 && r % 5 == 0) q.ubA[r] = kInf;
        if (step % 13 == 9 && r % 5 == 0 && std::isfinite(q.lbA[r]))
          q.ubA[r] = std::max(q.lbA[r] + 0.5, q.A.row(r).dot(q.x0));
      }
      INFO("trial " << trial << " step " << step);
      const QpStatus sw = warm.Solve(q.f, q.lbA, q.ubA);
      const QpStatus sc = cold.Solve(q.f, q.lbA, q.ubA);
      REQUIRE(sc == QpStatus::kSolved);
      REQUIRE(sw == QpStatus::kSolved);
      CHECK((warm.solution() - cold.solution()).cwiseAbs().maxCoeff() < 1e-9);
      RequireKkt(q, warm, 1e-9);
    }
  }
}

TEST_CASE("qp: long warm-started run (factor refreshes) agrees with cold solves", "[qp]") {
  // Many active-set changes on one solver: the working-set LDLᵀ is refactorised periodically.
  std::mt19937 rng(4242);
  RandomOptions o;
  o.n = 6;
  o.m = 24;
  o.p_eq = 0.1;
  o.p_redundant = 0.2;
  const Qp q0 = MakeRandomQp(o, rng);
  DualActiveSetSolver warm(q0.H, q0.A, q0.lb, q0.ub);
  QpSettings cs;
  cs.warm_start = false;
  DualActiveSetSolver cold(q0.H, q0.A, q0.lb, q0.ub, cs);
  std::normal_distribution<double> N(0.0, 1.0);
  Qp q = q0;
  long changes = 0;
  double worst = 0.0;
  for (int step = 0; step < 1500; ++step) {
    for (int i = 0; i < o.n; ++i) q.f[i] = 0.8 * q.f[i] + 2.0 * N(rng);
    REQUIRE(warm.Solve(q.f, q.lbA, q.ubA) == QpStatus::kSolved);
    REQUIRE(cold.Solve(q.f, q.lbA, q.ubA) == QpStatus::kSolved);
    changes += warm.iterations();
    worst = std::max(worst, (warm.solution() - cold.solution()).cwiseAbs().maxCoeff());
  }
  INFO("active-set changes " << changes);
  CHECK(changes > 1000);
  CHECK(worst < 1e-9);
  RequireKkt(q, warm, 1e-9);
}

TEST_CASE("qp: agrees with brute-force enumeration of active sets", "[qp]") {
  std::mt19937 rng(2024);
  int feasible = 0, infeasible = 0;
  for (int trial = 0; trial < 400; ++trial) {
    RandomOptions o;
    o.n = 1 + trial % 4;
    o.m = trial % 7;  // 0..6
    o.p_inf = 0.25;
    o.p_eq = trial % 5 == 0 ? 0.3 : 0.0;
    o.p_eq_bound = trial % 7 == 3 ? 0.3 : 0.0;
    o.p_redundant = trial % 6 == 2 ? 0.4 : 0.0;
    o.feasible = trial % 3 != 2;  // every third: random intervals, often infeasible
    const Qp q = MakeRandomQp(o, rng);
    Vector xb;
    const bool has = BruteForce(q, &xb);
    DualActiveSetSolver s(q.H, q.A, q.lb, q.ub);
    const QpStatus st = s.Solve(q.f, q.lbA, q.ubA);
    INFO("trial " << trial << " n " << o.n << " m " << o.m << " status " << uavmpc::qp::ToString(st));
    if (has) {
      ++feasible;
      REQUIRE(st == QpStatus::kSolved);
      CHECK((s.solution() - xb).cwiseAbs().maxCoeff() < 1e-8);
      CHECK(Objective(q, s.solution()) <= Objective(q, xb) + 1e-9 * (1 + std::abs(Objective(q, xb))));
      RequireKkt(q, s, 1e-9);
    } else {
      ++infeasible;
      CHECK(st == QpStatus::kInfeasible);
    }
  }
  INFO("feasible " << feasible << " infeasible " << infeasible);
  CHECK(feasible > 200);
  CHECK(infeasible > 20);
}

namespace {
void RunSequence(const std::string& file, bool warm) {
  const uavmpc::test::QpsSequence seq = uavmpc::test::ReadQps(DataPath(file));
  REQUIRE(seq.steps.size() == 200);
  QpSettings settings;
  settings.warm_start = warm;
  DualActiveSetSolver s(seq.H, seq.A, seq.lb, seq.ub, settings);
  double worst = 0.0;
  int with_active = 0;
  for (std::size_t k = 0; k < seq.steps.size(); ++k) {
    const auto& st = seq.steps[k];
    INFO(file << " step " << k << (warm ? " warm" : " cold"));
    REQUIRE(s.Solve(st.f, st.lbA, st.ubA) == QpStatus::kSolved);
    const double err = (s.solution() - st.x).cwiseAbs().maxCoeff();
    worst = std::max(worst, err);
    CHECK(err <= 1e-9);
    with_active += s.num_active() > 0 ? 1 : 0;
    Qp q{seq.H, seq.A, seq.lb, seq.ub, st.f, st.lbA, st.ubA, st.x};
    RequireKkt(q, s, 1e-9);
  }
  INFO(file << " worst |x - x_ref| " << worst);
  CHECK(worst <= 1e-9);
  CHECK(with_active > 0);
}
}  // namespace

TEST_CASE("qp: data/qp/siso_roll.qps warm and cold within 1e-9", "[qp][data]") {
  RunSequence("siso_roll.qps", true);
  RunSequence("siso_roll.qps", false);
}

TEST_CASE("qp: data/qp/lateral.qps warm and cold within 1e-9", "[qp][data]") {
  RunSequence("lateral.qps", true);
  RunSequence("lateral.qps", false);
}

TEST_CASE("qp: infeasible problems are reported as kInfeasible", "[qp]") {
  Matrix H = Matrix::Identity(2, 2);
  Vector f = Vector::Zero(2);
  Vector lb = Vector::Constant(2, -1.0), ub = Vector::Constant(2, 1.0);

  SECTION("row out of reach of the box (x0 + x1 >= 3, |x| <= 1)") {
    Matrix A(1, 2);
    A << 1, 1;
    DualActiveSetSolver s(H, A, lb, ub);
    Vector lo(1), up(1);
    lo << 3;
    up << kInf;
    CHECK(s.Solve(f, lo, up) == QpStatus::kInfeasible);
    CHECK(s.solution().allFinite());
    // The solver recovers on the next (feasible) QP, warm-started from the failed run.
    lo << 1.5;
    REQUIRE(s.Solve(f, lo, up) == QpStatus::kSolved);
    CHECK(s.solution()[0] == Approx(0.75));
    CHECK(s.solution()[1] == Approx(0.75));
  }
  SECTION("contradicting rows x0 >= 1 and x0 <= 0") {
    Matrix A(2, 2);
    A << 1, 0, 1, 0;
    DualActiveSetSolver s(H, A, Vector::Constant(2, -kInf), Vector::Constant(2, kInf));
    Vector lo(2), up(2);
    lo << 1, -kInf;
    up << kInf, 0;
    CHECK(s.Solve(f, lo, up) == QpStatus::kInfeasible);
  }
  SECTION("inconsistent equalities x0 + x1 = 1, 2x0 + 2x1 = 3") {
    Matrix A(2, 2);
    A << 1, 1, 2, 2;
    DualActiveSetSolver s(H, A, Vector::Constant(2, -kInf), Vector::Constant(2, kInf));
    Vector lo(2);
    lo << 1, 3;
    CHECK(s.Solve(f, lo, lo) == QpStatus::kInfeasible);
    // consistent redundant equalities are fine
    lo << 1, 2;
    REQUIRE(s.Solve(f, lo, lo) == QpStatus::kSolved);
    CHECK(s.solution()[0] == Approx(0.5));
  }
  SECTION("empty row interval lbA > ubA and zero row with violated bound") {
    Matrix A(2, 2);
    A << 1, 0, 0, 0;
    DualActiveSetSolver s(H, A, lb, ub);
    Vector lo(2), up(2);
    lo << 0.5, -1;
    up << 0.4, 1;
    CHECK(s.Solve(f, lo, up) == QpStatus::kInfeasible);
    lo << -1, 0.5;  // 0 x >= 0.5
    up << 1, 1;
    CHECK(s.Solve(f, lo, up) == QpStatus::kInfeasible);
    lo << -1, -0.5;
    REQUIRE(s.Solve(f, lo, up) == QpStatus::kSolved);
  }
  SECTION("infeasible MPC step: siso_roll with an impossible output window") {
    const auto seq = uavmpc::test::ReadQps(DataPath("siso_roll.qps"));
    DualActiveSetSolver s(seq.H, seq.A, seq.lb, seq.ub);
    Vector lo = seq.steps[3].lbA, up = seq.steps[3].ubA;
    lo[40] = 5.0;  // predicted roll rate ≥ 5 with |u| limits: unreachable
    up[40] = kInf;
    REQUIRE(s.Solve(seq.steps[2].f, seq.steps[2].lbA, seq.steps[2].ubA) == QpStatus::kSolved);
    CHECK(s.Solve(seq.steps[3].f, lo, up) == QpStatus::kInfeasible);
    REQUIRE(s.Solve(seq.steps[3].f, seq.steps[3].lbA, seq.steps[3].ubA) == QpStatus::kSolved);
    CHECK((s.solution() - seq.steps[3].x).cwiseAbs().maxCoeff() <= 1e-9);
  }
}

TEST_CASE("qp: iteration limit gives kMaxIterations and the last iterate", "[qp]") {
  std::mt19937 rng(99);
  int checked = 0;
  for (int trial = 0; trial < 50 && checked < 10; ++trial) {
    RandomOptions o;
    o.n = 6;
    o.m = 30;
    o.f_scale = 20.0;
    const Qp q = MakeRandomQp(o, rng);
    DualActiveSetSolver full(q.H, q.A, q.lb, q.ub);
    REQUIRE(full.Solve(q.f, q.lbA, q.ubA) == QpStatus::kSolved);
    const int needed = full.iterations();
    if (needed < 3) continue;
    QpSettings ls;
    ls.max_iterations = needed - 1;
    DualActiveSetSolver limited(q.H, q.A, q.lb, q.ub, ls);
    CHECK(limited.Solve(q.f, q.lbA, q.ubA) == QpStatus::kMaxIterations);
    CHECK(limited.iterations() == needed - 1);
    CHECK(limited.solution().allFinite());
    ls.max_iterations = 0;
    limited.set_settings(ls);
    limited.ResetWarmStart();
    CHECK(limited.Solve(q.f, q.lbA, q.ubA) == QpStatus::kMaxIterations);
    CHECK(limited.iterations() == 0);
    CHECK(limited.num_active() == 0);
    ++checked;
  }
  CHECK(checked >= 5);
}

TEST_CASE("qp: non-SPD or malformed H is rejected", "[qp]") {
  const Matrix A(0, 2);
  const Vector lb = Vector::Constant(2, -1), ub = Vector::Constant(2, 1);
  Matrix indefinite(2, 2);
  indefinite << 1, 2, 2, 1;
  Matrix singular(2, 2);
  singular << 1, 1, 1, 1;
  Matrix nonsym(2, 2);
  nonsym << 2, 1, 0, 2;
  Matrix nan(2, 2);
  nan << 1, 0, 0, std::nan("");
  CHECK_THROWS_AS(DualActiveSetSolver(indefinite, A, lb, ub), uavmpc::InvalidArgument);
  CHECK_THROWS_WITH(DualActiveSetSolver(indefinite, A, lb, ub),
                    Catch::Contains("H is not symmetric positive definite"));
  CHECK_THROWS_WITH(DualActiveSetSolver(singular, A, lb, ub), Catch::Contains("positive definite"));
  CHECK_THROWS_WITH(DualActiveSetSolver(-Matrix::Identity(2, 2), A, lb, ub), Catch::Contains("positive definite"));
  CHECK_THROWS_WITH(DualActiveSetSolver(nonsym, A, lb, ub), Catch::Contains("symmetric"));
  CHECK_THROWS_AS(DualActiveSetSolver(nan, A, lb, ub), uavmpc::InvalidArgument);
  CHECK_THROWS_AS(DualActiveSetSolver(Matrix(2, 3), A, lb, ub), uavmpc::InvalidArgument);
  CHECK_THROWS_AS(DualActiveSetSolver(Matrix::Identity(2, 2), Matrix(1, 3), lb, ub), uavmpc::InvalidArgument);
  CHECK_THROWS_AS(DualActiveSetSolver(Matrix::Identity(2, 2), A, ub, lb), uavmpc::InvalidArgument);

  DualActiveSetSolver ok(Matrix::Identity(2, 2), Matrix::Ones(1, 2), lb, ub);
  const Vector f = Vector::Zero(2), one = Vector::Ones(1);
  CHECK_THROWS_AS(ok.Solve(Vector::Zero(3), one, one), uavmpc::InvalidArgument);
  CHECK_THROWS_AS(ok.Solve(Vector::Constant(2, std::nan("")), -one, one), uavmpc::InvalidArgument);
  CHECK_THROWS_AS(ok.Solve(f, Vector::Constant(1, std::nan("")), one), uavmpc::InvalidArgument);
  CHECK(ok.Solve(f, -one, one) == QpStatus::kSolved);
}

TEST_CASE("qp: no heap allocation inside Solve after construction", "[qp][alloc]") {
  // The counter itself is tested in tests/unit/test_allocation_counter.cpp.
  for (const std::string file : {"siso_roll.qps", "lateral.qps"}) {
    const auto seq = uavmpc::test::ReadQps(DataPath(file));
    DualActiveSetSolver s(seq.H, seq.A, seq.lb, seq.ub);
    QpSettings limited = s.settings();
    limited.max_iterations = 1;
    const QpSettings normal = s.settings();
    Vector impossible_lo = seq.steps[0].lbA, impossible_up = seq.steps[0].ubA;
    impossible_lo[seq.mA - 1] = 1e3;  // unreachable output: infeasible via the singular branch
    impossible_up[seq.mA - 1] = kInf;
    std::vector<QpStatus> statuses;
    statuses.reserve(2000);
    AllocationCounter counter;
    for (int pass = 0; pass < 3; ++pass) {
      for (const auto& st : seq.steps) statuses.push_back(s.Solve(st.f, st.lbA, st.ubA));
      s.ResetWarmStart();
      for (const auto& st : seq.steps) statuses.push_back(s.Solve(st.f, st.lbA, st.ubA));
      statuses.push_back(s.Solve(seq.steps[0].f, impossible_lo, impossible_up));
      s.set_settings(limited);
      s.ResetWarmStart();
      statuses.push_back(s.Solve(seq.steps[90].f, seq.steps[90].lbA, seq.steps[90].ubA));
      s.set_settings(normal);
    }
    const long allocations = counter.Stop();
    INFO(file);
    CHECK(allocations == 0);
    CHECK(std::count(statuses.begin(), statuses.end(), QpStatus::kInfeasible) == 3);
    CHECK(std::count(statuses.begin(), statuses.end(), QpStatus::kSolved) >= 3 * 400);
  }
}

TEST_CASE("qps reader rejects malformed input", "[qp][io]") {
  using uavmpc::test::ParseQps;
  const std::string good =
      "# c\nn 1\nmA 1\nsteps 1\nH\n2\nA\n1\nlb\n-inf\nub\ninf\nstep 0\nf\n1\nlbA\n-1\nubA\n1\nx\n-0.5\n";
  {
    std::istringstream in(good);
    const auto seq = ParseQps(in);
    CHECK(seq.n == 1);
    CHECK(seq.steps.size() == 1);
    CHECK(std::isinf(seq.lb[0]));
    CHECK(seq.steps[0].x[0] == -0.5);
  }
  auto bad = [&](const std::string& from, const std::string& to) {
    std::string text = good;
    text.replace(text.find(from), from.size(), to);
    std::istringstream in(text);
    return ParseQps(in, "bad");
  };
  CHECK_THROWS_AS(bad("H\n2", "H\nabc"), std::runtime_error);
  CHECK_THROWS_AS(bad("step 0", "step 1"), std::runtime_error);
  CHECK_THROWS_AS(bad("x\n-0.5\n", "x\n"), std::runtime_error);
  CHECK_THROWS_AS(bad("x\n-0.5\n", "x\n-0.5 7\n"), std::runtime_error);
  CHECK_THROWS_AS(bad("mA 1", "mA -1"), std::runtime_error);
  CHECK_THROWS_AS(bad("lbA\n-1", "lbA\nnan"), std::runtime_error);
  CHECK_THROWS_AS(uavmpc::test::ReadQps("/nonexistent/file.qps"), std::runtime_error);
}
