// plant.transfer_function in the matrix form (issue 15, item 5): the shipped 2x2 config against the same
// plant written as the state space it was computed from (paper eq. 48's rate subsystem, the rudder delay as
// an input delay), the --print-config round trip of the matrix form, and the loader's refusals; the
// Wood-Berry column (dead times differing within a column) against its elements stepped on their own.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <string>
#include <vector>

#include "scenario/build.hpp"
#include "scenario/loader.hpp"
#include "sim/simulator.hpp"

using namespace uavmpc;

namespace tf_matrix_plant_test {

std::string ConfigText() {
  return scenario::ReadScenarioText(std::string(UAVMPC_SOURCE_DIR) + "/configs/trainer60_rates_tf_dmc.yaml");
}

/// The config with its plant block's transfer_function replaced by `model` (YAML lines at indent 2).
std::string WithModel(const std::string& model) {
  std::string text = ConfigText();
  const auto begin = text.find("  transfer_function:\n"), end = text.find("  inputs:");
  REQUIRE(begin != std::string::npos);
  REQUIRE(end != std::string::npos);
  return text.replace(begin, end - begin, model);
}

sim::SimulationResult RunOf(const scenario::Scenario& s) {
  auto r = scenario::BuildRun(s);
  return sim::Simulate(r.plant, *r.controller, r.references, r.disturbances, r.measured, r.names, r.settings);
}

double MaxDifference(const sim::Trace& a, const sim::Trace& b, const std::string& column) {
  const Index ca = a.column(column), cb = b.column(column);
  REQUIRE(a.num_rows() == b.num_rows());
  return (a.data().col(ca) - b.data().col(cb)).cwiseAbs().maxCoeff();
}

std::string LoadError(const std::string& text) {
  try {
    (void)scenario::LoadScenarioText(text, "s.yaml");
  } catch (const scenario::ScenarioError& e) {
    return e.what();
  }
  return "";
}

const char* kStateSpace = R"(  state_space:
    A: [[-0.7724, 0, -18.9671], [1.9247, -19.9149, 7.7565], [69.1314, -23.8689, -2.5966]]
    B: [[0, 2.2582], [-23.8289, 1.5015], [-11.7532, -15.2855]]
    C: [[0, 1, 0], [0, 0, 1]]
    input_delays: [0, 0.02]
)";

}  // namespace tf_matrix_plant_test

using namespace tf_matrix_plant_test;

TEST_CASE("A 2x2 transfer-function matrix plant runs as the state space it came from", "[scenario][transfer_matrix]") {
  const auto tfm = scenario::LoadScenarioText(ConfigText(), "tfm.yaml");
  REQUIRE(tfm.plant.model.kind == scenario::ModelSpec::Kind::kTransferMatrix);
  CHECK(tfm.plant.model.A.rows() == 3);  // minimal: 12 appended states reduced to the McMillan degree
  CHECK(tfm.plant.model.input_delays == std::vector<double>{0.0, 0.02});
  const auto ss = scenario::LoadScenarioText(WithModel(kStateSpace), "ss.yaml");
  const auto a = RunOf(tfm), b = RunOf(ss);
  // The elements were printed to 10 significant digits; the traces agree to that rounding.
  for (const char* column : {"y_p", "y_r"}) {
    INFO(column);
    CHECK(MaxDifference(a.trace, b.trace, column) < 1e-9);  // measured 4e-11
  }
  for (const char* column : {"u_delta_a", "u_delta_r"}) {
    INFO(column);
    CHECK(MaxDifference(a.trace, b.trace, column) < 3e-9);  // measured 3e-10
  }
  // The roll-rate step is tracked (a closed loop, not two quiet traces).
  CHECK(a.trace.at(a.trace.num_rows() - 1, a.trace.column("y_p")) == Catch::Detail::Approx(0.5).margin(1e-9));
}

