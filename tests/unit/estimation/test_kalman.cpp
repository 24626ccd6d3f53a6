// Discrete Kalman filter: the DARE, the time-varying recursion, a seeded Monte Carlo check of the
// estimation-error covariance, Van Loan's process-noise discretisation, output disturbances.
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "core/linalg.hpp"
#include "estimation/kalman_filter.hpp"
#include "models/continuous_lti.hpp"
#include "models/discretize.hpp"

using namespace uavmpc;
using namespace uavmpc::estimation;
using Approx = Catch::Detail::Approx;

namespace {

/// Eq. 48 with the measured outputs p and phi (states v, p, r, phi).
models::ContinuousLti LateralPPhi() {
  Matrix A(4, 4), B(4, 2), C(2, 4);
  A << -0.7724, 0, -18.9671, 9.0867, 1.9247, -19.9149, 7.7565, 0, 69.1314, -23.8689, -2.5966, 0, 0, 1, 0, 0;
  B << 0, 2.2582, -23.8289, 1.5015, -11.7532, -15.2855, 0, 0;
  C << 0, 1, 0, 0, 0, 0, 0, 1;
  return models::ContinuousLti(A, B, C, Matrix::Zero(2, 2));
}

KalmanSettings LateralFilter(double dt, bool time_varying) {
  const auto plant = LateralPPhi();
  KalmanSettings k;
  k.model = models::DiscretizeZoh(plant, dt);
  // Process noise: white accelerations on v, p, r (intensities [unit²/s]).
  const Matrix W = Vector((Vector(4) << 0.05, 0.01, 0.01, 0.0).finished()).asDiagonal();
  k.process_noise = DiscretiseProcessNoise(plant.A(), W, dt);
  k.measurement_noise = Vector((Vector(2) << 1e-4, 3e-5).finished()).asDiagonal();
  k.time_varying = time_varying;
  k.measured = {0, 1};
  return k;
}

/// A square root of a symmetric positive semidefinite matrix (for sampling N(0, S)).
Matrix SqrtPsd(const Matrix& S) {
  const linalg::SymmetricDecomposition es = linalg::SymmetricEigenDecompose(0.5 * (S + S.transpose()));
  return es.vectors * es.values.cwiseMax(0.0).cwiseSqrt().asDiagonal();
}

Vector Gaussian(std::mt19937_64& rng, Index n) {
  std::normal_distribution<double> g(0.0, 1.0);
  Vector v(n);
  for (Index i = 0; i < n; ++i) v(i) = g(rng);
  return v;
}

}  // namespace

TEST_CASE("Van Loan process-noise discretisation: scalar closed form w (e^{2a dt} - 1) / (2a)", "[kalman]") {
  for (double a : {-3.0, 0.5}) {
    const double w = 0.7, dt = 0.05;
    const Matrix Qd = DiscretiseProcessNoise(Matrix::Constant(1, 1, a), Matrix::Constant(1, 1, w), dt);
    CHECK(Qd(0, 0) == Approx(w * (std::exp(2 * a * dt) - 1) / (2 * a)).epsilon(1e-12));
  }
}

TEST_CASE("Kalman filter: the steady-state covariance solves the filter DARE", "[kalman]") {
  const KalmanFilter kf(LateralFilter(0.01, false));
  const Matrix& X = kf.steady_prior_covariance();
  const Matrix &F = kf.Phi(), &C = kf.C(), &Q = kf.process_noise();
  const Matrix R = kf.settings().measurement_noise;
  const Matrix S = C * X * C.transpose() + R;
  const Matrix res = F * X * F.transpose() - F * X * C.transpose() * S.inverse() * C * X * F.transpose() + Q - X;
  CHECK(res.norm() <= 1e-12 * X.norm());
  CHECK(kf.dare_residual() < 1e-10);
  // X is symmetric positive definite and the error dynamics (I − M C) Φ are stable.
  CHECK(linalg::SymmetricEigenDecompose(X).values.minCoeff() > 0);
  const Matrix Ae = (Matrix::Identity(4, 4) - kf.steady_gain() * C) * F;
  CHECK(linalg::EigenDecompose(Ae).values.cwiseAbs().maxCoeff() < 1.0);
}

TEST_CASE("Kalman filter: the time-varying gain converges to the steady-state gain", "[kalman]") {
  auto s = LateralFilter(0.01, true);
  s.initial_covariance = 10.0 * Matrix::Identity(4, 4);
  KalmanFilter kf(s);
  const Vector y = Vector::Zero(2), u = Vector::Zero(2);
  kf.Update(y, u);
  const double first = (kf.gain() - kf.steady_gain()).norm();
  for (int k = 0; k < 3000; ++k) kf.Update(y, u);
  CHECK(first > 1e-2 * kf.steady_gain().norm());
  CHECK((kf.gain() - kf.steady_gain()).norm() <= 1e-9 * kf.steady_gain().norm());
  CHECK((kf.posterior_covariance() - kf.steady_posterior_covariance()).norm() <=
        1e-9 * kf.steady_posterior_covariance().norm());
}

