#pragma once
/// The columns of a simulation trace (sim/trace.hpp): their names and offsets, computed in one
/// place (TraceLayout's constructor) and used by both the simulator and TraceColumns().
///
///   t | r_<y> | y_<y> | u_<u> | du_<u> | d_<d> | qp_status qp_iterations qp_active
///     | ym_<y> (names.measured_outputs) | ua_<u> (names.applied_inputs)
///     | yhat_<y> (names.model_predictions: the controller's ŷ(k|k−1))
///     | target_<y> (names.targets: the steady-state target the controller tracked at t_k)
///     | x_<s> xhat_<s> (with an estimator) | the plant's recorded names | each hook's columns
///
/// with ny outputs y, nu control inputs u, nd disturbance inputs d and ns estimated states s.
/// u is the command held over [t_k, t_{k+1}), du = u(t_k) − u(t_{k−1}), ua the input applied at
/// t_k⁺ (after the dead times and saturation, the actuator state a(t_k) where there is one, and an
/// actuator fault), ym the sensor's reading (what the controller sees, unless a detected sensor
/// fault has it receive the estimate instead: sim/fault.hpp), x the plant model's true states and
/// xhat the estimate x̂(k|k).
#include <string>
#include <vector>

#include "core/types.hpp"

namespace uavmpc::sim {

struct SignalNames {
  std::vector<std::string> outputs, inputs, disturbances;
  bool applied_inputs = false;    ///< add ua_<u> columns (the applied input, after the actuator)
  bool measured_outputs = false;  ///< add ym_<y> columns (the measurement the controller sees)
  /// add yhat_<y> columns: the controller's model prediction ŷ(k|k−1) of y(k), before its
  /// correction (Controller::model_prediction; the legacy cmpc's `ym`)
  bool model_predictions = false;
  /// add target_<y> columns: the steady-state target of the two-layer structure for r(t_k)
  /// (Controller::setpoint_target)
  bool targets = false;
};

struct TraceLayout {
  /// recorded: Plant::recorded_names(); hooks: each SampleHook's columns().
  TraceLayout(const SignalNames& names, const std::vector<std::string>& estimated_states,
              const std::vector<std::string>& recorded = {}, const std::vector<std::vector<std::string>>& hooks = {});

  std::vector<std::string> columns;  ///< every column name, in order
  /// First column of each block (a block of n columns occupies [offset, offset + n)). Optional
  /// blocks that are absent have offset −1.
  Index t = 0, r = 0, y = 0, u = 0, du = 0, d = 0, qp_status = 0, qp_iterations = 0, qp_active = 0;
  Index ym = -1, ua = -1, yhat = -1, target = -1, x = -1, xhat = -1;
  Index recorded = 0;        ///< the plant's recorded signals
  std::vector<Index> hooks;  ///< one per hook
};

}  // namespace uavmpc::sim
