#include "control/mpc/discrete_mpc_report.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.hpp"
#include "core/linalg.hpp"
#include "estimation/riccati.hpp"

namespace uavmpc::control::mpc {
namespace {}  // namespace

DesignReport ReviewDesign(const DiscreteMpcController& c) {
  const auto& d = c.design();
  const auto& mdl = d.model;
  const auto& ds = c.settings().design;
  DesignReport r;
  r.K = d.K_x;
  r.K_r0 = d.K_r0;
  r.hessian_condition = d.hessian_condition;
  const Eigen::VectorXcd ev = linalg::Eigenvalues(mdl.A - mdl.B * d.K_x);
  r.closed_loop.assign(ev.data(), ev.data() + ev.size());
  std::sort(r.closed_loop.begin(), r.closed_loop.end(), [](auto a, auto b) {
    return std::abs(a) != std::abs(b) ? std::abs(a) > std::abs(b) : a.imag() < b.imag();
  });
  for (const auto& z : r.closed_loop) r.spectral_radius = std::max(r.spectral_radius, std::abs(z));
  r.lqr_distance = std::numeric_limits<double>::quiet_NaN();
  // The DLQR reference needs R > 0: with a zero move weight there is none (no warning: asked for).
  if ((ds.move_weight.array() > 0).all()) {
    try {
      r.K_lqr = estimation::SolveDare(mdl.A, mdl.B, ds.Q, Matrix(ds.move_weight.asDiagonal())).K;
      r.lqr_distance = linalg::Norm2(d.K_x - r.K_lqr) / linalg::Norm2(r.K_lqr);
    } catch (const NumericalError& e) {
      r.warnings.push_back(std::string("no DLQR reference: ") + e.what());
    }
  }
  if (r.spectral_radius >= 1.0)
    r.warnings.push_back(fmt::format(
        "the nominal closed loop is not asymptotically stable (spectral radius {:.6g}); lengthen the horizons or "
        "use exponential_weight",
        r.spectral_radius));
  if (d.alpha > 1.0) {
    const Eigen::VectorXcd open = linalg::Eigenvalues(mdl.A);
    const double rho = open.cwiseAbs().maxCoeff();
    if (rho >= d.alpha)
      r.warnings.push_back(fmt::format(
          "exponential_weight {} does not exceed the spectral radius {:.6g} of the augmented model: the scaled "
          "predictions still grow",
          d.alpha, rho));
  }
  if (r.hessian_condition > 1e10)
    r.warnings.push_back(
        fmt::format("the Hessian is ill conditioned (cond {:.3g}): use exponential_weight > 1 or Laguerre functions",
                    r.hessian_condition));
  return r;
}

}  // namespace uavmpc::control::mpc
