#pragma once
// A sim::Plant with its input held, as an ode::OdeSystem, for the mission tests (the simulator's own
// adapter is not needed to check the plant's equations).
#include <utility>

#include "ode/cvode_integrator.hpp"
#include "sim/plant.hpp"

namespace mission_test {

class HeldInputOde : public uavmpc::ode::OdeSystem {
 public:
  HeldInputOde(const uavmpc::sim::Plant& plant, uavmpc::Vector w) : plant_(plant), w_(std::move(w)) {}
  int dimension() const override { return static_cast<int>(plant_.num_states()); }
  void Derivative(double t, const double* x, double* xdot) override {
    const auto n = plant_.num_states();
    plant_.Derivative(t, Eigen::Map<const uavmpc::Vector>(x, n), w_, Eigen::Map<uavmpc::Vector>(xdot, n));
  }
  bool has_jacobian() const override { return plant_.has_jacobian(); }
  void Jacobian(double t, const double* x, double* jacobian) override {
    const auto n = plant_.num_states();
    uavmpc::Matrix dfdw = uavmpc::Matrix::Zero(n, plant_.num_inputs());
    Eigen::Map<uavmpc::Matrix> dfdx(jacobian, n, n);
    plant_.Jacobian(t, Eigen::Map<const uavmpc::Vector>(x, n), w_, dfdx, dfdw);
  }
  uavmpc::Vector& input() { return w_; }

 private:
  const uavmpc::sim::Plant& plant_;
  uavmpc::Vector w_;
};

}  // namespace mission_test
