// LQR and receding-horizon LQ: closed forms, Riccati residuals, the Riccati ODE against its
// algebraic steady state and the scalar tanh/coth solution, F(0; T_p) → K_lqr, offset-free tracking.
#include <catch2/catch.hpp>
#include <cmath>

#include "analysis/linear_loop.hpp"
#include "control/lq/lq_controller.hpp"
#include "control/lq/lq_design.hpp"
#include "core/linalg.hpp"
#include "estimation/riccati.hpp"
#include "sim/simulator.hpp"

using namespace uavmpc;
using namespace uavmpc::control;
using Approx = Catch::Detail::Approx;

namespace {

signals::Signal Constant(double v) {
  signals::SignalComponent c;
  c.kind = signals::SignalComponent::Kind::kConstant;
  c.value = v;
  return signals::Signal({c});
}

models::ContinuousLti Lateral(double roll_damping_scale = 1.0, double aileron_scale = 1.0) {
  Matrix A(4, 4), B(4, 2), C(2, 4);
  A << -0.7724, 0, -18.9671, 9.0867, 1.9247, -19.9149 * roll_damping_scale, 7.7565, 0, 69.1314, -23.8689, -2.5966, 0, 0,
      1, 0, 0;
  B << 0, 2.2582, -23.8289 * aileron_scale, 1.5015, -11.7532 * aileron_scale, -15.2855, 0, 0;
  C << 0, 0, 0, 1, 1, 0, 0, 0;  // outputs phi, v
  return models::ContinuousLti(A, B, C, Matrix::Zero(2, 2));
}

Matrix TrackingQ(const lq::TrackingModel& t) {
  Matrix Q = Matrix::Zero(t.na(), t.na());
  Q.topLeftCorner(t.n, t.n) = t.Ct.transpose() * Vector::Constant(t.Ct.rows(), 10.0).asDiagonal() * t.Ct;
  for (int i = 0; i < t.nt; ++i) Q(t.n + i, t.n + i) = 30.0;
  return Q;
}

}  // namespace

TEST_CASE("LQR of the double integrator: K = (1, sqrt 3), residual 0, stable", "[lq]") {
  Matrix A(2, 2), B(2, 1);
  A << 0, 1, 0, 0;
  B << 0, 1;
  const models::ContinuousLti plant(A, B, Matrix::Identity(2, 2), Matrix::Zero(2, 1));
  const auto t = lq::MakeTrackingModel(plant, {}, 0.01, false, false);
  const auto d = lq::DesignLqr(t, Matrix::Identity(2, 2), Matrix::Identity(1, 1), false);
  CHECK(d.K(0, 0) == Approx(1.0).epsilon(1e-12));
  CHECK(d.K(0, 1) == Approx(std::sqrt(3.0)).epsilon(1e-12));
  CHECK(d.residual < 1e-12);
  // The continuous closed loop s² + √3 s + 1: ω_n = 1, ζ = √3/2; the sampled loop is stable.
  for (const auto& s : lq::Eigenvalues(t.A - t.B * d.K)) {
    CHECK(std::abs(s) == Approx(1.0).epsilon(1e-12));
    CHECK(s.real() == Approx(-std::sqrt(3.0) / 2).epsilon(1e-12));
  }
  for (const auto& z : d.sampled_eigenvalues) CHECK(std::abs(z) < 1.0);
}