TEST_CASE("The matrix form survives --print-config", "[scenario][transfer_matrix]") {
  const auto s = scenario::LoadScenarioText(ConfigText(), "tfm.yaml");
  const auto again = scenario::LoadScenarioText(scenario::ToYaml(s), "again.yaml");
  REQUIRE(again.plant.model.kind == scenario::ModelSpec::Kind::kTransferMatrix);
  CHECK(again.plant.model.A == s.plant.model.A);
  CHECK(again.plant.model.input_delays == s.plant.model.input_delays);
  CHECK(again.plant.model.tf_matrix.at(1, 1).numerator == s.plant.model.tf_matrix.at(1, 1).numerator);
  CHECK(scenario::ToYaml(again) == scenario::ToYaml(s));
}

TEST_CASE("Malformed transfer-function matrices are refused where they are written", "[scenario][transfer_matrix]") {
  const auto two_rows = [](const std::string& den, const std::string& extra = "") {
    return WithModel("  transfer_function:\n    numerator: [[[1], [2]], [[3], [4]]]\n    denominator: " + den + "\n" +
                     extra);
  };
  CHECK(LoadError(two_rows("[1, 1]", "    dead_time: [[0.1, 0], [0.3, 0]]\n")).empty());  // fans u_1 out
  CHECK_THAT(LoadError(two_rows("[[[1, 1], [1, 2]]]")),
             Catch::Contains("plant.transfer_function.denominator") && Catch::Contains("numerator's 2 rows"));
  CHECK_THAT(LoadError(two_rows("[1, 1]", "    dead_time: [[0, 0]]\n")),
             Catch::Contains("dead_time") && Catch::Contains("one value or 2x2"));
  CHECK_THAT(
      LoadError(WithModel("  transfer_function:\n    numerator: [[[1], [2]], [[3]]]\n    denominator: [1, 1]\n")),
      Catch::Contains("plant.transfer_function.numerator[1]") && Catch::Contains("must have 2 elements"));
  CHECK_THAT(
      LoadError(WithModel("  transfer_function:\n    numerator: [[[1, 0, 0], [2]], [[3], [4]]]\n    denominator: [1, "
                          "1]\n")),
      Catch::Contains("plant.transfer_function.numerator[0][0]") && Catch::Contains("not proper"));
  // [[1, 2], [3, 4]]/(s + 1): a rank-two residue, two states.
  CHECK(LoadError(two_rows("[1, 1]", "  initial_state: [0, 0]\n")).empty());
  CHECK_THAT(LoadError(two_rows("[1, 1]", "  initial_state: [1, 0]\n")),
             Catch::Contains("plant.initial_state") && Catch::Contains("must be zero for a transfer-function matrix"));
  CHECK_THAT(
      LoadError(two_rows("[1, 1]", "  states: [{name: a}, {name: b}]\n")),
      Catch::Contains("plant.states") && Catch::Contains("state names can only be given for a state_space plant"));
}

