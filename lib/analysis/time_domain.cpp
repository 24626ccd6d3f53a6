#include "analysis/time_domain.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "analysis/step_metrics.hpp"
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

LimitViolationAccumulator::LimitViolationAccumulator(double limit, bool upper, bool held)
    : limit_(limit), tol_(std::isinf(limit) ? 0.0 : Tolerance(limit)), upper_(upper), held_(held) {
  UAVMPC_DEMAND(!std::isnan(limit), "the limit must not be NaN");
  v_.first_time = kNaN;
}

void LimitViolationAccumulator::Add(double t, double y) {
  DemandNextSample("ComputeLimitViolation", count_, t_prev_, t, y);
  if (count_ == 0) t0_ = t;
  if (!std::isinf(limit_)) {
    const double excess = upper_ ? y - limit_ : limit_ - y;
    largest_ = count_ == 0 ? excess : std::max(largest_, excess);
    const double b = excess - tol_;  // beyond limit + tol (> 0: violated)
    if (count_ > 0) {
      const double h = t - t_prev_;
      const double a = e_prev_;
      if (held_) {
        if (a > 0) {
          v_.duration += h;
          if (std::isnan(v_.first_time)) v_.first_time = t_prev_ - t0_;
        }
      } else if (a > 0 && b > 0) {
        v_.duration += h;
        if (std::isnan(v_.first_time)) v_.first_time = t_prev_ - t0_;
      } else if (a > 0 || b > 0) {
        const double s = a / (a - b);  // zero of the linear excess inside the interval
        v_.duration += a > 0 ? s * h : (1.0 - s) * h;
        if (std::isnan(v_.first_time)) v_.first_time = (a > 0 ? t_prev_ : t_prev_ + s * h) - t0_;
      }
    }
    e_prev_ = b;
  }
  t_prev_ = t;
  ++count_;
}

LimitViolation LimitViolationAccumulator::Result() const {
  if (count_ < 2) throw InvalidArgument("ComputeLimitViolation: the time vector needs at least 2 samples");
  LimitViolation v = v_;
  if (std::isinf(limit_)) return v;
  v.largest = largest_ > tol_ ? largest_ : 0.0;
  // A held signal's last sample holds over nothing, but a violation there is still its first.
  if (held_ && e_prev_ > 0 && std::isnan(v.first_time)) v.first_time = t_prev_ - t0_;
  return v;
}

LimitViolation ComputeLimitViolation(const Eigen::Ref<const Vector>& t, const Eigen::Ref<const Vector>& y, double limit,
                                     bool upper, bool held) {
  Demand(t, y, "ComputeLimitViolation");
  LimitViolationAccumulator acc(limit, upper, held);
  for (Index k = 0; k < t.size(); ++k) acc.Add(t(k), y(k));
  return acc.Result();
}

SaturationAccumulator::SaturationAccumulator(double lo, double hi) : lo_(lo), hi_(hi) {
  UAVMPC_DEMAND(!(lo > hi), "the lower limit exceeds the upper one");
}

void SaturationAccumulator::Add(double t, double u) {
  DemandNextSample("TimeInSaturation", count_, t_prev_, t, u);
  if (count_ > 0 && prev_saturated_) total_ += t - t_prev_;  // u_{k−1} held over [t_{k−1}, t_k)
  prev_saturated_ = AtLimit(u);
  t_prev_ = t;
  ++count_;
}

bool SaturationAccumulator::AtLimit(double u) const {
  return (std::isfinite(lo_) && u <= lo_ + Tolerance(lo_)) || (std::isfinite(hi_) && u >= hi_ - Tolerance(hi_));
}

double SaturationAccumulator::Result() const {
  if (count_ < 2) throw InvalidArgument("TimeInSaturation: the time vector needs at least 2 samples");
  return total_;
}

double TimeInSaturation(const Eigen::Ref<const Vector>& t, const Eigen::Ref<const Vector>& u, double lo, double hi) {
  Demand(t, u, "TimeInSaturation");
  SaturationAccumulator acc(lo, hi);
  for (Index k = 0; k < t.size(); ++k) acc.Add(t(k), u(k));
  return acc.Result();
}

MoveViolationAccumulator::MoveViolationAccumulator(double move_max)
    : move_max_(move_max), tol_(std::isinf(move_max) ? 0.0 : Tolerance(move_max)) {
  UAVMPC_DEMAND(move_max >= 0.0, "the move limit must be >= 0");
}

void MoveViolationAccumulator::Add(double du) {
  UAVMPC_DEMAND(std::isfinite(du), "the moves must be finite");
  if (std::isinf(move_max_)) return;
  const double excess = std::abs(du) - move_max_;
  if (excess > tol_) {
    ++v_.samples;
    v_.largest = std::max(v_.largest, excess);
  }
}

MoveViolation ComputeMoveViolation(const Eigen::Ref<const Vector>& du, double move_max) {
  MoveViolationAccumulator acc(move_max);
  for (Index k = 0; k < du.size(); ++k) acc.Add(du(k));
  return acc.Result();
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
