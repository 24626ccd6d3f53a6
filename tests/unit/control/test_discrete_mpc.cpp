// Discrete state-space MPC (Wang 2009 ch. 1–4): closed forms, the DLQR limit against an
// independent Riccati recursion, Laguerre a = 0 ≡ classical, exponential weighting, constraints,
// soft limits, the linearised law, move blocking (all ones ≡ scalar Nc, a brute-force held-input
// cost, limits and held moves in the QP).
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

#include "control/conditioning.hpp"
#include "control/mpc/discrete_mpc_controller.hpp"
#include "control/mpc/discrete_mpc_design.hpp"
#include "control/mpc/discrete_mpc_report.hpp"
#include "core/constants.hpp"
#include "core/error.hpp"
#include "estimation/riccati.hpp"
#include "models/discretize.hpp"
#include "target_enumeration.hpp"

using namespace uavmpc;
using namespace uavmpc::control;
using namespace uavmpc::control::mpc;

namespace {

/// Eq. 48 (Trainer-60 lateral), outputs φ and v.
models::ContinuousLti Lateral() {
  Matrix A(4, 4), B(4, 2), C(2, 4);
  A << -0.7724, 0, -18.9671, 9.0867, 1.9247, -19.9149, 7.7565, 0, 69.1314, -23.8689, -2.5966, 0, 0, 1, 0, 0;
  B << 0, 2.2582, -23.8289, 1.5015, -11.7532, -15.2855, 0, 0;
  C << 0, 0, 0, 1, 1, 0, 0, 0;
  return models::ContinuousLti(A, B, C, Matrix::Zero(2, 2));
}

DesignSettings Weights(const AugmentedModel& m, double q_phi, double q_v, double r) {
  DesignSettings s;
  s.Q = Matrix::Zero(m.n(), m.n());
  s.Q(m.nm, m.nm) = q_phi;
  s.Q(m.nm + 1, m.nm + 1) = q_v;
  s.move_weight = Vector::Constant(m.nu, r);
  return s;
}

/// Constrained settings on the lateral model, as most cases here use them: Weights(m, 1, 0.1, 0.01),
/// Np, Nc, α; |Δu| ≤ 0.035, |u| ≤ u_lim for both inputs, y_lo ≤ y ≤ y_hi over the first n_con samples.
DiscreteMpcSettings Limited(const AugmentedModel& m, double dt, int Np, int Nc, double alpha, double u_lim,
                            const Vector& y_lo, const Vector& y_hi, int n_con) {
  DiscreteMpcSettings st;
  st.sample_period = dt;
  st.design = Weights(m, 1.0, 0.1, 0.01);
  st.design.prediction_horizon = Np;
  st.design.control_horizon = Nc;
  st.design.alpha = alpha;
  st.du_max = Vector::Constant(2, 0.035);
  st.u_min = Vector::Constant(2, -u_lim);
  st.u_max = Vector::Constant(2, u_lim);
  st.y_min = y_lo;
  st.y_max = y_hi;
  st.constraint_horizon = n_con;
  return st;
}

/// Independent reference: the first gain of the finite-horizon LQ problem
/// Σ_{j=1}^{Np} xᵀQx + Σ_{j=0}^{Np−1} ΔuᵀRΔu by the backward Riccati recursion (terminal P = Q).
Matrix FiniteHorizonGain(const Matrix& A, const Matrix& B, const Matrix& Q, const Matrix& R, int Np) {
  Matrix P = Q;
  for (int j = Np - 1; j >= 1; --j) {
    const Matrix S = R + B.transpose() * P * B;
    P = (Q + A.transpose() * P * A - A.transpose() * P * B * S.ldlt().solve(B.transpose() * P * A)).eval();
    P = 0.5 * (P + P.transpose()).eval();
  }
  return (R + B.transpose() * P * B).ldlt().solve(B.transpose() * P * A);
}

double RelErr(const Matrix& a, const Matrix& b) { return (a - b).norm() / b.norm(); }

/// Simulates the ZOH plant x⁺ = Φx + Γu under the controller for `steps` samples with a constant
/// reference; returns the inputs (nu × steps). Calls `check(k, controller, x)` after every step.
template <typename Check>
Matrix RunLoop(DiscreteMpcController& c, const models::DiscreteLti& p, Vector x, const Vector& r, int steps,
               Check check) {
  const int preview = c.preview_length();
  Matrix R = r.replicate(1, 1 + preview);
  Matrix U(p.Gamma.cols(), steps);
  const Vector none(0);
  for (int k = 0; k < steps; ++k) {
    c.ObservePlantState(x);
    const Vector y = p.C * x;
    const Vector u = c.Step(y, R, none);
    U.col(k) = u;
    check(k, c, x);
    x = (p.Phi * x + p.Gamma * u).eval();
  }
  return U;
}
}  // namespace

TEST_CASE("Discrete MPC: Laguerre functions are sqrt(1-a2) a^k at first, orthonormal, and unit pulses for a = 0",
          "[mpc]") {
  const double a = 0.6;
  const Matrix L = DiscreteLaguerreBasis(a, 5, 400);
  for (int k = 0; k < 20; ++k) CHECK(L(k, 0) == Approx(std::sqrt(1 - a * a) * std::pow(a, k)).epsilon(1e-12));
  // Orthonormality over an (effectively) infinite horizon: Σ_k L(k) L(k)ᵀ = I (a^800 ≈ 0).
  const Matrix G = L.transpose() * L;
  CHECK((G - Matrix::Identity(5, 5)).norm() < 1e-12);
  const Matrix P = DiscreteLaguerreBasis(0.0, 4, 6);
  Matrix expected = Matrix::Zero(6, 4);
  expected.topRows(4).setIdentity();
  CHECK((P - expected).norm() == 0.0);
}

