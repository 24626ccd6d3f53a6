// Continuous-time Laguerre MPC: basis, Sylvester convolution, Ω/Ψ quadrature, LQR limit,
// exponential weighting and prescribed stability, constraints, the closed loop.
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

#include "control/laguerre/laguerre_controller.hpp"
#include "control/laguerre/laguerre_design.hpp"
#include "control/laguerre/laguerre_report.hpp"
#include "core/error.hpp"
#include "core/linalg.hpp"
#include "estimation/riccati.hpp"
#include "models/discretize.hpp"
#include "qp/dual_active_set.hpp"
#include "qp/hildreth.hpp"

using namespace uavmpc;
using namespace uavmpc::control;
using namespace uavmpc::control::laguerre;
using Approx = Catch::Detail::Approx;

namespace {
/// The roll model of eq. 49 with its own sign; output φ.
models::ContinuousLti RollAngle() {
  Matrix A(2, 2), B(2, 1), C(1, 2);
  A << -19.9149, 0, 1, 0;
  B << -23.8289, 0;
  C << 0, 1;
  return models::ContinuousLti(A, B, C, Matrix::Zero(1, 1));
}
DesignSettings Settings(const AugmentedModel& m, double p, int N, double Tp, double r) {
  DesignSettings s;
  s.poles = {p};
  s.terms = {N};
  s.horizon = Tp;
  s.Q = m.C.transpose() * m.C;
  s.rate_weight = Vector::Constant(1, r);
  return s;
}
/// Composite Simpson on [0, T] with n (even) intervals of a matrix-valued function.
template <typename F>
Matrix Simpson(F f, double T, int n) {
  const double h = T / n;
  Matrix acc = f(0.0) + f(T);
  for (int i = 1; i < n; ++i) acc += (i % 2 ? 4.0 : 2.0) * f(i * h);
  return acc * h / 3.0;
}
}  // namespace

TEST_CASE("Laguerre functions are orthonormal on 0 <= t < inf", "[laguerre]") {
  for (double p : {0.5, 3.0, 15.0}) {
    const auto b = MakeBasis(p, 5);
    // Composite Simpson over [0, 60/p] (e^{−120} tail) with L(t) stepped exactly by e^{Ap h}.
    const int n = 200000;
    const double h = 60.0 / p / n;
    const Matrix step = linalg::Expm(b.Ap * h);
    Vector L = b.L0;
    Matrix G = Matrix::Zero(5, 5);
    for (int i = 0; i <= n; ++i) {
      const double w = (i == 0 || i == n) ? 1.0 : (i % 2 ? 4.0 : 2.0);
      G += w * L * L.transpose();
      L = step * L;
    }
    G *= h / 3.0;
    CHECK((G - Matrix::Identity(5, 5)).cwiseAbs().maxCoeff() < 1e-9);
  }
  // Laplace transform check of l_1: √(2p)/(s+p) → l_1(t) = √(2p) e^{−pt}.
  const auto b = MakeBasis(2.0, 3);
  CHECK(BasisAt(b, 0.7)(0) == Approx(std::sqrt(4.0) * std::exp(-1.4)).epsilon(1e-13));
  // ∫_0^τ L = Ap⁻¹(e^{Ap τ} − I) L(0) against quadrature.
  const Vector I = BasisIntegral(b, 1.3);
  const Matrix Iq = Simpson([&](double t) -> Matrix { return BasisAt(b, t); }, 1.3, 4000);
  CHECK((I - Iq).cwiseAbs().maxCoeff() < 1e-11);
}

TEST_CASE("The Sylvester solution equals the direct convolution integral", "[laguerre]") {
  const auto m = Augment(RollAngle());
  std::vector<LaguerreBasis> basis{MakeBasis(3.0, 4)};
  for (double tau : {0.05, 0.4, 2.0}) {
    const Matrix phi_t = PhiTranspose(m.A, m.B, basis, tau);
    // I(τ) = ∫_0^τ e^{A(τ−γ)} B L(γ)ᵀ dγ
    const Matrix conv = Simpson(
        [&](double g) -> Matrix { return linalg::Expm(m.A * (tau - g)) * m.B * BasisAt(basis[0], g).transpose(); }, tau,
        4000);
    CHECK((phi_t - conv).cwiseAbs().maxCoeff() < 1e-9 * std::max(1.0, conv.cwiseAbs().maxCoeff()));
  }
}

