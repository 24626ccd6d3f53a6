// Scenario loading: defaults, overrides, round trip of the effective configuration, plant assembly.
#include <catch2/catch.hpp>

#include "models/continuous_lti.hpp"
#include "scenario/build.hpp"
#include "scenario/limits.hpp"
#include "scenario/loader.hpp"

using namespace uavmpc;
using namespace uavmpc::scenario;
using Approx = Catch::Detail::Approx;

namespace {
const char* kMinimal = R"(
plant:
  transfer_function: {numerator: [1.1965], denominator: [0.0502, 1]}
  inputs: [{name: delta_a, unit: deg}]
  outputs: [{name: p, unit: deg/s}]
disturbances:
  - {name: D, unit: "1", output: p, filter: {transfer_function: {numerator: [0.1], denominator: [0.01, 1]}},
     signal: {type: step, time: 3, value: 10}}
references:
  p: {type: step, value: 5}
simulation: {duration: 6, sample_time: 0.1}
controller: {type: dmc, model_horizon: 60}
)";

std::string ErrorOf(const std::string& text, const std::vector<std::string>& overrides = {}) {
  try {
    LoadScenarioText(text, "s.yaml", overrides);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST_CASE("Defaults are filled in", "[scenario]") {
  const Scenario s = LoadScenarioText(kMinimal, "minimal.yaml");
  CHECK(s.name == "minimal");
  CHECK(std::get<DmcSpec>(s.controller).prediction_horizon == 10);
  CHECK(std::get<DmcSpec>(s.controller).control_horizon == std::vector<int>{2});
  CHECK(std::get<DmcSpec>(s.controller).output_weight.at("p") == HorizonValues{1.0});
  CHECK(std::get<DmcSpec>(s.controller).move_weight.at("delta_a") == HorizonValues{0.1});
  CHECK(s.simulation.integrator.relative_tolerance == 1e-11);
  CHECK(std::get<DmcSpec>(s.controller).preview);
  CHECK(s.references.at("p").Evaluate(0.0) == 5.0);
  REQUIRE(s.disturbances.size() == 1);
  CHECK(s.disturbances[0].signal.Evaluate(2.9) == 0.0);
  CHECK(s.disturbances[0].signal.Evaluate(3.0) == 10.0);
}

TEST_CASE("The effective configuration round-trips", "[scenario]") {
  const Scenario s = LoadScenarioText(kMinimal, "minimal.yaml", {"controller.control_horizon=[1, 3]"});
  const std::string once = ToYaml(s);
  const std::string twice = ToYaml(LoadScenarioText(once, "minimal.yaml"));
  CHECK(once == twice);
}

TEST_CASE("Overrides are validated like the file and located at --set", "[scenario]") {
  const Scenario s =
      LoadScenarioText(kMinimal, "s.yaml", {"controller.prediction_horizon=30", "simulation.integrator.method=adams"});
  CHECK(std::get<DmcSpec>(s.controller).prediction_horizon == 30);
  CHECK(s.simulation.integrator.method == ode::Method::kAdams);
  CHECK(ErrorOf(kMinimal, {"controller.prediction_horizon=0"}) ==
        "--set controller.prediction_horizon=0: controller.prediction_horizon: must be >= 1 (got '0')");
  CHECK(ErrorOf(kMinimal, {"controller.prediction_horizont=5"}).find("did you mean 'prediction_horizon'") !=
        std::string::npos);
  CHECK(ErrorOf(kMinimal, {"disturbances[0].signal.value=abc"}).find("--set disturbances[0].signal.value=abc") == 0);
  CHECK(ErrorOf(kMinimal, {"noequals"}).find("key.path=value") != std::string::npos);
}

TEST_CASE("Errors name the file, line and column of the offending key", "[scenario]") {
  std::string text = kMinimal;
  text.replace(text.find("model_horizon: 60"), 17, "model_horizon: -1");
  CHECK(ErrorOf(text) == "s.yaml:12:40: controller.model_horizon: must be >= 1 (got '-1')");
}

TEST_CASE("The plant ODE carries the disturbance filter as states, outputs add", "[scenario]") {
  const Scenario s = LoadScenarioText(kMinimal, "s.yaml");
  const auto plant = BuildPlant(s);
  CHECK(plant.model.num_states() == 2);
  CHECK(plant.model.num_inputs() == 2);
  CHECK(plant.num_control_inputs == 1);
  const Matrix G = plant.model.DcGain();
  CHECK(G(0, 0) == Approx(1.1965));
  CHECK(G(0, 1) == Approx(0.1));
}

TEST_CASE("ScalarAtKeyPath reads a scalar at a --set key path and nothing elsewhere", "[scenario]") {
  const std::string text = "a:\n  b: 3\n  c: [x, {d: 1.5}]\n  m: {k: v}\n";
  CHECK(ScalarAtKeyPath(text, "a.b") == std::optional<std::string>("3"));
  CHECK(ScalarAtKeyPath(text, "a.c[1].d") == std::optional<std::string>("1.5"));
  CHECK(ScalarAtKeyPath(text, "a.c.0") == std::optional<std::string>("x"));
  CHECK_FALSE(ScalarAtKeyPath(text, "a.m"));     // a map
  CHECK_FALSE(ScalarAtKeyPath(text, "a.c"));     // a list
  CHECK_FALSE(ScalarAtKeyPath(text, "a.c[2]"));  // no such element
  CHECK_FALSE(ScalarAtKeyPath(text, "a.z"));
  CHECK_FALSE(ScalarAtKeyPath(text, "a.b.c"));  // below a scalar
  CHECK_FALSE(ScalarAtKeyPath(text, ""));
  CHECK_FALSE(ScalarAtKeyPath("a: [", "a"));  // not YAML
}

TEST_CASE("The effective configuration writes a diagonal weight matrix by its diagonal", "[scenario]") {
  // A diagonal state_weight and observer noise of a laguerre controller (earlier versions wrote
  // the first column instead of the diagonal, so the printed scenario ran a different design).
  std::string laguerre = kMinimal;
  laguerre.replace(laguerre.find("controller: {type: dmc, model_horizon: 60}"),
                   std::string("controller: {type: dmc, model_horizon: 60}").size(),
                   "controller: {type: laguerre, pole: 10, terms: 3, horizon: 0.5, state_weight: [1, 2], "
                   "state: observer, observer: {process_noise: [1, 3], measurement_noise: 0.01}}");
  const Scenario s = LoadScenarioText(laguerre, "l.yaml");
  const std::string once = ToYaml(s);
  CHECK(once.find("state_weight: [1, 2]") != std::string::npos);
  CHECK(once.find("process_noise: [1, 3]") != std::string::npos);
  const Scenario again = LoadScenarioText(once, "l.yaml");
  const auto& l = std::get<LaguerreSpec>(again.controller);
  CHECK(l.state_weight(1, 1) == 2.0);
  CHECK(l.process_noise(1, 1) == 3.0);
  CHECK(ToYaml(again) == once);
}

TEST_CASE("Signal names are checked by a loop, not a recursive regex", "[scenario]") {
  // A 100 000-character name: std::regex recursed once per character and overflowed the stack.
  // Names are now at most limits::kMaxStringBytes long, and checked by a loop up to that length.
  std::string text = kMinimal;
  const std::string longest(limits::kMaxStringBytes, 'a');
  text.replace(text.find("name: delta_a"), 13, "name: " + longest);
  const Scenario s = LoadScenarioText(text, "s.yaml");
  CHECK(s.plant.inputs.at(0).name == longest);
  std::string bad = kMinimal;
  bad.replace(bad.find("name: delta_a"), 13, "name: " + longest.substr(1) + "-");
  const std::string message = ErrorOf(bad);
  CHECK(message.find("plant.inputs[0].name: must be an identifier (letters, digits, _) (got 'aaaa") !=
        std::string::npos);
  CHECK(message.find("(4096 bytes)") != std::string::npos);  // the echo is abbreviated
  CHECK(message.size() < 400);
  std::string huge = kMinimal;
  huge.replace(huge.find("name: delta_a"), 13, "name: " + std::string(100000, 'a'));
  CHECK(ErrorOf(huge).find("a value of 100000 bytes; a string has at most 4096") != std::string::npos);
  CHECK(ErrorOf(kMinimal, {"plant.outputs[0].name=9p"}) ==
        "--set plant.outputs[0].name=9p: plant.outputs[0].name: must be an identifier (letters, digits, _) (got '9p')");
}
