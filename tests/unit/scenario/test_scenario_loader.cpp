// ScenarioLoader (one text, many override lists) against a fresh LoadScenarioText per call: the
// same effective scenario, and the same error, whatever the order of the calls.
#include <catch2/catch.hpp>
#include <string>
#include <vector>

#include "scenario/loader.hpp"

using namespace uavmpc::scenario;

namespace {

const std::string kSource = std::string(UAVMPC_SOURCE_DIR) + "/configs/paper_fig4.yaml";

/// The effective scenario, or the error's message.
template <typename Load>
std::string Outcome(Load load) {
  try {
    return ToYaml(load());
  } catch (const ScenarioError& e) {
    return std::string("error: ") + e.what();
  }
}

void RequireSame(ScenarioLoader& loader, const std::string& text, const std::vector<std::string>& overrides) {
  std::string list;
  for (const auto& o : overrides) list += " " + o;
  INFO("overrides:" << list);
  REQUIRE(Outcome([&] { return loader.Load(overrides); }) ==
          Outcome([&] { return LoadScenarioText(text, kSource, overrides); }));
}

}  // namespace

TEST_CASE("ScenarioLoader gives what a fresh load gives, the same keys over many calls", "[scenario][loader]") {
  const std::string text = ReadScenarioText(kSource);
  ScenarioLoader loader(text, kSource);
  // Past kLoadsPerParse, so the tree is parsed again on the way; the values change every call.
  for (int i = 0; i < ScenarioLoader::kLoadsPerParse + 20; ++i)
    RequireSame(loader, text,
                {"controller.move_weight=" + std::to_string(0.001 * (i + 1)),
                 "controller.target.enabled=" + std::string(i % 2 ? "true" : "false"),  // a map the first call creates
                 "plant.transfer_function.numerator[0]=" + std::to_string(1.0 + 0.01 * i)});
  // A different value of the overridden keys is taken every time (not the first call's).
  CHECK(ToYaml(loader.Load({"controller.move_weight=0.25", "controller.target.enabled=true",
                            "plant.transfer_function.numerator[0]=2"})) !=
        ToYaml(loader.Load({"controller.move_weight=0.5", "controller.target.enabled=true",
                            "plant.transfer_function.numerator[0]=2"})));
}

TEST_CASE("ScenarioLoader gives what a fresh load gives, changing keys and errors", "[scenario][loader]") {
  const std::string text = ReadScenarioText(kSource);
  ScenarioLoader loader(text, kSource);
  const std::vector<std::vector<std::string>> calls = {
      {"controller.move_weight=0.5"},
      {"controller.prediction_horizon=40"},  // another key: move_weight is back to the file's value
      {"controller.move_weight=0.5", "controller.prediction_horizon=40"},
      {},
      {"controller.move_weight=abc"},                              // not a number
      {"controller.move_weight=0.25"},                             // the same key after an error
      {"controller.constraints=5"},                                // a map replaced by a scalar: an error
      {"controller.constraints={delta_a: {max: 10}}"},             // the same key, a valid map
      {"controller.constraints={delta_a: {max: 20}}"},             //   and again
      {"plant.transfer_function.numerator[3]=1"},                  // no such element
      {"plant.transfer_function.numerator[0]=2"},                  // a list element
      {"controller.move_weight=0.5", "controller.move_weght=1"},   // a typo after a valid override
      {"controller.move_weight=0.5", "controller.move_weight=2"},  // the later one wins
      {"controller.move_weight=0.5", "controller.move_weight=3"},
      {"controller={type: dmc, model_horizon: 60}"},  // a whole block replaced
      {"controller={type: dmc, model_horizon: 50}"},
      {"controller.move_weight=0.5"},
  };
  for (int pass = 0; pass < 2; ++pass)
    for (const auto& overrides : calls) RequireSame(loader, text, overrides);
}

TEST_CASE("ScenarioLoader reports the file's errors as a fresh load does", "[scenario][loader]") {
  const std::string bad =
      "plant:\n  transfer_function: {numerator: [1], denominator: [1, 1]}\n  inputs: [{name: u}]\n"
      "  outputs: [{name: y}]\nsimulation: {duration: 1, sample_time: 0.1}\ncontroler: {}\n";
  ScenarioLoader loader(bad, "bad.yaml");
  for (int i = 0; i < 3; ++i) {
    std::string fresh, reused;
    try {
      LoadScenarioText(bad, "bad.yaml", {"simulation.duration=2"});
    } catch (const ScenarioError& e) {
      fresh = e.what();
    }
    try {
      loader.Load({"simulation.duration=2"});
    } catch (const ScenarioError& e) {
      reused = e.what();
    }
    CHECK_FALSE(fresh.empty());
    CHECK(reused == fresh);
  }
}
