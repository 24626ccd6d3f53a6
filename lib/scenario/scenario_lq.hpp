#pragma once
/// Scenario structs of the LQ controllers (`lqr`, `rhlq`), the PID autopilot (`pid`) and the
/// top-level state estimator (`estimator:`). Included by scenario.hpp; see README "Scenario
/// reference" for every key, its unit and default.
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "core/types.hpp"

namespace uavmpc::scenario {

/// controller.type lqr | rhlq.
struct LqSpec {
  std::string design = "discrete";           ///< lqr: discrete (DARE on the ZOH model) | continuous (CARE)
  std::vector<std::string> tracked_outputs;  ///< default: every output
  bool integral_action = true;
  bool reference_feedforward = true;
  Matrix state_weight;                            ///< n×n on the plant states (empty: none)
  std::map<std::string, double> output_weight;    ///< per output, Q_x += Cᵀ diag C (default 1)
  std::map<std::string, double> integral_weight;  ///< per tracked output (default 1)
  std::map<std::string, double> input_weight;     ///< R = diag, per input (default 1)
  std::map<std::string, double> u_min, u_max;     ///< per input (default ∓inf)
  // rhlq only
  double horizon = 0.0;           ///< T_p [s]
  std::string mode = "receding";  ///< receding | finite_horizon
  Matrix terminal_weight;         ///< S (na×na; empty: 0)
};

/// One PID loop: u = kp e + ki ∫e − kd d/dt(y) filtered by 1/(tf s + 1).
struct PidLoopSpec {
  bool enabled = false;
  std::string output;  ///< the measured output
  std::string input;   ///< the input it drives (inner loop, yaw damper)
  double kp = 0.0, ki = 0.0, kd = 0.0, tf = 0.0;
  double washout = 0.0;                                    ///< yaw damper: washout time constant τ_w [s] (0: none)
  double limit = std::numeric_limits<double>::infinity();  ///< |output of the loop| (outer: the rate command)
};

/// controller.type pid: bank-angle (outer) → roll-rate (inner) → aileron, optional yaw damper.
struct PidSpec {
  PidLoopSpec outer, inner, yaw_damper;
  std::map<std::string, double> u_min, u_max;  ///< per input
  std::string anti_windup = "clamping";        ///< clamping | back_calculation | none
  double tracking_time = 0.0;                  ///< back-calculation T_t [s] (0: sqrt(Ti·Td) or Ti)
  std::string discretisation = "tustin";       ///< tustin | backward_euler
};

/// Top-level `estimator:` (type kalman) for the ZOH-discretised plant model.
struct EstimatorSpec {
  bool enabled = false;
  std::string type = "kalman";
  std::string mode = "steady_state";  ///< steady_state | time_varying
  std::vector<std::string> measured;  ///< plant outputs the filter uses (default: all)
  Matrix process_noise;               ///< W (n×n), continuous intensity [state unit²/s]
  Matrix measurement_noise;           ///< V (p×p), variance of each sample [output unit²]
  bool output_disturbance = false;
  std::map<std::string, double> disturbance_noise;  ///< per measured output, variance per sample of the random walk
  Vector initial_estimate;                          ///< x̂(0|−1) (n; default 0)
  Matrix initial_covariance;                        ///< P(0|−1) (empty: the steady-state prior covariance)
};

}  // namespace uavmpc::scenario