TEST_CASE("Discrete MPC: first-order plant with Np = Nc = 1 has the closed-form gain", "[mpc]") {
  // x⁺ = a x + b u, y = x; augmented [Δx; y]: y(k+1) = a Δx + y + b Δu, J = q (r − y(k+1))² + ρ Δu².
  const double a = 0.8, b = 0.5, q = 2.0, rho = 0.3;
  models::DiscreteLti p{Matrix::Constant(1, 1, a), Matrix::Constant(1, 1, b), Matrix::Ones(1, 1), Matrix::Zero(1, 1),
                        0.1};
  DesignSettings s;
  s.prediction_horizon = 1;
  s.control_horizon = 1;
  s.Q = Matrix::Zero(2, 2);
  s.Q(1, 1) = q;
  s.move_weight = Vector::Constant(1, rho);
  const auto d = DesignMpc(p, s);
  const double g = q * b / (q * b * b + rho);
  CHECK(d.K_x(0, 0) == Approx(g * a).epsilon(1e-13));
  CHECK(d.K_x(0, 1) == Approx(g).epsilon(1e-13));
  CHECK(d.K_r0(0, 0) == Approx(g).epsilon(1e-13));
  CHECK(d.model.A(1, 0) == Approx(a));
  CHECK(d.model.B(1, 0) == Approx(b));
}

TEST_CASE("Discrete MPC: the gain equals the finite-horizon Riccati recursion and tends to DLQR", "[mpc]") {
  const auto plant = Lateral();
  const auto zoh = models::DiscretizeZoh(plant, 0.02);
  const auto m = Augment(zoh);
  auto s = Weights(m, 1.0, 0.1, 0.01);
  const Matrix R = s.move_weight.asDiagonal();
  const auto lqr = estimation::SolveDare(m.A, m.B, s.Q, R);
  double previous = kInf;
  // (Beyond Np ≈ 80 the error sits at the round-off floor of the condensed Hessian: 1e-12…1e-10.)
  for (int Np : {5, 10, 20, 40, 80}) {
    s.prediction_horizon = s.control_horizon = Np;
    const auto d = DesignMpc(zoh, s);
    // The same finite-horizon problem, solved independently.
    CHECK(RelErr(d.K_x, FiniteHorizonGain(m.A, m.B, s.Q, R, Np)) < 1e-8);
    const double err = RelErr(d.K_x, lqr.K);
    INFO("Np = " << Np << ": ||K_mpc - K_lqr|| / ||K_lqr|| = " << err);
    CHECK(err < previous);
    previous = err;
  }
  CHECK(previous < 1e-10);
}

TEST_CASE("Discrete MPC: Laguerre moves with a = 0 and N = Nc reproduce the classical gain and constrained trajectory",
          "[mpc]") {
  const auto plant = Lateral();
  const double dt = 0.01;
  const auto zoh = models::DiscretizeZoh(plant, dt);
  const auto m = Augment(zoh);
  for (double alpha : {1.0, 1.1}) {
    DiscreteMpcSettings classical = Limited(m, dt, 40, 5, alpha, 0.436, (Vector(2) << -0.785, -kInf).finished(),
                                            (Vector(2) << 0.6, kInf).finished(), 10);
    DiscreteMpcSettings laguerre = classical;
    laguerre.design.laguerre_pole = {0.0, 0.0};
    laguerre.design.terms = {5, 5};
    DiscreteMpcController c1(plant, classical), c2(plant, laguerre);
    // η is ordered by input (η_a, η_r), z by move (Δu(0), Δu(1), …): same gain, same H up to a permutation.
    CHECK((c1.design().K_x - c2.design().K_x).norm() < 1e-10 * c1.design().K_x.norm());
    CHECK((c1.design().K_r - c2.design().K_r).norm() < 1e-10 * c1.design().K_r.norm());
    const Vector r = (Vector(2) << 0.5236, 0.0).finished();
    const Matrix U1 =
        RunLoop(c1, zoh, Vector::Zero(4), r, 150, [](int, const DiscreteMpcController&, const Vector&) {});
    int solved = 0;
    const Matrix U2 =
        RunLoop(c2, zoh, Vector::Zero(4), r, 150, [&](int, const DiscreteMpcController& c, const Vector&) {
          solved += c.last_step().status == StepStatus::kSolved;
        });
    CHECK(solved == 150);
    CHECK((U1 - U2).cwiseAbs().maxCoeff() < 1e-8);
    CHECK(U1.cwiseAbs().maxCoeff() == Approx(0.436));  // the input limit was active
  }
}

TEST_CASE("Discrete MPC: exponential weighting keeps H well conditioned and the DLQR limit", "[mpc]") {
  const auto plant = Lateral();
  const auto zoh = models::DiscretizeZoh(plant, 0.01);
  const auto m = Augment(zoh);
  auto s = Weights(m, 1.0, 0.1, 0.01);
  const Matrix R = s.move_weight.asDiagonal();
  const Matrix K_lqr = estimation::SolveDare(m.A, m.B, s.Q, R).K;
  s.prediction_horizon = s.control_horizon = 300;
  const auto plain = DesignMpc(zoh, s);
  s.alpha = 1.05;
  s.weighting = ExponentialWeighting::kStable;
  const auto weighted = DesignMpc(zoh, s);
  INFO("cond(H): unweighted " << plain.hessian_condition << ", alpha 1.05 " << weighted.hessian_condition);
  CHECK(weighted.hessian_condition * 1e3 < plain.hessian_condition);
  CHECK(weighted.hessian_condition < 1e4);
  // Wang §4.4: the weighted problem with Q_α, R_α has the DARE solution P_∞ of the original one, so
  // both long-horizon gains are the DLQR gain (and therefore equal).
  INFO("unweighted distance " << RelErr(plain.K_x, K_lqr) << ", weighted " << RelErr(weighted.K_x, K_lqr));
  CHECK(RelErr(weighted.K_x, K_lqr) < 1e-12);  // measured 6e-14
  CHECK(RelErr(plain.K_x, K_lqr) < 1e-9);      // measured 3e-11: the round-off of cond(H) ≈ 1e7
  CHECK(RelErr(weighted.K_x, plain.K_x) < 1e-9);
  // Already at a short horizon the stable weighting is close to DLQR (P_∞ in Q_α acts as a terminal cost).
  s.prediction_horizon = s.control_horizon = 20;
  const auto short_w = DesignMpc(zoh, s);
  s.alpha = 1.0;
  const auto short_plain = DesignMpc(zoh, s);
  CHECK(RelErr(short_w.K_x, K_lqr) < 0.1 * RelErr(short_plain.K_x, K_lqr));
  // The plain weighting (no P_∞ term) is a different controller.
  s.alpha = 1.05;
  s.weighting = ExponentialWeighting::kPlain;
  s.prediction_horizon = s.control_horizon = 300;
  const auto plain_w = DesignMpc(zoh, s);
  CHECK(RelErr(plain_w.K_x, K_lqr) > 1e-2);
}

