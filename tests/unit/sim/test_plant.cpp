// The plant seam (sim/plant.hpp): a nonlinear plant through Simulate against its closed form, with
// and without its Jacobian, recorded plant signals, sample hooks, and LtiPlant against PlantModel.
#include <catch2/catch.hpp>
#include <cmath>
#include <functional>

#include "control/controller.hpp"
#include "playback_controller.hpp"
#include "scenario/build.hpp"
#include "scenario/loader.hpp"
#include "sim/lti_plant.hpp"
#include "sim/simulator.hpp"

using namespace uavmpc;

namespace {
using test_support::Playback;

/// ẋ = (u + d)(1 + x²), y = x + d/2: with u and d constant over [t0, t1],
/// x(t1) = tan(atan x(t0) + (u + d)(t1 − t0)) (separation of variables).
/// ∂f/∂x = 2x(u + d), ∂f/∂u = ∂f/∂d = 1 + x². Records atan x and u + d.
class TanPlant final : public sim::Plant {
 public:
  explicit TanPlant(bool jacobian) : jacobian_(jacobian) {}
  Index num_states() const override { return 1; }
  Index num_control_inputs() const override { return 1; }
  Index num_disturbance_inputs() const override { return 1; }
  Index num_outputs() const override { return 1; }
  void Derivative(double, const Eigen::Ref<const Vector>& x, const Eigen::Ref<const Vector>& w,
                  Eigen::Ref<Vector> xdot) const override {
    xdot(0) = (w(0) + w(1)) * (1.0 + x(0) * x(0));
  }
  void Output(double, const Eigen::Ref<const Vector>& x, const Eigen::Ref<const Vector>& w,
              Eigen::Ref<Vector> y) const override {
    y(0) = x(0) + 0.5 * w(1);
  }
  bool has_jacobian() const override { return jacobian_; }
  void Jacobian(double, const Eigen::Ref<const Vector>& x, const Eigen::Ref<const Vector>& w, Eigen::Ref<Matrix> dfdx,
                Eigen::Ref<Matrix> dfdw) const override {
    dfdx(0, 0) = 2.0 * x(0) * (w(0) + w(1));
    dfdw(0, 0) = dfdw(0, 1) = 1.0 + x(0) * x(0);
  }
  std::vector<std::string> recorded_names() const override { return {"atan_x", "speed"}; }
  void Record(double, const Eigen::Ref<const Vector>& x, const Eigen::Ref<const Vector>& w,
              Eigen::Ref<Vector> out) const override {
    out(0) = std::atan(x(0));
    out(1) = w(0) + w(1);
  }

 private:
  bool jacobian_;
};

double U(int k) { return 0.3 * std::sin(0.7 * k); }

sim::SimulationResult RunTan(bool jacobian, std::vector<sim::ActuatorModel> actuators = {}, int dense = 1,
                             std::vector<std::shared_ptr<sim::SampleHook>> hooks = {}, Playback* keep = nullptr,
                             int preview = 0) {
  sim::PlantSetup setup;
  setup.plant = std::make_shared<TanPlant>(jacobian);
  setup.initial_state = Vector::Constant(1, 0.2);
  setup.actuators = std::move(actuators);
  sim::SimulationSettings s;
  s.duration = 3.0;
  s.sample_period = 0.1;
  s.dense_subdivisions = dense;
  s.hooks = std::move(hooks);
  Playback local(
      0.1, 1, 1, [](int k, int) { return U(k); }, preview);
  Playback& ctrl = keep ? *keep : local;
  sim::SignalNames names{{"y"}, {"u"}, {"d"}};
  names.applied_inputs = true;
  return sim::Simulate(setup, ctrl, {signals::Signal::Step(0.5, 1.0)}, {signals::Signal::Step(1.0, 0.2)}, {}, names, s);
}

/// Writes r = 10 + k over the whole window and records 2k.
class RewriteReference final : public sim::SampleHook {
 public:
  std::vector<std::string> columns() const override { return {"hook_k2"}; }
  void Reset() override { ++resets; }
  void OnSample(Index k, double, const Eigen::Ref<const Vector>& x, Eigen::Ref<Matrix> reference,
                Eigen::Ref<Vector> out) override {
    states.push_back(x(0));
    reference.setConstant(10.0 + static_cast<double>(k));
    out(0) = 2.0 * static_cast<double>(k);
  }
  int resets = 0;
  std::vector<double> states;
};
}  // namespace

