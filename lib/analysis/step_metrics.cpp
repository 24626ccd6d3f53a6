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

/// Simpson's rule on [0, h]: exact for polynomials of degree <= 3.
double Simpson(double f0, double fm, double f1, double h) { return h * (f0 + 4.0 * fm + f1) / 6.0; }

}  // namespace

void DemandNextSample(const char* who, Index count, double t_prev, double t, double value) {
  if (!std::isfinite(t)) throw InvalidArgument(std::string(who) + ": the time vector has non-finite entries");
  if (!std::isfinite(value)) throw InvalidArgument(std::string(who) + ": the signal has non-finite entries");
  if (count > 0 && !(t > t_prev))
    throw InvalidArgument(std::string(who) + ": the time vector is not strictly increasing at index " +
                          std::to_string(count));
}

namespace {
void DemandTwoSamples(const char* who, Index count) {
  if (count < 2)
    throw InvalidArgument(std::string(who) + ": the time vector needs at least 2 samples, got " +
                          std::to_string(count));
}
}  // namespace

StepInfoAccumulator::StepInfoAccumulator(double y_init, double y_final, const StepInfoOptions& options)
    : y_init_(y_init), y_final_(y_final), delta_(y_final - y_init), opt_(options) {
  UAVMPC_DEMAND(std::isfinite(y_init) && std::isfinite(y_final), "y_init and y_final must be finite");
  const double st = options.settling_threshold, lo = options.rise_low, hi = options.rise_high;
  UAVMPC_DEMAND(st > 0.0 && st < 1.0, "settling_threshold must lie in (0, 1), got " + std::to_string(st));
  UAVMPC_DEMAND(lo >= 0.0 && lo < hi && hi <= 1.0, "rise limits must satisfy 0 <= rise_low < rise_high <= 1, got [" +
                                                       std::to_string(lo) + ", " + std::to_string(hi) + "]");
}

void StepInfoAccumulator::Mark(Exit& e, bool outside, double t, double y) {
  if (outside) {
    e.set = true;
    e.have_next = false;
    e.t = t;
    e.y = y;
  } else if (e.set && !e.have_next) {
    e.have_next = true;
    e.t_next = t;
    e.y_next = y;
  }
}

/// Time from t(0) after which |y − center| ≤ band for the rest of the record, interpolated at the
/// last exit from the band: 0 if inside throughout, NaN if the last sample is outside.
double StepInfoAccumulator::ExitTime(const Exit& e, double center, double band, double t0) {
  if (!e.set) return 0.0;
  if (!e.have_next) return kNaN;  // the last sample is outside
  // y_j is outside, y_{j+1} inside: the linear piece crosses the boundary on y_j's side once.
  const double boundary = center + (e.y > center ? band : -band);
  const double s = (boundary - e.y) / (e.y_next - e.y);
  return e.t + s * (e.t_next - e.t) - t0;
}

void StepInfoAccumulator::Add(double t, double y) {
  DemandNextSample("ComputeStepInfo", count_, t_prev_, t, y);
  if (count_ == 0) t0_ = t;
  // Peak: max |y − y_init|, first occurrence.
  const double dev = std::abs(y - y_init_);
  if (dev > peak_) {
    peak_ = dev;
    peak_time_ = t - t0_;
  }
  // Transient band st·e_max with the running maximum (see the class comment).
  const double e = std::abs(y - y_final_);
  if (count_ == 0 || e > e_max_) e_max_ = e;
  Mark(transient_, e > opt_.settling_threshold * e_max_, t, y);
  if (delta_ != 0.0) {
    const double yn = (y - y_init_) / delta_;
    if (count_ == 0) {
      yn_max_ = yn_min_ = yn;
    } else {
      yn_max_ = std::max(yn_max_, yn);
      yn_min_ = std::min(yn_min_, yn);
    }
    Mark(settling_, e > opt_.settling_threshold * std::abs(delta_), t, y);
    // First up-crossings of the rise limits, linearly interpolated (at the first sample: t(0)).
    auto crossing = [&](double level) {
      if (count_ == 0) return t;
      const double s = (level - yn_prev_) / (yn - yn_prev_);  // yn_prev < level <= yn
      return t_prev_ + s * (t - t_prev_);
    };
    if (!lo_reached_ && yn >= opt_.rise_low) {
      lo_reached_ = true;
      t_lo_ = crossing(opt_.rise_low);
    }
    if (hi_reached_) {
      tail_min_ = std::min(tail_min_, y);
      tail_max_ = std::max(tail_max_, y);
    } else if (yn >= opt_.rise_high) {
      hi_reached_ = true;
      t_hi_ = crossing(opt_.rise_high);
      // Settling min / max over t ≥ t_hi, with the interpolated point at t_hi.
      double y_at_hi = y;
      if (count_ > 0) {
        const double s = (t_hi_ - t_prev_) / (t - t_prev_);
        y_at_hi = y_prev_ + s * (y - y_prev_);
      }
      tail_min_ = std::min(y_at_hi, y);
      tail_max_ = std::max(y_at_hi, y);
    }
    yn_prev_ = yn;
  }
  t_prev_ = t;
  y_prev_ = y;
  ++count_;
}