TEST_CASE("Discrete MPC: limits on u and du and the predicted y hold at every sample on eq. 48", "[mpc]") {
  const auto plant = Lateral();
  const double dt = 0.01;
  const auto zoh = models::DiscretizeZoh(plant, dt);
  const auto m = Augment(zoh);
  for (int variant = 0; variant < 4; ++variant) {
    const int lag = variant % 2;
    const double alpha = variant < 2 ? 1.0 : 1.05;
    DiscreteMpcSettings st = Limited(m, dt, 60, 5, alpha, 0.3, (Vector(2) << -0.45, -0.15).finished(),
                                     (Vector(2) << 0.45, 0.15).finished(), 40);
    if (lag) {
      st.design.laguerre_pole = {0.7, 0.7};
      st.design.terms = {4, 4};
    }
    DiscreteMpcController c(plant, st);
    const auto& d = c.design();
    const Vector r = (Vector(2) << 0.5236, 0.0).finished();  // beyond the bank limit 0.45
    Vector u_prev = Vector::Zero(2);
    int solved = 0;
    RunLoop(c, zoh, Vector::Zero(4), r, 300, [&](int k, const DiscreteMpcController& ctl, const Vector& x) {
      INFO("laguerre " << lag << ", alpha " << alpha << ", sample " << k << ", x " << x.transpose());
      REQUIRE(ctl.last_step().status == StepStatus::kSolved);
      ++solved;
      // Replay the planned move sequence Δu(k+j) = α^j T_j z on the plant model, open loop.
      const Vector& z = ctl.last_solution();
      const Vector dU = d.T * z;
      const Vector u_before = u_prev;
      Vector xs = x, up = u_prev;
      for (int j = 0; j < st.constraint_horizon; ++j) {
        const Vector du = std::pow(alpha, j) * dU.segment(j * 2, 2);  // the scaled moves Δû(j) = α^{−j} Δu(k+j)
        CHECK(du.cwiseAbs().maxCoeff() <= 0.035 + 1e-9);
        const Vector u = up + du;
        CHECK(u.cwiseAbs().maxCoeff() <= 0.3 + 1e-9);
        xs = (zoh.Phi * xs + zoh.Gamma * u).eval();
        const Vector y = zoh.C * xs;
        CHECK(std::abs(y(0)) <= 0.45 + 1e-8);
        CHECK(std::abs(y(1)) <= 0.15 + 1e-8);
        up = u;
      }
      u_prev = u_before + dU.segment(0, 2);  // the applied u(k)
    });
    CHECK(solved == 300);
  }
}

TEST_CASE("Discrete MPC: soft output limits give zero slack when feasible and a positive slack when not", "[mpc]") {
  const auto plant = Lateral();
  const double dt = 0.01;
  const auto zoh = models::DiscretizeZoh(plant, dt);
  const auto m = Augment(zoh);
  const DiscreteMpcSettings hard = Limited(m, dt, 50, 4, 1.0, 0.436, (Vector(2) << -0.785, -kInf).finished(),
                                           (Vector(2) << 0.45, kInf).finished(), 40);
  DiscreteMpcSettings soft = hard;
  soft.soft_output_limits = true;
  const Vector r = (Vector(2) << 0.5236, 0.0).finished();
  {
    DiscreteMpcController ch(plant, hard), cs(plant, soft);
    double max_slack = 0.0;
    const Matrix Uh =
        RunLoop(ch, zoh, Vector::Zero(4), r, 200, [](int k, const DiscreteMpcController& c, const Vector&) {
          INFO("sample " << k);
          REQUIRE(c.last_step().status == StepStatus::kSolved);
        });
    const Matrix Us =
        RunLoop(cs, zoh, Vector::Zero(4), r, 200, [&](int, const DiscreteMpcController& c, const Vector&) {
          REQUIRE(c.last_step().status == StepStatus::kSolved);
          max_slack = std::max(max_slack, c.last_step().slack);
        });
    CHECK(max_slack <= 1e-9);
    CHECK((Uh - Us).cwiseAbs().maxCoeff() < 1e-7);
  }
  {
    // Start beyond the bank limit (φ = 0.6 > 0.45): y(k+1) cannot be brought back in one sample.
    const Vector x0 = (Vector(4) << 0, 0, 0, 0.6).finished();
    DiscreteMpcController ch(plant, hard), cs(plant, soft);
    ch.ObservePlantState(x0);
    cs.ObservePlantState(x0);
    const Matrix R = r.replicate(1, 51);
    const Vector y = zoh.C * x0, none(0);
    const Vector uh = ch.Step(y, R, none);
    CHECK(ch.last_step().status == StepStatus::kInfeasible);
    CHECK(ch.last_step().fallback);
    CHECK(uh.isZero(0.0));  // hold: Δu = 0 from u(−1) = 0
    cs.Step(y, R, none);
    CHECK(cs.last_step().status == StepStatus::kSolved);
    CHECK(cs.last_step().slack > 1e-3);
  }
}

