// Scenario schema of `controller.type: mpc` (lib/scenario/src/controllers/mpc.cpp): defaults, per-signal
// values, the settings handed to the controller, and the --print-config round trip.
#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "control/mpc/discrete_mpc_controller.hpp"
#include "scenario/build.hpp"
#include "scenario/loader.hpp"

using namespace uavmpc;
using namespace uavmpc::scenario;

namespace {
const char* kLateral = R"(
plant:
  state_space:
    A: [[-0.7724, 0, -18.9671, 9.0867], [1.9247, -19.9149, 7.7565, 0], [69.1314, -23.8689, -2.5966, 0], [0, 1, 0, 0]]
    B: [[0, 2.2582], [-23.8289, 1.5015], [-11.7532, -15.2855], [0, 0]]
    C: [[0, 0, 0, 1], [1, 0, 0, 0]]
  inputs: [{name: delta_a, unit: rad}, {name: delta_r, unit: rad}]
  outputs: [{name: phi, unit: rad}, {name: v, unit: m/s}]
references: {phi: 0.1, v: 0}
simulation: {duration: 1, sample_time: 0.01}
controller:
  type: mpc
)";
}  // namespace

TEST_CASE("MPC scenario: defaults and the controller settings", "[scenario]") {
  const auto s = LoadScenarioText(kLateral, "lateral.yaml");
  const auto& m = std::get<MpcSpec>(s.controller);
  CHECK(m.prediction_horizon == 10);
  CHECK(m.control_horizon == 3);
  CHECK(m.laguerre_pole.empty());
  CHECK(m.output_weight.at("v") == 1.0);
  CHECK(m.move_weight.at("delta_r") == 0.1);
  CHECK(m.exponential_weight == 1.0);
  CHECK(m.exponential_weighting == "stable");
  CHECK(std::isinf(m.constraints.at("delta_a").move_max[0]));
  const auto c = BuildDiscreteMpcSettings(s);
  CHECK(c.design.Q.rows() == 6);
  CHECK(c.design.Q(4, 4) == 1.0);  // φ, after the four Δx_m entries
  CHECK(c.design.Q.trace() == 2.0);
  auto setup = BuildRun(s);
  REQUIRE(dynamic_cast<control::DiscreteMpcController*>(setup.controller.get()) != nullptr);
  CHECK(setup.controller->wants_plant_state());
  CHECK(setup.controller->preview_length() == 10);
}

TEST_CASE("MPC scenario: Laguerre moves, weights and limits per signal round-trip through print-config", "[scenario]") {
  const std::vector<std::string> set = {
      "controller.laguerre_pole={delta_a: 0.5, delta_r: 0.7}",
      "controller.terms=[4]",
      "controller.terms=4",
      "controller.output_weight={phi: 2, v: 0.1}",
      "controller.exponential_weight=1.2",
      "controller.exponential_weighting=plain",
      "controller.prediction_horizon=30",
      "controller.constraints={delta_a: {min: -0.4, max: 0.4, move_max: 0.03}, phi: {max: 0.7}}",
      "controller.constraint_horizon=5",
      "controller.soft_output_limits=true",
      "controller.preview=false"};
  const auto s = LoadScenarioText(kLateral, "lateral.yaml", set);
  const auto& m = std::get<MpcSpec>(s.controller);
  CHECK(m.laguerre_pole.at("delta_r") == 0.7);
  CHECK(m.terms.at("delta_a") == 4);
  CHECK(m.constraints.at("phi").max[0] == 0.7);
  const auto again = LoadScenarioText(ToYaml(s), "again.yaml");
  CHECK(ToYaml(again) == ToYaml(s));
  const auto c = BuildDiscreteMpcSettings(again);
  CHECK(c.design.laguerre_pole == std::vector<double>{0.5, 0.7});
  CHECK(c.design.terms == std::vector<int>{4, 4});
  CHECK(c.design.alpha == 1.2);
  CHECK(c.design.weighting == control::mpc::ExponentialWeighting::kPlain);
  CHECK(c.du_max(0) == 0.03);
  CHECK(std::isinf(c.du_max(1)));
  CHECK(c.y_max(0) == 0.7);
  CHECK(c.constraint_horizon == 5);
  CHECK_FALSE(c.preview);
  control::DiscreteMpcController ctl(ToLti(again.plant.model).model, c);
  CHECK(ctl.num_variables() == 9);  // 2 × 4 η + slack
  CHECK(ctl.preview_length() == 0);
}

TEST_CASE("MPC scenario: errors are located at the key", "[scenario]") {
  CHECK_THROWS_WITH(LoadScenarioText(kLateral, "lateral.yaml", {"controller.terms=3"}),
                    Catch::Contains("laguerre_pole and terms go together"));
  CHECK_THROWS_WITH(
      LoadScenarioText(kLateral, "lateral.yaml", {"controller.laguerre_pole={delta_x: 0.5}", "controller.terms=2"}),
      Catch::Contains("unknown signal; did you mean 'delta_a'?"));
  CHECK_THROWS_WITH(LoadScenarioText(kLateral, "lateral.yaml", {"controller.control_horizon=11"}),
                    Catch::Contains("controller.control_horizon: must not exceed the prediction horizon 10"));
}

TEST_CASE("MPC scenario: control_horizon as blocks, and a one-element list read as Nc as for dmc", "[scenario]") {
  const auto one = LoadScenarioText(kLateral, "lateral.yaml", {"controller.control_horizon=[4]"});
  CHECK(std::get<MpcSpec>(one.controller).control_horizon == 4);
  CHECK(std::get<MpcSpec>(one.controller).move_blocks.empty());
  const auto blocks = LoadScenarioText(kLateral, "lateral.yaml", {"controller.control_horizon=[1, 2, 4]"});
  CHECK(std::get<MpcSpec>(blocks.controller).move_blocks == std::vector<int>{1, 2, 4});
  const auto again = LoadScenarioText(ToYaml(blocks), "again.yaml");  // --print-config round trip
  CHECK(std::get<MpcSpec>(again.controller).move_blocks == std::vector<int>{1, 2, 4});
  CHECK(BuildDiscreteMpcSettings(again).design.move_blocks == std::vector<int>{1, 2, 4});
  CHECK_THROWS_WITH(
      LoadScenarioText(kLateral, "lateral.yaml", {"controller.control_horizon=[11]"}),
      Catch::Contains("controller.control_horizon") && Catch::Contains("must not exceed the prediction horizon 10"));
}
