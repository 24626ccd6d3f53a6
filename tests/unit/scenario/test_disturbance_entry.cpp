// Disturbances into inputs and states (issue 13, item 2): the plant they build, the steady state
// they leave under each controller against the closed-form fixed point of the linear loop, the
// offset-free rejection the theory promises (integral action, the augmented MPC model), the DMC
// feed-forward path, and the loader's refusals.
#include <catch2/catch.hpp>
#include <cmath>
#include <string>
#include <vector>

#include "models/discretize.hpp"
#include "models/transfer_function.hpp"
#include "scenario/build.hpp"
#include "scenario/loader.hpp"
#include "sim/simulator.hpp"

using namespace uavmpc;
using Approx = Catch::Detail::Approx;

namespace disturbance_entry_test {

/// The Trainer-60 lateral model (paper eq. 48), a bank step to 0.2 rad; `extra` follows.
std::string Lateral(const std::string& controller, const std::string& disturbance) {
  return R"(name: lateral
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
simulation: {duration: 30, sample_time: 0.02}
)" + disturbance +
         controller;
}

const char* kLqr =
    "controller: {type: lqr, tracked_outputs: [phi, v], output_weight: {phi: 10, p: 0, r: 0, v: 1}, integral_weight: "
    "{phi: 30, v: 30}}\n";
const char* kLqrNoIntegral =
    "controller: {type: lqr, tracked_outputs: [phi, v], integral_action: false, output_weight: {phi: 10, p: 0, r: 0, "
    "v: 1}}\n";
const char* kMpc =
    "controller: {type: mpc, prediction_horizon: 40, control_horizon: 4, output_weight: {phi: 10, p: 0, r: 0, v: 1}, "
    "move_weight: 0.5}\n";
/// A rolling-moment step: ṗ += 2 rad/s² from t = 2 s (what 5° of aileron gives on eq. 48).
const char* kRollingMoment =
    "disturbances: [{name: moment, unit: rad/s^2, state: p, signal: {type: step, time: 2, value: 2}}]\n";
/// An aileron bias: +2° (0.0349 rad) added to the applied aileron from t = 2 s.
const char* kAileronBias =
    "disturbances: [{name: bias, unit: rad, input: delta_a, signal: {type: step, time: 2, value: 0.0349}}]\n";

struct LoopRun {
  scenario::Scenario s;
  scenario::RunSetup setup;
  sim::SimulationResult result;
};

LoopRun SimulateText(const std::string& text) {
  LoopRun r{scenario::LoadScenarioText(text, "s.yaml"), {}, {}};
  r.setup = scenario::BuildRun(r.s);
  r.result = sim::Simulate(r.setup.plant, *r.setup.controller, r.setup.references, r.setup.disturbances,
                           r.setup.measured, r.setup.names, r.setup.settings);
  return r;
}

double Final(const sim::SimulationResult& r, const std::string& column) {
  return r.trace.at(r.trace.num_rows() - 1, r.trace.column(column));
}

/// The fixed point of the sampled loop under constant r and d: the plant (A, B, C; input [u; d])
/// at rest, ẋ = 0 (so x is constant over a sample and the ZOH changes nothing), and the
/// controller's linear model (Linearize) at its fixed point ξ = A_c ξ + B_y v + B_r r, u = C_c ξ +
/// D_y v + D_r r, with v = x for a full-state controller, else v = y. Returns x.
Vector FixedPoint(const LoopRun& run, const Vector& r, double d) {
  const auto& P = run.setup.plant.model;
  const auto L = run.setup.controller->Linearize();
  REQUIRE(L);
  const Index n = P.num_states(), m = run.setup.plant.num_control_inputs, nc = L->A.rows();
  const Matrix Bu = P.B().leftCols(m), Bd = P.B().rightCols(P.num_inputs() - m);
  const Matrix V = L->feeds_back_state ? Matrix(Matrix::Identity(n, n)) : P.C();  // v = V x
  // [A + Bu D_y V, Bu C_c; B_y V, A_c − I] [x; ξ] = −[Bu D_r r + Bd d; B_r r]
  Matrix M(n + nc, n + nc);
  M << P.A() + Bu * L->Dy * V, Bu * L->C, L->By * V, L->A - Matrix::Identity(nc, nc);
  Vector rhs(n + nc);
  rhs << -(Bu * L->Dr * r + Bd * Vector::Constant(Bd.cols(), d)), -(L->Br * r);
  const Vector z = M.fullPivLu().solve(rhs);
  REQUIRE((M * z - rhs).norm() < 1e-9 * (1 + rhs.norm()));
  return z.head(n);
}

}  // namespace disturbance_entry_test
using namespace disturbance_entry_test;

