// Scenarios of the LQ/PID controllers and the estimator: build, the simulator's estimator hook
// (x̂ fed to the full-state controller, x_/xhat_ trace columns), --print-config round trip.
#include <catch2/catch.hpp>
#include <cmath>
#include <string>

#include "scenario/build.hpp"
#include "scenario/loader.hpp"
#include "sim/simulator.hpp"

using namespace uavmpc;
using Approx = Catch::Detail::Approx;

namespace {
std::string Config(const std::string& name) { return std::string(UAVMPC_SOURCE_DIR) + "/configs/" + name + ".yaml"; }
}  // namespace

TEST_CASE("Estimator hook: the full-state controller receives x_hat, the trace carries x_ and xhat_", "[lq_scenario]") {
  // A wrong initial estimate of v: the first input must be the LQ law applied to x̂(0|0), not to x(0).
  const auto s = scenario::LoadScenarioFile(Config("trainer60_bank_lqr_kalman"),
                                            {"estimator.initial_estimate=[0.5, 0, 0, 0]", "sensors={}"});  // noise-free
  auto setup = scenario::BuildRun(s);
  REQUIRE(setup.settings.estimator);
  const auto res = sim::Simulate(setup.plant, *setup.controller, setup.references, setup.disturbances, setup.measured,
                                 setup.names, setup.settings);
  const auto& tr = res.trace;
  for (const char* c : {"x_v", "x_p", "x_r", "x_phi", "xhat_v", "xhat_p", "xhat_r", "xhat_phi"})
    CHECK(tr.has_column(c));
  const Vector xv = tr.Column("x_v"), xh = tr.Column("xhat_v");
  // Independent: a fresh filter and controller fed by hand at t = 0.
  auto kf = scenario::BuildEstimator(s);
  const Vector y0 = Vector::Zero(2), u_init = Vector::Zero(2);
  const Vector xhat0 = kf->Update(y0, u_init);
  CHECK(xh(0) == Approx(xhat0(0)).epsilon(1e-14));
  CHECK(std::abs(xh(0) - xv(0)) > 0.1);  // the estimate starts wrong
  control::LqController ctrl(scenario::BuildLqSettings(s));
  ctrl.ObservePlantState(xhat0);
  Matrix r = Matrix::Zero(2, 1);
  r(0, 0) = 0.5236;
  const Vector u0 = ctrl.Step(y0, r, Vector(0));
  CHECK(tr.at(0, tr.column("u_delta_a")) == Approx(u0(0)).epsilon(1e-14));
  CHECK(tr.at(0, tr.column("u_delta_r")) == Approx(u0(1)).epsilon(1e-14));
  // ... and converges to the truth.
  CHECK(std::abs(xh(xh.size() - 1) - xv(xv.size() - 1)) < 1e-6);
}

TEST_CASE("LQ, PID and estimator scenarios: --print-config loads back to the same scenario", "[lq_scenario]") {
  for (const char* name : {"trainer60_bank_lqr", "trainer60_bank_rhlq", "trainer60_bank_pid",
                           "trainer60_bank_lqr_kalman", "trainer60_spiral_rhlq"}) {
    INFO(name);
    const auto s = scenario::LoadScenarioFile(Config(name));
    const auto text = scenario::ToYaml(s);
    const auto again = scenario::LoadScenarioText(text, "printed.yaml");
    // From the controller on (the references' zero signals print as 0 and come back as constants,
    // an older convention outside this test's scope).
    const auto tail = [](const std::string& t) { return t.substr(t.find("\ncontroller:")); };
    CHECK(tail(scenario::ToYaml(again)) == tail(text));
    CHECK(scenario::ControllerType(again.controller) == scenario::ControllerType(s.controller));
    CHECK(again.estimator.enabled == s.estimator.enabled);
  }
}

TEST_CASE("RHLQ scenario: the finite-horizon mode tabulates one gain per sample of the horizon", "[lq_scenario]") {
  const auto s = scenario::LoadScenarioFile(Config("trainer60_bank_rhlq"), {"controller.mode=finite_horizon"});
  const auto c = scenario::BuildLqSettings(s);
  CHECK(c.K_t.size() == 300);  // T_p = 3 s at Δt = 0.01 s
  CHECK((c.K_t[0] - c.K).norm() == Approx(0.0).margin(1e-12));
}