TEST_CASE("A nonlinear plant through Simulate agrees with its closed form to 1e-8", "[sim][plant]") {
  const auto r = RunTan(true, {}, 10);
  const auto& tr = r.trace;
  REQUIRE(tr.num_rows() == 31);
  double x = 0.2;
  for (Index k = 0; k < tr.num_rows(); ++k) {
    const double d = tr.at(k, tr.column("d_d"));
    CHECK(d == (k >= 10 ? 0.2 : 0.0));
    // Measurement convention: y(t_k) = g(x(t_k), [u(t_k⁻); d(t_k)]).
    CHECK(std::abs(tr.at(k, tr.column("y_y")) - (x + 0.5 * d)) <= 1e-8);
    CHECK(std::abs(tr.at(k, tr.column("atan_x")) - std::atan(x)) <= 1e-8);
    CHECK(tr.at(k, tr.column("speed")) == (k == 0 ? 0.0 : U(static_cast<int>(k) - 1)) + d);
    x = std::tan(std::atan(x) + (U(static_cast<int>(k)) + d) * 0.1);
  }
  // Dense output: the closed form inside the intervals too.
  const auto& dense = r.dense;
  REQUIRE(dense.t.size() == 30 * 10 + 1);
  double xk = 0.2;
  for (Index k = 0; k < 30; ++k) {
    const double d = k >= 10 ? 0.2 : 0.0;
    for (Index j = 1; j < 10; ++j) {
      const double exact = std::tan(std::atan(xk) + (U(static_cast<int>(k)) + d) * 0.01 * static_cast<double>(j));
      CHECK(std::abs(dense.x(k * 10 + j, 0) - exact) <= 1e-8);
      CHECK(std::abs(dense.y(k * 10 + j, 0) - (dense.x(k * 10 + j, 0) + 0.5 * d)) <= 1e-15);
    }
    xk = std::tan(std::atan(xk) + (U(static_cast<int>(k)) + d) * 0.1);
  }
}

TEST_CASE("A plant with and without its analytic Jacobian gives the same run to 1e-9", "[sim][plant]") {
  sim::ActuatorModel servo;  // a lag and a rate limit: the dfdw column goes to the actuator state
  servo.time_constant = 0.05;
  servo.rate_max = 2.0;
  for (const auto& actuators : {std::vector<sim::ActuatorModel>{}, std::vector<sim::ActuatorModel>{servo}}) {
    const auto a = RunTan(true, actuators), b = RunTan(false, actuators);
    REQUIRE(a.trace.data().rows() == b.trace.data().rows());
    CHECK((a.trace.data() - b.trace.data()).cwiseAbs().maxCoeff() <= 1e-9);
    CHECK(a.stats.integrator.jacobian_evaluations > 0);
    // Difference quotients cost one right-hand side per state and Jacobian.
    CHECK(b.stats.integrator.rhs_evaluations > a.stats.integrator.rhs_evaluations);
  }
}

TEST_CASE("Trace columns: the simulator's, then the plant's recorded names, then each hook's", "[sim][plant]") {
  const auto hook = std::make_shared<RewriteReference>();
  const auto r = RunTan(true, {}, 1, {hook});
  auto columns = sim::TraceColumns({{"y"}, {"u"}, {"d"}});
  columns.insert(columns.end(), {"ua_u", "atan_x", "speed", "hook_k2"});
  CHECK(r.trace.columns() == columns);
  // Without hooks or recorded names, the columns are TraceColumns' alone.
  sim::PlantModel lti{models::ContinuousLti(-Matrix::Identity(1, 1), Matrix::Identity(1, 1), Matrix::Identity(1, 1),
                                            Matrix::Zero(1, 1)),
                      1,
                      -1,
                      {},
                      Vector(),
                      Vector(),
                      {},
                      {}};
  Playback ctrl(0.1, 1, 1, [](int k, int) { return U(k); });
  sim::SimulationSettings s;
  s.duration = 1.0;
  s.sample_period = 0.1;
  const auto plain = sim::Simulate(lti, ctrl, {signals::Signal()}, {}, {}, {{"y"}, {"u"}, {}}, s);
  CHECK(plain.trace.columns() == sim::TraceColumns({{"y"}, {"u"}, {}}));
}

TEST_CASE("A sample hook sees the true state, rewrites the reference the controller receives, is recorded",
          "[sim][plant]") {
  const auto hook = std::make_shared<RewriteReference>();
  Playback ctrl(
      0.1, 1, 1, [](int k, int) { return U(k); }, 2);
  const auto r = RunTan(true, {}, 1, {hook}, &ctrl, 2);
  const auto again = RunTan(true, {}, 1, {hook});  // Reset before every simulation
  CHECK(hook->resets == 2);
  const auto& tr = r.trace;
  REQUIRE(ctrl.windows.size() == static_cast<std::size_t>(tr.num_rows()));
  for (Index k = 0; k < tr.num_rows(); ++k) {
    const Matrix& w = ctrl.windows[static_cast<std::size_t>(k)];
    REQUIRE(w.rows() == 1);
    REQUIRE(w.cols() == 3);
    CHECK((w.array() == 10.0 + static_cast<double>(k)).all());
    CHECK(tr.at(k, tr.column("r_y")) == 10.0 + static_cast<double>(k));
    CHECK(tr.at(k, tr.column("hook_k2")) == 2.0 * static_cast<double>(k));
    // The hook saw x(t_k): y = x + d/2.
    CHECK(std::abs(hook->states[static_cast<std::size_t>(k)] -
                   (tr.at(k, tr.column("y_y")) - 0.5 * tr.at(k, tr.column("d_d")))) <= 1e-15);
  }
  CHECK(again.trace.data() == r.trace.data());
}