TEST_CASE("Disturbance entry: an input and a state disturbance build the plant's columns", "[disturbance_entry]") {
  const auto bias = scenario::BuildPlant(scenario::LoadScenarioText(Lateral(kLqr, kAileronBias), "s.yaml"));
  const auto moment = scenario::BuildPlant(scenario::LoadScenarioText(Lateral(kLqr, kRollingMoment), "s.yaml"));
  const auto none = scenario::BuildPlant(scenario::LoadScenarioText(Lateral(kLqr, ""), "s.yaml"));
  REQUIRE(bias.model.num_inputs() == 3);
  REQUIRE(moment.model.num_inputs() == 3);
  CHECK(bias.model.num_states() == 4);                    // no filter: a static gain, no state
  CHECK(bias.model.B().col(2) == none.model.B().col(0));  // exactly the aileron's column
  CHECK(bias.model.D().col(2) == none.model.D().col(0));
  Vector e_p = Vector::Zero(4);
  e_p(1) = 1.0;
  CHECK(moment.model.B().col(2) == e_p);
  CHECK(moment.model.D().col(2).isZero(0.0));
  CHECK(moment.model.A() == none.model.A());

  // Through a filter 1/(0.5 s + 1): one more state, driven by the input, feeding ṗ.
  const std::string filtered =
      "disturbances: [{name: moment, unit: rad/s^2, state: p, filter: {transfer_function: {numerator: [1], "
      "denominator: [0.5, 1]}}, signal: {type: step, time: 2, value: 2}}]\n";
  const auto f = scenario::BuildPlant(scenario::LoadScenarioText(Lateral(kLqr, filtered), "s.yaml"));
  REQUIRE(f.model.num_states() == 5);
  CHECK(f.model.A()(4, 4) == Approx(-2.0));
  CHECK(f.model.A()(1, 4) == Approx(2.0));  // ṗ += f, f = C_f x_f with C_f = 2, ẋ_f = −2 x_f + w
  CHECK(f.model.B()(4, 2) == Approx(1.0));
  CHECK(f.model.B().col(2).head(4).isZero(0.0));
}

TEST_CASE("Disturbance entry: the closed loop settles at the linear loop's fixed point", "[disturbance_entry]") {
  for (const char* controller : {kLqr, kLqrNoIntegral}) {
    for (const auto& [dist, d] :
         std::vector<std::pair<const char*, double>>{{kRollingMoment, 2.0}, {kAileronBias, 0.0349}}) {
      INFO(controller << dist);
      const auto run = SimulateText(Lateral(controller, dist));
      REQUIRE_FALSE(run.result.health.diverged);
      Vector r = Vector::Zero(4);
      r(0) = 0.2;
      const Vector x = FixedPoint(run, r, d);
      CHECK(Final(run.result, "y_phi") == Approx(x(3)).margin(1e-7));
      CHECK(Final(run.result, "y_v") == Approx(x(0)).margin(1e-7));
      CHECK(Final(run.result, "y_p") == Approx(x(1)).margin(1e-7));
      if (controller == kLqr) {
        // Integral action on phi and v: no offset, whatever the constant disturbance.
        CHECK(x(3) == Approx(0.2).margin(1e-9));
        CHECK(x(0) == Approx(0.0).margin(1e-9));
      } else {
        CHECK(std::abs(x(3) - 0.2) > 1e-3);  // without it, the disturbance leaves an offset
      }
    }
  }
}

TEST_CASE("Disturbance entry: integral action and the augmented MPC model reject both without offset",
          "[disturbance_entry]") {
  const auto nominal = SimulateText(Lateral(kLqr, ""));
  for (const char* controller : {kLqr, kMpc}) {
    for (const char* dist : {kRollingMoment, kAileronBias}) {
      INFO(controller << dist);
      const auto run = SimulateText(Lateral(controller, dist));
      CHECK(Final(run.result, "y_phi") == Approx(0.2).margin(1e-6));
      CHECK(Final(run.result, "y_v") == Approx(0.0).margin(1e-6));
      // It did disturb: the bank left the reference after t = 2 s.
      const Vector phi = run.result.trace.Column("y_phi"), t = run.result.trace.Column("t");
      double largest = 0.0;
      for (Index k = 0; k < t.size(); ++k)
        if (t(k) > 2.0 && t(k) < 4.0) largest = std::max(largest, std::abs(phi(k) - 0.2));
      CHECK(largest > 1e-4);
    }
  }
  // The aileron bias is cancelled at the surface: the commanded aileron moves by −bias.
  const auto biased = SimulateText(Lateral(kLqr, kAileronBias));
  CHECK(Final(biased.result, "u_delta_a") == Approx(Final(nominal.result, "u_delta_a") - 0.0349).margin(1e-7));
  CHECK(Final(biased.result, "u_delta_r") == Approx(Final(nominal.result, "u_delta_r")).margin(1e-7));
}

