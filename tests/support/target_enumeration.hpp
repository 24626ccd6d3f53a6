#pragma once
// The steady-state target of control/steady_state_target.hpp computed independently, by
// enumerating the faces of the feasible set (for the dmc and mpc target tests).
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <optional>
#include <utility>
#include <vector>

#include "core/types.hpp"

namespace uavmpc::test {

/// The steady-state target by enumeration (independent of the controller's QP): the convex
/// problem min ‖W(y∞ + SΔ − r)‖² over the half-spaces u_lo ≤ u_prev + Δ ≤ u_hi, y_lo ≤ y∞ + SΔ ≤ y_hi
/// (Δ ∈ R², S of full column rank) has its minimiser at the least-squares point of some face:
/// none, one or two active half-spaces. Every feasible candidate is tried; the best one wins.
inline Vector TargetByEnumeration(const Matrix& S, const Vector& w, const Vector& yinf, const Vector& r,
                                  const Vector& u_prev, const Vector& u_lo, const Vector& u_hi, const Vector& y_lo,
                                  const Vector& y_hi) {
  const Index nu = S.cols(), ny = S.rows();
  REQUIRE(nu == 2);
  // Half-spaces a·Δ ≤ b.
  std::vector<std::pair<Vector, double>> rows;
  for (Index i = 0; i < nu; ++i) {
    const Vector e = Vector::Unit(nu, i);
    if (std::isfinite(u_hi(i))) rows.push_back({e, u_hi(i) - u_prev(i)});
    if (std::isfinite(u_lo(i))) rows.push_back({-e, u_prev(i) - u_lo(i)});
  }
  for (Index o = 0; o < ny; ++o) {
    const Vector a = S.row(o).transpose();
    if (std::isfinite(y_hi(o))) rows.push_back({a, y_hi(o) - yinf(o)});
    if (std::isfinite(y_lo(o))) rows.push_back({-a, yinf(o) - y_lo(o)});
  }
  const Matrix WS = w.asDiagonal() * S;
  const Vector We = w.asDiagonal() * (r - yinf);
  auto cost = [&](const Vector& d) { return (WS * d - We).squaredNorm(); };
  auto feasible = [&](const Vector& d) {
    for (const auto& [a, b] : rows)
      if (a.dot(d) > b + 1e-9) return false;
    return true;
  };
  // Least squares on the affine set {Δ : a_iᵀΔ = b_i, i ∈ active} by the KKT system.
  auto solve_on = [&](const std::vector<std::size_t>& active) -> std::optional<Vector> {
    const Index m = static_cast<Index>(active.size());
    Matrix K = Matrix::Zero(nu + m, nu + m);
    Vector rhs = Vector::Zero(nu + m);
    K.topLeftCorner(nu, nu) = WS.transpose() * WS;
    rhs.head(nu) = WS.transpose() * We;
    for (Index k = 0; k < m; ++k) {
      K.block(0, nu + k, nu, 1) = rows[active[static_cast<std::size_t>(k)]].first;
      K.block(nu + k, 0, 1, nu) = rows[active[static_cast<std::size_t>(k)]].first.transpose();
      rhs(nu + k) = rows[active[static_cast<std::size_t>(k)]].second;
    }
    const Eigen::FullPivLU<Matrix> lu(K);
    if (!lu.isInvertible()) return std::nullopt;
    return Vector(lu.solve(rhs).head(nu));
  };
  std::vector<std::vector<std::size_t>> faces = {{}};
  for (std::size_t i = 0; i < rows.size(); ++i) {
    faces.push_back({i});
    for (std::size_t j = i + 1; j < rows.size(); ++j) faces.push_back({i, j});
  }
  double best = std::numeric_limits<double>::infinity();
  Vector best_d;
  for (const auto& f : faces) {
    const auto d = solve_on(f);
    if (d && feasible(*d) && cost(*d) < best) {
      best = cost(*d);
      best_d = *d;
    }
  }
  REQUIRE(std::isfinite(best));
  return yinf + S * best_d;
}
}  // namespace uavmpc::test