TEST_CASE("Omega and Psi match a brute-force fine quadrature, also for large p*Tp", "[laguerre]") {
  const auto m = Augment(RollAngle());
  for (auto [p, Tp] : {std::pair{3.0, 3.0}, std::pair{15.0, 4.0}}) {  // p·Tp = 9 and 60
    const auto s = Settings(m, p, 4, Tp, 0.01);
    const Design d = DesignLaguerre(m, s);
    const auto omega = Simpson(
        [&](double t) -> Matrix {
          const Matrix ph = PhiTranspose(m.A, m.B, d.basis, t);
          return ph.transpose() * s.Q * ph;
        },
        Tp, 6000);
    const auto psi = Simpson(
        [&](double t) -> Matrix {
          return PhiTranspose(m.A, m.B, d.basis, t).transpose() * s.Q * linalg::Expm(m.A * t);
        },
        Tp, 6000);
    const Matrix omega_ref = omega + 0.01 * Matrix::Identity(4, 4);
    CHECK((d.Omega - omega_ref).norm() <= 1e-9 * omega_ref.norm());
    CHECK((d.Psi - psi).norm() <= 1e-9 * psi.norm());
  }
}

TEST_CASE("K_mpc tends to the LQR gain as N and Tp grow", "[laguerre]") {
  const auto m = Augment(RollAngle());
  const Matrix R = Matrix::Constant(1, 1, 0.01);
  const Matrix K_lqr = estimation::SolveCare(m.A, m.B, m.C.transpose() * m.C, R).K;
  double previous = std::numeric_limits<double>::infinity();
  for (auto [N, Tp] : {std::pair{2, 1.0}, std::pair{4, 3.0}, std::pair{8, 6.0}, std::pair{14, 10.0}}) {
    const Design d = DesignLaguerre(m, Settings(m, 3.0, N, Tp, 0.01));
    const double dist = (d.K - K_lqr).norm() / K_lqr.norm();
    CHECK(dist < previous);
    previous = dist;
  }
  CHECK(previous < 1e-3);
}

TEST_CASE("Exponential weighting with Q_alpha keeps the LQR limit, beta places all eigenvalues left of -beta",
          "[laguerre]") {
  const auto m = Augment(RollAngle());
  const Matrix R = Matrix::Constant(1, 1, 0.01);
  const Matrix K_lqr = estimation::SolveCare(m.A, m.B, m.C.transpose() * m.C, R).K;
  auto s = Settings(m, 3.0, 10, 10.0, 0.01);
  s.alpha = 1.0;
  const Design d = DesignLaguerre(m, s);
  CHECK((d.K - K_lqr).norm() / K_lqr.norm() < 2e-3);
  // Weighting improves the conditioning at a long horizon.
  auto plain = Settings(m, 3.0, 4, 10.0, 0.01);
  auto weighted = plain;
  weighted.alpha = 1.0;
  CHECK(DesignLaguerre(m, weighted).omega_condition < DesignLaguerre(m, plain).omega_condition / 100);
  // β = 1.
  auto sb = Settings(m, 3.0, 8, 10.0, 0.01);
  sb.alpha = 1.0;
  sb.beta = 1.0;
  const Design db = DesignLaguerre(m, sb);
  const Eigen::VectorXcd ev = linalg::EigenDecompose(m.A - m.B * db.K).values;
  for (Index i = 0; i < ev.size(); ++i) CHECK(ev(i).real() < -1.0);
}

