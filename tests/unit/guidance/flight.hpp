#pragma once
// Test-only flight simulation for the guidance tests: a fixed-step classical Runge–Kutta (RK4)
// integrator written here (not CVODE), and the coordinated-turn point-mass aircraft with an
// optional first-order bank lag, flown by a guidance callback sampled at a fixed rate.
#include <functional>
#include <vector>

#include "guidance/kinematics.hpp"

namespace guidance_test {

using uavmpc::guidance::Vec2;

/// One classical RK4 step of x' = f(x).
template <typename State, typename F>
State Rk4Step(const State& x, double h, F&& f) {
  const State k1 = f(x);
  const State k2 = f(State(x + 0.5 * h * k1));
  const State k3 = f(State(x + 0.5 * h * k2));
  const State k4 = f(State(x + h * k3));
  return x + h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

/// State (n, e, ψ, φ) of the aircraft.
using AircraftState = Eigen::Vector4d;

struct Aircraft {
  double airspeed = 19.0;
  double bank_lag = 0.0;  ///< τ_φ [s] of φ̇ = (φ_cmd − φ)/τ_φ; 0: φ = φ_cmd (ideal bank)
  Vec2 wind = Vec2::Zero();
  double gravity = uavmpc::guidance::kStandardGravity;

  /// The state derivative under a held bank command.
  AircraftState Rates(const AircraftState& x, double bank_command) const {
    const double bank = bank_lag > 0.0 ? x(3) : bank_command;
    const Eigen::Vector3d k = uavmpc::guidance::CoordinatedTurnRates(x(2), airspeed, bank, wind, gravity);
    AircraftState dx;
    dx << k, bank_lag > 0.0 ? (bank_command - x(3)) / bank_lag : 0.0;
    return dx;
  }
  Vec2 GroundVelocity(const AircraftState& x) const { return uavmpc::guidance::GroundVelocity(x(2), airspeed, wind); }
};

struct Sample {
  double time;
  AircraftState state;
  double bank_command;
};

/// Flies the aircraft for `duration` seconds: every `dt` the guidance maps (time, state, ground
/// velocity) to a bank command, held over one RK4 step of length dt.
inline std::vector<Sample> Fly(const Aircraft& aircraft, AircraftState x, double duration, double dt,
                               const std::function<double(double, const AircraftState&, const Vec2&)>& guidance) {
  std::vector<Sample> samples;
  const int steps = static_cast<int>(duration / dt + 0.5);
  samples.reserve(steps + 1);
  for (int k = 0; k <= steps; ++k) {
    const double t = k * dt;
    const double command = guidance(t, x, aircraft.GroundVelocity(x));
    samples.push_back({t, x, command});
    x = Rk4Step(x, dt, [&](const AircraftState& s) { return aircraft.Rates(s, command); });
  }
  return samples;
}

}  // namespace guidance_test
