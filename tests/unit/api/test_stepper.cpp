// The stepping API (lib/api/uavmpc/stepper.hpp): its step is the simulator's per-sample path, so a
// caller that feeds it what `uavmpc run` measured gets `uavmpc run`'s inputs (to rounding: the same
// code on the same numbers); its own closed loop on the scenario's plant reproduces the run; bad
// calls are errors, never a crash.
#include <unsupported/Eigen/MatrixFunctions>

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <vector>

#include "allocation_counter.hpp"
#include "models/discretize.hpp"
#include "scenario/build.hpp"
#include "scenario/loader.hpp"
#include "sim/simulator.hpp"
#include "uavmpc/stepper.hpp"

namespace api_test {

namespace sim = uavmpc::sim;
namespace scenario = uavmpc::scenario;
using Eigen::MatrixXd;
using Eigen::VectorXd;

std::string Config(const std::string& name) { return std::string(UAVMPC_SOURCE_DIR) + "/configs/" + name + ".yaml"; }

/// `uavmpc run`'s closed loop in memory, with the measurement the controller saw (ym_<y>) and the
/// input applied to the plant (ua_<u>).
sim::SimulationResult Simulate(const scenario::Scenario& s) {
  auto setup = scenario::BuildRun(s);
  setup.names.measured_outputs = true;
  setup.names.applied_inputs = true;
  // Samples only: the exact ZOH then takes one step per sample, as the replay's state does (with
  // dense output it steps to the interior points too, the same states to rounding).
  setup.settings.dense_subdivisions = 1;
  return sim::Simulate(setup.plant, *setup.controller, setup.references, setup.disturbances, setup.measured,
                       setup.names, setup.settings);
}

/// Replays the run's measurements through the Stepper: max |u_stepper − u_run| over the run. The
/// caller's plant knows its own actuator faults (SetAppliedInputMap: a stuck surface's angle, a
/// held one's applied input at t_f) and, for a full-state controller without an estimator, its
/// state: propagated here from the run's inputs by the simulator's own exact ZOH (models::ZohCache)
/// of Stepper::Plant(), so that the replay sees the run's states to the bit.
double ReplayError(const std::string& name) {
  const auto s = scenario::LoadScenarioFile(Config(name));
  const auto run = Simulate(s);
  const auto& trace = run.trace;
  auto ctl = uavmpc::Stepper::FromFile(Config(name));
  const auto plan = scenario::BuildRun(s).settings.faults;
  const int ny = ctl.num_outputs(), nu = ctl.num_inputs();
  const auto p = ctl.Plant();
  const Eigen::Index m = p.B.cols();
  uavmpc::models::ZohCache zoh(uavmpc::models::ContinuousLti(p.A, p.B, p.C, p.D));
  VectorXd y(ny), x = p.initial_state, w(m);
  double worst = 0.0;
  for (Eigen::Index k = 0; k < trace.num_rows(); ++k) {
    const double t = trace.at(k, trace.column("t"));
    for (int o = 0; o < ny; ++o) y(o) = trace.at(k, trace.column("ym_" + ctl.output_names()[o]));
    for (const auto& f : plan.actuators) {
      if (t < f.time - 1e-9 || t > f.time + ctl.sample_period() - 1e-9) continue;  // the sample at t_f
      if (f.kind == sim::ActuatorFaultKind::kStuck) ctl.SetAppliedInputMap(f.channel, 0.0, f.value);
      if (f.kind == sim::ActuatorFaultKind::kHold)
        ctl.SetAppliedInputMap(f.channel, 0.0, trace.at(k, trace.column("ua_" + ctl.input_names()[f.channel])));
      if (f.kind == sim::ActuatorFaultKind::kFloat) ctl.SetAppliedInputMap(f.channel, 0.0, 0.0);
      if (f.kind == sim::ActuatorFaultKind::kEffectiveness) ctl.SetAppliedInputMap(f.channel, f.value, 0.0);
    }
    const VectorXd& u = ctl.Step(y, ctl.ReferencePreview(), ctl.MeasuredDisturbances(t),
                                 ctl.needs_plant_state() ? VectorXd(x.head(ctl.num_states())) : VectorXd());
    REQUIRE(ctl.last_step().index == k);
    for (int i = 0; i < nu; ++i)
      worst = std::max(worst, std::abs(u(i) - trace.at(k, trace.column("u_" + ctl.input_names()[i]))));
    for (int i = 0; i < nu; ++i) w(i) = trace.at(k, trace.column("u_" + ctl.input_names()[i]));
    w.tail(m - nu) = ctl.DisturbanceInputs(t);
    zoh.Advance(ctl.sample_period(), w, x);
  }
  return worst;
}

}  // namespace api_test