TEST_CASE("Discrete LQR equals the limit of the Riccati difference equation", "[lq]") {
  const auto t = lq::MakeTrackingModel(Lateral(), {0, 1}, 0.01, true, true);
  const Matrix Q = TrackingQ(t), R = Matrix::Identity(2, 2);
  const auto d = lq::DesignLqr(t, Q, R, true);
  CHECK(d.residual < 1e-10);
  // Independent computation: iterate P ← Q + ΦᵀPΦ − ΦᵀPΓ(R + ΓᵀPΓ)⁻¹ΓᵀPΦ from P = Q.
  Matrix P = Q;
  for (int it = 0; it < 200000; ++it) {
    const Matrix G = (R + t.Gamma.transpose() * P * t.Gamma).ldlt().solve(t.Gamma.transpose() * P * t.Phi);
    const Matrix Pn = Q + t.Phi.transpose() * P * t.Phi - t.Phi.transpose() * P * t.Gamma * G;
    const double change = (Pn - P).norm();
    P = 0.5 * (Pn + Pn.transpose());
    if (change < 1e-12 * P.norm()) break;
  }
  const Matrix K = (R + t.Gamma.transpose() * P * t.Gamma).ldlt().solve(t.Gamma.transpose() * P * t.Phi);
  CHECK((K - d.K).norm() <= 1e-7 * d.K.norm());
  for (const auto& z : d.sampled_eigenvalues) CHECK(std::abs(z) < 1.0);
}

TEST_CASE("Riccati ODE: the steady state equals the CARE solution", "[lq]") {
  // Tolerance: CVODE runs at rtol 1e-10; after T_p = 40 s the slowest closed-loop mode (≈ −0.75 1/s)
  // has decayed by e^{−60}, so P(τ) agrees with X to the integrator's accuracy, ≤ 1e-8 relative.
  const auto t = lq::MakeTrackingModel(Lateral(), {0, 1}, 0.01, true, true);
  const Matrix Q = TrackingQ(t), R = Matrix::Identity(2, 2);
  const auto care = estimation::SolveCare(t.A, t.B, Q, R);
  const Matrix S = Matrix::Zero(t.na(), t.na());
  const auto P = lq::IntegrateRiccati(t.A, t.B, Q, R, S, {40.0}, lq::RiccatiIntegratorSettings());
  CHECK((P[0] - care.X).norm() <= 1e-8 * care.X.norm());
  const auto d = lq::DesignRhlq(t, Q, R, S, 40.0, lq::RhlqMode::kReceding);
  CHECK(linalg::Norm2(d.F0 - care.K) <= 1e-8 * linalg::Norm2(care.K));
}

TEST_CASE("Scalar Riccati ODE against the closed-form tanh/coth solution", "[lq]") {
  // dp/dτ = 2a p + q − (b²/r) p²: with β = √(a² + b² q/r), p± = r(a ± β)/b²,
  // (p − p+)/(p − p−) = ρ0 e^{−2βτ}; for s = 0: p(τ) = q / (β coth(βτ) − a).
  const double a = 0.5, b = 2.0, q = 3.0, r = 0.5;
  const double beta = std::sqrt(a * a + b * b * q / r);
  const double pp = r * (a + beta) / (b * b), pm = r * (a - beta) / (b * b);
  const Matrix A = Matrix::Constant(1, 1, a), B = Matrix::Constant(1, 1, b), Q = Matrix::Constant(1, 1, q),
               R = Matrix::Constant(1, 1, r);
  const std::vector<double> taus{0.01, 0.1, 0.3, 0.7, 1.5, 3.0, 6.0};
  for (double s : {0.0, 0.2, 5.0}) {
    const auto P = lq::IntegrateRiccati(A, B, Q, R, Matrix::Constant(1, 1, s), taus, lq::RiccatiIntegratorSettings());
    for (std::size_t i = 0; i < taus.size(); ++i) {
      const double tau = taus[i];
      double exact;
      if (s == 0.0) {
        exact = q / (beta / std::tanh(beta * tau) - a);
      } else {
        const double rho = (s - pp) / (s - pm) * std::exp(-2 * beta * tau);
        exact = (pp - rho * pm) / (1 - rho);
      }
      INFO("s = " << s << ", tau = " << tau);
      CHECK(P[i](0, 0) == Approx(exact).epsilon(1e-8));
    }
  }
}

