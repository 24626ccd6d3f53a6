// controller.model (issue 13, item 1): a design model apart from the plant for every controller
// type. Checked against a closed form (a scalar LQR designed on the wrong model), against an
// independent closed loop (the plant's exact ZOH recursion driven by the linear model of the
// controller designed on the model as if it were the plant), and against the loader's refusals.
#include <catch2/catch.hpp>
#include <cmath>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "core/error.hpp"
#include "models/discretize.hpp"
#include "scenario/build.hpp"
#include "scenario/loader.hpp"
#include "sim/simulator.hpp"

using namespace uavmpc;
using Approx = Catch::Detail::Approx;

namespace design_model_test {

sim::SimulationResult RunOf(const scenario::Scenario& s) {
  auto r = scenario::BuildRun(s);
  return sim::Simulate(r.plant, *r.controller, r.references, r.disturbances, r.measured, r.names, r.settings);
}

std::string DesignModelError(const std::string& text, const std::vector<std::string>& overrides) {
  try {
    (void)scenario::LoadScenarioText(text, "s.yaml", overrides);
  } catch (const scenario::ScenarioError& e) {
    return e.what();
  }
  return "";
}

/// ẋ = a x + b u, y = x, x(0) = 1, regulated to 0 by a continuous LQR without integral action or
/// feed-forward (u = −K x), designed on ẋ = a_m x + b_m u when `model` is true.
std::string ScalarLqr(double a, double b, double a_m, double b_m, bool model) {
  std::string text = fmt::format(R"(name: scalar
plant:
  state_space: {{A: [[{}]], B: [[{}]], C: [[1]], D: [[0]]}}
  states: [{{name: x, unit: "-"}}]
  inputs: [{{name: u, unit: "-"}}]
  outputs: [{{name: y, unit: "-"}}]
  initial_state: [1]
simulation: {{duration: 2, sample_time: 0.05}}
controller:
  type: lqr
  design: continuous
  integral_action: false
  reference_feedforward: false
  output_weight: 4
  input_weight: 0.25
)",
                                 a, b);
  if (model) text += fmt::format("  model:\n    state_space: {{A: [[{}]], B: [[{}]], C: [[1]], D: [[0]]}}\n", a_m, b_m);
  return text;
}

}  // namespace design_model_test
using namespace design_model_test;

TEST_CASE("Design model: a scalar LQR designed on the wrong model follows the closed form", "[design_model]") {
  // CARE of (a_m, b_m, q = 4, r = 0.25): K = (a_m + sqrt(a_m² + b_m² q/r)) / b_m. The true plant
  // under u_k = −K x_k held over Δt: x_{k+1} = (φ − γ K) x_k, φ = e^{aΔt}, γ = b (φ − 1)/a.
  const double a = -1.0, b = 2.0, a_m = 0.5, b_m = 1.0, q = 4.0, r = 0.25, dt = 0.05;
  auto gain = [&](double am, double bm) { return (am + std::sqrt(am * am + bm * bm * q / r)) / bm; };
  const double K = gain(a_m, b_m), K_plant = gain(a, b);
  const double phi = std::exp(a * dt), gamma = b * (phi - 1) / a;
  const auto res = RunOf(scenario::LoadScenarioText(ScalarLqr(a, b, a_m, b_m, true), "s.yaml"));
  const auto nominal = RunOf(scenario::LoadScenarioText(ScalarLqr(a, b, a_m, b_m, false), "s.yaml"));
  const Vector t = res.trace.Column("t"), y = res.trace.Column("y_y"), u = res.trace.Column("u_u");
  const Vector y_nominal = nominal.trace.Column("y_y");
  double largest_difference = 0.0;
  for (Index i = 0; i < t.size(); ++i) {
    const double k = std::round(t(i) / dt);
    if (std::abs(t(i) - k * dt) > 1e-9) continue;  // sample instants only
    const double x = std::pow(phi - gamma * K, k);
    CHECK(y(i) == Approx(x).margin(1e-8));
    CHECK(u(i) == Approx(-K * x).margin(1e-8));
    CHECK(y_nominal(i) == Approx(std::pow(phi - gamma * K_plant, k)).margin(1e-8));
    largest_difference = std::max(largest_difference, std::abs(y(i) - y_nominal(i)));
  }
  CHECK(largest_difference > 0.05);  // the model is not ignored: the two loops differ visibly
}

