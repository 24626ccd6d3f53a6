// Actuator and sensor models in the closed loop (sim/mission.hpp): limits on the dense output,
// servo-lag step responses against closed forms, seeded sensor noise statistics.
#include <catch2/catch.hpp>
#include <cmath>
#include <functional>

#include "control/controller.hpp"
#include "playback_controller.hpp"
#include "scenario/build.hpp"
#include "scenario/loader.hpp"
#include "sim/simulator.hpp"

using namespace uavmpc;
using Approx = Catch::Detail::Approx;

namespace {
using test_support::Playback;

/// ẋ = −x + u, y = x.
sim::PlantModel FirstOrder(sim::ActuatorModel act) {
  const models::ContinuousLti m(-Matrix::Identity(1, 1), Matrix::Identity(1, 1), Matrix::Identity(1, 1),
                                Matrix::Zero(1, 1));
  sim::PlantModel p{m, 1, -1, {}, Vector(), Vector(), {act}, {}};
  return p;
}

sim::SimulationResult Run(const sim::PlantModel& plant, std::function<double(int)> f, double T, double dt, int dense,
                          std::vector<sim::SensorModel> sensors = {}, std::uint64_t seed = 1,
                          Playback* keep = nullptr) {
  Playback local(dt, 1, 1, [f](int k, int) { return f(k); });
  Playback& ctrl = keep ? *keep : local;
  sim::SimulationSettings s;
  s.duration = T;
  s.sample_period = dt;
  s.dense_subdivisions = dense;
  s.sensors = std::move(sensors);
  s.seed = seed;
  sim::SignalNames names{{"y"}, {"u"}, {}};
  names.applied_inputs = true;
  names.measured_outputs = !s.sensors.empty();
  return sim::Simulate(plant, ctrl, {signals::Signal()}, {}, {}, names, s);
}
}  // namespace

TEST_CASE("Position and rate limits hold on the dense applied input, which follows the exact rate-limited path",
          "[sim]") {
  sim::ActuatorModel act;
  act.min = -5.0;
  act.max = 5.0;
  act.rate_max = 20.0;
  const double dt = 0.1;
  const int n = 20;
  // Commands beyond the limits, switching every 3 samples, and a small move every 7th sample.
  auto cmd = [](int k) { return k % 7 == 6 ? 0.3 : ((k / 3) % 2 ? 10.0 : -10.0); };
  const auto r = Run(FirstOrder(act), cmd, 6.0, dt, n);
  const auto& u = r.dense.u;
  const double h = dt / n;
  // Independent path: a += clamp(clip(c) − a, ±R h) on the dense grid (exact, since the command only
  // changes at samples and the slope is constant until the target is reached).
  double a = 0.0;
  for (Index i = 0; i < u.rows(); ++i) {
    CHECK(u(i, 0) >= -5.0);
    CHECK(u(i, 0) <= 5.0);
    if (i > 0) CHECK(std::abs(u(i, 0) - u(i - 1, 0)) <= 20.0 * h * (1 + 1e-9));
    CHECK(u(i, 0) == Approx(a).margin(1e-9));
    const int k = static_cast<int>(i / n);  // the command held on (t_k, t_{k+1}]
    const double target = std::min(5.0, std::max(-5.0, cmd(k)));
    a += std::min(20.0 * h, std::max(-20.0 * h, target - a));
  }
  // The trace keeps the command and shows the applied input at t_k⁺.
  const auto& tr = r.trace;
  CHECK(tr.at(0, tr.column("u_u")) == -10.0);
  CHECK(tr.at(0, tr.column("ua_u")) == 0.0);
  CHECK(tr.at(1, tr.column("ua_u")) == Approx(-2.0).margin(1e-12));
}

TEST_CASE("A servo lag gives a = 1 - exp(-t/tau), and the plant sees it", "[sim]") {
  sim::ActuatorModel act;
  act.time_constant = 0.2;
  const auto r = Run(
      FirstOrder(act), [](int) { return 1.0; }, 3.0, 0.05, 10);
  const double tau = 0.2, c = tau / (1.0 - tau);
  for (Index i = 0; i < r.dense.t.size(); ++i) {
    const double t = r.dense.t(i);
    CHECK(r.dense.u(i, 0) == Approx(1.0 - std::exp(-t / tau)).margin(1e-8));
    // ẋ = −x + 1 − e^{−t/τ}, x(0) = 0.
    CHECK(r.dense.y(i, 0) == Approx(1.0 + c * std::exp(-t / tau) - (1.0 + c) * std::exp(-t)).margin(1e-8));
  }
}

