// The one-pass accumulators of lib/analysis (step_metrics.hpp, time_domain.hpp) against the
// two-pass formulation they replaced: whole vectors, the transient band from the record's maximum
// error, the last band exit found by a backward scan. The results must agree bit for bit.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <random>

#include "analysis/step_metrics.hpp"
#include "analysis/time_domain.hpp"
#include "core/error.hpp"

namespace streaming_metrics_test {
using uavmpc::Index;
using uavmpc::Vector;
using namespace uavmpc::analysis;
const double kNaN = std::numeric_limits<double>::quiet_NaN();

// ---- the two-pass reference (the implementation of 2026-12-23, kept here verbatim in substance)
double FirstUpCrossing(const Vector& t, const Vector& x, double level, Index* index) {
  for (Index k = 0; k < x.size(); ++k)
    if (x[k] >= level) {
      *index = k;
      if (k == 0) return t[0];
      const double s = (level - x[k - 1]) / (x[k] - x[k - 1]);
      return t[k - 1] + s * (t[k] - t[k - 1]);
    }
  *index = -1;
  return kNaN;
}
double LastBandExit(const Vector& t, const Vector& y, double center, double band) {
  const Index K = y.size();
  if (std::abs(y[K - 1] - center) > band) return kNaN;
  Index j = -1;
  for (Index k = K - 2; k >= 0; --k)
    if (std::abs(y[k] - center) > band) {
      j = k;
      break;
    }
  if (j < 0) return 0.0;
  const double boundary = center + (y[j] > center ? band : -band);
  const double s = (boundary - y[j]) / (y[j + 1] - y[j]);
  return t[j] + s * (t[j + 1] - t[j]) - t[0];
}
StepInfo TwoPassStepInfo(const Vector& t, const Vector& y, double y_init, double y_final, const StepInfoOptions& o) {
  const Index K = y.size();
  const double delta = y_final - y_init;
  StepInfo info{};
  info.steady_state_error = y_final - y[K - 1];
  Index peak_index = 0;
  (y.array() - y_init).abs().maxCoeff(&peak_index);
  info.peak = std::abs(y[peak_index] - y_init);
  info.peak_time = t[peak_index] - t[0];
  const double e_max = (y.array() - y_final).abs().maxCoeff();
  info.transient_time = LastBandExit(t, y, y_final, o.settling_threshold * e_max);
  if (delta == 0.0) {
    info.rise_time = info.settling_time = info.settling_min = info.settling_max = kNaN;
    info.overshoot = info.undershoot = kNaN;
    return info;
  }
  const Vector ynorm = (y.array() - y_init) / delta;
  info.overshoot = std::max(0.0, 100.0 * (ynorm.maxCoeff() - 1.0));
  info.undershoot = std::max(0.0, -100.0 * ynorm.minCoeff());
  info.settling_time = LastBandExit(t, y, y_final, o.settling_threshold * std::abs(delta));
  Index lo_index = -1, hi_index = -1;
  const double t_lo = FirstUpCrossing(t, ynorm, o.rise_low, &lo_index);
  const double t_hi = FirstUpCrossing(t, ynorm, o.rise_high, &hi_index);
  if (hi_index < 0) {
    info.rise_time = info.settling_min = info.settling_max = kNaN;
    return info;
  }
  info.rise_time = t_hi - t_lo;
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

/// Bitwise equality, NaN equal to NaN.
bool Same(double a, double b) { return (std::isnan(a) && std::isnan(b)) || a == b; }

/// Random records of several kinds: noisy steps, oscillations, a response that leaves the band
/// late, a constant, signals with repeated values (ties of the peak).
struct Record {
  Vector t, y;
  double y_init, y_final;
};
Record MakeRecord(std::mt19937_64& rng, int kind) {
  std::uniform_int_distribution<int> len(2, 400);
  std::normal_distribution<double> noise(0.0, 1.0);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  const Index K = len(rng);
  Record r;
  r.t.resize(K);
  r.y.resize(K);
  double t = -1.0 + 2.0 * uni(rng);
  for (Index k = 0; k < K; ++k) {
    t += kind == 3 ? 0.1 : 0.01 + uni(rng);  // uneven steps but for kind 3
    r.t[k] = t;
    const double tau = r.t[k] - r.t[0];
    switch (kind) {
      case 0:
        r.y[k] = 2.0 * (1.0 - std::exp(-tau)) + 0.05 * noise(rng);
        break;
      case 1:
        r.y[k] = -1.5 * (1.0 - std::exp(-0.3 * tau) * std::cos(2.0 * tau));
        break;
      case 2:
        r.y[k] = k == K - 2 ? 5.0 : 1.0 + 0.001 * noise(rng);
        break;  // a late excursion
      case 3:
        r.y[k] = std::round(3.0 * uni(rng));
        break;  // ties
      default:
        r.y[k] = 0.25;
        break;  // constant
    }
  }
  r.y_init = kind == 2 ? 0.0 : r.y[0];
  r.y_final = kind == 4 && uni(rng) < 0.5 ? 0.25 : (kind == 1 ? -1.5 : kind == 3 ? 2.0 : kind == 4 ? 1.0 : 2.0);
  return r;
}
}  // namespace streaming_metrics_test
using namespace streaming_metrics_test;

TEST_CASE("Streaming step indices equal the two-pass formulation bit for bit", "[analysis][step][streaming]") {
  std::mt19937_64 rng(20261223);
  StepInfoOptions opt;
  for (int n = 0; n < 2000; ++n) {
    const Record r = MakeRecord(rng, n % 5);
    opt.settling_threshold = n % 3 == 0 ? 0.02 : 0.05;
    opt.rise_low = n % 2 ? 0.1 : 0.0;
    opt.rise_high = n % 2 ? 0.9 : 1.0;
    const StepInfo a = ComputeStepInfo(r.t, r.y, r.y_init, r.y_final, opt);
    const StepInfo b = TwoPassStepInfo(r.t, r.y, r.y_init, r.y_final, opt);
    INFO("record " << n << " kind " << n % 5 << " samples " << r.t.size());
    CHECK(Same(a.rise_time, b.rise_time));
    CHECK(Same(a.transient_time, b.transient_time));
    CHECK(Same(a.settling_time, b.settling_time));
    CHECK(Same(a.settling_min, b.settling_min));
    CHECK(Same(a.settling_max, b.settling_max));
    CHECK(Same(a.overshoot, b.overshoot));
    CHECK(Same(a.undershoot, b.undershoot));
    CHECK(Same(a.peak, b.peak));
    CHECK(Same(a.peak_time, b.peak_time));
    CHECK(Same(a.steady_state_error, b.steady_state_error));
  }
}

TEST_CASE("The transient band grows with the running maximum error and the exit is still exact",
          "[analysis][step][streaming]") {
  // e = |y − 1|: 0.5 early, then 0.02 (outside 2 % of 0.5 = 0.01), then a maximum of 2 at t = 3:
  // the final band is 0.04, so the exit at t = 2 no longer counts; the last one is after t = 3.
  const Vector t = Vector::LinSpaced(7, 0.0, 6.0);
  Vector y(7);
  y << 0.5, 1.02, 1.02, 3.0, 1.05, 1.0, 1.0;
  const StepInfo si = ComputeStepInfo(t, y, 0.0, 1.0);
  // Exit from |y − 1| ≤ 0.04 between t = 4 (e = 0.05) and t = 5 (e = 0): 4 + 0.01/0.05.
  CHECK(si.transient_time == Approx(4.2).margin(1e-12));
  CHECK(si.transient_time == TwoPassStepInfo(t, y, 0.0, 1.0, {}).transient_time);
}

TEST_CASE("Streaming integral, effort, saturation and violation indices equal their sums", "[analysis][streaming]") {
  std::mt19937_64 rng(7);
  for (int n = 0; n < 500; ++n) {
    const Record r = MakeRecord(rng, n % 5);
    const Index K = r.t.size();
    Vector ref = Vector::Constant(K, r.y_final);
    // The integral indices by the two-pass definitions: sums over the intervals.
    const auto ii = ComputeIntegralIndices(r.t, ref, r.y);
    double iae = 0, ise = 0;
    for (Index k = 0; k + 1 < K; ++k) {
      const double h = r.t[k + 1] - r.t[k], a = ref[k] - r.y[k], b = ref[k + 1] - r.y[k + 1];
      ise += h * (a * a + a * b + b * b) / 3.0;
      iae += (a * b >= 0) ? 0.5 * h * (std::abs(a) + std::abs(b)) : 0.5 * h * (a * a + b * b) / (std::abs(a - b));
    }
    CHECK(ii.iae == Approx(iae).epsilon(1e-12).margin(1e-14));
    CHECK(ii.ise == Approx(ise).epsilon(1e-12).margin(1e-14));
    // Held-signal saturation: the sum of the intervals whose left sample is at a limit.
    const double lo = 0.5, hi = 1.5;
    double sat = 0, over = 0;
    for (Index k = 0; k + 1 < K; ++k) {
      if (r.y[k] <= lo + 1e-9 || r.y[k] >= hi - 1e-9) sat += r.t[k + 1] - r.t[k];
      if (r.y[k] > hi + 1e-9 * 1.5) over += r.t[k + 1] - r.t[k];
    }
    CHECK(TimeInSaturation(r.t, r.y, lo, hi) == Approx(sat).epsilon(1e-12).margin(1e-14));
    CHECK(ComputeLimitViolation(r.t, r.y, hi, true, true).duration == Approx(over).epsilon(1e-12).margin(1e-14));
    CHECK(ControlEffort(r.t, r.y, true) ==
          Approx((r.y.head(K - 1).array().square() * (r.t.tail(K - 1) - r.t.head(K - 1)).array()).sum())
              .epsilon(1e-12)
              .margin(1e-14));
  }
}

TEST_CASE("A streamed record with a bad sample is refused as the vectors were", "[analysis][streaming]") {
  StepInfoAccumulator acc(0.0, 1.0);
  acc.Add(0.0, 0.0);
  CHECK_THROWS_AS(acc.Add(0.0, 1.0), uavmpc::InvalidArgument);  // time does not increase
  CHECK_THROWS_AS(acc.Add(1.0, std::nan("")), uavmpc::InvalidArgument);
  CHECK_THROWS_AS(acc.Result(), uavmpc::InvalidArgument);  // one sample only
  IntegralIndicesAccumulator ii;
  ii.Add(0.0, 1.0, 0.0);
  CHECK_THROWS_AS(ii.Result(), uavmpc::InvalidArgument);
}