TEST_CASE("api: Stepper replays uavmpc run's inputs from its measurements", "[api]") {
  // DMC (Fig. 4, unconstrained and constrained), a measured disturbance fed forward, full-state
  // Laguerre with constraints, Kalman filters with sensor noise, and faults whose detections
  // reconfigure the controller and the estimator mid-run (a held aileron, a lost bank sensor).
  for (const char* name : {"paper_fig4", "paper_fig4_constrained", "paper_fig4_disturbance", "roll_rate_feedforward",
                           "laguerre_roll_angle_constrained", "trainer60_bank_lqr_kalman", "trainer60_bank_mpc",
                           "trainer60_bank_mpc_aileron_stuck", "trainer60_bank_mpc_phi_dropout",
                           "trainer60_spiral_mpc_kalman", "trainer60_bank_mpc_full_state", "trainer60_bank_lqr"}) {
    INFO(name);
    const double error = api_test::ReplayError(name);
    INFO("max |u_api - u_run| = " << error);
    CHECK(error == 0.0);  // the same code on the same numbers: the same bits
  }
}

TEST_CASE("api: a caller's own exact ZOH loop reproduces uavmpc run on paper_fig4 to 1e-12", "[api]") {
  using Eigen::MatrixXd;
  using Eigen::VectorXd;
  auto ctl = uavmpc::Stepper::FromFile(api_test::Config("paper_fig4"));
  const auto p = ctl.Plant();
  const double dt = ctl.sample_period();
  const Eigen::Index n = p.A.rows(), m = p.B.cols(), nu = p.num_control_inputs;
  MatrixXd M = MatrixXd::Zero(n + m, n + m);  // exp([A B; 0 0] Δt) = [Φ Γ; 0 I]
  M.topLeftCorner(n, n) = p.A * dt;
  M.topRightCorner(n, m) = p.B * dt;
  const MatrixXd E = M.exp();
  const MatrixXd Phi = E.topLeftCorner(n, n), Gamma = E.topRightCorner(n, m);
  VectorXd x = p.initial_state, w(m), y;
  w.head(nu) = p.initial_input;

  const auto run = api_test::Simulate(uavmpc::scenario::LoadScenarioFile(api_test::Config("paper_fig4")));
  REQUIRE(run.trace.num_rows() == ctl.num_samples());
  double worst_u = 0.0, worst_y = 0.0;
  for (long k = 0; k < ctl.num_samples(); ++k) {
    const double t = k * dt;
    w.tail(m - nu) = ctl.DisturbanceInputs(t);
    y = p.C * x + p.D * w;  // y(t_k): u(t_k⁻), d(t_k) (the simulator's measurement convention)
    const VectorXd& u = ctl.Step(y, ctl.ReferencePreview(), ctl.MeasuredDisturbances(t));
    worst_y = std::max(worst_y, std::abs(y(0) - run.trace.at(k, run.trace.column("y_p"))));
    worst_u = std::max(worst_u, std::abs(u(0) - run.trace.at(k, run.trace.column("u_delta_a"))));
    w.head(nu) = u;
    x = Phi * x + Gamma * w;
  }
  CHECK(worst_y <= 1e-12);
  CHECK(worst_u <= 1e-12);
  // And the loop tracks: y(6 s) is at the 5 deg/s reference.
  CHECK(std::abs(y(0) - 5.0) < 0.01);
}

