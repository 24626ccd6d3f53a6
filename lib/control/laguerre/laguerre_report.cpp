#include "control/laguerre/laguerre_report.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.hpp"
#include "core/linalg.hpp"
#include "estimation/riccati.hpp"

namespace uavmpc::control::laguerre {
namespace {
std::vector<std::complex<double>> Eigenvalues(const Matrix& M) {
  const Eigen::VectorXcd ev = linalg::Eigenvalues(M);
  std::vector<std::complex<double>> v(ev.data(), ev.data() + ev.size());
  std::sort(v.begin(), v.end(),
            [](auto a, auto b) { return a.real() != b.real() ? a.real() < b.real() : a.imag() < b.imag(); });
  return v;
}
}  // namespace

DesignReport ReviewDesign(const LaguerreController& c) {
  const auto& d = c.design();
  const auto& mdl = d.model;
  DesignReport r;
  r.K = d.K;
  r.closed_loop = Eigenvalues(mdl.A - mdl.B * d.K);
  if (c.observer_gain().size()) r.observer = Eigenvalues(mdl.A - c.observer_gain() * mdl.C);
  r.omega_condition = d.omega_condition;
  std::vector<double> poles;
  for (const auto& b : d.basis) poles.push_back(b.pole);
  r.sylvester_separation = SylvesterSeparation(mdl, poles, d.alpha);
  r.lqr_distance = std::numeric_limits<double>::quiet_NaN();
  try {
    const Matrix R = c.settings().design.rate_weight.asDiagonal();
    const Matrix A_lqr = mdl.A + d.beta * Matrix::Identity(mdl.n(), mdl.n());
    r.K_lqr = estimation::SolveCare(A_lqr, mdl.B, c.settings().design.Q, R).K;
    r.lqr_distance = linalg::Norm2(d.K - r.K_lqr) / linalg::Norm2(r.K_lqr);
  } catch (const NumericalError& e) {
    r.warnings.push_back(std::string("no LQR reference: ") + e.what());
  }
  if (r.omega_condition > 1e8)
    r.warnings.push_back(fmt::format(
        "Ω is ill conditioned (cond {:.3g}): shorten Tp, or use exponential weighting alpha", r.omega_condition));
  for (const auto& b : d.basis)
    if (b.pole * d.horizon > 50)
      r.warnings.push_back(
          fmt::format("p·Tp = {:.3g} is large: the Laguerre functions vanish long before Tp", b.pole * d.horizon));
  if (r.sylvester_separation < 1e-3)
    r.warnings.push_back(fmt::format(
        "a Laguerre pole is within {:.2g} of −eig(A − αI): the prediction is nearly singular", r.sylvester_separation));
  const double max_re =
      r.closed_loop.empty() ? 0.0 : std::max_element(r.closed_loop.begin(), r.closed_loop.end(), [](auto a, auto b) {
                                      return a.real() < b.real();
                                    })->real();
  if (max_re >= 0)
    r.warnings.push_back(
        fmt::format("the nominal closed loop is not asymptotically stable (max Re λ = {:.3g})", max_re));
  if (d.beta > 0 && max_re >= -d.beta)
    r.warnings.push_back(
        fmt::format("the prescribed degree of stability β = {} is not reached (max Re λ = {:.4g}); increase N or Tp",
                    d.beta, max_re));
  // Observability of (A, C) by the PBH test, for the observer.
  if (c.settings().observer) {
    const Eigen::VectorXcd ev = linalg::Eigenvalues(mdl.A);
    for (Index i = 0; i < ev.size(); ++i) {
      Eigen::MatrixXcd P(mdl.n() + mdl.q, mdl.n());
      P.topRows(mdl.n()) = ev(i) * Eigen::MatrixXcd::Identity(mdl.n(), mdl.n()) - mdl.A.cast<std::complex<double>>();
      P.bottomRows(mdl.q) = mdl.C.cast<std::complex<double>>();
      const auto sv = linalg::SingularValues(Eigen::MatrixXcd(P));
      if (sv(sv.size() - 1) < 1e-8 * std::max(1.0, sv(0)))
        r.warnings.push_back(
            fmt::format("the mode λ = {:.4g}{:+.4g}j is unobservable from the outputs", ev(i).real(), ev(i).imag()));
    }
  }
  return r;
}

}  // namespace uavmpc::control::laguerre
