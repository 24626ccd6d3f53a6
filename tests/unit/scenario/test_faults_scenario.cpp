// The `faults:` block end to end (issue 13, item 4): the shipped failure configs built into the
// simulator's fault plan, and the closed loops they fly checked against the physics they claim —
// the jammed aileron holds its position while the reconfigured MPC leaves it alone and the rudder
// levels the wings; the Kalman filter on p and r keeps the bank angle after the AHRS drops out,
// while the same loop without the detection rolls the aircraft over.
#include <catch2/catch.hpp>
#include <cmath>
#include <string>
#include <vector>

#include "scenario/build.hpp"
#include "scenario/loader.hpp"
#include "sim/simulator.hpp"

using namespace uavmpc;

namespace faults_scenario_test {

struct Flown {
  scenario::RunSetup setup;
  sim::SimulationResult result;
  double at(double t, const std::string& column) const {
    const auto& tr = result.trace;
    const Index k = static_cast<Index>(std::lround(t / setup.settings.sample_period));
    return tr.at(k, tr.column(column));
  }
  /// ∫ |φ − φ_ref| dt from t0 on (rectangles at the samples).
  double BankIae(double t0) const {
    const auto& tr = result.trace;
    double sum = 0.0;
    for (Index k = 0; k < tr.num_rows(); ++k)
      if (tr.at(k, tr.column("t")) >= t0 - 1e-9)
        sum += std::abs(tr.at(k, tr.column("y_phi")) - tr.at(k, tr.column("r_phi"))) * setup.settings.sample_period;
    return sum;
  }
  /// max |a − b| over t ≥ t0.
  double MaxGap(const std::string& a, const std::string& b, double t0) const {
    const auto& tr = result.trace;
    double m = 0.0;
    for (Index k = 0; k < tr.num_rows(); ++k)
      if (tr.at(k, tr.column("t")) >= t0 - 1e-9)
        m = std::max(m, std::abs(tr.at(k, tr.column(a)) - tr.at(k, tr.column(b))));
    return m;
  }
};

Flown Fly(const std::string& config, const std::vector<std::string>& overrides = {}) {
  const auto s = scenario::LoadScenarioFile(std::string(UAVMPC_SOURCE_DIR) + "/configs/" + config, overrides);
  Flown f{scenario::BuildRun(s), {}};
  auto& r = f.setup;
  f.result = sim::Simulate(r.plant, *r.controller, r.references, r.disturbances, r.measured, r.names, r.settings);
  return f;
}
}  // namespace faults_scenario_test
using namespace faults_scenario_test;

TEST_CASE("Stuck aileron: the fault plan, the held surface, the MPC leaves it and the rudder levels the wings",
          "[scenario][faults]") {
  const auto told = Fly("trainer60_bank_mpc_aileron_stuck.yaml");
  const auto& plan = told.setup.settings.faults;
  REQUIRE(plan.actuators.size() == 1);
  CHECK(plan.actuators[0].kind == sim::ActuatorFaultKind::kHold);
  CHECK(plan.actuators[0].time == 3.0);
  REQUIRE(plan.detections.size() == 1);
  CHECK(plan.detections[0].time == Approx(3.1));
  CHECK(plan.detections[0].controller_variant == 0);
  CHECK(plan.detections[0].known_inputs == std::vector<Index>{0});
  REQUIRE_FALSE(told.result.health.diverged);
  // The fault column: healthy, failed, detected.
  CHECK(told.at(2.99, "fault_delta_a") == 0.0);
  CHECK(told.at(3.0, "fault_delta_a") == 1.0);
  CHECK(told.at(3.1, "fault_delta_a") == 2.0);
  // The surface stays where it was just before t_f (the command held over [2.99, 3)).
  const double jammed = told.at(2.99, "u_delta_a");
  for (double t : {3.0, 5.0, 9.0, 15.0}) CHECK(told.at(t, "ua_delta_a") == jammed);
  // After the reconfiguration the MPC no longer moves the aileron command.
  for (double t : {3.2, 6.0, 15.0}) CHECK(told.at(t, "u_delta_a") == told.at(3.09, "u_delta_a"));
  // The rudder takes the bank: wings level within 0.01 rad from 10 s on, the rudder holding the
  // jammed aileron's rolling moment (eq. 48's steady state: delta_r = +0.19 rad).
  CHECK(told.MaxGap("y_phi", "r_phi", 10.0) < 0.01);
  CHECK(told.at(15.0, "u_delta_r") == Approx(0.19).margin(0.05));
  // The filter fed the jammed position keeps the bank angle (0.002 rad); fed the command, it does not.
  const auto blind = Fly("trainer60_bank_mpc_aileron_stuck.yaml", {"faults.delta_a.detected=false"});
  CHECK(blind.setup.settings.faults.detections.empty());
  CHECK(told.MaxGap("xhat_phi", "x_phi", 3.0) < 0.005);
  CHECK(blind.MaxGap("xhat_phi", "x_phi", 3.0) > 3 * told.MaxGap("xhat_phi", "x_phi", 3.0));
  // Undetected, the aileron command winds up to its limit and the return to wings level is worse.
  CHECK(blind.at(6.0, "u_delta_a") == Approx(0.436).margin(1e-3));
  CHECK(told.BankIae(5.0) < 0.9 * blind.BankIae(5.0));
  // Both are far from the healthy aircraft's recovery.
  const auto healthy = Fly("trainer60_bank_mpc_aileron_stuck.yaml", {"faults.delta_a.time=100"});
  CHECK(healthy.BankIae(5.0) < 0.5 * told.BankIae(5.0));
}

TEST_CASE("Bank-angle sensor dropout: the Kalman filter on p and r keeps the bank, undetected the aircraft rolls over",
          "[scenario][faults]") {
  const auto told = Fly("trainer60_bank_mpc_phi_dropout.yaml");
  const auto& plan = told.setup.settings.faults;
  REQUIRE(plan.sensors.size() == 1);
  CHECK(plan.sensors[0].kind == sim::SensorFaultKind::kDropout);
  REQUIRE(plan.detections.size() == 1);
  REQUIRE(plan.detections[0].estimator != nullptr);
  const auto reduced = std::dynamic_pointer_cast<estimation::KalmanFilter>(plan.detections[0].estimator);
  REQUIRE(reduced != nullptr);
  CHECK(reduced->settings().measured == std::vector<int>{1, 2});  // r and p
  CHECK(plan.detections[0].reconstructed_outputs == std::vector<Index>{0});
  // The sensor reads 0 from t_f; the estimate stays on the true bank angle within 0.005 rad.
  CHECK(told.at(2.99, "ym_phi") != 0.0);
  CHECK(told.at(3.0, "ym_phi") == 0.0);
  CHECK(told.at(9.0, "ym_phi") == 0.0);
  CHECK(told.MaxGap("xhat_phi", "x_phi", 3.0) < 0.005);
  CHECK(told.MaxGap("y_phi", "r_phi", 6.0) < 0.01);
  // Undetected: the MPC and the filter believe the dead reading and the bank runs away.
  const auto blind = Fly("trainer60_bank_mpc_phi_dropout.yaml", {"faults.phi.detected=false"});
  CHECK(blind.at(7.0, "y_phi") > 2.0);
  CHECK(blind.BankIae(5.0) > 50 * told.BankIae(5.0));
}
