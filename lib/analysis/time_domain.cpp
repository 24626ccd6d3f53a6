#include "analysis/time_domain.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/constants.hpp"
#include "core/error.hpp"

namespace uavmpc::analysis {
namespace {

void Demand(const Eigen::Ref<const Vector>& t, const Eigen::Ref<const Vector>& y, const char* who) {
  const std::string w(who);
  if (t.size() < 2) throw InvalidArgument(w + ": the time vector needs at least 2 samples");
  if (y.size() != t.size())
    throw InvalidArgument(w + ": the signal has " + std::to_string(y.size()) + " samples but t has " +
                          std::to_string(t.size()));
  if (!t.allFinite() || !y.allFinite()) throw InvalidArgument(w + ": non-finite samples");
  for (Index k = 0; k + 1 < t.size(); ++k)
    if (!(t[k + 1] > t[k]))
      throw InvalidArgument(w + ": the time vector is not strictly increasing at index " + std::to_string(k + 1));
}
double Tolerance(double limit) { return 1e-9 * std::max(1.0, std::abs(limit)); }
}  // namespace

LimitViolation ComputeLimitViolation(const Eigen::Ref<const Vector>& t, const Eigen::Ref<const Vector>& y, double limit,
                                     bool upper, bool held) {
  Demand(t, y, "ComputeLimitViolation");
  UAVMPC_DEMAND(!std::isnan(limit), "the limit must not be NaN");
  LimitViolation v;
  v.first_time = kNaN;
  if (std::isinf(limit)) return v;
  const double tol = Tolerance(limit);
  const Index K = t.size();
  Vector e(K);  // excess beyond limit + tol (> 0: violated)
  for (Index k = 0; k < K; ++k) e(k) = (upper ? y(k) - limit : limit - y(k));
  const double largest = e.maxCoeff();
  v.largest = largest > tol ? largest : 0.0;
  e.array() -= tol;
  for (Index k = 0; k + 1 < K; ++k) {
    const double h = t(k + 1) - t(k);
    if (held) {
      if (e(k) > 0) {
        v.duration += h;
        if (std::isnan(v.first_time)) v.first_time = t(k) - t(0);
      }
      continue;
    }
    const double a = e(k), b = e(k + 1);
    if (a > 0 && b > 0) {
      v.duration += h;
      if (std::isnan(v.first_time)) v.first_time = t(k) - t(0);
    } else if (a > 0 || b > 0) {
      const double s = a / (a - b);  // zero of the linear excess inside the interval
      v.duration += a > 0 ? s * h : (1.0 - s) * h;
      if (std::isnan(v.first_time)) v.first_time = (a > 0 ? t(k) : t(k) + s * h) - t(0);
    }
  }
  if (held && e(K - 1) > 0 && std::isnan(v.first_time)) v.first_time = t(K - 1) - t(0);
  return v;
}

double TimeInSaturation(const Eigen::Ref<const Vector>& t, const Eigen::Ref<const Vector>& u, double lo, double hi) {
  Demand(t, u, "TimeInSaturation");
  UAVMPC_DEMAND(!(lo > hi), "the lower limit exceeds the upper one");
  double total = 0.0;
  for (Index k = 0; k + 1 < t.size(); ++k) {
    const bool at_lo = std::isfinite(lo) && u(k) <= lo + Tolerance(lo);
    const bool at_hi = std::isfinite(hi) && u(k) >= hi - Tolerance(hi);
    if (at_lo || at_hi) total += t(k + 1) - t(k);
  }
  return total;
}

MoveViolation ComputeMoveViolation(const Eigen::Ref<const Vector>& du, double move_max) {
  UAVMPC_DEMAND(du.allFinite(), "the moves must be finite");
  UAVMPC_DEMAND(move_max >= 0.0, "the move limit must be >= 0");
  MoveViolation v;
  if (std::isinf(move_max)) return v;
  const double tol = Tolerance(move_max);
  for (Index k = 0; k < du.size(); ++k) {
    const double excess = std::abs(du(k)) - move_max;
    if (excess > tol) {
      ++v.samples;
      v.largest = std::max(v.largest, excess);
    }
  }
  return v;
}

double TimeToChange(const Eigen::Ref<const Vector>& t, const Eigen::Ref<const Vector>& y, double change) {
  Demand(t, y, "TimeToChange");
  UAVMPC_DEMAND(change > 0.0 && std::isfinite(change), "the change must be > 0");
  const double y0 = y(0);
  for (Index k = 1; k < t.size(); ++k) {
    const double b = std::abs(y(k) - y0);
    if (b >= change) {
      // |y − y0| is piecewise linear unless y crosses y0 inside the interval; interpolate on the
      // signed change in the direction of y(k).
      const double sgn = y(k) >= y0 ? 1.0 : -1.0;
      const double sa = sgn * (y(k - 1) - y0), sb = sgn * (y(k) - y0);
      const double s = sb == sa ? 1.0 : (change - sa) / (sb - sa);
      return t(k - 1) + std::clamp(s, 0.0, 1.0) * (t(k) - t(k - 1)) - t(0);
    }
  }
  return kNaN;
}

}  // namespace uavmpc::analysis