TEST_CASE("A rate-limited servo lag ramps at the limit, then follows the lag", "[sim]") {
  sim::ActuatorModel act;
  act.time_constant = 0.2;
  act.rate_max = 2.0;
  const auto r = Run(
      FirstOrder(act), [](int) { return 1.0; }, 2.0, 0.05, 20);
  // ȧ = min((1 − a)/τ, R): ramp 2t until 1 − a = Rτ = 0.4 at t* = 0.3, then 1 − 0.4 e^{−(t − 0.3)/τ}.
  for (Index i = 0; i < r.dense.t.size(); ++i) {
    const double t = r.dense.t(i);
    const double expected = t <= 0.3 ? 2.0 * t : 1.0 - 0.4 * std::exp(-(t - 0.3) / 0.2);
    CHECK(r.dense.u(i, 0) == Approx(expected).margin(1e-8));
    if (i > 0) CHECK(r.dense.u(i, 0) - r.dense.u(i - 1, 0) <= 2.0 * (r.dense.t(i) - r.dense.t(i - 1)) * (1 + 1e-9));
  }
}

TEST_CASE("Sensor noise: same seed bit-identical, different seeds differ, mean and std as stated", "[sim]") {
  sim::ActuatorModel ideal;
  const auto plant = FirstOrder(ideal);
  const std::vector<sim::SensorModel> sensors{{0.3, 0.1, 0.0}};
  const double dt = 0.01, T = 400.0;  // N = 40001 independent samples
  Playback seen(dt, 1, 1, [](int, int) { return 0.0; });
  const auto a = Run(
      plant, [](int) { return 0.0; }, T, dt, 1, sensors, 42, &seen);
  const auto b = Run(
      plant, [](int) { return 0.0; }, T, dt, 1, sensors, 42);
  const auto c = Run(
      plant, [](int) { return 0.0; }, T, dt, 1, sensors, 43);
  CHECK(a.trace.data() == b.trace.data());
  CHECK(a.trace.Column("ym_y") != c.trace.Column("ym_y"));
  const Vector ym = a.trace.Column("ym_y");
  CHECK(a.trace.Column("y_y").cwiseAbs().maxCoeff() == 0.0);  // the true output is untouched
  // The controller saw the measurement.
  REQUIRE(seen.measured.size() == static_cast<std::size_t>(ym.size()));
  for (Index k = 0; k < ym.size(); ++k) CHECK(seen.measured[static_cast<std::size_t>(k)](0) == ym(k));
  const double N = static_cast<double>(ym.size());
  const double mean = ym.mean();
  const double sd = std::sqrt((ym.array() - mean).square().sum() / (N - 1));
  // 4 standard errors: SE(mean) = σ/√N = 0.0015, SE(s)/σ ≈ 1/√(2N) = 0.35 %.
  CHECK(std::abs(mean - 0.1) < 4 * 0.3 / std::sqrt(N));
  CHECK(std::abs(sd / 0.3 - 1.0) < 4 / std::sqrt(2 * N));
}

TEST_CASE("Quantisation rounds the measurement to multiples of the step", "[sim]") {
  const auto plant = FirstOrder(sim::ActuatorModel{});
  const auto r = Run(plant, [](int k) { return std::sin(0.1 * k); }, 10.0, 0.05, 1, {{0.0, 0.0, 0.05}});
  const Vector y = r.trace.Column("y_y"), ym = r.trace.Column("ym_y");
  for (Index k = 0; k < y.size(); ++k) {
    CHECK(std::abs(ym(k) - y(k)) <= 0.025 + 1e-12);
    CHECK(std::abs(ym(k) / 0.05 - std::round(ym(k) / 0.05)) < 1e-9);
  }
}

