#pragma once
// A small closed loop for the path MPC tests and benchmark: the Trainer-60 lateral model (eq. 48,
// x_l = [v, p, r, φ], u = [δa, δr]) coupled with the exact coordinated-turn kinematics
//   ṅ = V cos ψ,  ė = V sin ψ,  ψ̇ = (g/V) tan φ
// as one ODE integrated by CVODE (BDF, analytic Jacobian not provided), the input held over each
// sample (zero-order hold, the integrator restarted at every sample).
#include <chrono>
#include <cmath>
#include <vector>

#include "control/path/path_mpc_controller.hpp"
#include "guidance/keep_out.hpp"
#include "models/continuous_lti.hpp"
#include "ode/cvode_integrator.hpp"

namespace uavmpc::test_path {

inline models::ContinuousLti Trainer60Lateral() {
  Matrix A(4, 4), B(4, 2);
  A << -0.7724, 0, -18.9671, 9.0867, 1.9247, -19.9149, 7.7565, 0, 69.1314, -23.8689, -2.5966, 0, 0, 1, 0, 0;
  B << 0, 2.2582, -23.8289, 1.5015, -11.7532, -15.2855, 0, 0;
  Matrix C = Matrix::Zero(1, 4);
  C(0, 3) = 1.0;
  return models::ContinuousLti(A, B, C, Matrix::Zero(1, 2));
}

class LateralFlight final : public ode::OdeSystem {
 public:
  LateralFlight(models::ContinuousLti lateral, double airspeed, double gravity = guidance::kStandardGravity)
      : lat_(std::move(lateral)), V_(airspeed), g_(gravity), u_(Vector::Zero(lat_.num_inputs())) {}
  int dimension() const override { return static_cast<int>(lat_.num_states()) + 3; }
  void set_input(const Vector& u) { u_ = u; }
  void Derivative(double, const double* x, double* xdot) override {
    const int nl = static_cast<int>(lat_.num_states());
    for (int i = 0; i < nl; ++i) {
      double v = 0.0;
      for (int j = 0; j < nl; ++j) v += lat_.A()(i, j) * x[j];
      for (int j = 0; j < u_.size(); ++j) v += lat_.B()(i, j) * u_(j);
      xdot[i] = v;
    }
    const double psi = x[nl + 2], phi = x[bank_state];
    xdot[nl] = V_ * std::cos(psi);
    xdot[nl + 1] = V_ * std::sin(psi);
    xdot[nl + 2] = g_ / V_ * std::tan(phi);
  }
  int bank_state = 3;

 private:
  models::ContinuousLti lat_;
  double V_, g_;
  Vector u_;
};

struct FlightLog {
  std::vector<double> t, cross_track, bank, roll_rate, north, east;
  std::vector<Vector> inputs;
  std::vector<Vector> states;             // [x_l; n; e; ψ] at every sample
  std::vector<double> separation;         // min over regions and intruders of distance − radius (no margin)
  std::vector<double> region_distance;    // per sample: min over static regions of the distance to the region
  std::vector<double> intruder_distance;  // per sample: min over intruders of the distance between centres
  int fallbacks = 0;
  double step_seconds = 0.0;  // wall time inside Step()
  int max_iterations = 0;
};

/// Flies `duration` seconds from x0 = [x_l; n; e; ψ] (φ and p at the given indices of x_l).
inline FlightLog Fly(control::PathMpcController& mpc, const models::ContinuousLti& lateral, double airspeed,
                     const Vector& x0, double duration, const std::vector<guidance::KeepOutRegion>& regions = {},
                     const std::vector<guidance::Intruder>& intruders = {}, int bank_state = 3,
                     int roll_rate_state = 1) {
  LateralFlight plant(lateral, airspeed);
  plant.bank_state = bank_state;
  ode::IntegratorSettings is;
  is.relative_tolerance = 1e-8;
  is.absolute_tolerance = 1e-10;
  ode::CvodeIntegrator cvode(plant, is);
  const double dt = mpc.sample_period();
  const int steps = static_cast<int>(std::lround(duration / dt));
  Vector x = x0;
  const Vector y = Vector::Zero(mpc.num_outputs());
  const Matrix r = Matrix::Zero(mpc.num_outputs(), 1);
  const Vector dist(0);
  FlightLog log;
  const int nl = static_cast<int>(lateral.num_states());
  for (int k = 0; k <= steps; ++k) {
    const double t = k * dt;
    mpc.ObservePlantState(x);
    const auto start = std::chrono::steady_clock::now();
    const Vector u = mpc.Step(y, r, dist);
    log.step_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    log.t.push_back(t);
    log.cross_track.push_back(mpc.cross_track());
    log.bank.push_back(x(bank_state));
    log.roll_rate.push_back(x(roll_rate_state));
    log.north.push_back(x(nl));
    log.east.push_back(x(nl + 1));
    log.inputs.push_back(u);
    log.states.push_back(x);
    const guidance::Vec2 p(x(nl), x(nl + 1));
    double rd = 1e300, id = 1e300;
    for (const auto& reg : regions) rd = std::min(rd, reg.SignedDistance(p) + reg.margin());
    for (const auto& intr : intruders) id = std::min(id, (intr.PositionAt(t) - p).norm());
    log.region_distance.push_back(rd);
    log.intruder_distance.push_back(id);
    if (mpc.last_step().fallback) ++log.fallbacks;
#ifdef PATH_FLIGHT_DEBUG
    if (mpc.last_step().iterations > 40 || mpc.last_step().fallback)
      std::printf("t %.2f it %d st %d active %d slack %.3g ey %.2f side %d\n", t, mpc.last_step().iterations,
                  (int)mpc.last_step().status, mpc.last_step().active, mpc.last_step().slack, mpc.cross_track(),
                  regions.size() + intruders.size() ? (int)mpc.pass_side(0) : -1);
#endif
    log.max_iterations = std::max(log.max_iterations, mpc.last_step().iterations);
    if (k == steps) break;
    plant.set_input(u);
    cvode.Reset(t, x);
    x = cvode.AdvanceTo(t + dt);
  }
  return log;
}

/// The eq. 48 path MPC settings used by the tests: V = 19 m/s, Δt = 0.02 s, a 6 s horizon in
/// 9 blocks, bank ≤ 45°, roll rate ≤ 1.5 rad/s, surfaces ±25° at 3.5 rad/s.
inline control::PathMpcSettings Eq48Settings() {
  control::PathMpcSettings s;
  s.sample_period = 0.02;
  s.airspeed = 19.0;
  s.bank_state = 3;
  s.roll_rate_state = 1;
  s.sideslip_state = 0;
  s.design.prediction_horizon = 300;
  s.design.move_blocks = {1, 1, 2, 4, 8, 16, 32, 64, 172};
  s.u_min = Vector::Constant(2, -0.436);
  s.u_max = Vector::Constant(2, 0.436);
  s.rate_max = Vector::Constant(2, 3.5);
  s.max_bank = 45.0 * guidance::kPi / 180.0;
  s.max_roll_rate = 1.5;
  return s;
}

}  // namespace uavmpc::test_path