TEST_CASE("LtiPlant through PlantSetup is bit-identical to the PlantModel overload on a scenario", "[sim][plant]") {
  // Actuators with states, turbulence on a disturbance hold grid, a computation delay, sensors.
  for (const char* name : {"avoidance_lateral_moderate", "avoidance_roll_light"}) {
    const auto s = scenario::LoadScenarioFile(std::string(UAVMPC_SOURCE_DIR) + "/configs/" + name + ".yaml");
    auto run = scenario::BuildRun(s);
    auto settings = run.settings;
    settings.dense_subdivisions = 4;
    const auto a =
        sim::Simulate(run.plant, *run.controller, run.references, run.disturbances, run.measured, run.names, settings);
    sim::PlantSetup setup;
    setup.plant = std::make_shared<sim::LtiPlant>(run.plant.model, run.plant.num_control_inputs);
    setup.num_model_states = run.plant.num_model_states;
    setup.input_delays = run.plant.input_delays;
    setup.initial_state = run.plant.initial_state;
    setup.initial_input = run.plant.initial_input;
    setup.actuators = run.plant.actuators;
    auto again = scenario::BuildRun(s);  // a fresh controller
    const auto b = sim::Simulate(setup, *again.controller, again.references, again.disturbances, again.measured,
                                 again.names, settings);
    CHECK(a.trace.columns() == b.trace.columns());
    CHECK(a.trace.data() == b.trace.data());
    CHECK(a.dense.y == b.dense.y);
    CHECK(a.dense.x == b.dense.x);
    CHECK(a.dense.u == b.dense.u);
    CHECK(setup.plant->linear_model() != nullptr);
  }
}

TEST_CASE("LtiPlant: f, g and the Jacobian are those of the model", "[sim][plant]") {
  Matrix A(2, 2), B(2, 2), C(1, 2), D(1, 2);
  A << -1, 2, 0, -3;
  B << 1, 0.5, 0, 2;
  C << 1, -1;
  D << 0.25, 0.5;
  const sim::LtiPlant p(models::ContinuousLti(A, B, C, D), 1);
  CHECK(p.num_states() == 2);
  CHECK(p.num_control_inputs() == 1);
  CHECK(p.num_disturbance_inputs() == 1);
  CHECK(p.num_inputs() == 2);
  CHECK(p.num_outputs() == 1);
  const Vector x = (Vector(2) << 0.3, -0.7).finished(), w = (Vector(2) << 1.5, -2.0).finished();
  Vector xdot(2), y(1);
  p.Derivative(0.0, x, w, xdot);
  p.Output(0.0, x, w, y);
  CHECK(xdot == A * x + B * w);
  CHECK(y == C * x + D * w);
  Matrix dfdx = Matrix::Zero(2, 2), dfdw = Matrix::Zero(2, 2);
  REQUIRE(p.has_jacobian());
  p.Jacobian(0.0, x, w, dfdx, dfdw);
  CHECK(dfdx == A);
  CHECK(dfdw == B);
  CHECK(p.linear_model()->A() == A);
  CHECK(p.recorded_names().empty());
}

TEST_CASE("A position-limited actuator without a state clips the input the plant integrates", "[sim][plant]") {
  // ẋ = −x + u, u = 5 held, ū = clip(u, −1, 1) = 1: x(t) = 1 − e^{−t}; the dense applied input is ū.
  sim::ActuatorModel limit;
  limit.min = -1.0;
  limit.max = 1.0;
  REQUIRE_FALSE(limit.has_state());
  sim::PlantModel plant{models::ContinuousLti(-Matrix::Identity(1, 1), Matrix::Identity(1, 1), Matrix::Identity(1, 1),
                                              Matrix::Zero(1, 1)),
                        1,
                        -1,
                        {},
                        Vector(),
                        Vector(),
                        {limit},
                        {}};
  Playback ctrl(0.1, 1, 1, [](int, int) { return 5.0; });
  sim::SimulationSettings s;
  s.duration = 2.0;
  s.sample_period = 0.1;
  s.dense_subdivisions = 5;
  const auto r = sim::Simulate(plant, ctrl, {signals::Signal()}, {}, {}, {{"y"}, {"u"}, {}}, s);
  for (Index k = 0; k < r.trace.num_rows(); ++k) {
    const double t = r.trace.at(k, 0);
    CHECK(std::abs(r.trace.at(k, r.trace.column("y_y")) - (1.0 - std::exp(-t))) <= 1e-9);
  }
  CHECK(r.dense.u.maxCoeff() == 1.0);
}