namespace design_model_test {

/// The Trainer-60 lateral model (paper eq. 48) as plant, its roll damping L_p and aileron power
/// L_δa 30 % off in the design model (given by --set controller.model=…); a bank step.
const char* kLateralPlant = R"(name: lateral
plant:
  state_space:
    A: [[-0.7724, 0, -18.9671, 9.0867], [1.9247, -19.9149, 7.7565, 0], [69.1314, -23.8689, -2.5966, 0], [0, 1, 0, 0]]
    B: [[0, 2.2582], [-23.8289, 1.5015], [-11.7532, -15.2855], [0, 0]]
    C: [[0, 0, 0, 1], [0, 1, 0, 0], [0, 0, 1, 0], [1, 0, 0, 0]]
  states: [{name: v, unit: m/s}, {name: p, unit: rad/s}, {name: r, unit: rad/s}, {name: phi, unit: rad}]
  inputs: [{name: delta_a, unit: rad}, {name: delta_r, unit: rad}]
  outputs: [{name: phi, unit: rad}, {name: p, unit: rad/s}, {name: r, unit: rad/s}, {name: v, unit: m/s}]
references:
  phi: {type: step, time: 0, value: 0.2}
simulation: {duration: 3, sample_time: 0.02}
)";
const char* kLateralModel =
    "{state_space: {A: [[-0.7724, 0, -18.9671, 9.0867], [1.9247, -13.9404, 7.7565, 0], [69.1314, -23.8689, -2.5966, "
    "0], [0, 1, 0, 0]], B: [[0, 2.2582], [-16.6802, 1.5015], [-11.7532, -15.2855], [0, 0]], C: [[0, 0, 0, 1], [0, 1, "
    "0, 0], [0, 0, 1, 0], [1, 0, 0, 0]]}}";

/// The same scenario with the design model as its plant: the controller it builds is the one a
/// mismatched scenario must use.
std::string ModelAsPlant(std::string text) {
  const std::string plant_l = "[1.9247, -19.9149, 7.7565, 0]", model_l = "[1.9247, -13.9404, 7.7565, 0]";
  const std::string plant_b = "[-23.8289, 1.5015]", model_b = "[-16.6802, 1.5015]";
  text.replace(text.find(plant_l), plant_l.size(), model_l);
  text.replace(text.find(plant_b), plant_b.size(), model_b);
  return text;
}

}  // namespace design_model_test
using namespace design_model_test;

TEST_CASE("Design model: every model-based controller is designed on it and flies the plant", "[design_model]") {
  const std::vector<std::pair<const char*, std::string>> controllers = {
      {"lqr", "controller: {type: lqr, tracked_outputs: [phi, v], output_weight: {phi: 10, p: 0, r: 0, v: 1}}\n"},
      {"rhlq",
       "controller: {type: rhlq, horizon: 1.5, tracked_outputs: [phi, v], output_weight: {phi: 10, p: 0, r: 0, "
       "v: 1}}\n"},
      {"mpc",
       "controller: {type: mpc, prediction_horizon: 40, control_horizon: 4, output_weight: {phi: 10, p: 0, r: "
       "0, v: 1}, move_weight: 0.5}\n"},
      {"laguerre",
       "controller: {type: laguerre, pole: 8, terms: 3, horizon: 1.0, output_weight: {phi: 10, p: 0, r: 0, "
       "v: 1}, rate_weight: 0.05}\n"},
  };
  for (const auto& [type, block] : controllers) {
    INFO(type);
    const std::string base = std::string(kLateralPlant) + block;
    const auto s = scenario::LoadScenarioText(base, "s.yaml", {std::string("controller.model=") + kLateralModel});
    REQUIRE(s.controller_model.has_value());
    const auto as_plant = scenario::LoadScenarioText(ModelAsPlant(base), "s.yaml");
    const auto nominal = scenario::LoadScenarioText(base, "s.yaml");

    // 1. The controller is the one designed on the model.
    const auto built = scenario::BuildRun(s), reference = scenario::BuildRun(as_plant);
    const auto nominal_built = scenario::BuildRun(nominal);
    const auto L = built.controller->Linearize(), Lm = reference.controller->Linearize();
    const auto Ln = nominal_built.controller->Linearize();
    REQUIRE(L);
    REQUIRE(Lm);
    CHECK((L->Dy - Lm->Dy).norm() <= 1e-12 * (1 + Lm->Dy.norm()));
    CHECK((L->C - Lm->C).norm() <= 1e-12 * (1 + Lm->C.norm()));
    CHECK((L->A - Lm->A).norm() <= 1e-12 * (1 + Lm->A.norm()));
    CHECK((L->Dy - Ln->Dy).norm() > 1e-3 * Ln->Dy.norm());  // and not the plant's design

    // 2. The closed loop is the plant's, under that controller: the exact ZOH recursion of the
    // plant with the controller's linear model, against the simulated trace.
    const auto plant = scenario::ToLti(s.plant.model).model;
    const auto d = models::DiscretizeZoh(plant, s.simulation.sample_time);
    const auto res = RunOf(s);
    const Vector t = res.trace.Column("t"), ua = res.trace.Column("u_delta_a"), phi = res.trace.Column("y_phi");
    Vector x = Vector::Zero(4), xi = Vector::Zero(L->A.rows());
    Vector r = Vector::Zero(L->Br.cols());
    r(0) = 0.2;
    const double dt = s.simulation.sample_time;
    Index row = 0;
    for (int k = 0; k < 150; ++k) {
      while (row < t.size() && t(row) < k * dt - 1e-9) ++row;
      REQUIRE(row < t.size());
      const Vector y = plant.C() * x;
      const Vector fed = L->feeds_back_state ? x : y;
      const Vector u = L->C * xi + L->Dy * fed + L->Dr * r;
      CHECK(ua(row) == Approx(u(0)).margin(1e-7));
      CHECK(phi(row) == Approx(y(0)).margin(1e-7));
      xi = L->A * xi + L->By * fed + L->Br * r;
      x = d.Phi * x + d.Gamma * u;
    }
  }
}

