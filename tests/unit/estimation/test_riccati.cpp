// Algebraic Riccati equations (SLICOT SB02MD): closed forms and residuals.
#include <catch2/catch.hpp>
#include <cmath>

#include "core/error.hpp"
#include "core/linalg.hpp"
#include "estimation/riccati.hpp"

using namespace uavmpc;
using namespace uavmpc::estimation;
using Approx = Catch::Detail::Approx;

TEST_CASE("Scalar CARE: X = (a + sqrt(a^2 + b^2 q / r)) r / b^2", "[riccati]") {
  const double a = 1.0, b = 2.0, q = 3.0, r = 0.5;
  const auto res = SolveCare(Matrix::Constant(1, 1, a), Matrix::Constant(1, 1, b), Matrix::Constant(1, 1, q),
                             Matrix::Constant(1, 1, r));
  const double X = (a + std::sqrt(a * a + b * b * q / r)) * r / (b * b);
  CHECK(res.X(0, 0) == Approx(X).epsilon(1e-12));
  CHECK(res.K(0, 0) == Approx(b * X / r).epsilon(1e-12));
  CHECK(res.residual < 1e-12);
}

TEST_CASE("Double-integrator LQR: K = (1, sqrt 3) for Q = I, R = 1", "[riccati]") {
  Matrix A(2, 2), B(2, 1);
  A << 0, 1, 0, 0;
  B << 0, 1;
  const auto res = LinearQuadraticRegulator(A, B, Matrix::Identity(2, 2), Matrix::Identity(1, 1));
  CHECK(res.K(0, 0) == Approx(1.0).epsilon(1e-12));
  CHECK(res.K(0, 1) == Approx(std::sqrt(3.0)).epsilon(1e-12));
  // The closed loop is stable.
  const Eigen::VectorXcd ev = linalg::EigenDecompose(A - B * res.K).values;
  for (int i = 0; i < 2; ++i) CHECK(ev(i).real() < 0);
}

TEST_CASE("DARE of a scalar system matches the closed form", "[riccati]") {
  // x+ = a x + b u: X = q + a² X − a² b² X² / (r + b² X).
  const double a = 1.2, b = 0.5, q = 1.0, r = 2.0;
  const auto res = SolveDare(Matrix::Constant(1, 1, a), Matrix::Constant(1, 1, b), Matrix::Constant(1, 1, q),
                             Matrix::Constant(1, 1, r));
  const double X = res.X(0, 0);
  CHECK(X == Approx(q + a * a * X - a * a * b * b * X * X / (r + b * b * X)).epsilon(1e-12));
  CHECK(std::abs(a - b * res.K(0, 0)) < 1.0);
}

TEST_CASE("Kalman-Bucy gain is the dual of the LQR gain", "[riccati]") {
  Matrix A(2, 2), C(1, 2);
  A << 0, 1, -2, -3;
  C << 1, 0;
  const Matrix W = Matrix::Identity(2, 2), V = Matrix::Constant(1, 1, 0.1);
  const auto kf = KalmanBucyGain(A, C, W, V);
  const auto dual = SolveCare(A.transpose(), C.transpose(), W, V);
  CHECK((kf.K - dual.K.transpose()).norm() < 1e-14);
  const Matrix P = kf.X;
  CHECK((A * P + P * A.transpose() - P * C.transpose() * V.inverse() * C * P + W).norm() < 1e-9);
}

TEST_CASE("A non-stabilisable pair is reported, bad shapes rejected", "[riccati]") {
  Matrix A(2, 2), B(2, 1);
  A << 1, 0, 0, 2;
  B << 1, 0;  // the mode at +2 is uncontrollable
  CHECK_THROWS_AS(SolveCare(A, B, Matrix::Identity(2, 2), Matrix::Identity(1, 1)), NumericalError);
  CHECK_THROWS_AS(SolveCare(A, B, Matrix::Identity(3, 3), Matrix::Identity(1, 1)), InvalidArgument);
  CHECK_THROWS_AS(SolveCare(A, B, Matrix::Identity(2, 2), -Matrix::Identity(1, 1)), InvalidArgument);
}
