#pragma once
/// The controller's side of one sample t_k (docs/simulator.md), the one code path shared by the
/// simulator's closed loop (sim::Simulate) and the stepping API (lib/api, uavmpc::Stepper). Its
/// phases, called in this order at every sample:
///   Reconfigure(t_k)            the fault detections due at t_k (sim/fault.hpp): the controller's
///                               variant, the estimator on the remaining sensors, the inputs the
///                               estimator is fed as applied, the outputs rebuilt from x̂
///   Estimate(y_m, x_m)          x̂(k|k) from y_m(t_k) and u(t_{k−1}) (estimation/kalman_filter.hpp);
///                               a full-state controller observes x̂ (without an estimator: x_m)
///   Control(R, d_m)             u(t_k) = Controller::Step(y_c, R, d_m), timed
///   Accept()                    u(t_k) is u(t_{k−1}) of the next sample
/// Sizes: y_m ny (the sensors' outputs), x_m the plant model's n states (read only by a full-state
/// controller without an estimator), R ny × (1 + P) (column j is r(t_k + jΔt), P =
/// Controller::preview_length()), d_m the measured disturbances, u nu. y_c (ny) is what the
/// controller receives: y_m with a lost sensor's output replaced by C x̂ + D u.
/// Everything is sized at construction; the phases do not allocate.
#include <vector>

#include "control/controller.hpp"
#include "core/types.hpp"
#include "estimation/state_estimator.hpp"
#include "sim/fault.hpp"

namespace uavmpc::sim {

class ControlPath {
 public:
  /// estimator may be null (none); faults.detections must be sorted by time (Simulate checks the
  /// plan). initial_input: u before t = 0 (nu; empty: zero). Not owned: controller, estimator,
  /// faults (they outlive the path).
  ControlPath(control::Controller& controller, estimation::StateEstimator* estimator, const FaultPlan& faults,
              const Vector& initial_input);

  /// Back to t = 0: the estimators reset to x̂(0|−1), the detections re-armed, u(t_{−1}) = u(0⁻),
  /// every input map healthy. (The controller's own memory is the controller's: build a new one.)
  void Reset();

  /// The applied input of control channel c is g·u_c + o (a fault's affine map, as the simulator's
  /// actuator bank applies it); the estimator is fed it once a detection names c (1, 0: healthy).
  void SetInputMap(Index c, double gain, double offset);

  void Reconfigure(double t);
  /// false when x̂ is not finite (estimate() is then the offending vector); the caller ends the run.
  bool Estimate(const Eigen::Ref<const Vector>& measurement, const Eigen::Ref<const Vector>& model_state);
  /// u(t_k), owned by the controller (valid until the next Control).
  const Vector& Control(const Eigen::Ref<const Matrix>& reference_preview,
                        const Eigen::Ref<const Vector>& measured_disturbance);
  void Accept() { u_prev_ = *u_; }

  const Vector& input() const { return *u_; }               ///< u(t_k) after Control
  const Vector& previous_input() const { return u_prev_; }  ///< u(t_{k−1}) (before Accept)
  const Vector& controller_measurement() const { return ymc_; }
  const control::StepInfo& last_step() const { return controller_.last_step(); }
  double step_us() const { return step_us_; }  ///< the wall time of the last Controller::Step [µs]
  /// The estimator now (the run's, or the last detection's); null without one.
  const estimation::StateEstimator* estimator() const { return estimator_; }
  const Vector& estimate() const { return estimator_->estimate(); }  ///< x̂(k|k) (with an estimator)

 private:
  control::Controller& controller_;
  estimation::StateEstimator* const initial_estimator_;
  estimation::StateEstimator* estimator_;
  const FaultPlan& faults_;
  const Vector initial_input_;
  Vector u_prev_, ymc_, u_est_, gain_, offset_;
  std::vector<bool> known_input_, reconstructed_;
  std::size_t next_detection_ = 0;
  const Vector* u_ = nullptr;
  double step_us_ = 0.0;
};

}  // namespace uavmpc::sim