TEST_CASE("The plain exponential weighting designs with Q on A - alpha I and tends to that LQR", "[laguerre]") {
  // Wang's exponentially weighted cost ∫e^{−2ατ}(xᵀQx + u̇ᵀRu̇)dτ is the unweighted one of the model
  // A − αI: the plain design must equal the α = 0 design of the shifted model, and approach the
  // LQR gain of (A − αI, B, Q, R) as N and Tp grow; `stable` keeps the unshifted LQR limit instead.
  const auto m = Augment(RollAngle());
  const double alpha = 1.0;
  const Matrix R = Matrix::Constant(1, 1, 0.01);
  auto s = Settings(m, 3.0, 10, 10.0, 0.01);
  s.alpha = alpha;
  s.plain_weighting = true;
  const Design plain = DesignLaguerre(m, s);
  CHECK(plain.Q_design == s.Q);
  auto shifted_model = m;
  shifted_model.A -= alpha * Matrix::Identity(m.n(), m.n());
  const Design shifted = DesignLaguerre(shifted_model, Settings(m, 3.0, 10, 10.0, 0.01));
  CHECK((plain.K - shifted.K).norm() <= 1e-9 * shifted.K.norm());
  const Matrix K_shifted_lqr = estimation::SolveCare(shifted_model.A, m.B, s.Q, R).K;
  CHECK((plain.K - K_shifted_lqr).norm() / K_shifted_lqr.norm() < 2e-3);
  const Matrix K_lqr = estimation::SolveCare(m.A, m.B, s.Q, R).K;
  s.plain_weighting = false;
  CHECK((DesignLaguerre(m, s).K - K_lqr).norm() / K_lqr.norm() < 2e-3);
  CHECK((plain.K - K_lqr).norm() / K_lqr.norm() > 1e-2);  // a different loop
  // With β > 0 the prescribed degree of stability stays Q + 2(α+β)P_β: plain is refused.
  s.plain_weighting = true;
  s.beta = 1.0;
  CHECK_THROWS_AS(DesignLaguerre(m, s), InvalidArgument);
}

TEST_CASE("A Laguerre pole at -eig(A) is rejected", "[laguerre]") {
  const models::ContinuousLti lag(Matrix::Constant(1, 1, -3.0), Matrix::Ones(1, 1), Matrix::Ones(1, 1),
                                  Matrix::Zero(1, 1));
  const auto m = Augment(lag);
  CHECK(SylvesterSeparation(m, {3.0}, 0.0) < 1e-12);
  CHECK_THROWS_AS(DesignLaguerre(m, Settings(m, 3.0, 3, 1.0, 0.1)), NumericalError);
  CHECK_NOTHROW(DesignLaguerre(m, Settings(m, 2.0, 3, 1.0, 0.1)));
}

TEST_CASE("Nominal closed loop: the sampled loop's poles approach eig(A - B K) as dt shrinks", "[laguerre]") {
  const auto plant = RollAngle();
  const auto m = Augment(plant);
  for (double dt : {0.01, 0.001}) {
    LaguerreSettings s;
    s.sample_period = dt;
    s.design = Settings(m, 3.0, 4, 3.0, 0.01);
    LaguerreController c(plant, s);
    const auto lc = c.Linearize();
    REQUIRE(lc);
    REQUIRE(lc->feeds_back_state);
    // Closed loop of the ZOH plant x⁺ = Φx + Γu with the controller ξ⁺ = Aξ + B_y x, u = Cξ + D_y x
    // (the controller's u(k) acts over [k, k+1)).
    const auto zoh = models::DiscretizeZoh(plant, dt);
    const Index nx = 2, nc = lc->A.rows();
    Matrix Acl(nx + nc, nx + nc);
    Acl << zoh.Phi + zoh.Gamma * lc->Dy, zoh.Gamma * lc->C, lc->By, lc->A;
    const Eigen::VectorXcd z = linalg::EigenDecompose(Acl).values;
    const Eigen::VectorXcd lam = linalg::EigenDecompose(m.A - m.B * c.design().K).values;
    // Every continuous eigenvalue has a sampled counterpart ln(z)/dt within O(dt·|λ|²).
    for (Index i = 0; i < lam.size(); ++i) {
      double best = std::numeric_limits<double>::infinity();
      for (Index j = 0; j < z.size(); ++j) best = std::min(best, std::abs(std::log(z(j)) / dt - lam(i)));
      CHECK(best < 2.0 * dt * std::norm(lam(i)) + 1e-6);
    }
  }
}

TEST_CASE("The controller follows Linearize() exactly when unconstrained (observer case)", "[laguerre]") {
  const auto plant = RollAngle();
  const auto m = Augment(plant);
  LaguerreSettings s;
  s.sample_period = 0.01;
  s.design = Settings(m, 3.0, 4, 3.0, 0.01);
  s.observer = true;
  s.process_noise = Matrix::Identity(3, 3);
  s.measurement_noise = Matrix::Constant(1, 1, 0.01);
  LaguerreController c(plant, s);
  const auto lc = *c.Linearize();
  Vector xi = Vector::Zero(lc.A.rows()), none(0);
  Matrix r = Matrix::Constant(1, 1, 0.5);
  for (int k = 0; k < 50; ++k) {
    Vector y(1);
    y << 0.01 * k * std::cos(0.3 * k) + (k == 0 ? 0.0 : 0.1);
    if (k == 0) y(0) = 0.0;  // x̂(0) = [0; y(0)] = 0, the linear model's start
    const double u = c.Step(y, r, none)(0);
    const Vector u_lin = lc.C * xi + lc.Dy * y + lc.Dr * r.col(0);
    CHECK(u == Approx(u_lin(0)).margin(1e-12));
    xi = lc.A * xi + lc.By * y + lc.Br * r.col(0);
  }
}