TEST_CASE("Scenario actuators: saturation and a one-sample computation delay, separate from the MPC limits",
          "[scenario]") {
  const std::string text = R"(
plant:
  transfer_function: {numerator: [1.1965], denominator: [0.0502, 1]}
  inputs: [{name: delta_a, unit: deg}]
  outputs: [{name: p, unit: deg/s}]
references: {p: {type: step, value: 10}}
simulation: {duration: 3, sample_time: 0.1}
controller: {type: dmc, model_horizon: 40, prediction_horizon: 20, move_weight: 0.01}
actuators:
  delta_a: {min: -6, max: 6, computation_delay: true}
seed: 7
)";
  const auto s = scenario::LoadScenarioText(text, "s.yaml");
  CHECK(s.mission.seed == 7);
  auto run = scenario::BuildRun(s);
  const auto r = sim::Simulate(run.plant, *run.controller, run.references, run.disturbances, run.measured, run.names,
                               run.settings);
  const Vector u = r.trace.Column("u_delta_a"), ua = r.trace.Column("ua_delta_a");
  CHECK(u.maxCoeff() > 6.0);  // the controller does not know the plant's saturation
  CHECK(ua(0) == 0.0);
  for (Index k = 1; k < u.size(); ++k) CHECK(ua(k) == Approx(std::min(6.0, std::max(-6.0, u(k - 1)))));
  CHECK(r.dense.u.maxCoeff() <= 6.0);
  // Round trip of the new keys.
  const auto again = scenario::LoadScenarioText(scenario::ToYaml(s), "s.yaml");
  CHECK(again.mission.actuators.at("delta_a").computation_delay);
  CHECK(again.mission.actuators.at("delta_a").max == 6.0);
  CHECK(again.mission.seed == 7);
}

TEST_CASE(
    "Scenario turbulence: coupling columns are minus the A columns without the kinematic rows, runs reproducible by "
    "seed",
    "[scenario]") {
  const std::string path = std::string(UAVMPC_SOURCE_DIR) + "/configs/avoidance_lateral_moderate.yaml";
  const auto s = scenario::LoadScenarioFile(path);
  REQUIRE(s.mission.turbulence);
  const auto plant = scenario::BuildPlant(s);
  const Matrix& A = s.plant.model.A;
  const Matrix& B = plant.model.B();
  REQUIRE(B.cols() == 2 + 3);  // delta_a, delta_r, then the gusts p, r, v (map order)
  Vector p = -A.col(1), r = -A.col(2), v = -A.col(0);
  p(3) = 0;         // phi_dot = p is kinematic
  r(0) = r(3) = 0;  // -U0 r and phi rows
  CHECK(B.col(2).head(4) == p);
  CHECK(B.col(3).head(4) == r);
  CHECK(B.col(4).head(4) == v);
  auto run = [&](const std::vector<std::string>& overrides) {
    auto setup = scenario::BuildRun(scenario::LoadScenarioFile(path, overrides));
    return sim::Simulate(setup.plant, *setup.controller, setup.references, setup.disturbances, setup.measured,
                         setup.names, setup.settings);
  };
  const auto a = run({}), b = run({}), c = run({"seed=2"});
  CHECK(a.trace.data() == b.trace.data());
  CHECK(a.trace.Column("d_gust_v") != c.trace.Column("d_gust_v"));
  CHECK(a.trace.Column("y_phi") != c.trace.Column("y_phi"));
  // The gust seen by the plant is the generator's, held over the noise period (0.005 s here).
  CHECK(a.trace.Column("d_gust_v").cwiseAbs().maxCoeff() > 0.1);
  // The applied surfaces respect the servo limits on the dense output.
  CHECK(a.dense.u.cwiseAbs().maxCoeff() <= 0.4363);
}

TEST_CASE("Scenario turbulence as a filtered disturbance of a transfer-function plant", "[scenario]") {
  const std::string path = std::string(UAVMPC_SOURCE_DIR) + "/configs/paper_fig4_turbulence.yaml";
  auto setup = scenario::BuildRun(scenario::LoadScenarioFile(path));
  CHECK(setup.settings.disturbance_substeps == 10);  // 0.1 s / 0.01 s
  const auto& c = setup.disturbances.at(0).components().at(0);
  REQUIRE(c.kind == signals::SignalComponent::Kind::kHeld);
  CHECK(c.width == Approx(0.01));
  CHECK(c.values.size() == 61u * 10u + 1u);
  // Its standard deviation is the analytic σ_p (0.0999 rad/s here: k_p² π/(2τ_p)), within the
  // short run's sampling error (a loose 30 %: 6 s is about 45 correlation times of 0.134 s).
  double ss = 0;
  for (double v : c.values) ss += v * v;
  const double sd = std::sqrt(ss / static_cast<double>(c.values.size()));
  CHECK(c.value == 57.29578);  // the gain multiplies the held gust [rad/s → deg/s]
  CHECK(sd == Approx(0.0999).epsilon(0.3));
}