TEST_CASE("Receding-horizon LQ: F(0, T_p) tends to K_lqr monotonically as T_p grows", "[lq]") {
  const auto t = lq::MakeTrackingModel(Lateral(), {0, 1}, 0.01, true, true);
  const Matrix Q = TrackingQ(t), R = Matrix::Identity(2, 2), S = Matrix::Zero(t.na(), t.na());
  const auto care = estimation::SolveCare(t.A, t.B, Q, R);
  const std::vector<double> horizons{0.05, 0.1, 0.2, 0.5, 1, 1.5, 2, 3, 4, 6, 8};
  const auto err = lq::GainConvergence(t, Q, R, S, horizons, care.K);
  for (std::size_t i = 1; i < err.size(); ++i) {
    INFO("T_p = " << horizons[i]);
    CHECK(err[i] < err[i - 1]);
  }
  CHECK(err.back() < 1e-5 * linalg::Norm2(care.K));
  // With S = 0, P(τ) increases to X in the Loewner order: X − P(τ) ≥ 0 and ‖X − P(τ)‖_F decreases.
  const auto P = lq::IntegrateRiccati(t.A, t.B, Q, R, S, horizons, lq::RiccatiIntegratorSettings());
  double last = 1e300;
  for (const auto& p : P) {
    CHECK(linalg::SymmetricEigenDecompose(care.X - p).values.minCoeff() >= -1e-8 * care.X.norm());
    const double e = (care.X - p).norm();
    CHECK(e < last);
    last = e;
  }
}

TEST_CASE("Finite-horizon LQ: F(t_k) equals the receding gain of the remaining horizon T_p - t_k", "[lq]") {
  const auto t = lq::MakeTrackingModel(Lateral(), {0, 1}, 0.01, true, true);
  const Matrix Q = TrackingQ(t), R = Matrix::Identity(2, 2), S = Matrix::Zero(t.na(), t.na());
  const auto rec = lq::DesignRhlq(t, Q, R, S, 2.0, lq::RhlqMode::kReceding);
  const auto fin = lq::DesignRhlq(t, Q, R, S, 2.0, lq::RhlqMode::kFiniteHorizon);
  REQUIRE(fin.F.size() == 200);
  // Separate integrations stop at different points: agreement to the integrator's accuracy
  // (rtol 1e-10 per step, accumulated over a few thousand steps: 1e-8 relative).
  CHECK((fin.F[0] - rec.F0).norm() <= 1e-8 * rec.F0.norm());
  for (int k : {1, 50, 150, 199}) {
    const auto shorter = lq::DesignRhlq(t, Q, R, S, 2.0 - k * 0.01, lq::RhlqMode::kReceding);
    INFO("k = " << k);
    CHECK((fin.F[static_cast<std::size_t>(k)] - shorter.F0).norm() <= 1e-8 * shorter.F0.norm());
  }
  // The gain decreases towards the end of the horizon (S = 0: F(T_p) = 0).
  CHECK(fin.F.back().norm() < 0.2 * fin.F[0].norm());
}

TEST_CASE("LQR with integral action holds a bank angle without offset under model mismatch", "[lq]") {
  // Designed on the nominal eq. 48, run on a plant with 30 % less roll damping and 20 % less aileron
  // power: the integrators on phi and v remove the steady-state error.
  const double dt = 0.01;
  const auto nominal = Lateral();
  LqSettings s;
  s.model = lq::MakeTrackingModel(nominal, {0, 1}, dt, true, true);
  s.Q = TrackingQ(s.model);
  s.R = Matrix::Identity(2, 2);
  s.K = lq::DesignLqr(s.model, s.Q, s.R, true).K;
  s.num_outputs = 2;
  LqController ctrl(s);
  const auto actual = Lateral(0.7, 0.8);
  sim::PlantModel plant{actual, 2, 4, {}, Vector(), Vector(), {}, {}};
  sim::SimulationSettings set;
  set.duration = 40.0;
  set.sample_period = dt;
  set.dense_subdivisions = 1;
  const auto res = sim::Simulate(plant, ctrl, {Constant(0.5236), signals::Signal()}, {}, {},
                                 {{"phi", "v"}, {"delta_a", "delta_r"}, {}}, set);
  const auto phi = res.trace.Column("y_phi"), v = res.trace.Column("y_v");
  CHECK(phi(phi.size() - 1) == Approx(0.5236).epsilon(1e-6));
  CHECK(std::abs(v(v.size() - 1)) < 1e-6);
  // Without integral action (feed-forward only) the same mismatch leaves an offset.
  LqSettings s2 = s;
  s2.model = lq::MakeTrackingModel(nominal, {0, 1}, dt, false, true);
  s2.Q = s.Q.topLeftCorner(4, 4);
  s2.K = lq::DesignLqr(s2.model, s2.Q, s2.R, true).K;
  LqController p_only(s2);
  const auto res2 = sim::Simulate(plant, p_only, {Constant(0.5236), signals::Signal()}, {}, {},
                                  {{"phi", "v"}, {"delta_a", "delta_r"}, {}}, set);
  const auto phi2 = res2.trace.Column("y_phi");
  CHECK(std::abs(phi2(phi2.size() - 1) - 0.5236) > 1e-3);
}