TEST_CASE("api: a fanned-out plant's channels, delayed by the caller, reproduce uavmpc run on Wood-Berry",
          "[api][transfer_matrix]") {
  // LinearPlant over the input channels: channel c carries command input_sources[c] delayed by
  // input_delays[c], here whole samples (1, 3, 7 min at Δt = 1 min), so the caller's exact ZOH sees
  // u_{s_c}(k − d_c) over sample k.
  using Eigen::MatrixXd;
  using Eigen::VectorXd;
  auto ctl = uavmpc::Stepper::FromFile(api_test::Config("wood_berry_dmc"));
  const auto p = ctl.Plant();
  REQUIRE(p.num_control_inputs == 3);
  REQUIRE(p.input_sources == std::vector<int>{0, 1, 0});
  REQUIRE(p.initial_input.size() == 2);
  const double dt = ctl.sample_period();
  const Eigen::Index n = p.A.rows(), m = p.B.cols();
  REQUIRE(m == 3);  // no disturbance inputs
  MatrixXd M = MatrixXd::Zero(n + m, n + m);
  M.topLeftCorner(n, n) = p.A * dt;
  M.topRightCorner(n, m) = p.B * dt;
  const MatrixXd E = M.exp();
  const MatrixXd Phi = E.topLeftCorner(n, n), Gamma = E.topRightCorner(n, m);
  VectorXd x = p.initial_state, w = VectorXd::Zero(m);
  std::vector<VectorXd> commands;
  const auto run = api_test::Simulate(uavmpc::scenario::LoadScenarioFile(api_test::Config("wood_berry_dmc")));
  double worst_u = 0.0, worst_y = 0.0;
  for (long k = 0; k < ctl.num_samples(); ++k) {
    const VectorXd y = p.C * x;  // strictly proper
    commands.push_back(ctl.Step(y, ctl.ReferencePreview(), ctl.MeasuredDisturbances(k * dt)));
    worst_y = std::max({worst_y, std::abs(y(0) - run.trace.at(k, run.trace.column("y_xd"))),
                        std::abs(y(1) - run.trace.at(k, run.trace.column("y_xb")))});
    worst_u = std::max({worst_u, std::abs(commands.back()(0) - run.trace.at(k, run.trace.column("u_reflux"))),
                        std::abs(commands.back()(1) - run.trace.at(k, run.trace.column("u_steam")))});
    for (Eigen::Index c = 0; c < m; ++c) {
      const long lag = k - std::lround(p.input_delays[static_cast<std::size_t>(c)] / dt);
      w(c) = lag >= 0 ? commands[static_cast<std::size_t>(lag)](p.input_sources[static_cast<std::size_t>(c)]) : 0.0;
    }
    x = Phi * x + Gamma * w;
  }
  CHECK(worst_y <= 1e-10);
  CHECK(worst_u <= 1e-10);
}
TEST_CASE("api: Stepper names, sizes, design report and reset", "[api]") {
  auto ctl = uavmpc::Stepper::FromFile(api_test::Config("paper_fig4"));
  CHECK(ctl.name() == "paper_fig4");
  CHECK(ctl.sample_period() == 0.1);
  CHECK(ctl.num_samples() == 61);
  CHECK(ctl.num_inputs() == 1);
  CHECK(ctl.num_outputs() == 1);
  CHECK(ctl.preview_length() == 50);
  CHECK(ctl.input_names() == std::vector<std::string>{"delta_a"});
  CHECK(ctl.output_names() == std::vector<std::string>{"p"});
  CHECK_FALSE(ctl.needs_plant_state());
  CHECK_FALSE(ctl.has_estimator());
  CHECK(ctl.ReferencePreview().cols() == 51);
  CHECK(ctl.ReferencePreview()(0, 0) == 5.0);
  CHECK(ctl.DesignReportJson().find("\"type\": \"dmc\"") != std::string::npos);
  CHECK(ctl.EffectiveScenarioYaml().find("prediction_horizon: 50") != std::string::npos);
  CHECK(uavmpc::Version().rfind("0.", 0) == 0);

  const Eigen::VectorXd y = Eigen::VectorXd::Zero(1);
  const double u0 = ctl.Step(y, ctl.ReferencePreview())(0);
  const double u1 = ctl.Step(y, ctl.ReferencePreview())(0);
  CHECK(ctl.next_index() == 2);
  CHECK(u1 != u0);  // the DMC's memory: the same measurement gives another input
  ctl.Reset();
  CHECK(ctl.next_index() == 0);
  CHECK(ctl.Step(y, ctl.ReferencePreview())(0) == u0);
  // A one-column preview is held over the horizon: the same input as the constant preview.
  ctl.Reset();
  CHECK(ctl.Step(y, Eigen::MatrixXd::Constant(1, 1, 5.0))(0) == u0);
  // Scenario overrides as --set.
  auto slow = uavmpc::Stepper::FromFile(api_test::Config("paper_fig4"), {"controller.move_weight=10"});
  CHECK(std::abs(slow.Step(y, slow.ReferencePreview())(0)) < std::abs(u0));
}

