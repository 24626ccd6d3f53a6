// uavmpc info SCENARIO [--set k=v]... [--json]: the controller's design report (io/design_report.hpp).
#include <fmt/format.h>

#include <memory>

#include "app.hpp"
#include "exit_codes.hpp"
#include "io/design_report.hpp"
#include "scenario/build.hpp"
#include "scenario/loader.hpp"

namespace uavmpc::app {

void RegisterInfo(CLI::App& app, Context& ctx) {
  struct Options {
    std::string scenario;
    std::vector<std::string> overrides;
    bool json = false;
  };
  auto opt = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("info", "Print the controller's design report (gains, eigenvalues, warnings)");
  cmd->add_option("scenario", opt->scenario, "Scenario YAML file")->required();
  cmd->add_option("--set", opt->overrides, "Override a scenario key: key.path=value; repeatable")->take_all();
  cmd->add_flag("--json", opt->json, "Print the report as JSON");
  cmd->callback([opt, &ctx] {
    ctx.action = [opt] {
      const auto s = scenario::LoadScenarioFile(opt->scenario, opt->overrides);
      const auto setup = scenario::BuildRun(s);
      const std::string report = io::DesignReport(s, setup, opt->json ? nullptr : stdout);
      if (opt->json) fmt::print("{}\n", report);
      return static_cast<int>(kOk);
    };
  });
}

}  // namespace uavmpc::app
