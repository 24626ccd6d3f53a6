// uavmpc validate SCENARIO [--set k=v]...: load, check and design without running.
#include <fmt/format.h>

#include <memory>

#include "app.hpp"
#include "exit_codes.hpp"
#include "scenario/build.hpp"
#include "scenario/loader.hpp"

namespace uavmpc::app {

void RegisterValidate(CLI::App& app, Context& ctx) {
  struct Options {
    std::string scenario;
    std::vector<std::string> overrides;
  };
  auto opt = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("validate", "Check a scenario and its controller design without running it");
  cmd->add_option("scenario", opt->scenario, "Scenario YAML file")->required();
  cmd->add_option("--set", opt->overrides, "Override a scenario key: key.path=value; repeatable")->take_all();
  cmd->callback([opt, &ctx] {
    ctx.action = [opt] {
      const scenario::Scenario s = scenario::LoadScenarioFile(opt->scenario, opt->overrides);
      const auto setup = scenario::BuildRun(s);  // the controller design is part of validation
      for (const auto& w : setup.warnings) fmt::print(stderr, "warning: {}\n", w);
      fmt::print("{}: valid ({} input(s), {} output(s), {} disturbance(s), {} samples of {} s)\n", opt->scenario,
                 s.plant.inputs.size(), s.plant.outputs.size(), s.disturbances.size(),
                 sim::NumSamples(s.simulation.duration, s.simulation.sample_time), s.simulation.sample_time);
      for (const auto& line : scenario::ControllerDesignSummary(s.controller, *setup.controller))
        fmt::print("  {}\n", line);
      for (const auto& line : scenario::FaultSummary(s)) fmt::print("  {}\n", line);
      return static_cast<int>(kOk);
    };
  });
}

}  // namespace uavmpc::app
