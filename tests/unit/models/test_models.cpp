// Models: closed forms for the first-order lag K/(T s + 1), realisations, connections.
#include <catch2/catch.hpp>
#include <cmath>

#include "core/error.hpp"
#include "core/linalg.hpp"
#include "models/continuous_lti.hpp"
#include "models/discretize.hpp"
#include "models/transfer_function.hpp"

using namespace uavmpc;
using namespace uavmpc::models;
using Approx = Catch::Detail::Approx;

namespace {
const double K = 1.1965, T = 0.0502, dt = 0.1;
TransferFunction Lag() { return {{K}, {T, 1.0}, 0.0}; }
}  // namespace

TEST_CASE("ZOH of a first-order lag: Phi = exp(-dt/T), Gamma = K (1 - exp(-dt/T))", "[models]") {
  const auto zoh = DiscretizeZoh(ToStateSpace(Lag()), dt);
  REQUIRE(zoh.Phi.rows() == 1);
  CHECK(zoh.Phi(0, 0) == Approx(std::exp(-dt / T)).epsilon(1e-14));
  // y = C x: the realisation has x = y / C, so compare the input-to-output map C Gamma.
  CHECK((zoh.C * zoh.Gamma)(0, 0) == Approx(K * (1 - std::exp(-dt / T))).epsilon(1e-13));
}

TEST_CASE("Step-response coefficients S_k = K (1 - exp(-k dt/T))", "[models]") {
  const auto S = StepResponseCoefficients(ToStateSpace(Lag()), dt, 60);
  REQUIRE(S.size() == 60);
  for (int k = 1; k <= 60; ++k) CHECK(S[k - 1](0, 0) == Approx(K * (1 - std::exp(-k * dt / T))).epsilon(1e-12));
}

TEST_CASE("Step-response coefficients with a fractional dead time: S_k = K (1 - exp(-(k dt - theta)/T))", "[models]") {
  const double theta = 0.25;
  const auto S = StepResponseCoefficients(ToStateSpace(Lag()), dt, 20, {theta});
  for (int k = 1; k <= 20; ++k) {
    const double tk = k * dt - theta;
    const double expected = tk > 0 ? K * (1 - std::exp(-tk / T)) : 0.0;
    CHECK(S[k - 1](0, 0) == Approx(expected).margin(1e-13).epsilon(1e-12));
  }
  // A whole number of samples: the response is the delay-free one, shifted.
  const auto S0 = StepResponseCoefficients(ToStateSpace(Lag()), dt, 20);
  const auto S3 = StepResponseCoefficients(ToStateSpace(Lag()), dt, 20, {0.3});
  for (int k = 1; k <= 3; ++k) CHECK(S3[k - 1](0, 0) == 0.0);
  for (int k = 4; k <= 20; ++k) CHECK(S3[k - 1](0, 0) == Approx(S0[k - 4](0, 0)).epsilon(1e-12));
}

TEST_CASE("Transfer function to state space: tf2ss form, DC gain, biproper", "[models]") {
  // G(s) = (2 s + 3) / (s^2 + 4 s + 5): DC gain 3/5; the realisation has the same poles.
  const auto m = ToStateSpace({{2, 3}, {1, 4, 5}, 0});
  CHECK(m.num_states() == 2);
  CHECK(m.A()(0, 0) == -4);
  CHECK(m.A()(0, 1) == -5);
  CHECK(m.A()(1, 0) == 1);
  CHECK(m.C()(0, 0) == 2);
  CHECK(m.C()(0, 1) == 3);
  CHECK(m.DcGain()(0, 0) == Approx(0.6));
  // Biproper: (s + 2)/(s + 1) = 1 + 1/(s + 1): D = 1, DC gain 2.
  const auto b = ToStateSpace({{1, 2}, {1, 1}, 0});
  CHECK(b.D()(0, 0) == 1);
  CHECK(b.DcGain()(0, 0) == Approx(2.0));
  // Leading denominator not 1 and leading zeros in the numerator.
  const auto c = ToStateSpace({{0, 0, 6}, {2, 4, 2}, 0});
  CHECK(c.DcGain()(0, 0) == Approx(3.0));
  // A static gain.
  const auto g = ToStateSpace({{3}, {2}, 0});
  CHECK(g.num_states() == 0);
  CHECK(g.DcGain()(0, 0) == 1.5);
}