TEST_CASE("Discrete MPC: Linearize reproduces the unconstrained Step", "[mpc]") {
  const auto plant = Lateral();
  const double dt = 0.01;
  const auto zoh = models::DiscretizeZoh(plant, dt);
  const auto m = Augment(zoh);
  DiscreteMpcSettings st;
  st.sample_period = dt;
  st.design = Weights(m, 1.0, 0.1, 0.01);
  st.design.prediction_horizon = 30;
  st.design.control_horizon = 3;
  DiscreteMpcController c(plant, st);
  REQUIRE_FALSE(c.has_constraints());
  const auto lin = c.Linearize();
  REQUIRE(lin);
  CHECK(lin->feeds_back_state);
  const Vector r = (Vector(2) << 0.2, 0.0).finished();
  // Start at rest (x_m(−1) = x_m(0) = 0, u(−1) = 0: ξ(0) = 0).
  Vector xi = Vector::Zero(lin->A.rows());
  double worst = 0.0;
  RunLoop(c, zoh, Vector::Zero(4), r, 100, [&](int, const DiscreteMpcController&, const Vector&) {});
  DiscreteMpcController c2(plant, st);
  Vector x = Vector::Zero(4);
  const Matrix R = r.replicate(1, 31);
  for (int k = 0; k < 100; ++k) {
    c2.ObservePlantState(x);
    const Vector u = c2.Step(zoh.C * x, R, Vector(0));
    const Vector ul = lin->C * xi + lin->Dy * x + lin->Dr * r;
    worst = std::max(worst, (u - ul).cwiseAbs().maxCoeff());
    xi = (lin->A * xi + lin->By * x + lin->Br * r).eval();
    x = (zoh.Phi * x + zoh.Gamma * u).eval();
  }
  CHECK(worst < 1e-12);
  // The nominal loop converges to the reference without offset (integral action of the [Δx; y] model).
  CHECK((zoh.C * x)(0) == Approx(0.2).epsilon(1e-3));
}

TEST_CASE("Discrete MPC: design review of a long horizon is stable and near DLQR", "[mpc]") {
  const auto plant = Lateral();
  const auto zoh = models::DiscretizeZoh(plant, 0.02);
  const auto m = Augment(zoh);
  DiscreteMpcSettings st;
  st.sample_period = 0.02;
  st.design = Weights(m, 1.0, 0.1, 0.01);
  st.design.prediction_horizon = st.design.control_horizon = 100;
  DiscreteMpcController c(plant, st);
  const auto rep = ReviewDesign(c);
  CHECK(rep.spectral_radius < 1.0);
  CHECK(rep.lqr_distance < 1e-4);
  CHECK(rep.closed_loop.size() == 6);
  CHECK(rep.warnings.empty());
}

TEST_CASE("Discrete MPC: a varying reference preview gives K_r R minus K_x x", "[mpc]") {
  const auto plant = Lateral();
  const auto zoh = models::DiscretizeZoh(plant, 0.01);
  const auto m = Augment(zoh);
  DiscreteMpcSettings st;
  st.sample_period = 0.01;
  st.design = Weights(m, 1.0, 0.1, 0.01);
  st.design.prediction_horizon = 20;
  st.design.control_horizon = 4;
  DiscreteMpcController c(plant, st);
  const auto& d = c.design();
  // A step in φ at j = 8 of the preview and a ramp in v, from a moving state.
  Matrix Rp = Matrix::Zero(2, 21);
  for (int j = 0; j <= 20; ++j) {
    Rp(0, j) = j >= 8 ? 0.3 : 0.0;
    Rp(1, j) = 0.01 * j;
  }
  const Vector x0 = (Vector(4) << 0.1, -0.2, 0.05, 0.1).finished();
  c.ObservePlantState(x0);
  const Vector u = c.Step(zoh.C * x0, Rp, Vector(0));
  // Independent: x_m(−1) = Φ⁻¹ x0 (u(−1) = 0), x = [x0 − x_m(−1); C x0], R = columns 1 … 20.
  const Vector xprev = zoh.Phi.inverse() * x0;
  Vector x(6);
  x << x0 - xprev, zoh.C * x0;
  Vector R(40);
  for (int j = 1; j <= 20; ++j) R.segment(2 * (j - 1), 2) = Rp.col(j);
  const Vector expected = d.K_r * R - d.K_x * x;
  CHECK((u - expected).cwiseAbs().maxCoeff() < 1e-12);
  // The preview matters: the same state with the reference held at r(k+1) gives another move.
  DiscreteMpcController c2(plant, st);
  c2.ObservePlantState(x0);
  const Vector u2 = c2.Step(zoh.C * x0, Rp.col(1).replicate(1, 21), Vector(0));
  CHECK((u2 - (d.K_r0 * Rp.col(1) - d.K_x * x)).cwiseAbs().maxCoeff() < 1e-12);
  CHECK((u - u2).norm() > 1e-3);
}

TEST_CASE("Discrete MPC: Laguerre gains approach DLQR as the number of terms grows", "[mpc]") {
  // Wang §3.3: with a long horizon (Σ L Lᵀ → I, so R_L = r I is the exact move cost) the Laguerre
  // expansion converges to the unconstrained infinite-horizon optimum as N grows.
  const auto plant = Lateral();
  const auto zoh = models::DiscretizeZoh(plant, 0.02);
  const auto m = Augment(zoh);
  auto s = Weights(m, 1.0, 0.1, 0.01);
  const Matrix K_lqr = estimation::SolveDare(m.A, m.B, s.Q, Matrix(s.move_weight.asDiagonal())).K;
  s.prediction_horizon = 150;
  double previous = kInf;
  for (int N : {1, 2, 4, 8, 16}) {
    s.laguerre_pole = {0.6, 0.6};
    s.terms = {N, N};
    const double err = RelErr(DesignMpc(zoh, s).K_x, K_lqr);
    INFO("N = " << N << ": distance to DLQR " << err);
    CHECK(err < previous);
    previous = err;
  }
  CHECK(previous < 1e-4);  // measured 3.2e-5 at N = 16 (0.82, 0.24, 0.11, 4.1e-3 at N = 1, 2, 4, 8)
}

