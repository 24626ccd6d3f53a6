#include "signals/turbulence.hpp"

#include <algorithm>
#include <cmath>

#include "core/constants.hpp"
#include "core/error.hpp"
#include "core/linalg.hpp"

namespace uavmpc::signals {
namespace {
constexpr double kFt = 0.3048;       // m per ft
constexpr double kKt = 0.514444444;  // m/s per kt

// MIL-F-8785C Fig. 7 (JSBSim transcription), σ [ft/s] at these altitudes [ft].
constexpr std::array<double, 9> kPoeAltitude{500, 1750, 3750, 7500, 15000, 25000, 35000, 45000, 55000};
constexpr std::array<double, 9> kPoeLight{6.6, 6.9, 7.4, 6.7, 4.6, 2.7, 0.4, 0, 0};
constexpr std::array<double, 9> kPoeModerate{8.6, 9.6, 10.6, 10.1, 8.0, 6.6, 5.0, 4.2, 2.7};
constexpr std::array<double, 9> kPoeSevere{15.6, 17.6, 23.0, 23.6, 22.1, 20.0, 16.0, 15.1, 12.1};

double Interp(const std::array<double, 9>& x, const std::array<double, 9>& y, double v) {
  if (v <= x.front()) return y.front();
  if (v >= x.back()) return y.back();
  std::size_t j = 1;
  while (x[j] < v) ++j;
  return y[j - 1] + (y[j] - y[j - 1]) * (v - x[j - 1]) / (x[j] - x[j - 1]);
}

/// Low-altitude model at h [ft], W20 [m/s]: σ [m/s], L [m].
TurbulenceIntensity Low(double h_ft, double w20) {
  const double h = std::max(h_ft, 10.0);
  const double f = 0.177 + 0.000823 * h;
  TurbulenceIntensity i;
  i.length_w = h * kFt;
  i.length_u = i.length_v = h / std::pow(f, 1.2) * kFt;
  i.sigma_w = 0.1 * w20;
  i.sigma_u = i.sigma_v = i.sigma_w / std::pow(f, 0.4);
  return i;
}

/// Medium/high-altitude model at h [ft]: σ [m/s], L [m].
TurbulenceIntensity High(double h_ft, Severity s, TurbulenceModel m) {
  const auto& table = s == Severity::kLight ? kPoeLight : s == Severity::kModerate ? kPoeModerate : kPoeSevere;
  TurbulenceIntensity i;
  i.sigma_u = i.sigma_v = i.sigma_w = Interp(kPoeAltitude, table, h_ft) * kFt;
  i.length_u = i.length_v = i.length_w = (m == TurbulenceModel::kVonKarman ? 2500.0 : 1750.0) * kFt;
  return i;
}

/// Appends the SISO filter num(s)/den(s) (descending powers, deg num < deg den) driven by noise
/// column `noise`, output row `row`, in controllable canonical form; returns its first state index.
Index Append(Matrix& A, Matrix& B, Matrix& C, const std::vector<double>& num_in, const std::vector<double>& den_in,
             Index noise, Index row) {
  const Index n = static_cast<Index>(den_in.size()) - 1;
  const double a0 = den_in.front();
  std::vector<double> num(static_cast<std::size_t>(n), 0.0);  // b_1 … b_n (b_0 = 0)
  const std::size_t off = static_cast<std::size_t>(n) + 1 - num_in.size();
  for (std::size_t k = 0; k < num_in.size(); ++k)
    if (off + k >= 1) num[off + k - 1] = num_in[k] / a0;
  const Index s0 = A.rows();
  Matrix A2 = Matrix::Zero(s0 + n, s0 + n);
  A2.topLeftCorner(s0, s0) = A;
  Matrix B2 = Matrix::Zero(s0 + n, B.cols());
  B2.topRows(s0) = B;
  Matrix C2 = Matrix::Zero(C.rows(), s0 + n);
  C2.leftCols(s0) = C;
  for (Index k = 0; k < n; ++k) A2(s0, s0 + k) = -den_in[static_cast<std::size_t>(k) + 1] / a0;
  for (Index k = 1; k < n; ++k) A2(s0 + k, s0 + k - 1) = 1.0;
  B2(s0, noise) = 1.0;
  for (Index k = 0; k < n; ++k) C2(row, s0 + k) = num[static_cast<std::size_t>(k)];
  A = A2;
  B = B2;
  C = C2;
  return s0;
}

Matrix SymmetricSqrt(const Matrix& Q) {
  const linalg::SymmetricDecomposition es = linalg::SymmetricEigenDecompose(0.5 * (Q + Q.transpose()));
  const Vector d = es.values.cwiseMax(0.0).cwiseSqrt();
  return es.vectors * d.asDiagonal() * es.vectors.transpose();
}
}  // namespace

const char* ToString(TurbulenceModel m) {
  switch (m) {
    case TurbulenceModel::kDryden8785C:
      return "dryden_8785c";
    case TurbulenceModel::kDryden1797:
      return "dryden_1797";
    case TurbulenceModel::kVonKarman:
      return "von_karman";
  }
  return "?";
}
const char* ToString(Severity s) {
  switch (s) {
    case Severity::kLight:
      return "light";
    case Severity::kModerate:
      return "moderate";
    case Severity::kSevere:
      return "severe";
  }
  return "?";
}
const char* GustName(int gust) {
  static const char* names[] = {"u", "v", "w", "p", "r"};
  return gust >= 0 && gust < kNumGusts ? names[gust] : "?";
}

TurbulenceIntensity Intensity(const TurbulenceConditions& c) {
  UAVMPC_DEMAND(c.altitude >= 0 && std::isfinite(c.altitude), "turbulence altitude must be >= 0 m");
  const double w20 = c.wind_speed_6m >= 0                ? c.wind_speed_6m
                     : c.severity == Severity::kLight    ? 15.0 * kKt
                     : c.severity == Severity::kModerate ? 30.0 * kKt
                                                         : 45.0 * kKt;
  const double h = c.altitude / kFt;
  if (h <= 1000.0) return Low(h, w20);
  if (h >= 2000.0) return High(h, c.severity, c.model);
  const auto lo = Low(1000.0, w20), hi = High(2000.0, c.severity, c.model);
  const double f = (h - 1000.0) / 1000.0;
  auto mix = [&](double a, double b) { return a + f * (b - a); };
  TurbulenceIntensity i;
  i.sigma_u = mix(lo.sigma_u, hi.sigma_u);
  i.sigma_v = mix(lo.sigma_v, hi.sigma_v);
  i.sigma_w = mix(lo.sigma_w, hi.sigma_w);
  i.length_u = mix(lo.length_u, hi.length_u);
  i.length_v = mix(lo.length_v, hi.length_v);
  i.length_w = mix(lo.length_w, hi.length_w);
  return i;
}

FormingFilters MakeFormingFilters(const TurbulenceConditions& c, const TurbulenceIntensity& i) {
  UAVMPC_DEMAND(c.airspeed > 0 && std::isfinite(c.airspeed), "turbulence airspeed must be > 0 m/s");
  UAVMPC_DEMAND(c.wingspan > 0 && std::isfinite(c.wingspan), "turbulence wingspan must be > 0 m");
  const double V = c.airspeed, b = c.wingspan;
  Matrix A(0, 0), B(0, 4), C(kNumGusts, 0);
  const auto& m = c.model;
  // Translational gusts.
  auto lateral = [&](double sigma, double L, Index noise, Index row) {
    if (m == TurbulenceModel::kVonKarman) {
      const double a = L / V, k = sigma * std::sqrt(L / (kPi * V));
      return Append(A, B, C, {k * 0.3398 * a * a, k * 2.7478 * a, k},
                    {0.1539 * a * a * a, 1.9754 * a * a, 2.9958 * a, 1.0}, noise, row);
    }
    if (m == TurbulenceModel::kDryden1797) {
      const double Lh = 0.5 * L, a = Lh / V, k = sigma * std::sqrt(2.0 * Lh / (kPi * V));
      return Append(A, B, C, {k * 2.0 * std::sqrt(3.0) * a, k}, {4.0 * a * a, 4.0 * a, 1.0}, noise, row);
    }
    const double a = L / V, k = sigma * std::sqrt(L / (kPi * V));
    return Append(A, B, C, {k * std::sqrt(3.0) * a, k}, {a * a, 2.0 * a, 1.0}, noise, row);
  };
  {
    const double L = i.length_u, a = L / V, k = i.sigma_u * std::sqrt(2.0 * L / (kPi * V));
    if (m == TurbulenceModel::kVonKarman)
      Append(A, B, C, {k * 0.25 * a, k}, {0.1987 * a * a, 1.357 * a, 1.0}, 0, kGustU);
    else
      Append(A, B, C, {k}, {a, 1.0}, 0, kGustU);
  }
  const Index v0 = lateral(i.sigma_v, i.length_v, 1, kGustV);
  const Index nv = A.rows() - v0;
  lateral(i.sigma_w, i.length_w, 2, kGustW);
  // p_g on its own noise.
  const double tp = 4.0 * b / (kPi * V);
  const double kp = i.sigma_w * std::sqrt(0.8 / V) * std::pow(kPi / (4.0 * b), 1.0 / 6.0) / std::cbrt(i.length_w);
  Append(A, B, C, {kp}, {tp, 1.0}, 3, kGustP);
  // r_g = −(s/V)/(1 + τ_r s)·v_g: a state x_r with ẋ_r = (v_g − x_r)/τ_r, r_g = −(v_g − x_r)/(V τ_r).
  const double tr = 3.0 * b / (kPi * V);
  const Index s0 = A.rows();
  Matrix A2 = Matrix::Zero(s0 + 1, s0 + 1);
  A2.topLeftCorner(s0, s0) = A;
  A2.block(s0, v0, 1, nv) = C.block(kGustV, v0, 1, nv) / tr;
  A2(s0, s0) = -1.0 / tr;
  Matrix B2 = Matrix::Zero(s0 + 1, 4);
  B2.topRows(s0) = B;
  Matrix C2 = Matrix::Zero(kNumGusts, s0 + 1);
  C2.leftCols(s0) = C;
  C2.block(kGustR, v0, 1, nv) = -C.block(kGustV, v0, 1, nv) / (V * tr);
  C2(kGustR, s0) = 1.0 / (V * tr);
  return {A2, B2, C2};
}

TurbulenceGenerator::TurbulenceGenerator(const TurbulenceConditions& conditions, double period, std::uint64_t seed)
    : intensity_(Intensity(conditions)),
      filters_(MakeFormingFilters(conditions, intensity_)),
      period_(period),
      noise_(seed) {
  UAVMPC_DEMAND(period > 0 && std::isfinite(period), "the turbulence noise period must be > 0 s");
  const Matrix& A = filters_.A;
  const Matrix& B = filters_.B;
  const Index n = A.rows();
  // Van Loan: q = π (unit one-sided PSD of each noise).
  Matrix M = Matrix::Zero(2 * n, 2 * n);
  M.topLeftCorner(n, n) = -A;
  M.topRightCorner(n, n) = kPi * B * B.transpose();
  M.bottomRightCorner(n, n) = A.transpose();
  const Matrix E = linalg::Expm(M * period);
  Ad_ = E.bottomRightCorner(n, n).transpose();
  Qd_ = Ad_ * E.topRightCorner(n, n);
  Qd_ = 0.5 * (Qd_ + Qd_.transpose());
  S_ = SymmetricSqrt(Qd_);
  // Stationary covariance: vec P = (I − A_d ⊗ A_d)⁻¹ vec Q_d.
  Matrix K(n * n, n * n);
  for (Index i = 0; i < n; ++i)
    for (Index j = 0; j < n; ++j) K.block(i * n, j * n, n, n) = Ad_(i, j) * Ad_;
  const Vector vecQ = Eigen::Map<const Vector>(Qd_.data(), n * n);
  const Vector vecP = (Matrix::Identity(n * n, n * n) - K).partialPivLu().solve(vecQ);
  P_ = Eigen::Map<const Matrix>(vecP.data(), n, n);
  P_ = 0.5 * (P_ + P_.transpose());
  n_.resize(n);
  for (Index k = 0; k < n; ++k) n_(k) = noise_.Next();
  x_ = SymmetricSqrt(P_) * n_;
  xn_.resize(n);
  g_ = filters_.C * x_;
}

void TurbulenceGenerator::Advance() {
  for (Index k = 0; k < n_.size(); ++k) n_(k) = noise_.Next();
  xn_.noalias() = Ad_ * x_;
  xn_.noalias() += S_ * n_;
  x_.swap(xn_);
  g_.noalias() = filters_.C * x_;
}

Matrix TurbulenceGenerator::Generate(Index count) {
  Matrix out(kNumGusts, count);
  for (Index j = 0; j < count; ++j) {
    out.col(j) = g_;
    Advance();
  }
  return out;
}

}  // namespace uavmpc::signals
