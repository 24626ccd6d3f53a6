#pragma once
/// Per-manoeuvre step indices (issue 14, item 4): the record is cut at every change of the
/// reference (a step, the start of a ramp, a doublet edge, a sequence segment) and each piece is
/// measured as a step response of its own, from the output at the change to the level the
/// reference comes to — what MATLAB's stepinfo gives when it is called on each piece by hand.
///
/// Pure numerics: no I/O. Same conventions as step_metrics.hpp (t: K ≥ 2 finite, strictly
/// increasing samples; r, y: K finite samples). Bad arguments throw uavmpc::InvalidArgument.
#include <map>
#include <string>
#include <vector>

#include "analysis/step_metrics.hpp"
#include "core/types.hpp"

namespace uavmpc::analysis {

/// One manoeuvre: the samples [first, last] of the record (last = the first sample of the next
/// manoeuvre, or the record's last sample), the reference levels it goes between, and how.
///
/// Segmentation of the sampled reference r_k (tol = 1e-9·max(1, max|r|); r_k "changes" if
/// |r_k − r_{k−1}| > tol):
///  * a change that takes one sample interval (r_{a+1} ≠ r_a, r_{a+2} = r_{a+1}) is a `step`; its
///    manoeuvre starts at the first sample with the new value, a+1 (a zero-order-hold controller
///    sees the new reference there, so the response starts there);
///  * a change over several intervals is a `ramp` (any gradual change: a ramp, an exponential,
///    a smoothed step); it starts at the last sample at the old level, a;
///  * a reference that is still changing at the end of the record does not come to a level:
///    `settles` = false, and the step indices of that manoeuvre are not defined;
///  * the record's start is a manoeuvre (`initial`) when |r_0 − y_0| > tol (the paper's Fig. 4: a
///    unit reference from t = 0 on a plant at rest); otherwise the record before the first change
///    is a hold and not a manoeuvre.
struct Maneuver {
  Index first = 0, last = 0;
  std::string kind;             ///< initial | step | ramp
  double from = 0.0, to = 0.0;  ///< reference level before, and the level it comes to (r at the
                                ///< end of the change; for `initial` from = y_0)
  double change_end = 0.0;      ///< t at which r reached `to` (= start for a step)
  bool settles = true;          ///< r is constant from change_end to the end of the manoeuvre
};

/// The manoeuvres of the record, in time order. t: K ≥ 2; r, y: K samples.
std::vector<Maneuver> FindManeuvers(const Eigen::Ref<const Vector>& t, const Eigen::Ref<const Vector>& r,
                                    const Eigen::Ref<const Vector>& y);

/// Why each undefined (NaN) index of `info` is undefined, keyed by the summary's JSON names
/// (rise_time, transient_time, settling_time, settling_min, settling_max, overshoot_percent,
/// undershoot_percent): "no net step: the final value equals the initial value", "the output does
/// not reach 90 % of the step within the record", "the output is outside the 2 % band at the end of
/// the record". Empty when every index is defined. y_init, y_final and options as given to
/// ComputeStepInfo.
std::map<std::string, std::string> UndefinedStepIndices(const StepInfo& info, double y_init, double y_final,
                                                        const StepInfoOptions& options);

}  // namespace uavmpc::analysis