TEST_CASE("api: bad calls are uavmpc::Error, never a crash", "[api]") {
  using K = uavmpc::Error::Kind;
  auto kind_of = [](auto&& f) {
    try {
      f();
    } catch (const uavmpc::Error& e) {
      return e.kind();
    }
    FAIL("no uavmpc::Error");
    return K::kNumerical;
  };
  // A scenario error keeps its location and key.
  try {
    uavmpc::Stepper::FromYaml(
        "name: x\nplant: {transfer_function: {numerator: [1], denominator: [1, 1]}}\n"
        "controller: {type: dmc, model_horizon: -3}\n",
        "inline.yaml");
    FAIL("no error");
  } catch (const uavmpc::Error& e) {
    CHECK(e.kind() == K::kScenario);
    CHECK(std::string(e.what()).rfind("inline.yaml:", 0) == 0);
    CHECK_FALSE(e.location().empty());
  }
  CHECK(kind_of([] { uavmpc::Stepper::FromFile("/nonexistent/x.yaml"); }) == K::kScenario);
  CHECK(kind_of([] { uavmpc::Stepper::FromFile(api_test::Config("paper_fig4"), {"controller.nope=1"}); }) ==
        K::kScenario);
  CHECK(kind_of([] { uavmpc::Stepper::FromFile(api_test::Config("mission_route_l1")); }) == K::kScenario);

  auto ctl = uavmpc::Stepper::FromFile(api_test::Config("paper_fig4"));
  const Eigen::MatrixXd r = ctl.ReferencePreview();
  CHECK(kind_of([&] { ctl.Step(Eigen::VectorXd::Zero(2), r); }) == K::kInvalidArgument);
  CHECK(kind_of([&] { ctl.Step(Eigen::VectorXd::Zero(1), Eigen::MatrixXd::Zero(2, 51)); }) == K::kInvalidArgument);
  CHECK(kind_of([&] { ctl.Step(Eigen::VectorXd::Zero(1), Eigen::MatrixXd::Zero(1, 0)); }) == K::kInvalidArgument);
  CHECK(kind_of([&] { ctl.Step(Eigen::VectorXd::Constant(1, std::nan("")), r); }) == K::kInvalidArgument);
  Eigen::MatrixXd r_inf = r;
  r_inf(0, 7) = std::numeric_limits<double>::infinity();
  CHECK(kind_of([&] { ctl.Step(Eigen::VectorXd::Zero(1), r_inf); }) == K::kInvalidArgument);
  CHECK(kind_of([&] { ctl.Step(Eigen::VectorXd::Zero(1), r, Eigen::VectorXd::Zero(1)); }) == K::kInvalidArgument);
  CHECK(kind_of([&] { ctl.SetAppliedInputMap(3, 1.0, 0.0); }) == K::kInvalidArgument);
  CHECK(ctl.next_index() == 0);  // no bad call took a step
  // A full-state controller without an estimator needs x.
  auto lqr = uavmpc::Stepper::FromFile(api_test::Config("trainer60_bank_lqr"));
  REQUIRE(lqr.needs_plant_state());
  const Eigen::VectorXd y0 = Eigen::VectorXd::Zero(lqr.num_outputs());
  CHECK(kind_of([&] { lqr.Step(y0, lqr.ReferencePreview()); }) == K::kInvalidArgument);
  CHECK(lqr.Step(y0, lqr.ReferencePreview(), Eigen::VectorXd(), Eigen::VectorXd::Zero(lqr.num_states())).size() ==
        lqr.num_inputs());
}

TEST_CASE("api: Stepper::Step allocates nothing", "[api]") {
  // Constrained DMC, a Kalman filter with a QP MPC, and a held aileron's reconfiguration.
  for (const char* name : {"paper_fig4_constrained", "trainer60_bank_mpc", "trainer60_bank_mpc_aileron_stuck"}) {
    INFO(name);
    auto ctl = uavmpc::Stepper::FromFile(api_test::Config(name));
    const Eigen::VectorXd y = Eigen::VectorXd::Constant(ctl.num_outputs(), 0.1), none;
    Eigen::MatrixXd r = ctl.ReferencePreview();
    const Eigen::MatrixXd short_preview = r.leftCols(1);
    long allocations = 0;
    for (long k = 0; k < ctl.num_samples(); ++k) {
      uavmpc::testing::AllocationCounter counter;
      const Eigen::VectorXd& u = ctl.Step(y, k % 2 ? r : short_preview, none);
      allocations += counter.Stop();
      REQUIRE(u.allFinite());
    }
    CHECK(allocations == 0);
  }
}
