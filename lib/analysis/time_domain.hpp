#pragma once
/// Time-domain indices beyond the step characteristics (step_metrics.hpp): limit violations,
/// time in saturation, move-limit violations, and the first time a signal has changed by a
/// given amount (time to bank). Same conventions as step_metrics.hpp: t has K ≥ 2 finite,
/// strictly increasing samples, signals have K finite samples; a `held` signal is piecewise
/// constant (value k over [t_k, t_{k+1}), the last sample holds over nothing, as the trace's u),
/// otherwise it is the piecewise-linear interpolant of its samples (the plant output).
///
/// Pure numerics: no I/O. Bad arguments throw uavmpc::InvalidArgument.
#include "core/types.hpp"

namespace uavmpc::analysis {

/// How far and how long a signal went beyond one limit. Values within the tolerance
/// tol = 1e-9·max(1, |limit|) of the limit count as on it (a hard-constrained input sits there).
struct LimitViolation {
  double largest = 0.0;     ///< max over the record of the excess beyond the limit (≥ 0; 0 if none)
  double duration = 0.0;    ///< total time beyond limit + tol [s], exact for the interpolant
  double first_time = 0.0;  ///< τ = t − t(0) at which it first went beyond (NaN if never)
};

/// Excess y − limit (upper = true) or limit − y (upper = false). limit may be ±inf (no violation).
LimitViolation ComputeLimitViolation(const Eigen::Ref<const Vector>& t, const Eigen::Ref<const Vector>& y, double limit,
                                     bool upper, bool held);

/// ComputeLimitViolation in one pass, sample by sample (constant memory; the same sums).
class LimitViolationAccumulator {
 public:
  LimitViolationAccumulator(double limit, bool upper, bool held);
  void Add(double t, double y);
  LimitViolation Result() const;  ///< needs at least 2 samples

 private:
  double limit_, tol_;
  bool upper_, held_;
  Index count_ = 0;
  double t0_ = 0, t_prev_ = 0, e_prev_ = 0, largest_ = 0;
  LimitViolation v_;
};

/// Total time a held signal u sits at or beyond one of its limits lo ≤ hi (|u − limit| ≤ tol or
/// beyond; tol as above) — "time in saturation" [s]. Infinite limits never saturate.
double TimeInSaturation(const Eigen::Ref<const Vector>& t, const Eigen::Ref<const Vector>& u, double lo, double hi);

/// TimeInSaturation in one pass.
class SaturationAccumulator {
 public:
  SaturationAccumulator(double lo, double hi);
  void Add(double t, double u);
  bool AtLimit(double u) const;  ///< u at or beyond lo or hi (within the tolerance)
  double Result() const;         ///< needs at least 2 samples

 private:
  double lo_, hi_;
  Index count_ = 0;
  double t_prev_ = 0, total_ = 0;
  bool prev_saturated_ = false;
};

/// Move-limit check on the per-sample moves du (|du_k| ≤ move_max): the largest excess
/// max(|du_k| − move_max, 0) and the number of samples beyond move_max + tol.
struct MoveViolation {
  double largest = 0.0;
  int samples = 0;
};
MoveViolation ComputeMoveViolation(const Eigen::Ref<const Vector>& du, double move_max);
/// ComputeMoveViolation in one pass.
class MoveViolationAccumulator {
 public:
  explicit MoveViolationAccumulator(double move_max);
  void Add(double du);
  MoveViolation Result() const { return v_; }

 private:
  double move_max_, tol_;
  MoveViolation v_;
};

/// First τ = t − t(0) at which |y(t) − y(t(0))| ≥ change (> 0), linearly interpolated; NaN if
/// never within the record. Used for MIL-F-8785C's time to bank (φ from the dense record).
double TimeToChange(const Eigen::Ref<const Vector>& t, const Eigen::Ref<const Vector>& y, double change);

}  // namespace uavmpc::analysis