TEST_CASE("Discrete MPC: a constant output disturbance is rejected without offset in the measured output", "[mpc]") {
  const auto plant = Lateral();
  const auto zoh = models::DiscretizeZoh(plant, 0.01);
  const auto m = Augment(zoh);
  DiscreteMpcSettings st;
  st.sample_period = 0.01;
  st.design = Weights(m, 1.0, 0.1, 0.01);
  st.design.prediction_horizon = 40;
  st.design.control_horizon = 4;
  st.u_min = Vector::Constant(2, -0.436);  // constrained, to exercise the QP path as well
  st.u_max = Vector::Constant(2, 0.436);
  DiscreteMpcController c(plant, st);
  const Vector d = (Vector(2) << 0.05, -0.02).finished();  // added to φ and v from t = 0
  const Matrix R = (Vector(2) << 0.3, 0.0).finished().replicate(1, 41);
  Vector x = Vector::Zero(4);
  for (int k = 0; k < 600; ++k) {
    c.ObservePlantState(x);
    const Vector y = zoh.C * x + d;
    const Vector u = c.Step(y, R, Vector(0));
    REQUIRE(c.last_step().status == StepStatus::kSolved);
    x = (zoh.Phi * x + zoh.Gamma * u).eval();
  }
  const Vector y = zoh.C * x + d;
  CHECK(y(0) == Approx(0.3).margin(1e-6));
  CHECK(y(1) == Approx(0.0).margin(1e-6));
  CHECK((zoh.C * x)(0) == Approx(0.25).margin(1e-6));  // the true bank angle carries the disturbance
}

// ---- Move blocking (classical moves held over blocks, the legacy cmpc/dmc semantics). ----
namespace {
/// Double integrator (position, velocity; force input) and a second input on the velocity only:
/// ẋ1 = x2, ẋ2 = u1 + 0.5 u2, outputs x1 and x2 (2 inputs, 2 outputs), lightly damped.
models::ContinuousLti TwoInput() {
  Matrix A(2, 2), B(2, 2), C = Matrix::Identity(2, 2);
  A << 0, 1, 0, -0.2;
  B << 0, 0, 1, 0.5;
  return models::ContinuousLti(A, B, C, Matrix::Zero(2, 2));
}

/// Brute force, independent of T/S/H: the blocked cost J(z) = Σ_{j=1}^{Np} (y(k+j) − r)ᵀ diag(q) (y(k+j) − r)
/// + Σ_b Δu_bᵀ diag(ρ) Δu_b on the *plant* model x_m⁺ = Φ x_m + Γ u, with u held inside each block
/// (u(k+j) = u(k−1) + Σ_{s_b ≤ j} Δu_b), α = 1. J is quadratic in z; H and g are read off by
/// evaluating J at 0, ±e_i and e_i + e_l (exact for a quadratic, up to round-off), and the minimiser
/// z* = −H⁻¹ g gives the first move Δu(k) = z*_0.
Vector BruteForceFirstMove(const models::DiscreteLti& p, const std::vector<int>& starts, int Np, const Vector& q,
                           const Vector& rho, const Vector& xm0, const Vector& u_prev, const Vector& r) {
  const int nu = static_cast<int>(p.Gamma.cols());
  const int nb = static_cast<int>(starts.size()), nz = nb * nu;
  auto cost = [&](const Vector& z) {
    Vector x = xm0, u = u_prev;
    double J = 0.0;
    for (int j = 0; j < Np; ++j) {
      for (int b = 0; b < nb; ++b)
        if (starts[static_cast<std::size_t>(b)] == j) u += z.segment(b * nu, nu);
      x = (p.Phi * x + p.Gamma * u).eval();
      const Vector e = p.C * x - r;
      J += e.dot(q.cwiseProduct(e));
    }
    for (int b = 0; b < nb; ++b) J += z.segment(b * nu, nu).dot(rho.cwiseProduct(z.segment(b * nu, nu)));
    return J;
  };
  const Vector zero = Vector::Zero(nz);
  const double J0 = cost(zero);
  Matrix H(nz, nz);
  Vector g(nz), Jp(nz), Jm(nz);
  for (int i = 0; i < nz; ++i) {
    Vector e = Vector::Zero(nz);
    e(i) = 1.0;
    Jp(i) = cost(e);
    Jm(i) = cost(-e);
    g(i) = 0.5 * (Jp(i) - Jm(i));      // ∂J/∂z_i = (J(e) − J(−e)) / 2, exact for a quadratic
    H(i, i) = Jp(i) + Jm(i) - 2 * J0;  // ∂²J/∂z_i²
  }
  for (int i = 0; i < nz; ++i)
    for (int l = i + 1; l < nz; ++l) {
      Vector e = Vector::Zero(nz);
      e(i) = e(l) = 1.0;
      H(i, l) = H(l, i) = cost(e) - Jp(i) - Jp(l) + J0;
    }
  const Vector z = -H.ldlt().solve(g);
  return z.head(nu);
}
}  // namespace

TEST_CASE("Discrete MPC: move blocks of all ones give exactly the scalar control horizon", "[mpc]") {
  const auto plant = Lateral();
  const double dt = 0.01;
  const auto zoh = models::DiscretizeZoh(plant, dt);
  const auto m = Augment(zoh);
  for (double alpha : {1.0, 1.05}) {
    const DiscreteMpcSettings scalar = Limited(m, dt, 40, 5, alpha, 0.3, (Vector(2) << -0.45, -kInf).finished(),
                                               (Vector(2) << 0.45, kInf).finished(), 20);
    DiscreteMpcSettings blocked = scalar;
    blocked.design.control_horizon = 99;  // ignored with blocks
    blocked.design.move_blocks = {1, 1, 1, 1, 1};
    DiscreteMpcController c1(plant, scalar), c2(plant, blocked);
    const auto &d1 = c1.design(), &d2 = c2.design();
    CHECK_FALSE(d1.blocked);
    CHECK(d2.blocked);
    CHECK(d1.Nc == 5);
    CHECK(d2.Nc == 5);
    CHECK(d2.nz == d1.nz);
    CHECK(d2.move_samples == std::vector<int>{0, 1, 2, 3, 4});
    CHECK(d2.move_blocks == std::vector<int>{1, 1, 1, 1, 36});
    CHECK(d1.T == d2.T);
    CHECK(d1.Rz == d2.Rz);
    CHECK(d1.H == d2.H);
    CHECK(d1.Gx == d2.Gx);
    CHECK(d1.Gr == d2.Gr);
    CHECK(d1.K_x == d2.K_x);
    CHECK(d1.K_r == d2.K_r);
    CHECK(c1.num_constraint_rows() == c2.num_constraint_rows());
    CHECK(c1.num_variables() == c2.num_variables());
    const Vector r = (Vector(2) << 0.5236, 0.0).finished();
    const Matrix U1 =
        RunLoop(c1, zoh, Vector::Zero(4), r, 120, [](int, const DiscreteMpcController&, const Vector&) {});
    const Matrix U2 =
        RunLoop(c2, zoh, Vector::Zero(4), r, 120, [](int, const DiscreteMpcController&, const Vector&) {});
    CHECK((U1 - U2).cwiseAbs().maxCoeff() == 0.0);
    CHECK(U1.cwiseAbs().maxCoeff() == Approx(0.3));  // the u limit was active
  }
}

