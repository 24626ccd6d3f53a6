#pragma once
/// The state estimator of the sampled loop (the scenario's `estimator:`): the simulator
/// (sim::ControlPath) calls Update(y_k, u_{k−1}) at every sample t_k and a full-state controller
/// receives x̂(k). Two implementations: the discrete Kalman filter (kalman_filter.hpp) and the
/// continuous Kalman–Bucy observer with held measurements (kalman_bucy.hpp).
///
/// For the loop analysis (analysis/estimated_loop.hpp) an estimator with its steady-state gain is a
/// discrete linear system with a state η (nη), the plant's inputs u (m) and all its outputs y (q):
///   η_k = G1 η_{k−1} + G2 u_{k−1} + G3 y_k,   x̂(k) = the first n entries of η_k
/// Sizes: G1 nη×nη, G2 nη×m, G3 nη×q.
#include "core/types.hpp"

namespace uavmpc::estimation {

/// x̂(0) of an estimator with na ≥ n states (the plant's n, then output-disturbance states): the
/// given n entries (the others 0) or na entries, or zero when none are given (n, na, given: sizes).
/// Throws InvalidArgument for another size.
Vector InitialEstimate(const Vector& given, Index n, Index na);

struct LinearEstimatorModel {
  Matrix G1, G2, G3;
};

class StateEstimator {
 public:
  virtual ~StateEstimator() = default;
  /// Back to the initial estimate (the start of a run).
  virtual void Reset() = 0;
  /// y holds every plant output (the estimator picks its measured ones); returns x̂(k) of the n plant
  /// states. Allocation-free.
  virtual const Vector& Update(const Eigen::Ref<const Vector>& y, const Eigen::Ref<const Vector>& u_prev) = 0;
  /// Continues where `from` stands (an estimator of the same kind on the same plant model, possibly
  /// another measured set: the reconfiguration after a sensor fault, sim/fault.hpp). Throws
  /// InvalidArgument for another kind.
  virtual void TakeOver(const StateEstimator& from) = 0;
  virtual Index num_states() const = 0;        ///< n (plant states)
  virtual const Vector& estimate() const = 0;  ///< x̂(k) of the last Update (n)
  /// The estimator with its steady-state gain as the linear system above; num_outputs = q.
  virtual LinearEstimatorModel SteadyStateModel(Index num_outputs) const = 0;
};

}  // namespace uavmpc::estimation