TEST_CASE("Invalid transfer functions and models are rejected", "[models]") {
  CHECK_THROWS_AS(ToStateSpace({{1, 2, 3}, {1, 1}, 0}), InvalidArgument);
  CHECK_THROWS_AS(ToStateSpace({{1}, {0, 1}, 0}), InvalidArgument);
  CHECK_THROWS_AS(ToStateSpace({{1}, {1, 1}, -1}), InvalidArgument);
  CHECK_THROWS_AS(ContinuousLti(Matrix::Zero(2, 3), Matrix::Zero(2, 1), Matrix::Zero(1, 2), Matrix::Zero(1, 1)),
                  InvalidArgument);
  CHECK_THROWS_AS(ContinuousLti(Matrix::Zero(2, 2), Matrix::Zero(3, 1), Matrix::Zero(1, 2), Matrix::Zero(1, 1)),
                  InvalidArgument);
}

TEST_CASE("Series and parallel connections multiply and add DC gains", "[models]") {
  const auto a = ToStateSpace({{2}, {1, 1}, 0});    // 2/(s+1)
  const auto b = ToStateSpace({{3}, {0.5, 1}, 0});  // 3/(0.5 s + 1)
  CHECK(Series(a, b).DcGain()(0, 0) == Approx(6.0));
  CHECK(Parallel(a, b).DcGain()(0, 0) == Approx(5.0));
  const auto app = Append(a, b);
  CHECK(app.num_inputs() == 2);
  CHECK(app.DcGain()(0, 0) == Approx(2.0));
  CHECK(app.DcGain()(1, 1) == Approx(3.0));
  CHECK(app.DcGain()(0, 1) == 0.0);
  // Series: the poles of both.
  const Eigen::VectorXcd ev = linalg::EigenDecompose(Series(a, b).A()).values;
  std::vector<double> re;
  for (int i = 0; i < 2; ++i) re.push_back(ev(i).real());
  std::sort(re.begin(), re.end());
  CHECK(re[0] == Approx(-2.0));
  CHECK(re[1] == Approx(-1.0));
}

TEST_CASE("ZohCache: the exact scalar solution, one exponential per interval length", "[models]") {
  // ẋ = a x + b u: x(h) = e^{ah} x + (e^{ah} − 1)/a · b u.
  const double a = -2.5, b = 1.5;
  Matrix A(1, 1), B(1, 1), C(1, 1), D(1, 1);
  A << a;
  B << b;
  C << 1;
  D << 0;
  models::ZohCache cache(models::ContinuousLti(A, B, C, D), 2);
  Vector x(1), u(1);
  x << 0.7;
  u << -0.3;
  double exact = 0.7, bound = 1e-15;  // the reuse error is at most 1e-11 s·|ẋ| per interval
  for (const double h : {0.1, 0.1 + 3e-12, 0.1, 0.025, 0.1}) {
    bound += models::ZohCache::kSameLength * std::abs(a * exact + b * -0.3);
    cache.Advance(h, u, x);
    exact = std::exp(a * h) * exact + (std::exp(a * h) - 1.0) / a * b * -0.3;
    CHECK(std::abs(x(0) - exact) <= bound);
  }
  CHECK(cache.computed() == 2);  // 0.1 (reused within 1e-11 s) and 0.025
  CHECK(cache.size() == 2);
  cache.At(0.5);  // a third length replaces the oldest (capacity 2)
  CHECK(cache.size() == 2);
  CHECK(cache.computed() == 3);
  CHECK(cache.At(0.5).Phi(0, 0) == Approx(std::exp(a * 0.5)).epsilon(1e-14));
  CHECK_THROWS_AS(cache.At(0.0), InvalidArgument);
}

TEST_CASE("ZohCache: the entry the previous lookup returned survives the next replacement", "[models]") {
  Matrix A(1, 1), B(1, 1), C(1, 1), D(1, 1);
  A << -1.0;
  B << 1.0;
  C << 1;
  D << 0;
  models::ZohCache cache(models::ContinuousLti(A, B, C, D), 2);
  cache.At(0.1);
  cache.At(0.2);  // full: the next replacement would be the slot of 0.1
  const models::DiscreteLti& first = cache.At(0.1);
  const models::DiscreteLti& second = cache.At(0.3);  // a miss: must not overwrite 0.1
  CHECK(first.time_step == 0.1);
  CHECK(first.Phi(0, 0) == Approx(std::exp(-0.1)).epsilon(1e-14));
  CHECK(second.time_step == 0.3);
  CHECK(cache.computed() == 3);
}