StepInfo StepInfoAccumulator::Result() const {
  DemandTwoSamples("ComputeStepInfo", count_);
  const double st = opt_.settling_threshold;
  StepInfo info{};
  info.steady_state_error = y_final_ - y_prev_;
  info.peak = peak_;
  info.peak_time = peak_time_;
  info.transient_time = ExitTime(transient_, y_final_, st * e_max_, t0_);
  if (delta_ == 0.0) {
    info.rise_time = info.settling_time = info.settling_min = info.settling_max = kNaN;
    info.overshoot = info.undershoot = kNaN;
    return info;
  }
  info.overshoot = std::max(0.0, 100.0 * (yn_max_ - 1.0));
  info.undershoot = std::max(0.0, -100.0 * yn_min_);
  info.settling_time = ExitTime(settling_, y_final_, st * std::abs(delta_), t0_);
  if (!hi_reached_) {
    info.rise_time = info.settling_min = info.settling_max = kNaN;
    return info;
  }
  info.rise_time = t_hi_ - t_lo_;  // lo < hi, so ynorm reaches lo no later than hi
  info.settling_min = tail_min_;
  info.settling_max = tail_max_;
  return info;
}

StepInfo ComputeStepInfo(const Eigen::Ref<const Vector>& t, const Eigen::Ref<const Vector>& y, double y_init,
                         double y_final, const StepInfoOptions& options) {
  DemandTimeVector(t, __func__);
  DemandSignal(t, y, __func__, "y");
  StepInfoAccumulator acc(y_init, y_final, options);
  for (Index k = 0; k < t.size(); ++k) acc.Add(t[k], y[k]);
  return acc.Result();
}

void IntegralIndicesAccumulator::Add(double t, double r, double y) {
  DemandNextSample("ComputeIntegralIndices", count_, t_prev_, t, r);
  DemandNextSample("ComputeIntegralIndices", count_, t_prev_, t, y);
  const double eb = r - y;
  if (count_ == 0) {
    t0_ = t;
  } else {
    IntegralIndices& out = sum_;
    const double h = t - t_prev_;
    const double a = t_prev_ - t0_;  // tau at the left end
    const double ea = e_prev_;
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
  t_prev_ = t;
  e_prev_ = eb;
  ++count_;
}

IntegralIndices IntegralIndicesAccumulator::Result() const {
  DemandTwoSamples("ComputeIntegralIndices", count_);
  return sum_;
}

IntegralIndices ComputeIntegralIndices(const Eigen::Ref<const Vector>& t, const Eigen::Ref<const Vector>& r,
                                       const Eigen::Ref<const Vector>& y) {
  DemandTimeVector(t, __func__);
  DemandSignal(t, r, __func__, "r");
  DemandSignal(t, y, __func__, "y");
  IntegralIndicesAccumulator acc;
  for (Index k = 0; k < t.size(); ++k) acc.Add(t[k], r[k], y[k]);
  return acc.Result();
}

void ControlEffortAccumulator::Add(double t, double u) {
  DemandNextSample("ControlEffort", count_, t_prev_, t, u);
  if (count_ > 0) {
    const double h = t - t_prev_;
    if (zoh_) {
      sum_ += u_prev_ * u_prev_ * h;
    } else {
      sum_ += h * (u_prev_ * u_prev_ + u_prev_ * u + u * u) / 3.0;
    }
  }
  t_prev_ = t;
  u_prev_ = u;
  ++count_;
}

double ControlEffortAccumulator::Result() const {
  DemandTwoSamples("ControlEffort", count_);
  return sum_;
}

double ControlEffort(const Eigen::Ref<const Vector>& t, const Eigen::Ref<const Vector>& u, bool zero_order_hold) {
  DemandTimeVector(t, __func__);
  DemandSignal(t, u, __func__, "u");
  ControlEffortAccumulator acc(zero_order_hold);
  for (Index k = 0; k < t.size(); ++k) acc.Add(t[k], u[k]);
  return acc.Result();
}

void TotalVariationAccumulator::Add(double u) {
  UAVMPC_DEMAND(std::isfinite(u), "u has non-finite entries");
  if (count_ > 0) sum_ += std::abs(u - u_prev_);
  u_prev_ = u;
  ++count_;
}

double TotalVariation(const Eigen::Ref<const Vector>& u) {
  UAVMPC_DEMAND(u.size() >= 1, "u needs at least 1 sample");
  UAVMPC_DEMAND(u.allFinite(), "u has non-finite entries");
  TotalVariationAccumulator acc;
  for (Index k = 0; k < u.size(); ++k) acc.Add(u[k]);
  return acc.Result();
}

}  // namespace uavmpc::analysis
