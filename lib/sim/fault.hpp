#pragma once
/// Faults injected into a run from a time t_f (issue 13, item 4; docs/robustness.md, "Faults").
///
/// Actuator fault on control channel c (after the position limit, the rate limit and the servo lag
/// of sim/mission.hpp: it acts on the surface, not on the servo's command):
///   kStuck          a_c(t) = v                 (jammed at a given position v)
///   kHold           a_c(t) = a_c(t_f⁻)         (jammed where it was when the fault struck)
///   kFloat          a_c(t) = 0                 (floating: the surface trails at its hinge-moment-free
///                                               position, in the deviation variables the trim, so
///                                               the channel carries no control moment)
///   kEffectiveness  a_c(t) = k · a_c,servo(t)  (loss of effectiveness, 0 ≤ k ≤ 1: part of the surface
///                                               lost, a damaged linkage)
/// Each is an affine map a_c ← g_c·a_c + o_c of the applied input: the simulator applies it in the
/// ODE's right-hand side, at the measurement and in the dense record, and splits the integration at
/// t_f, so a fault between two samples acts from t_f exactly.
///
/// Sensor fault on output o (after the sensor model's noise, bias and quantisation), at every sample
/// t_k ≥ t_f:
///   kDropout  y_m,o = v                 (the signal is lost; the reading v, 0 by default)
///   kFreeze   y_m,o = y_m,o(t_{k_f−1})   (stuck at the last reading before t_f)
///   kBias     y_m,o = y_m,o + b         (a jump by b)
///
/// Detection (FaultDetection): a fault the controller is told of is detected at the first sample at
/// or after t_f + the detection delay; from then on the simulator runs the reconfigured loop:
///   actuator  the controller switches to its variant designed with the channel's effectiveness g_c
///             (control::Controller::Reconfigure), and the estimator is fed the applied input
///             g_c·u_c + o_c instead of the command;
///   sensor    the estimator switches to a filter on the remaining sensors (state and covariance
///             handed over), and the controller receives ŷ_o = C_o x̂(k|k) + D_o u(k−1) for the lost
///             output instead of the faulty reading.
/// An undetected fault changes the plant or the readings only.
#include <memory>
#include <vector>

#include "core/types.hpp"
#include "estimation/state_estimator.hpp"

namespace uavmpc::sim {

enum class ActuatorFaultKind { kStuck, kHold, kFloat, kEffectiveness };
enum class SensorFaultKind { kDropout, kFreeze, kBias };

struct ActuatorFault {
  Index channel = 0;  ///< control input c
  ActuatorFaultKind kind = ActuatorFaultKind::kStuck;
  double time = 0.0;   ///< t_f [s]
  double value = 0.0;  ///< kStuck: v [input unit]; kEffectiveness: k ∈ [0, 1]; otherwise unused
  /// The effectiveness g_c the reconfigured controller designs with: k for kEffectiveness, 0 otherwise.
  double effectiveness() const { return kind == ActuatorFaultKind::kEffectiveness ? value : 0.0; }
};

struct SensorFault {
  Index output = 0;  ///< output o
  SensorFaultKind kind = SensorFaultKind::kDropout;
  double time = 0.0;   ///< t_f [s]
  double value = 0.0;  ///< kDropout: the reading v; kBias: b [output unit]; kFreeze: unused
};

/// One reconfiguration of the loop, at the first sample t_k ≥ time (the faults it answers are
/// detected: they struck at or before it). Detections are cumulative: each one's objects are
/// designed for every fault detected up to it.
struct FaultDetection {
  double time = 0.0;  ///< t_f + detection delay [s]
  /// ≥ 0: control::Controller::Reconfigure(index) is called (an actuator fault); −1: none.
  int controller_variant = -1;
  /// The estimator from this detection on (same states, fewer measured outputs), or nullptr: keep.
  std::shared_ptr<estimation::StateEstimator> estimator;
  /// Control channels whose applied input (g_c·u_c + o_c) the estimator is fed from now on.
  std::vector<Index> known_inputs;
  /// Outputs the controller receives as ŷ_o = C_o x̂ + D_o u(k−1) from now on (a lost sensor).
  std::vector<Index> reconstructed_outputs;
};

struct FaultPlan {
  std::vector<ActuatorFault> actuators;
  std::vector<SensorFault> sensors;
  std::vector<FaultDetection> detections;  ///< by increasing time
  /// For reconstructed outputs: the design model's C (ny × n) and D (ny × nu, the control columns).
  Matrix output_C, output_D;
  bool empty() const { return actuators.empty() && sensors.empty(); }
};

}  // namespace uavmpc::sim