TEST_CASE("Constraints hold at the lead times, Hildreth agrees with the active-set solver", "[laguerre]") {
  const auto plant = RollAngle();
  const auto m = Augment(plant);
  const auto zoh = models::DiscretizeZoh(plant, 0.01);
  for (auto solver : {LaguerreSolver::kActiveSet, LaguerreSolver::kHildreth}) {
    LaguerreSettings s;
    s.sample_period = 0.01;
    s.design = Settings(m, 3.0, 4, 3.0, 0.01);
    s.u_min = Vector::Constant(1, -0.8);
    s.u_max = Vector::Constant(1, 0.8);
    s.du_min = Vector::Constant(1, -5);
    s.du_max = Vector::Constant(1, 5);
    s.lead_times = {0.0, 0.01, 0.02, 0.05};
    s.solver = solver;
    s.hildreth.max_sweeps = 2000;
    s.hildreth.tolerance = 1e-20;
    LaguerreController c(plant, s);
    Vector x = Vector::Zero(2), none(0);
    Matrix r = Matrix::Constant(1, 1, 1.0);
    double u_prev = 0;
    std::vector<double> us;
    for (int k = 0; k < 400; ++k) {
      c.ObservePlantState(x);
      Vector y = plant.C() * x;
      const double u = c.Step(y, r, none)(0);
      CHECK(c.last_step().status == StepStatus::kSolved);
      CHECK(std::abs(u) <= 0.8 + 1e-7);
      CHECK(std::abs(u - u_prev) / 0.01 <= 5 + 1e-6);
      us.push_back(u);
      u_prev = u;
      x = zoh.Phi * x + zoh.Gamma * Vector::Constant(1, u);
    }
    static std::vector<double> reference;
    if (solver == LaguerreSolver::kActiveSet) {
      reference = us;
    } else {
      for (std::size_t k = 0; k < us.size(); ++k) CHECK(us[k] == Approx(reference[k]).margin(1e-6));
    }
    CHECK(x(1) == Approx(1.0).epsilon(0.01));  // settled after 4 s (overshoot 2.9 % at 1.2 s)
  }
}

TEST_CASE("Hildreth returns the unconstrained optimum when feasible and the KKT point otherwise", "[laguerre][qp]") {
  Matrix H(2, 2), M(1, 2);
  H << 2, 0, 0, 2;
  M << 1, 1;
  qp::HildrethSolver h(H, M, {1000, 1e-24});
  Vector f(2), g(1);
  f << -2, -2;  // unconstrained optimum (1, 1)
  g << 5;
  CHECK(h.Solve(f, g));
  CHECK(h.solution()(0) == Approx(1.0));
  g << 1;  // x1 + x2 ≤ 1 → (0.5, 0.5)
  CHECK(h.Solve(f, g));
  CHECK(h.solution()(0) == Approx(0.5).epsilon(1e-9));
  CHECK(h.solution()(1) == Approx(0.5).epsilon(1e-9));
  CHECK(h.num_active() == 1);
}

TEST_CASE("The design report: LQR distance, eigenvalues, warnings", "[laguerre]") {
  const auto plant = RollAngle();
  const auto m = Augment(plant);
  LaguerreSettings s;
  s.sample_period = 0.01;
  s.design = Settings(m, 3.0, 4, 3.0, 0.01);
  LaguerreController c(plant, s);
  const auto rep = ReviewDesign(c);
  CHECK(rep.closed_loop.size() == 3);
  for (const auto& z : rep.closed_loop) CHECK(z.real() < 0);
  CHECK(rep.lqr_distance > 0);
  CHECK(rep.lqr_distance < 0.5);
  CHECK(rep.warnings.empty());
  auto bad = s;
  bad.design.horizon = 20;
  bad.design.poles = {3.0};
  LaguerreController c2(plant, bad);
  CHECK_FALSE(ReviewDesign(c2).warnings.empty());  // p·Tp = 60
}