TEST_CASE("Discrete MPC: blocked first move equals a brute-force minimisation of the held-input cost", "[mpc]") {
  const auto plant = TwoInput();
  const double dt = 0.1;
  const auto zoh = models::DiscretizeZoh(plant, dt);
  const auto m = Augment(zoh);
  const int Np = 12;
  const Vector q = (Vector(2) << 1.0, 0.3).finished(), rho = (Vector(2) << 0.05, 0.2).finished();
  DesignSettings s;
  s.prediction_horizon = Np;
  s.Q = Matrix::Zero(m.n(), m.n());
  s.Q.bottomRightCorner(2, 2) = q.asDiagonal();
  s.move_weight = rho;
  // Blocks summing to more than Np (truncated: [1, 2, 4, 8] → moves at 0, 1, 3, 7, the last block
  // 5 long), to less than Np (the last block extends to Np), with a block starting beyond Np (dropped).
  const std::vector<std::vector<int>> cases = {{1, 2, 4, 8}, {2, 3}, {3}, {1, 1, 3}, {5, 6, 4, 2}};
  const std::vector<std::vector<int>> starts = {{0, 1, 3, 7}, {0, 2}, {0}, {0, 1, 2}, {0, 5, 11}};
  const Vector xm0 = (Vector(2) << 0.3, -0.4).finished(), u_prev = (Vector(2) << 0.1, -0.2).finished();
  const Vector r = (Vector(2) << 1.0, 0.2).finished();
  // x_m(k−1) from x_m(k) = Φ x_m(k−1) + Γ u(k−1): the plant reached x_m(k) under u(k−1), so that
  // the augmented state [x_m(k) − x_m(k−1); C x_m(k)] describes the same plant as x_m(k), u(k−1).
  const Vector xm_prev = zoh.Phi.inverse() * (xm0 - zoh.Gamma * u_prev);
  for (std::size_t c = 0; c < cases.size(); ++c) {
    s.move_blocks = cases[c];
    const auto d = DesignMpc(zoh, s);
    INFO("blocks case " << c);
    REQUIRE(d.move_samples == starts[c]);
    CHECK(d.nz == 2 * static_cast<int>(starts[c].size()));
    int sum = 0;
    for (int b : d.move_blocks) sum += b;
    CHECK(sum == Np);
    // The design's law: Δu = K_r0 r − K_x x with x = [Δx_m; y].
    Vector x(4);
    x << xm0 - xm_prev, zoh.C * xm0;
    const Vector du = d.K_r0 * r - d.K_x * x;
    // Brute force on the plant model itself (the augmented state is only the design's bookkeeping:
    // the prediction from x_m(k) under u(k−1) + ΔU is the same).
    const Vector bf = BruteForceFirstMove(zoh, starts[c], Np, q, rho, xm0, u_prev, r);
    INFO("design " << du.transpose() << ", brute force " << bf.transpose());
    CHECK((du - bf).cwiseAbs().maxCoeff() < 1e-9);
  }
  s.laguerre_pole = {0.5, 0.5};
  s.terms = {3, 3};
  CHECK_THROWS_AS(DesignMpc(zoh, s), InvalidArgument);  // blocks and Laguerre moves do not mix
  s.laguerre_pole.clear();
  s.terms.clear();
  s.move_blocks = {2, 0, 3};
  CHECK_THROWS_AS(DesignMpc(zoh, s), InvalidArgument);
}

