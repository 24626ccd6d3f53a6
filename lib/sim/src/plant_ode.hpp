#pragma once
/// The ODE that CVODE integrates (private to lib/sim): z = [x; a], the plant's nx states and the
/// actuator bank's na states,
///
///   ẋ = f(t, x, w_eff),   ȧ = the actuator rates (actuator_bank.hpp),
///
/// w_eff: the held input w (input_schedule.hpp) with every control channel that has an actuator
/// state replaced by it, and every position-limited one without a state clipped. Jacobian (n = nx + na), when the plant
/// gives ∂f/∂x and ∂f/∂w:
///
///   [ ∂f/∂x   g_{c(1)}∂f/∂w_{c(1)} … g_{c(na)}∂f/∂w_{c(na)} ]
///   [   0     diag(∂ȧ_i/∂a_i)              ]
///
/// c(i): the control channel of actuator state i, g_c its fault gain (1 when healthy, sim/fault.hpp);
/// otherwise CVODE's difference quotients.
#include "actuator_bank.hpp"
#include "ode/cvode_integrator.hpp"
#include "sim/plant.hpp"

namespace uavmpc::sim::detail {

class PlantOde final : public ode::OdeSystem {
 public:
  /// Both must outlive the ODE.
  PlantOde(const Plant& plant, const ActuatorBank& actuators)
      : plant_(plant),
        actuators_(actuators),
        nx_(plant.num_states()),
        w_(Vector::Zero(plant.num_inputs())),
        weff_(Vector::Zero(plant.num_inputs())),
        dfdw_(Matrix::Zero(plant.num_states(), plant.num_inputs())) {}

  int dimension() const override { return static_cast<int>(nx_ + actuators_.num_states()); }
  void Derivative(double t, const double* z, double* zdot) override {
    const Eigen::Map<const Vector> x(z, nx_);
    Eigen::Map<Vector> xdot(zdot, nx_);
    weff_ = w_;
    actuators_.Substitute(z + nx_, weff_);
    plant_.Derivative(t, x, weff_, xdot);
    actuators_.Rates(z + nx_, zdot + nx_);
  }
  bool has_jacobian() const override { return plant_.has_jacobian(); }
  void Jacobian(double t, const double* z, double* jacobian) override {
    const Index n = dimension();
    Eigen::Map<Matrix> J(jacobian, n, n);  // arrives zeroed
    const Eigen::Map<const Vector> x(z, nx_);
    weff_ = w_;
    actuators_.Substitute(z + nx_, weff_);
    dfdw_.setZero();
    plant_.Jacobian(t, x, weff_, J.topLeftCorner(nx_, nx_), dfdw_);
    for (Index i = 0; i < actuators_.num_states(); ++i) {
      // A faulty channel's applied input is g_c·a_i + o_c (sim/fault.hpp).
      J.block(0, nx_ + i, nx_, 1) = actuators_.fault_gain(actuators_.channel(i)) * dfdw_.col(actuators_.channel(i));
      J(nx_ + i, nx_ + i) = actuators_.RateJacobian(i);
    }
  }
  /// The held input w (nu + nd) on the current piece: set by the simulator before integrating it.
  Vector& input() { return w_; }

 private:
  const Plant& plant_;
  const ActuatorBank& actuators_;
  Index nx_;
  Vector w_, weff_;
  Matrix dfdw_;  ///< nx × (nu + nd)
};

}  // namespace uavmpc::sim::detail