TEST_CASE("Disturbance entry: a measured input disturbance reaches the DMC through the model's input path",
          "[disturbance_entry]") {
  // The roll-rate plant of Fig. 4 with a measured aileron bias (no filter): its d → y path is the
  // plant itself, so its step response equals the plant's.
  const std::string text = R"(name: roll
plant:
  transfer_function: {numerator: [1.1965], denominator: [0.0502, 1]}
  inputs: [{name: delta_a, unit: deg}]
  outputs: [{name: p, unit: deg/s}]
references: {p: 5}
disturbances: [{name: bias, unit: deg, input: delta_a, measured: true, signal: {type: step, time: 3, value: 1}}]
simulation: {duration: 6, sample_time: 0.1}
controller: {type: dmc, model_horizon: 60, prediction_horizon: 50, control_horizon: 5, output_weight: 1, move_weight: 1}
)";
  const auto s = scenario::LoadScenarioText(text, "s.yaml");
  const auto m = scenario::BuildDmcModel(s);
  REQUIRE(m.measured.size() == 1);
  const auto plant = scenario::ToLti(s.plant.model).model;
  const auto Sd = models::StepResponseCoefficients(m.measured[0], 0.1, 30, {0.0});
  const auto Sp = models::StepResponseCoefficients(plant, 0.1, 30, {0.0});
  for (std::size_t k = 0; k < Sd.size(); ++k) CHECK(Sd[k](0, 0) == Approx(Sp[k](0, 0)).margin(1e-12));
  // Fed forward, the controller moves at the step itself (before p has moved) and p leaves 5 °/s
  // by less than without the measurement; both return to 5 °/s.
  auto peak_after_step = [](const std::string& yaml) {
    const auto sc = scenario::LoadScenarioText(yaml, "s.yaml");
    auto setup = scenario::BuildRun(sc);
    const auto res = sim::Simulate(setup.plant, *setup.controller, setup.references, setup.disturbances, setup.measured,
                                   setup.names, setup.settings);
    const auto& tr = res.trace;
    double peak = 0.0;
    for (Index k = 31; k < tr.num_rows(); ++k) peak = std::max(peak, std::abs(tr.at(k, tr.column("y_p")) - 5.0));
    CHECK(Final(res, "y_p") == Approx(5.0).margin(1e-6));
    return std::make_pair(peak, tr.at(30, tr.column("u_delta_a")) - tr.at(29, tr.column("u_delta_a")));
  };
  std::string unmeasured = text;
  unmeasured.replace(unmeasured.find("measured: true"), 14, "measured: false");
  const auto [peak_ff, move_ff] = peak_after_step(text);
  const auto [peak_fb, move_fb] = peak_after_step(unmeasured);
  CHECK(move_ff < -0.3);                       // it counters the bias at t = 3 s
  CHECK(move_fb == Approx(0.0).margin(1e-9));  // blind to it until p moves
  CHECK(peak_ff < 0.5 * peak_fb);
}

TEST_CASE("Disturbance entry: the loader refuses an ambiguous or unknown entry", "[disturbance_entry]") {
  auto error_of = [](const std::string& text) -> std::string {
    try {
      (void)scenario::LoadScenarioText(text, "s.yaml");
    } catch (const scenario::ScenarioError& e) {
      return e.what();
    }
    return "";
  };
  auto with = [](const std::string& entry) {
    return Lateral(kLqr, "disturbances: [{name: d, unit: '-', " + entry + ", signal: 1}]\n");
  };
  CHECK(error_of(with("output: phi, input: delta_a")).find("needs exactly one of 'output', 'input' or 'state'") !=
        std::string::npos);
  CHECK(error_of(with("measured: false")).find("needs exactly one of") != std::string::npos);
  CHECK(error_of(with("state: phii")).find("disturbances[0].state: unknown state 'phii'; did you mean 'phi'?") !=
        std::string::npos);
  CHECK(error_of(with("input: delta_e")).find("unknown input 'delta_e'") != std::string::npos);
  const std::string tf = R"(name: roll
plant:
  transfer_function: {numerator: [1.1965], denominator: [0.0502, 1]}
  inputs: [{name: delta_a, unit: deg}]
  outputs: [{name: p, unit: deg/s}]
references: {p: 5}
disturbances: [{name: m, unit: '-', state: x1, signal: 1}]
simulation: {duration: 6, sample_time: 0.1}
controller: {type: dmc, model_horizon: 60}
)";
  CHECK(error_of(tf).find("needs a state_space plant") != std::string::npos);
  // --print-config writes the entry back.
  const auto s = scenario::LoadScenarioText(Lateral(kLqr, kRollingMoment), "s.yaml");
  const auto text = scenario::ToYaml(s);
  CHECK(text.find("state: p") != std::string::npos);
  CHECK(scenario::ToYaml(scenario::LoadScenarioText(text, "again.yaml")) == text);
}
