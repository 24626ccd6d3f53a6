// Dryden / von Kármán turbulence (signals/turbulence.hpp): intensities from altitude, forming-filter
// variances against the spectra, the exact (Van Loan) discretisation against the analytic
// autocorrelation, and long seeded runs against σ² with tolerances from the number of
// independent samples.
#include <catch2/catch.hpp>
#include <cmath>

#include "core/constants.hpp"
#include "signals/turbulence.hpp"

using namespace uavmpc;
using namespace uavmpc::signals;
using Approx = Catch::Detail::Approx;

namespace {
constexpr double kFt = 0.3048;

TurbulenceConditions Low(TurbulenceModel m = TurbulenceModel::kDryden8785C) {
  TurbulenceConditions c;
  c.model = m;
  c.altitude = 100.0;  // 328 ft
  c.airspeed = 19.0;
  c.wingspan = 2.0;
  c.severity = Severity::kLight;
  return c;
}

/// Continuous stationary covariance: A P + P Aᵀ + π B Bᵀ = 0 (Kronecker solve), independent of
/// the discretisation.
Matrix ContinuousCovariance(const FormingFilters& f) {
  const Index n = f.A.rows();
  const Matrix I = Matrix::Identity(n, n);
  Matrix K = Matrix::Zero(n * n, n * n);
  for (Index i = 0; i < n; ++i)
    for (Index j = 0; j < n; ++j) K.block(i * n, j * n, n, n) = f.A(i, j) * I + (i == j ? f.A : Matrix::Zero(n, n));
  const Matrix Q = kPi * f.B * f.B.transpose();
  const Vector p = K.partialPivLu().solve(-Eigen::Map<const Vector>(Q.data(), n * n));
  return Eigen::Map<const Matrix>(p.data(), n, n);
}

/// Σ_{k=−∞}^{∞} ρ_k² of gust g from the discrete model (ρ_k = C A_dᵏ P Cᵀ / C P Cᵀ), for the
/// variance of sample moments: Var(s²)/σ⁴ ≈ 2 Σρ²/N (and Bartlett's bound for autocovariances).
double SumRhoSquared(const TurbulenceGenerator& gen, int g) {
  const Matrix& Ad = gen.discrete_transition();
  const RowVector c = gen.filters().C.row(g);
  Matrix Pk = gen.stationary_covariance();
  const double var = c * Pk * c.transpose();
  double sum = 1.0;
  for (int k = 1; k < 2000000; ++k) {
    Pk = Ad * Pk;
    const double rho = (c * Pk * c.transpose())(0, 0) / var;
    sum += 2 * rho * rho;
    if (std::abs(rho) < 1e-6 && k > 10) break;
  }
  return sum;
}
}  // namespace

TEST_CASE("Turbulence intensities and scale lengths follow MIL-F-8785C with altitude", "[signals]") {
  // Low altitude: h = 328.08 ft, W20 = 15 kt.
  const auto i = Intensity(Low());
  const double h = 100.0 / kFt, f = 0.177 + 0.000823 * h, w20 = 15 * 0.514444444;
  CHECK(i.length_w == Approx(100.0));
  CHECK(i.length_u == Approx(h / std::pow(f, 1.2) * kFt));
  CHECK(i.length_v == i.length_u);
  CHECK(i.sigma_w == Approx(0.1 * w20));
  CHECK(i.sigma_u == Approx(0.1 * w20 / std::pow(f, 0.4)));
  // Medium altitude, moderate: 10 000 ft lies between 7500 (10.1 ft/s) and 15 000 ft (8.0 ft/s).
  auto c = Low();
  c.altitude = 10000 * kFt;
  c.severity = Severity::kModerate;
  const auto m = Intensity(c);
  CHECK(m.sigma_u == Approx((10.1 + (8.0 - 10.1) * (2500.0 / 7500.0)) * kFt));
  CHECK(m.length_w == Approx(1750 * kFt));
  c.model = TurbulenceModel::kVonKarman;
  CHECK(Intensity(c).length_u == Approx(2500 * kFt));
  // The blend: 1500 ft is the mean of the two models at 1000 and 2000 ft.
  c = Low();
  c.altitude = 1500 * kFt;
  auto lo = Low(), hi = Low();
  lo.altitude = 1000 * kFt;
  hi.altitude = 2000 * kFt;
  CHECK(Intensity(c).sigma_w == Approx(0.5 * (Intensity(lo).sigma_w + Intensity(hi).sigma_w)));
  CHECK(Intensity(c).length_u == Approx(0.5 * (Intensity(lo).length_u + Intensity(hi).length_u)));
  CHECK(Intensity(hi).sigma_w == Approx((6.9 + 0.5 * 250.0 / 2000.0) * kFt));  // light POE table at 2000 ft
  // Below 10 ft the altitude is clipped.
  c.altitude = 1.0;
  lo.altitude = 10 * kFt;
  CHECK(Intensity(c).length_w == Approx(Intensity(lo).length_w));
}