TEST_CASE("Design model: the loader refuses a model that cannot stand for the plant", "[design_model]") {
  const std::string lqr = std::string(kLateralPlant) + "controller: {type: lqr}\n";
  auto located = [](const std::string& e, const std::string& what) {
    INFO(e);
    CHECK(e.find("controller.model") != std::string::npos);
    CHECK(e.find(what) != std::string::npos);
  };
  // Other inputs or outputs.
  located(DesignModelError(lqr, {"controller.model={transfer_function: {numerator: [1], denominator: [1, 1]}}"}),
          "must have the plant's 2 input(s) and 4 output(s) (got 1 and 1)");
  // Other states, for a controller that feeds back the plant's states.
  located(DesignModelError(
              lqr, {"controller.model={state_space: {A: [[-1, 0], [0, -2]], B: [[1, 0], [0, 1]], C: [[1, 0], [0, "
                    "1], [1, 1], [0, 0]]}}"}),
          "has 2 state(s) but the plant has 4: the lqr controller feeds back the plant's states");
  // pid has no model.
  const std::string pid = std::string(kLateralPlant) +
                          "controller: {type: pid, outer: {output: phi, kp: 3}, inner: {output: p, input: delta_a, kp: "
                          "0.2}}\n";
  CHECK(DesignModelError(pid, {}).empty());
  located(DesignModelError(pid, {std::string("controller.model=") + kLateralModel}), "is not used by pid");
  // Dead time the controller cannot predict is refused in the model, located there.
  const std::string mpc = std::string(kLateralPlant) + "controller: {type: mpc}\n";
  std::string delayed = kLateralModel;
  delayed.insert(delayed.size() - 2, ", input_delays: [0.04, 0]");
  located(DesignModelError(mpc, {"controller.model=" + delayed}), "does not support model dead time");
  // A dmc model may be of another order (it is a step response), and the error names unknown keys.
  located(DesignModelError(lqr, {"controller.model={state_spaces: {}}"}), "did you mean 'state_space'");
}

TEST_CASE("Design model: --print-config writes it and loads back to the same scenario", "[design_model]") {
  const auto s = scenario::LoadScenarioText(std::string(kLateralPlant) + "controller: {type: mpc}\n", "s.yaml",
                                            {std::string("controller.model=") + kLateralModel});
  const auto text = scenario::ToYaml(s);
  CHECK(text.find("  model:\n") != std::string::npos);
  const auto again = scenario::LoadScenarioText(text, "printed.yaml");
  REQUIRE(again.controller_model.has_value());
  CHECK(again.controller_model->A == s.controller_model->A);
  CHECK(again.controller_model->B == s.controller_model->B);
  CHECK(scenario::ToYaml(again) == text);
}

TEST_CASE("Design model: the top-level Kalman filter is designed on it", "[design_model]") {
  const std::string text = std::string(kLateralPlant) +
                           "controller: {type: lqr}\n"
                           "estimator: {type: kalman, measured: [phi, p, r], process_noise: 0.01, "
                           "measurement_noise: 0.0001, initial_estimate: [0.1, 0, 0, 0]}\n";
  const auto s = scenario::LoadScenarioText(text, "s.yaml", {std::string("controller.model=") + kLateralModel});
  auto kf = scenario::BuildEstimator(s);
  auto on_model = scenario::BuildEstimator(scenario::LoadScenarioText(ModelAsPlant(text), "s.yaml"));
  auto on_plant = scenario::BuildEstimator(scenario::LoadScenarioText(text, "s.yaml"));
  Vector y(3), u(2);
  double apart_from_plant = 0.0;
  for (int k = 0; k < 20; ++k) {
    y << 0.01 * k, 0.05, -0.02 * k;
    u << 0.1, -0.05;
    const Vector a = kf->Update(y, u), b = on_model->Update(y, u), c = on_plant->Update(y, u);
    CHECK((a - b).norm() <= 1e-12 * (1 + b.norm()));
    apart_from_plant = std::max(apart_from_plant, (a - c).norm());
  }
  CHECK(apart_from_plant > 1e-3);
  // It estimates the plant's named states: a model of other states is refused.
  const auto e =
      DesignModelError(text, {"controller.model={state_space: {A: [[-1, 0], [0, -2]], B: [[1, 0], [0, 1]], C: [[1, "
                              "0], [0, 1], [1, 1], [0, 0]]}}"});
  CHECK(e.find("controller.model") != std::string::npos);
}