TEST_CASE("Wood-Berry under DMC: the fanned-out plant against every element stepped exactly on its own",
          "[scenario][transfer_matrix]") {
  // With Δt = 1 min and whole-minute dead times each element is exactly the difference equation
  //   y_ij(k+1) = a_ij y_ij(k) + K_ij (1 − a_ij) u_j(k − d_ij),  a_ij = e^{−Δt/τ_ij},
  // no realisation, no channel and no ODE solver. A second design of the same controller is fed those
  // outputs; the run's trace (CVODE on the three-channel realisation) must give the same loop.
  const auto s = scenario::LoadScenarioFile(std::string(UAVMPC_SOURCE_DIR) + "/configs/wood_berry_dmc.yaml");
  const auto result = RunOf(s);
  const auto& tr = result.trace;
  auto run = scenario::BuildRun(s);
  REQUIRE(run.plant.num_control_inputs == 3);
  CHECK(run.plant.input_sources == std::vector<Index>{0, 1, 0});
  CHECK(run.plant.input_delays == std::vector<double>{1, 3, 7});
  auto& ctrl = *run.controller;
  const double K[2][2] = {{12.8, -18.9}, {6.6, -19.4}}, tau[2][2] = {{16.7, 21.0}, {10.9, 14.4}};
  const int d[2][2] = {{1, 3}, {7, 3}};
  double y[2][2] = {{0, 0}, {0, 0}};
  std::vector<Vector> u_history;
  Matrix window(2, ctrl.preview_length() + 1);
  double worst_y = 0, worst_u = 0, largest_u = 0;
  for (Index k = 0; k < tr.num_rows(); ++k) {
    Vector yk(2);
    yk << y[0][0] + y[0][1], y[1][0] + y[1][1];
    for (Index j = 0; j < window.cols(); ++j)
      for (Index o = 0; o < 2; ++o)
        window(o, j) = run.references[static_cast<std::size_t>(o)].Evaluate(sim::SampleTime(k + j, 1.0));
    const Vector u = ctrl.Step(yk, window, Vector(0));
    u_history.push_back(u);
    worst_y = std::max(
        {worst_y, std::abs(tr.at(k, tr.column("y_xd")) - yk(0)), std::abs(tr.at(k, tr.column("y_xb")) - yk(1))});
    worst_u = std::max(
        {worst_u, std::abs(tr.at(k, tr.column("u_reflux")) - u(0)), std::abs(tr.at(k, tr.column("u_steam")) - u(1))});
    largest_u = std::max(largest_u, u.cwiseAbs().maxCoeff());
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 2; ++j) {
        const Index lag = k - d[i][j];
        const double uj = lag >= 0 ? u_history[static_cast<std::size_t>(lag)](j) : 0.0;
        const double a = std::exp(-1.0 / tau[i][j]);
        y[i][j] = a * y[i][j] + K[i][j] * (1 - a) * uj;
      }
  }
  CHECK(worst_y < 1e-9);  // measured: below 1e-10
  CHECK(worst_u < 1e-9);
  CHECK(largest_u == Catch::Detail::Approx(0.6).margin(1e-9));  // the xd step drives reflux or steam onto its limit
  // The loop settles on both set-points (xd = 1, xb = -0.5 mol %) by the end.
  const Index last = tr.num_rows() - 1;
  CHECK(tr.at(last, tr.column("y_xd")) == Catch::Detail::Approx(1.0).margin(2e-3));
  CHECK(tr.at(last, tr.column("y_xb")) == Catch::Detail::Approx(-0.5).margin(2e-3));
  // ... on the inputs that hold them, G(0)⁻¹ [1; −0.5] with G(0) = [K_ij] (the dead times do not enter).
  Matrix G0(2, 2);
  G0 << K[0][0], K[0][1], K[1][0], K[1][1];
  const Vector u_ss = G0.partialPivLu().solve((Vector(2) << 1.0, -0.5).finished());
  CHECK(tr.at(last, tr.column("u_reflux")) == Catch::Detail::Approx(u_ss(0)).margin(2e-3));
  CHECK(tr.at(last, tr.column("u_steam")) == Catch::Detail::Approx(u_ss(1)).margin(2e-3));
}

TEST_CASE("A fanned-out plant: only dmc designs on it, and it survives --print-config", "[scenario][transfer_matrix]") {
  const std::string path = std::string(UAVMPC_SOURCE_DIR) + "/configs/wood_berry_dmc.yaml";
  const auto s = scenario::LoadScenarioFile(path);
  const auto again = scenario::LoadScenarioText(scenario::ToYaml(s), "printed.yaml");
  CHECK(scenario::ToYaml(again) == scenario::ToYaml(s));
  REQUIRE(again.plant.model.channels);
  CHECK(again.plant.model.channels->input_delays == std::vector<double>{1, 3, 7});
  // The model every other reader sees: the inputs' own (2 columns), the dead times dropped.
  CHECK(s.plant.model.B.cols() == 2);
  std::string text = scenario::ReadScenarioText(path);
  const auto at = text.find("controller:");
  REQUIRE(at != std::string::npos);
  text = text.substr(0, at) + "controller: {type: mpc, prediction_horizon: 10, control_horizon: 2}\n";
  CHECK_THAT(LoadError(text), Catch::Contains("does not support") && Catch::Contains("dead time"));
}
