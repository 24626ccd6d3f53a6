#pragma once
/// Classical roll/bank autopilot (the kind of baseline the paper's reference [9] designs):
/// a bank-angle outer loop commanding roll rate, a roll-rate inner loop on the aileron, and an
/// optional yaw damper on the rudder. Each PID term (e = setpoint − y, derivative on the
/// measurement so that set-point steps give no kick):
///   C(s) = kp + ki/s − kd s/(tf s + 1) · (y only)
/// discretised at Δt either by Tustin (s ← (2/Δt)(z − 1)/(z + 1)) or backward Euler (s ← (z − 1)/(zΔt)):
///   Tustin:    I_k = I_{k−1} + ki Δt/2 (e_k + e_{k−1}),   D_k = ((2tf − Δt) D_{k−1} − 2kd (y_k − y_{k−1}))/(2tf + Δt)
///   backward:  I_k = I_{k−1} + ki Δt e_k,                D_k = (tf D_{k−1} − kd (y_k − y_{k−1}))/(tf + Δt)
///   v_k = kp e_k + I_k + D_k,  u_k = sat(v_k)
/// Anti-windup when the loop's output is limited (outer: ±limit on the rate command; inner and yaw
/// damper: the input limits): clamping (conditional integration: the integral update is undone when
/// v is saturated and e pushes further) or back-calculation (I_k += (Δt/T_t)(u_k − v_k)).
/// Yaw damper: δr = kp · w, w = washout τ_w s/(τ_w s + 1) applied to −r (same discretisation;
/// τ_w = 0: w = −r). Inputs no loop drives stay at the initial input.
#include <vector>

#include "control/controller.hpp"

namespace uavmpc::control {

enum class PidDiscretisation { kTustin, kBackwardEuler };
enum class AntiWindup { kNone, kClamping, kBackCalculation };

struct PidLoop {
  bool enabled = false;
  int output = -1;  ///< measured output index
  int input = -1;   ///< driven input index (inner loop, yaw damper)
  double kp = 0.0, ki = 0.0, kd = 0.0, tf = 0.0, washout = 0.0;
  double limit = 0.0;  ///< outer loop: |rate command| limit (inf: none)
};

struct PidSettings {
  double sample_period = 0.01;
  int num_inputs = 0, num_outputs = 0;
  PidLoop outer, inner, yaw_damper;
  Vector u_min, u_max;  ///< per input (empty: none)
  AntiWindup anti_windup = AntiWindup::kClamping;
  double tracking_time = 0.0;  ///< T_t [s]; 0: |kp/ki| of the loop (Δt if either is 0)
  PidDiscretisation discretisation = PidDiscretisation::kTustin;
  Vector initial_input;
};

class PidController final : public Controller {
 public:
  explicit PidController(PidSettings settings);
  double sample_period() const override { return s_.sample_period; }
  Index num_inputs() const override { return s_.num_inputs; }
  Index num_outputs() const override { return s_.num_outputs; }
  int preview_length() const override { return 0; }
  const Vector& Step(const Eigen::Ref<const Vector>& measurement, const Eigen::Ref<const Matrix>& reference_preview,
                     const Eigen::Ref<const Vector>& measured_disturbance) override;
  const StepInfo& last_step() const override { return info_; }
  /// The unsaturated law as a discrete LTI system (exact: obtained column by column from the
  /// step map, which is linear when no limit is active).
  std::optional<LinearControllerModel> Linearize() const override;
  const PidSettings& settings() const { return s_; }
  static constexpr int kStates = 10;  ///< [I, D, y_prev, e_prev] outer and inner, [w, y_prev] yaw

 private:
  /// ξ⁺, u from ξ, y, r; saturate = false ignores every limit (linear map + constant); init: the first
  /// sample (the previous y and e are taken equal to the current ones).
  void Map(const Vector& xi, const Eigen::Ref<const Vector>& y, const Eigen::Ref<const Vector>& r, bool saturate,
           bool init, Vector& xi_next, Vector& u) const;
  PidSettings s_;
  Vector xi_, xi_next_, u_;
  bool first_ = true;
  StepInfo info_;
};

}  // namespace uavmpc::control
