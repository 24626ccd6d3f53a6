#pragma once
/// Realistic-mission pieces of the closed loop (issue 5): actuator models between the controller
/// and the plant, sensor models between the plant and the controller, and a seeded Gaussian source.
///
/// Actuator (per control input c, command u_c held over each sample, after any dead time):
///   ū = clip(u_c, min, max)                                  position saturation
///   no lag, no rate limit:   applied a = ū                    (no state)
///   rate limit R only:       ȧ = R·sign(ū − a) until a = ū, then ȧ = 0      (a state)
///   servo lag τ (and R):     ȧ = clip((ū − a)/τ, −R, R)                     (a state)
/// The actuator states are states of the plant ODE integrated by CVODE. The right-hand side is
/// nonlinear only through the clip; because ū is constant between switching instants and |ū − a|
/// decreases monotonically, the rate-limited phase comes first and ends at the known instant
///   t* = t0 + (|ū − a0| − Rτ)/R   (τ = 0: t* = t0 + |ū − a0|/R),
/// so the simulator stops the integrator there and each piece is linear (ȧ = ±R, then (ū − a)/τ):
/// rate and position limits hold on the continuous applied input, not only at the samples.
/// The one-sample computation delay (u computed at t_k applied at t_{k+1}) is an extra dead time of
/// Δt on the input (sim::PlantModel::input_delays), added by the scenario builder.
///
/// Sensor (per output o): y_m = q·round((y + b + σ n)/q) with n ~ N(0, 1) drawn once per sample
/// (q = 0: no quantisation). The controller sees y_m; the trace shows y and y_m.
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "signals/gaussian.hpp"

namespace uavmpc::sim {

struct ActuatorModel {
  double min = -std::numeric_limits<double>::infinity();  ///< position limits [input unit]
  double max = std::numeric_limits<double>::infinity();
  double rate_max = std::numeric_limits<double>::infinity();  ///< |ȧ| ≤ R [input unit/s]
  double time_constant = 0.0;                                 ///< servo lag τ [s] (0: none)
  bool has_state() const { return time_constant > 0.0 || std::isfinite(rate_max); }
};

struct SensorModel {
  double noise_std = 0.0;     ///< σ [output unit]
  double bias = 0.0;          ///< b [output unit]
  double quantization = 0.0;  ///< q > 0 [output unit] (0: none)
};

using signals::GaussianSource;

}  // namespace uavmpc::sim