TEST_CASE("Forming filters: Dryden variances are sigma squared, von Karman 0.96-0.97, rotary from the spectrum",
          "[signals]") {
  for (auto model : {TurbulenceModel::kDryden8785C, TurbulenceModel::kDryden1797, TurbulenceModel::kVonKarman}) {
    const auto c = Low(model);
    const auto i = Intensity(c);
    const auto f = MakeFormingFilters(c, i);
    const Matrix G = f.C * ContinuousCovariance(f) * f.C.transpose();
    const double s[3] = {i.sigma_u, i.sigma_v, i.sigma_w};
    for (int g = 0; g < 3; ++g) {
      INFO(ToString(model) << " gust " << GustName(g));
      if (model == TurbulenceModel::kVonKarman) {
        CHECK(G(g, g) / (s[g] * s[g]) > 0.955);
        CHECK(G(g, g) / (s[g] * s[g]) < 0.975);
      } else {
        CHECK(G(g, g) == Approx(s[g] * s[g]).epsilon(1e-9));
      }
    }
    // p: var = k² ∫₀^∞ dω/(1 + τ²ω²) = k² π/(2τ), τ = 4b/(πV).
    const double V = c.airspeed, b = c.wingspan, tp = 4 * b / (kPi * V);
    const double kp = i.sigma_w * std::sqrt(0.8 / V) * std::pow(kPi / (4 * b), 1.0 / 6.0) / std::cbrt(i.length_w);
    CHECK(G(kGustP, kGustP) == Approx(kp * kp * kPi / (2 * tp)).epsilon(1e-9));
    // Gusts driven by independent noises are uncorrelated; r is driven by v's.
    CHECK(std::abs(G(kGustU, kGustV)) < 1e-12);
    CHECK(std::abs(G(kGustP, kGustR)) < 1e-12);
    CHECK(G(kGustR, kGustR) > 0);
  }
  // The two Dryden forms give the same spectrum: the same covariances, r included.
  const auto a = MakeFormingFilters(Low(TurbulenceModel::kDryden8785C), Intensity(Low()));
  const auto b = MakeFormingFilters(Low(TurbulenceModel::kDryden1797), Intensity(Low()));
  const Matrix Ga = a.C * ContinuousCovariance(a) * a.C.transpose(),
               Gb = b.C * ContinuousCovariance(b) * b.C.transpose();
  CHECK((Ga - Gb).norm() < 1e-9 * Ga.norm());
}

TEST_CASE("The exact discretisation reproduces the analytic Dryden autocorrelation at any noise period", "[signals]") {
  const auto c = Low();
  for (double T : {0.01, 0.1, 0.5}) {
    const TurbulenceGenerator gen(c, T, 1);
    const auto& i = gen.intensity();
    const Matrix& P = gen.stationary_covariance();
    const Matrix& Ad = gen.discrete_transition();
    Matrix Pk = P;
    for (int k = 0; k <= 200; ++k) {
      const double tau = k * T;
      const Matrix R = gen.filters().C * Pk * gen.filters().C.transpose();
      const double V = c.airspeed;
      const double Ru = i.sigma_u * i.sigma_u * std::exp(-V * tau / i.length_u);
      auto Rvw = [&](double s, double L) { return s * s * (1 - V * tau / (2 * L)) * std::exp(-V * tau / L); };
      CHECK(R(kGustU, kGustU) == Approx(Ru).margin(1e-9 * i.sigma_u * i.sigma_u));
      CHECK(R(kGustV, kGustV) == Approx(Rvw(i.sigma_v, i.length_v)).margin(1e-9 * i.sigma_v * i.sigma_v));
      CHECK(R(kGustW, kGustW) == Approx(Rvw(i.sigma_w, i.length_w)).margin(1e-9 * i.sigma_w * i.sigma_w));
      Pk = Ad * Pk;
    }
  }
}

TEST_CASE("Long seeded runs: sample variance and autocorrelation of every gust within the statistical tolerance",
          "[signals]") {
  for (auto model : {TurbulenceModel::kDryden8785C, TurbulenceModel::kVonKarman}) {
    const auto c = Low(model);
    const double T = 0.1;
    const Index N = 2000000;  // 200 000 s of flight
    TurbulenceGenerator gen(c, T, 20260101);
    const Matrix g = gen.Generate(N);
    const Matrix G = gen.filters().C * gen.stationary_covariance() * gen.filters().C.transpose();
    const auto& i = gen.intensity();
    for (int k = 0; k < kNumGusts; ++k) {
      INFO(ToString(model) << " gust " << GustName(k));
      const Vector x = g.row(k).transpose();
      const double var = x.squaredNorm() / static_cast<double>(N);  // zero-mean process
      // 4 standard errors: Var(s²)/σ⁴ ≈ 2 Σρ²/N.
      const double tol = 4 * std::sqrt(2 * SumRhoSquared(gen, k) / static_cast<double>(N));
      CHECK(std::abs(var / G(k, k) - 1) < tol);
      CHECK(tol < 0.06);  // "within a few percent"
      if (model == TurbulenceModel::kDryden8785C && k < 3) {
        const double s = k == 0 ? i.sigma_u : k == 1 ? i.sigma_v : i.sigma_w;
        CHECK(std::abs(var / (s * s) - 1) < tol);
        // Autocovariance at lags 0.5, 1, 2 L/V against the closed form (Bartlett bound, 4 SE).
        const double L = k == 0 ? i.length_u : k == 1 ? i.length_v : i.length_w;
        for (double lag_in_L : {0.5, 1.0, 2.0}) {
          const double tau = lag_in_L * L / c.airspeed;
          const Index lag = static_cast<Index>(std::round(tau / T));
          const double tt = lag * T;
          const double c_hat = x.head(N - lag).dot(x.tail(N - lag)) / static_cast<double>(N - lag);
          const double xv = c.airspeed * tt / L;
          const double exact = s * s * (k == 0 ? std::exp(-xv) : (1 - xv / 2) * std::exp(-xv));
          CHECK(std::abs(c_hat - exact) < tol * s * s);
        }
      }
    }
  }
}

TEST_CASE("Turbulence is reproducible: same seed identical, different seeds different", "[signals]") {
  TurbulenceGenerator a(Low(), 0.01, 5), b(Low(), 0.01, 5), c(Low(), 0.01, 6);
  const Matrix ga = a.Generate(1000), gb = b.Generate(1000), gc = c.Generate(1000);
  CHECK(ga == gb);
  CHECK((ga - gc).cwiseAbs().minCoeff() > 0.0);
}
