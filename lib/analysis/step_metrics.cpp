#include "analysis/step_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/constants.hpp"
#include "core/error.hpp"

namespace uavmpc::analysis {
namespace {

void DemandTimeVector(const Eigen::Ref<const Vector>& t, const char* caller) {
  const std::string who(caller);
  if (t.size() < 2) {
    throw InvalidArgument(who + ": the time vector needs at least 2 samples, got " + std::to_string(t.size()));
  }
  if (!t.allFinite()) throw InvalidArgument(who + ": the time vector has non-finite entries");
  for (Index k = 0; k + 1 < t.size(); ++k) {
    if (!(t[k + 1] > t[k])) {
      throw InvalidArgument(who + ": the time vector is not strictly increasing at index " + std::to_string(k + 1));
    }
  }
}

void DemandSignal(const Eigen::Ref<const Vector>& t, const Eigen::Ref<const Vector>& s, const char* caller,
                  const char* name) {
  const std::string who(caller);
  if (s.size() != t.size()) {
    throw InvalidArgument(who + ": " + name + " has " + std::to_string(s.size()) + " samples but t has " +
                          std::to_string(t.size()));
  }
  if (!s.allFinite()) throw InvalidArgument(who + ": " + name + " has non-finite entries");
}

/// First time (absolute) at which x reaches `level` going upward (x[k] >= level), linearly
/// interpolated; index of the first sample at or above the level in *index (or -1). NaN if never.
double FirstUpCrossing(const Eigen::Ref<const Vector>& t, const Vector& x, double level, Index* index) {
  for (Index k = 0; k < x.size(); ++k) {
    if (x[k] >= level) {
      *index = k;
      if (k == 0) return t[0];
      const double s = (level - x[k - 1]) / (x[k] - x[k - 1]);  // x[k-1] < level <= x[k]
      return t[k - 1] + s * (t[k] - t[k - 1]);
    }
  }
  *index = -1;
  return kNaN;
}

/// Time from t(0) after which |y - center| <= band for the rest of the record, interpolated at the
/// last exit from the band. 0 if inside throughout; NaN if the last sample is outside.
double LastBandExit(const Eigen::Ref<const Vector>& t, const Eigen::Ref<const Vector>& y, double center, double band) {
  const Index K = y.size();
  if (std::abs(y[K - 1] - center) > band) return kNaN;
  Index j = -1;
  for (Index k = K - 2; k >= 0; --k) {
    if (std::abs(y[k] - center) > band) {
      j = k;
      break;
    }
  }
  if (j < 0) return 0.0;
  // y[j] is outside, y[j+1] inside: the linear piece crosses the boundary on y[j]'s side once.
  const double boundary = center + (y[j] > center ? band : -band);
  const double s = (boundary - y[j]) / (y[j + 1] - y[j]);
  return t[j] + s * (t[j + 1] - t[j]) - t[0];
}

/// Simpson's rule on [0, h]: exact for polynomials of degree <= 3.
double Simpson(double f0, double fm, double f1, double h) { return h * (f0 + 4.0 * fm + f1) / 6.0; }

}  // namespace

StepInfo ComputeStepInfo(const Eigen::Ref<const Vector>& t, const Eigen::Ref<const Vector>& y, double y_init,
                         double y_final, const StepInfoOptions& options) {
  DemandTimeVector(t, __func__);
  DemandSignal(t, y, __func__, "y");
  UAVMPC_DEMAND(std::isfinite(y_init) && std::isfinite(y_final), "y_init and y_final must be finite");
  const double st = options.settling_threshold;
  const double lo = options.rise_low;
  const double hi = options.rise_high;
  UAVMPC_DEMAND(st > 0.0 && st < 1.0, "settling_threshold must lie in (0, 1), got " + std::to_string(st));
  UAVMPC_DEMAND(lo >= 0.0 && lo < hi && hi <= 1.0, "rise limits must satisfy 0 <= rise_low < rise_high <= 1, got [" +
                                                       std::to_string(lo) + ", " + std::to_string(hi) + "]");

  const Index K = y.size();
  const double t0 = t[0];
  const double delta = y_final - y_init;

  StepInfo info{};
  info.steady_state_error = y_final - y[K - 1];

  // Peak: max |y - y_init|, first occurrence.
  Index peak_index = 0;
  (y.array() - y_init).abs().maxCoeff(&peak_index);
  info.peak = std::abs(y[peak_index] - y_init);
  info.peak_time = t[peak_index] - t0;

  // Transient time: band relative to the peak error over the record.
  const double e_max = (y.array() - y_final).abs().maxCoeff();
  info.transient_time = LastBandExit(t, y, y_final, st * e_max);

  if (delta == 0.0) {
    info.rise_time = info.settling_time = info.settling_min = info.settling_max = kNaN;
    info.overshoot = info.undershoot = kNaN;
    return info;
  }

  const Vector ynorm = (y.array() - y_init) / delta;
  info.overshoot = std::max(0.0, 100.0 * (ynorm.maxCoeff() - 1.0));
  info.undershoot = std::max(0.0, -100.0 * ynorm.minCoeff());
  info.settling_time = LastBandExit(t, y, y_final, st * std::abs(delta));

  Index lo_index = -1;
  Index hi_index = -1;
  const double t_lo = FirstUpCrossing(t, ynorm, lo, &lo_index);
  const double t_hi = FirstUpCrossing(t, ynorm, hi, &hi_index);
  if (hi_index < 0) {
    info.rise_time = info.settling_min = info.settling_max = kNaN;
    return info;
  }
  info.rise_time = t_hi - t_lo;  // lo < hi, so ynorm reaches lo no later than hi

  // Settling min / max over t >= t_hi, including the interpolated point at t_hi.
  double y_at_hi = y[0];
  if (hi_index > 0) {
    const Index k = hi_index;
    const double s = (t_hi - t[k - 1]) / (t[k] - t[k - 1]);
    y_at_hi = y[k - 1] + s * (y[k] - y[k - 1]);
  }
  const auto tail = y.segment(hi_index, K - hi_index);
  info.settling_min = std::min(y_at_hi, tail.minCoeff());
  info.settling_max = std::max(y_at_hi, tail.maxCoeff());
  return info;
}

IntegralIndices ComputeIntegralIndices(const Eigen::Ref<const Vector>& t, const Eigen::Ref<const Vector>& r,
                                       const Eigen::Ref<const Vector>& y) {
  DemandTimeVector(t, __func__);
  DemandSignal(t, r, __func__, "r");
  DemandSignal(t, y, __func__, "y");

  IntegralIndices out{0.0, 0.0, 0.0, 0.0};
  const double t0 = t[0];
  for (Index k = 0; k + 1 < t.size(); ++k) {
    const double h = t[k + 1] - t[k];
    const double a = t[k] - t0;  // tau at the left end
    const double ea = r[k] - y[k];
    const double eb = r[k + 1] - y[k + 1];
    const double em = 0.5 * (ea + eb);
    const double am = a + 0.5 * h;
    // e^2 (degree 2) and tau e^2 (degree 3): Simpson is exact.
    out.ise += Simpson(ea * ea, em * em, eb * eb, h);
    out.itse += Simpson(a * ea * ea, am * em * em, (a + h) * eb * eb, h);
    // |e| and tau |e|: split at the zero crossing when the sign changes strictly inside.
    if ((ea > 0.0 && eb < 0.0) || (ea < 0.0 && eb > 0.0)) {
      const double s = h * ea / (ea - eb);  // crossing offset in (0, h)
      const double h2 = h - s;
      const double aa = std::abs(ea);
      const double ab = std::abs(eb);
      out.iae += 0.5 * (aa * s + ab * h2);
      // Piece 1: tau from a to a+s, |e| linear from aa to 0. Piece 2: a+s to a+h, 0 to ab.
      out.itae += Simpson(a * aa, (a + 0.5 * s) * 0.5 * aa, 0.0, s) +
                  Simpson(0.0, (a + s + 0.5 * h2) * 0.5 * ab, (a + h) * ab, h2);
    } else {
      const double aa = std::abs(ea);
      const double ab = std::abs(eb);
      out.iae += 0.5 * h * (aa + ab);
      out.itae += Simpson(a * aa, am * 0.5 * (aa + ab), (a + h) * ab, h);
    }
  }
  return out;
}

double ControlEffort(const Eigen::Ref<const Vector>& t, const Eigen::Ref<const Vector>& u, bool zero_order_hold) {
  DemandTimeVector(t, __func__);
  DemandSignal(t, u, __func__, "u");
  double sum = 0.0;
  for (Index k = 0; k + 1 < t.size(); ++k) {
    const double h = t[k + 1] - t[k];
    if (zero_order_hold) {
      sum += u[k] * u[k] * h;
    } else {
      sum += h * (u[k] * u[k] + u[k] * u[k + 1] + u[k + 1] * u[k + 1]) / 3.0;
    }
  }
  return sum;
}

double TotalVariation(const Eigen::Ref<const Vector>& u) {
  UAVMPC_DEMAND(u.size() >= 1, "u needs at least 1 sample");
  UAVMPC_DEMAND(u.allFinite(), "u has non-finite entries");
  double sum = 0.0;
  for (Index k = 0; k + 1 < u.size(); ++k) sum += std::abs(u[k + 1] - u[k]);
  return sum;
}

}  // namespace uavmpc::analysis