TEST_CASE("Discrete MPC: with move blocks the limits hold at every predicted sample and moves only at block starts",
          "[mpc]") {
  const auto plant = Lateral();
  const double dt = 0.01;
  const auto zoh = models::DiscretizeZoh(plant, dt);
  const auto m = Augment(zoh);
  const std::vector<int> blocks = {1, 2, 4, 8, 16};
  const std::vector<bool> move_at = [] {  // block starts 0, 1, 3, 7, 15, written out
    std::vector<bool> v(60, false);
    for (int j : {0, 1, 3, 7, 15}) v[static_cast<std::size_t>(j)] = true;
    return v;
  }();
  for (double alpha : {1.0, 1.05}) {
    DiscreteMpcSettings st = Limited(m, dt, 60, 3, alpha, 0.3, (Vector(2) << -0.45, -0.15).finished(),
                                     (Vector(2) << 0.45, 0.15).finished(), 40);
    st.design.move_blocks = blocks;  // (control_horizon is not used with blocks)
    DiscreteMpcController c(plant, st);
    const auto& d = c.design();
    REQUIRE(d.nz == 10);
    // Rows: u rows at the 5 block starts < 40 for both inputs, y rows for 2 outputs at 40 samples
    // (the Δu limits are simple bounds).
    CHECK(c.num_constraint_rows() == 5 * 2 + 40 * 2);
    const Vector r = (Vector(2) << 0.5236, 0.0).finished();  // beyond the bank limit 0.45
    Vector u_prev = Vector::Zero(2);
    int solved = 0;
    double max_du = 0.0, max_u = 0.0, max_phi = 0.0;
    RunLoop(c, zoh, Vector::Zero(4), r, 300, [&](int k, const DiscreteMpcController& ctl, const Vector& x) {
      INFO("alpha " << alpha << ", sample " << k << ", x " << x.transpose());
      REQUIRE(ctl.last_step().status == StepStatus::kSolved);
      ++solved;
      const Vector& z = ctl.last_solution();
      const Vector dU = d.T * z;  // scaled moves Δû(j) = α^{−j} Δu(k+j)
      const Vector u_before = u_prev;
      Vector xs = x, up = u_prev;
      for (int j = 0; j < 60; ++j) {
        const Vector du = std::pow(alpha, j) * dU.segment(j * 2, 2);
        if (!move_at[static_cast<std::size_t>(j)]) CHECK(du.isZero(0.0));  // held inside the block
        const Vector u = up + du;
        xs = (zoh.Phi * xs + zoh.Gamma * u).eval();
        const Vector y = zoh.C * xs;
        if (j < st.constraint_horizon) {
          CHECK(du.cwiseAbs().maxCoeff() <= 0.035 + 1e-9);
          CHECK(u.cwiseAbs().maxCoeff() <= 0.3 + 1e-9);
          CHECK(std::abs(y(0)) <= 0.45 + 1e-8);
          CHECK(std::abs(y(1)) <= 0.15 + 1e-8);
          max_du = std::max(max_du, du.cwiseAbs().maxCoeff());
          max_u = std::max(max_u, u.cwiseAbs().maxCoeff());
          max_phi = std::max(max_phi, std::abs(y(0)));
        }
        up = u;
      }
      u_prev = u_before + dU.segment(0, 2);  // the applied u(k)
    });
    CHECK(solved == 300);
    // The limits were active (else the test would prove nothing).
    CHECK(max_du == Approx(0.035).epsilon(1e-6));
    CHECK(max_u == Approx(0.3).epsilon(1e-6));
    CHECK(max_phi == Approx(0.45).epsilon(1e-6));
  }
}

TEST_CASE("Discrete MPC: Wang's Example 1.2 with r_w = 0 gives the dead-beat moves 7.2 and -6.4", "[mpc]") {
  // x⁺ = 0.8 x + 0.1 u, y = x, Np = 10, Nc = 4, r_w = 0, x(k_i) = [Δx; y] = [0.1; 0.2], r = 1 (Wang
  // 2009, Example 1.2): y(k+1) = 0.28 + 0.1 Δu_1 = 1 gives Δu_1 = 7.2, then Δx = 0.8 and
  // y(k+2) = 1 + 0.64 + 0.1 Δu_2 = 1 gives Δu_2 = −6.4, after which Δx = 0 and nothing moves.
  models::DiscreteLti p{Matrix::Constant(1, 1, 0.8), Matrix::Constant(1, 1, 0.1), Matrix::Ones(1, 1),
                        Matrix::Zero(1, 1), 1.0};
  DesignSettings s;
  s.prediction_horizon = 10;
  s.control_horizon = 4;
  s.Q = Matrix::Zero(2, 2);
  s.Q(1, 1) = 1.0;
  s.move_weight = Vector::Zero(1);
  const auto d = DesignMpc(p, s);
  Vector x(2);
  x << 0.1, 0.2;
  const Vector dU = d.H.ldlt().solve(d.Gr * Vector::Ones(10) - d.Gx * x);
  CHECK(dU(0) == Approx(7.2).epsilon(1e-10));
  CHECK(dU(1) == Approx(-6.4).epsilon(1e-10));
  CHECK(std::abs(dU(2)) < 1e-9);
  CHECK(std::abs(dU(3)) < 1e-9);
  CHECK(d.hessian_condition <= kMaxZeroWeightCondition);
  // Two inputs that act alike (equal columns of B): their split never shows in the cost, H is
  // singular: refused, naming the condition number; a positive weight on either makes it definite.
  models::DiscreteLti twin{Matrix::Constant(1, 1, 0.8), Matrix::Constant(1, 2, 0.1), Matrix::Ones(1, 1),
                           Matrix::Zero(1, 2), 1.0};
  DesignSettings singular = s;
  singular.move_weight = Vector::Zero(2);
  CHECK_THROWS_WITH(DesignMpc(twin, singular), Catch::Contains("condition number"));
  singular.move_weight(1) = 0.5;
  CHECK_NOTHROW(DesignMpc(twin, singular));
  // With α > 1 the stable weighting needs R > 0.
  DesignSettings stable = s;
  stable.alpha = 1.2;
  CHECK_THROWS_WITH(DesignMpc(p, stable), Catch::Contains("exponential_weighting: plain"));
  stable.weighting = ExponentialWeighting::kPlain;
  CHECK_NOTHROW(DesignMpc(p, stable));
}

namespace mpc_target_test {
/// The steady state with the input held, by simulating the exact discrete plant long enough
/// (independent of the controller's (I − Φ)⁻¹ formula): y_∞ = C x_∞ + the output disturbance.
Vector SettledOutput(const models::DiscreteLti& p, Vector x, const Vector& u, const Vector& disturbance) {
  for (int j = 0; j < 3000; ++j) x = p.Phi * x + p.Gamma * u;
  return p.C * x + disturbance;
}
}  // namespace mpc_target_test

