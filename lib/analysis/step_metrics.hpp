#pragma once
/// Time-domain performance metrics of sampled responses: step-response characteristics in the
/// sense of MATLAB's stepinfo (R2021b+ definitions, explicit y_init / y_final) and integral
/// indices (IAE, ISE, ITAE, ITSE, control effort, total variation).
///
/// Pure numerics: no I/O. Bad arguments throw uavmpc::InvalidArgument.
///
/// Common conventions for every function taking a time vector t:
///  * t has K >= 2 samples, all finite, strictly increasing; every signal argument has size K and
///    finite entries.
///  * The sampled signal is interpreted as the piecewise-linear interpolant of its samples. Every
///    crossing time and every integral below is computed exactly for that interpolant.
///  * Times are measured from the first sample: the record is assumed to start at the step instant
///    (or the start of the evaluation window), and every reported time is t - t(0). For a record
///    with t(0) = 0 (MATLAB's convention: the step is applied at t = 0) the reported times are
///    exactly the time-axis values MATLAB reports; for t(0) != 0 they are shifted by -t(0).
#include "core/types.hpp"

namespace uavmpc::analysis {

/// Options of ComputeStepInfo (MATLAB: 'SettlingTimeThreshold', 'RiseTimeLimits').
///  settling_threshold: ST, 0 < ST < 1 (default 0.02 = 2 %).
///  rise_low, rise_high: RT = [lo hi], 0 <= lo < hi <= 1 (default [0.1 0.9]).
struct StepInfoOptions {
  double settling_threshold = 0.02;
  double rise_low = 0.1;
  double rise_high = 0.9;
};

/// Step-response characteristics, following the definitions of MATLAB stepinfo(y, t, yfinal, yinit,
/// 'SettlingTimeThreshold', ST, 'RiseTimeLimits', [lo hi]) (R2021b+; mathworks.com/help/control/
/// ref/dynamicsystem.stepinfo.html, and the identical TransientTime / SettlingTime / Peak wording
/// of mathworks.com/help/ident/ref/lsiminfo.html). Where MATLAB leaves the sampled case open, the
/// conventions below (interpolation, t(0) origin, NaN cases) are this library's.
///
/// Notation: Delta = y_final - y_init (may be negative),
/// ynorm(t) = (y(t) - y_init) / Delta (the normalized response, rising from 0 to 1 for either sign
/// of Delta), e(t) = |y(t) - y_final|, tau = t - t(0). NaN marks an undefined index.
///
///  rise_time       tau_hi - tau_lo; tau_lo, tau_hi = first times ynorm reaches lo, hi (first
///                  crossing, linearly interpolated between samples; if ynorm(t0) >= lo already,
///                  tau_lo = 0). NaN if ynorm never reaches hi, or Delta == 0.
///  transient_time  first tau such that e(t) <= ST * e_max for all later t in the record, where
///                  e_max = max e(t) over the record. Interpolated at the last exit from the band;
///                  0 if the response is inside the band throughout (e.g. e_max == 0); NaN if the
///                  last sample is outside the band. Defined also for Delta == 0.
///  settling_time   first tau such that e(t) <= ST * |Delta| for all later t in the record,
///                  interpolated at the last exit from the band; 0 if inside throughout; NaN if the
///                  last sample is outside the band ("never settles within the record") or
///                  Delta == 0.
///  settling_min    min y(t) over t >= t_hi (once the response has risen, i.e. ynorm reached hi;
///                  the interpolated crossing point y_init + hi * Delta is included). NaN if it
///                  never rises or Delta == 0.
///  settling_max    max y(t) over t >= t_hi, same conventions.
///  overshoot       max(0, 100 * max ynorm(t) - 100): percentage of |Delta| by which the response
///                  passes y_final in the direction of the step. Never negative. NaN if Delta == 0.
///  undershoot      max(0, -100 * min ynorm(t)): percentage of |Delta| by which the response goes
///                  past y_init against the direction of the step. Never negative. NaN if
///                  Delta == 0.
///  peak            max |y(t) - y_init| (a non-negative magnitude; with y_init = 0 it is the peak
///                  absolute value of y, as in MATLAB's older wording).
///  peak_time       tau at which the peak first occurs (a sample: the maximum of a piecewise-linear
///                  signal is attained at a sample).
///  steady_state_error  y_final - y(t_end).
struct StepInfo {
  double rise_time, transient_time, settling_time, settling_min, settling_max, overshoot /*%*/, undershoot /*%*/, peak,
      peak_time, steady_state_error /* y_final - y(t_end) */;
};

/// The step characteristics in one pass over the record, sample by sample, in constant memory (a
/// ten-minute mission's dense record is never held: io::BuildSummary). y_init and y_final are
/// fixed up front. The transient band st·e_max depends on the maximum error over the whole record,
/// yet one pass suffices: after the last sample at which the running maximum grows, the running
/// band is the final one, and that sample is itself outside it, so the last exit from the final
/// band is never earlier. Result() equals ComputeStepInfo on the same samples bit for bit.
/// Add throws InvalidArgument on a non-finite sample or a time that does not increase; Result
/// needs at least 2 samples.
class StepInfoAccumulator {
 public:
  StepInfoAccumulator(double y_init, double y_final, const StepInfoOptions& options = {});
  void Add(double t, double y);
  Index size() const { return count_; }
  StepInfo Result() const;