TEST_CASE("Kalman filter Monte Carlo: the error covariance matches the predicted one (eq. 48, v and r from p and phi)",
          "[kalman]") {
  // M independent seeded replications. Each starts from x(0) ~ N(0, X) with x̂(0|−1) = 0, so the
  // prior error is stationary from the start; after K steps with noise w ~ N(0, Q_d), v ~ N(0, R_d)
  // the error e = x − x̂(K|K) has covariance P⁺ = (I − M C) X (I − M C)ᵀ + M R Mᵀ. The M errors are
  // independent Gaussian vectors, so each entry of the sample covariance has standard deviation
  // sqrt((P⁺_ij² + P⁺_ii P⁺_jj) / M) (Wishart); the test allows 5 of them (a false alarm has
  // probability < 1e-5 per entry; the seed is fixed, so the outcome is deterministic).
  const double dt = 0.01;
  const KalmanFilter proto(LateralFilter(dt, false));
  const Matrix& Phi = proto.Phi();
  const Matrix& Gam = proto.Gamma();
  const Matrix& C = proto.C();
  const Matrix Lw = SqrtPsd(proto.process_noise()), Lv = SqrtPsd(proto.settings().measurement_noise),
               Lx = SqrtPsd(proto.steady_prior_covariance());
  const Matrix& P = proto.steady_posterior_covariance();
  const int M = 6000, K = 50;
  std::mt19937_64 rng(20261215);
  Matrix sum = Matrix::Zero(4, 4);
  Vector x(4), y(2), u = Vector::Zero(2), u_prev = Vector::Zero(2);
  for (int i = 0; i < M; ++i) {
    KalmanFilter kf(LateralFilter(dt, false));
    x = Lx * Gaussian(rng, 4);
    for (int k = 0; k <= K; ++k) {
      // A small deterministic input exercises the Γ u path.
      u << 0.02 * std::sin(0.3 * k), 0.01 * std::cos(0.2 * k);
      y = C * x + Lv * Gaussian(rng, 2);
      kf.Update(y, u_prev);
      if (k == K) break;
      x = Phi * x + Gam * u + Lw * Gaussian(rng, 4);
      u_prev = u;
    }
    const Vector e = x - kf.estimate();
    sum += e * e.transpose();
  }
  const Matrix S = sum / M;
  for (Index i = 0; i < 4; ++i)
    for (Index j = 0; j <= i; ++j) {
      const double sd = std::sqrt((P(i, j) * P(i, j) + P(i, i) * P(j, j)) / M);
      INFO("entry (" << i << ", " << j << "): sample " << S(i, j) << ", predicted " << P(i, j) << ", sd " << sd);
      CHECK(std::abs(S(i, j) - P(i, j)) <= 5 * sd);
    }
}

TEST_CASE("Time-varying Kalman filter Monte Carlo: v and r are recovered from p and phi, covariance as predicted",
          "[kalman]") {
  // As above, but from a wide initial spread x(0) ~ N(0, P0), P0 = diag(1, 0.1, 0.1, 0.01), x̂ = 0:
  // after K steps the error covariance is the recursion's P(K|K) (the same for every replication),
  // and the unmeasured v and r must have been estimated (error variance far below P0's).
  const double dt = 0.01;
  auto settings = LateralFilter(dt, true);
  const Matrix P0 = Vector((Vector(4) << 1.0, 0.1, 0.1, 0.01).finished()).asDiagonal();
  settings.initial_covariance = P0;
  const KalmanFilter proto(settings);
  const Matrix Lw = SqrtPsd(proto.process_noise()), Lv = SqrtPsd(settings.measurement_noise), Lx = SqrtPsd(P0);
  const int M = 6000, K = 100;
  std::mt19937_64 rng(42);
  Matrix sum = Matrix::Zero(4, 4), P;
  Vector x(4), y(2), u = Vector::Zero(2);
  for (int i = 0; i < M; ++i) {
    KalmanFilter kf(settings);
    x = Lx * Gaussian(rng, 4);
    for (int k = 0; k <= K; ++k) {
      y = proto.C() * x + Lv * Gaussian(rng, 2);
      kf.Update(y, u);
      if (k == K) break;
      x = proto.Phi() * x + Lw * Gaussian(rng, 4);
    }
    const Vector e = x - kf.estimate();
    sum += e * e.transpose();
    if (i == 0) P = kf.posterior_covariance();
  }
  const Matrix S = sum / M;
  for (Index i = 0; i < 4; ++i)
    for (Index j = 0; j <= i; ++j) {
      const double sd = std::sqrt((P(i, j) * P(i, j) + P(i, i) * P(j, j)) / M);
      INFO("entry (" << i << ", " << j << "): sample " << S(i, j) << ", predicted " << P(i, j) << ", sd " << sd);
      CHECK(std::abs(S(i, j) - P(i, j)) <= 5 * sd);
    }
  CHECK(S(0, 0) < 0.01 * P0(0, 0));  // v: variance 1 → ≈ 0.002
  CHECK(S(2, 2) < 0.1 * P0(2, 2));   // r: 0.1 → ≈ 0.005 (weakly observable from p, phi)
}

TEST_CASE("Kalman filter with output disturbances: a constant sensor bias is absorbed, the states stay unbiased",
          "[kalman]") {
  // The plant rests at x = 0 (u = 0, no noise); the phi sensor reads a constant bias b.
  const double b = 0.05;
  auto s = LateralFilter(0.01, false);
  KalmanFilter plain(s);
  s.output_disturbance = true;
  s.disturbance_noise = 1e-6 * Matrix::Identity(2, 2);
  KalmanFilter od(s);
  const Vector y = (Vector(2) << 0.0, b).finished(), u = Vector::Zero(2);
  for (int k = 0; k < 200000; ++k) {
    plain.Update(y, u);
    od.Update(y, u);
  }
  CHECK(od.estimate().norm() < 1e-6);
  CHECK(od.full_estimate()(4) == Approx(0.0).margin(1e-6));
  CHECK(od.full_estimate()(5) == Approx(b).epsilon(1e-6));
  CHECK(plain.estimate().norm() > 1e-3);  // without the model the bias corrupts x̂
}