TEST_CASE("LQR with integral action rejects a constant aileron bias without offset", "[lq]") {
  // The plant's inputs are [δa, δr, d] with d a constant 0.03 rad added to the aileron (a trim error).
  const double dt = 0.01;
  const auto nominal = Lateral();
  LqSettings s;
  s.model = lq::MakeTrackingModel(nominal, {0, 1}, dt, true, true);
  s.Q = TrackingQ(s.model);
  s.R = Matrix::Identity(2, 2);
  s.K = lq::DesignLqr(s.model, s.Q, s.R, true).K;
  s.num_outputs = 2;
  LqController ctrl(s);
  Matrix B(4, 3);
  B << nominal.B(), nominal.B().col(0);
  const models::ContinuousLti withd(nominal.A(), B, nominal.C(), Matrix::Zero(2, 3));
  sim::PlantModel plant{withd, 2, 4, {}, Vector(), Vector(), {}, {}};
  sim::SimulationSettings set;
  set.duration = 40.0;
  set.sample_period = dt;
  const auto res = sim::Simulate(plant, ctrl, {Constant(0.2), Constant(0.0)}, {Constant(0.03)}, {},
                                 {{"phi", "v"}, {"delta_a", "delta_r"}, {"d"}}, set);
  const auto phi = res.trace.Column("y_phi"), v = res.trace.Column("y_v"), da = res.trace.Column("u_delta_a");
  CHECK(phi(phi.size() - 1) == Approx(0.2).epsilon(1e-6));
  CHECK(std::abs(v(v.size() - 1)) < 1e-6);
  // The aileron has absorbed the bias: at the steady state δa + d equals the undisturbed trim N_u r.
  const Vector rt = (Vector(2) << 0.2, 0.0).finished();
  CHECK(da(da.size() - 1) + 0.03 == Approx((s.model.Nu * rt)(0)).epsilon(1e-5));
}

TEST_CASE("LQ Linearize: the analysed closed loop contains eig(Phi_a - Gamma_a K)", "[lq]") {
  const double dt = 0.01;
  LqSettings s;
  s.model = lq::MakeTrackingModel(Lateral(), {0, 1}, dt, true, true);
  s.Q = TrackingQ(s.model);
  s.R = Matrix::Identity(2, 2);
  const auto d = lq::DesignLqr(s.model, s.Q, s.R, true);
  s.K = d.K;
  s.num_outputs = 2;
  LqController ctrl(s);
  const auto lin = ctrl.Linearize();
  REQUIRE(lin);
  const auto sampled = analysis::SamplePlant(Lateral(), {0.0, 0.0}, dt);
  const auto eig = lq::Eigenvalues(analysis::ClosedLoopMatrix(sampled, *lin));
  for (const auto& z : d.sampled_eigenvalues) {
    double best = 1e300;
    for (const auto& w : eig) best = std::min(best, std::abs(w - z));
    CHECK(best < 1e-8);
  }
}