TEST_CASE("Discrete MPC steady-state target: the closed form and the enumeration, y_inf by a long simulation",
          "[mpc][target]") {
  using namespace mpc_target_test;
  const double K = 1.1965, T = 0.0502;
  const models::ContinuousLti lag(Matrix::Constant(1, 1, -1 / T), Matrix::Constant(1, 1, K / T), Matrix::Ones(1, 1),
                                  Matrix::Zero(1, 1));
  auto siso = [&](bool target, double y_max) {
    DiscreteMpcSettings s;
    s.sample_period = 0.1;
    s.design.prediction_horizon = 30;
    s.design.control_horizon = 3;
    s.design.Q = Matrix::Zero(2, 2);
    s.design.Q(1, 1) = 1.0;
    s.design.move_weight = Vector::Ones(1);
    s.u_max = Vector::Constant(1, 4.3);
    s.y_max = Vector::Constant(1, y_max);
    s.target.enabled = target;
    return s;
  };
  SECTION("SISO: min(r, y_max, y_inf + K(u_max - u)) at every sample, output then input limit deciding") {
    DiscreteMpcController c(lag, siso(true, 4.8));
    const auto p = models::DiscretizeZoh(lag, 0.1);
    const Matrix R = Matrix::Constant(1, c.preview_length() + 1, 5.0);
    Vector x = Vector::Zero(1), u_prev = Vector::Zero(1);
    double worst = 0;
    int output_bound = 0, input_bound = 0;
    for (int k = 0; k < 120; ++k) {
      const Vector dist = Vector::Constant(1, k >= 40 ? -0.8 : 0.0);
      const Vector y = p.C * x + dist;
      const double yinf = SettledOutput(p, x, u_prev, dist)(0);
      const double by_input = yinf + K * (4.3 - u_prev(0));
      const double expected = std::min({5.0, 4.8, by_input});
      c.ObservePlantState(x);
      const Vector u = c.Step(y, R, Vector());
      REQUIRE(c.setpoint_target() != nullptr);
      worst = std::max(worst, std::abs((*c.setpoint_target())(0) - expected));
      output_bound += std::abs(expected - 4.8) < 1e-12;
      input_bound += std::abs(expected - by_input) < 1e-12;
      u_prev = u;
      x = p.Phi * x + p.Gamma * u;
    }
    INFO("worst target error " << worst);
    CHECK(worst < 1e-7);
    CHECK(output_bound >= 20);
    CHECK(input_bound >= 20);
    CHECK((p.C * x)(0) - 0.8 == Approx(K * 4.3 - 0.8).margin(1e-6));
  }
  SECTION("SISO: a reachable set-point is the target itself and the moves do not change") {
    DiscreteMpcController plain(lag, siso(false, 4.8)), targeted(lag, siso(true, 4.8));
    const auto p = models::DiscretizeZoh(lag, 0.1);
    const Matrix R = Matrix::Constant(1, 31, 3.0);
    Vector x1 = Vector::Zero(1), x2 = Vector::Zero(1);
    double worst_u = 0, worst_target = 0;
    for (int k = 0; k < 80; ++k) {
      plain.ObservePlantState(x1);
      targeted.ObservePlantState(x2);
      const Vector u1 = plain.Step(p.C * x1, R, Vector());
      const Vector u2 = targeted.Step(p.C * x2, R, Vector());
      worst_u = std::max(worst_u, (u1 - u2).cwiseAbs().maxCoeff());
      worst_target = std::max(worst_target, std::abs((*targeted.setpoint_target())(0) - 3.0));
      x1 = p.Phi * x1 + p.Gamma * u1;
      x2 = p.Phi * x2 + p.Gamma * u2;
    }
    CHECK(worst_u < 1e-12);
    CHECK(worst_target < 1e-12);
    CHECK(plain.setpoint_target() == nullptr);
  }
  SECTION("2 inputs, 3 outputs against the enumeration at every sample") {
    Matrix A = Matrix::Zero(3, 3), B(3, 2), gain(3, 2);
    A.diagonal() << -1 / 0.3, -1 / 0.4, -1 / 0.5;
    gain << 1.0, 0.4, -0.3, 1.2, 0.5, 0.8;
    for (int i = 0; i < 3; ++i) B.row(i) = -A(i, i) * gain.row(i);
    const models::ContinuousLti lti(A, B, Matrix::Identity(3, 3), Matrix::Zero(3, 2));
    DiscreteMpcSettings s;
    s.sample_period = 0.1;
    s.design.prediction_horizon = 30;
    s.design.control_horizon = 3;
    s.design.Q = Matrix::Zero(6, 6);
    s.design.Q.bottomRightCorner(3, 3).setIdentity();
    s.design.move_weight = Vector::Constant(2, 0.3);
    s.u_max = (Vector(2) << 0.5, 1.0).finished();
    s.y_min = (Vector(3) << -kInf, -kInf, -0.2).finished();
    s.y_max = (Vector(3) << 0.7, kInf, 0.6).finished();
    s.target.enabled = true;
    s.target.output_weight = (Vector(3) << 1.0, 2.0, 0.5).finished();
    DiscreteMpcController c(lti, s);
    const auto p = models::DiscretizeZoh(lti, s.sample_period);
    const Vector r = (Vector(3) << 1.0, 0.5, -0.3).finished();
    const Matrix R = r.replicate(1, 31);
    Vector x = Vector::Zero(3), u_prev = Vector::Zero(2);
    double worst = 0;
    for (int k = 0; k < 100; ++k) {
      const Vector dist = k >= 50 ? Vector((Vector(3) << 0.2, -0.1, 0.3).finished()) : Vector(Vector::Zero(3));
      const Vector y = p.C * x + dist;
      const Vector yinf = SettledOutput(p, x, u_prev, dist);
      const Vector expected = uavmpc::test::TargetByEnumeration(gain, s.target.output_weight, yinf, r, u_prev,
                                                                Vector::Constant(2, -kInf), s.u_max, s.y_min, s.y_max);
      c.ObservePlantState(x);
      const Vector u = c.Step(y, R, Vector());
      worst = std::max(worst, (*c.setpoint_target() - expected).cwiseAbs().maxCoeff());
      u_prev = u;
      x = p.Phi * x + p.Gamma * u;
    }
    INFO("worst target error " << worst);
    CHECK(worst < 1e-7);
  }
  SECTION("an integrator has no steady state: refused") {
    const models::ContinuousLti integrator(Matrix::Zero(1, 1), Matrix::Ones(1, 1), Matrix::Ones(1, 1),
                                           Matrix::Zero(1, 1));
    CHECK_THROWS_AS(DiscreteMpcController(integrator, siso(true, 4.8)), InvalidArgument);
  }
}
