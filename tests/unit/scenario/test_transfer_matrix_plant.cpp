// plant.transfer_function in the matrix form (issue 15, item 5): the shipped 2x2 config against the same
// plant written as the state space it was computed from (paper eq. 48's rate subsystem, the rudder delay as
// an input delay), the --print-config round trip of the matrix form, and the loader's refusals.
#include <catch2/catch.hpp>
#include <string>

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
  CHECK_THAT(LoadError(two_rows("[1, 1]", "    dead_time: [[0.1, 0], [0.3, 0]]\n")),
             Catch::Contains("plant.transfer_function.dead_time") &&
                 Catch::Contains("elements (1,1) and (2,1) have dead times 0.1 s and 0.3 s"));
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