 private:
  /// The last sample outside a band and the sample after it (the exit's interpolation). Set without
  /// a next sample: the record's last sample so far is outside.
  struct Exit {
    bool set = false, have_next = false;
    double t = 0, y = 0, t_next = 0, y_next = 0;
  };
  static void Mark(Exit& e, bool outside, double t, double y);
  static double ExitTime(const Exit& e, double center, double band, double t0);

  double y_init_, y_final_, delta_;
  StepInfoOptions opt_;
  Index count_ = 0;
  double t0_ = 0, t_prev_ = 0, y_prev_ = 0, yn_prev_ = 0;
  double peak_ = -1, peak_time_ = 0;
  double e_max_ = 0;
  Exit transient_, settling_;
  double yn_max_ = 0, yn_min_ = 0;
  bool lo_reached_ = false, hi_reached_ = false;
  double t_lo_ = 0, t_hi_ = 0, tail_min_ = 0, tail_max_ = 0;
};

/// Step-response characteristics of the record (t, y), see StepInfo for the definitions.
/// t: K >= 2 finite, strictly increasing samples; y: size K, finite; y_init, y_final finite.
/// Throws InvalidArgument on bad sizes, non-increasing t, non-finite values or bad options.
StepInfo ComputeStepInfo(const Eigen::Ref<const Vector>& t, const Eigen::Ref<const Vector>& y, double y_init,
                         double y_final, const StepInfoOptions& options = {});

/// Integral error indices, e = r - y, tau = t - t(0).
struct IntegralIndices {
  double iae;   ///< int |e| dtau
  double ise;   ///< int e^2 dtau
  double itae;  ///< int tau |e| dtau
  double itse;  ///< int tau e^2 dtau
};

/// Integral indices over [t(0), t(K-1)] of the piecewise-linear interpolant of e_k = r_k - y_k.
/// All four integrals are exact for that interpolant: |e| and tau|e| are split at the zero
/// crossing of e inside an interval; e^2 and tau e^2 (polynomials of degree <= 3 per interval) are
/// integrated exactly. NOTE: for ISE/ITSE this is not the trapezoid rule applied to the samples
/// e_k^2 (which overestimates int e^2 by h (e_{k+1} - e_k)^2 / 6 per interval); for IAE without a
/// sign change inside an interval it coincides with the trapezoid rule.
/// t: K >= 2 finite, strictly increasing; r, y: size K, finite.
IntegralIndices ComputeIntegralIndices(const Eigen::Ref<const Vector>& t, const Eigen::Ref<const Vector>& r,
                                       const Eigen::Ref<const Vector>& y);

/// ComputeIntegralIndices in one pass, sample by sample (constant memory; the same sums).
class IntegralIndicesAccumulator {
 public:
  void Add(double t, double r, double y);
  Index size() const { return count_; }
  IntegralIndices Result() const;  ///< needs at least 2 samples

 private:
  Index count_ = 0;
  double t0_ = 0, t_prev_ = 0, e_prev_ = 0;
  IntegralIndices sum_{0.0, 0.0, 0.0, 0.0};
};

/// Control effort int u^2 dt over [t(0), t(K-1)].
///  zero_order_hold = true : u_k is held over [t_k, t_{k+1}); result sum_{k<K-1} u_k^2
///  (t_{k+1}-t_k).
///                           The last sample u_{K-1} holds over nothing and does not contribute.
///  zero_order_hold = false: exact integral of the square of the piecewise-linear interpolant of u,
///                           sum h (u_k^2 + u_k u_{k+1} + u_{k+1}^2) / 3 (not the trapezoid rule on
///                           u_k^2, which exceeds it by h (u_{k+1} - u_k)^2 / 6 per interval).
/// t: K >= 2 finite, strictly increasing; u: size K, finite.
double ControlEffort(const Eigen::Ref<const Vector>& t, const Eigen::Ref<const Vector>& u, bool zero_order_hold);

/// ControlEffort in one pass, sample by sample.
class ControlEffortAccumulator {
 public:
  explicit ControlEffortAccumulator(bool zero_order_hold) : zoh_(zero_order_hold) {}
  void Add(double t, double u);
  double Result() const;  ///< needs at least 2 samples

 private:
  bool zoh_;
  Index count_ = 0;
  double t_prev_ = 0, u_prev_ = 0, sum_ = 0;
};

/// Total variation sum_{k=0}^{K-2} |u_{k+1} - u_k|. u: K >= 1 finite entries (K = 1 gives 0).
double TotalVariation(const Eigen::Ref<const Vector>& u);

/// TotalVariation in one pass.
class TotalVariationAccumulator {
 public:
  void Add(double u);
  double Result() const { return sum_; }  ///< 0 for a single sample; needs at least 1

 private:
  Index count_ = 0;
  double u_prev_ = 0, sum_ = 0;
};

/// Checks the next sample of a record read one sample at a time (the accumulators here and in
/// time_domain.hpp): t and every value finite, t above the previous time. count = samples so far.
void DemandNextSample(const char* who, Index count, double t_prev, double t, double value);

}  // namespace uavmpc::analysis
