// uavmpc report SCENARIO.yaml|DIR -o report.html [--set k=v]... [--require METRIC<=V]... [--title T]
// One self-contained HTML sign-off report of a scenario (lib/batch/report.hpp): the run, the
// design, requirements with pass/fail, time- and frequency-domain figures and indices, margins,
// flying qualities and provenance. Exit 8 when a requirement is not met (the report is written).
#include <fmt/format.h>

#include <filesystem>
#include <memory>

#include "app.hpp"
#include "batch/report.hpp"
#include "exit_codes.hpp"
#include "io/staged_file.hpp"

namespace uavmpc::app {

void RegisterReport(CLI::App& app, Context& ctx) {
  struct Options {
    std::string scenario, output, title;
    std::vector<std::string> overrides, requirements;
    bool quiet = false;
  };
  auto opt = std::make_shared<Options>();
  auto* cmd = app.add_subcommand(
      "report", "Write a self-contained HTML sign-off report of a scenario (figures, indices, margins, requirements)");
  cmd->add_option("scenario", opt->scenario,
                  "Scenario YAML file, or a compare, sweep or run directory (compare.json, sweep.json, scenario.yaml)")
      ->required();
  cmd->add_option("-o,--output", opt->output, "The HTML file to write ('-' for stdout)")->required();
  cmd->add_option("--set", opt->overrides, "Override a scenario key: key.path=value; repeatable")->take_all();
  cmd->add_option("--require", opt->requirements,
                  "A requirement METRIC<=V or METRIC>=V (the metrics of `uavmpc tune`); repeatable")
      ->take_all();
  cmd->add_option("--title", opt->title, "Report title (default: '<scenario name>: design report')");
  cmd->add_flag("-q,--quiet", opt->quiet, "No warnings");
  cmd->callback([opt, &ctx] {
    ctx.action = [opt, &ctx] {
      io::CheckOutputs({opt->scenario}, {opt->output});
      io::StagedFile out(opt->output);  // checked before the run; published only when complete
      batch::ReportOptions ro;
      ro.scenario_path = opt->scenario;
      ro.overrides = opt->overrides;
      ro.requirements = opt->requirements;
      ro.command_line = ctx.command_line;
      ro.title = opt->title;
      const batch::ReportResult r = std::filesystem::is_directory(opt->scenario)
                                        ? batch::BuildDirectoryReport(ro, opt->scenario)
                                        : batch::BuildScenarioReport(ro);
      out.Write(r.html);
      out.Commit();
      if (!opt->quiet)
        for (const auto& w : r.warnings) fmt::print(stderr, "warning: {}\n", w);
      return static_cast<int>(r.all_met ? kOk : kRequirementsNotMet);
    };
  });
}

}  // namespace uavmpc::app
