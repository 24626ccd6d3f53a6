// uavmpc compare A.yaml B.yaml ... [-o DIR] [--set k=v]... [--kpi PREFIX]... [--no-plot]
// The same task (plant, disturbances, references, simulation, output options) with several
// controllers: one run each, a KPI table side by side on stdout, and in DIR one directory per
// controller, compare.csv, compare.json and an overlay plot compare.svg (lib/batch/compare.hpp).
#include <fmt/format.h>

#include <filesystem>
#include <memory>

#include "app.hpp"
#include "batch/compare.hpp"
#include "batch/plot.hpp"
#include "exit_codes.hpp"

namespace uavmpc::app {

void RegisterCompare(CLI::App& app, Context& ctx) {
  struct Options {
    std::vector<std::string> files, overrides, kpis, variants;
    std::string dir;
    bool no_plot = false, quiet = false, all = false;
  };
  auto opt = std::make_shared<Options>();
  auto* cmd =
      app.add_subcommand("compare", "Run one task with several controllers and tabulate their KPIs side by side");
  cmd->add_option("scenarios", opt->files, "Scenario YAML files (same task, different controllers)")->required();
  cmd->add_option("-o,--output", opt->dir, "Directory for traces, summaries, compare.csv/json and compare.svg");
  cmd->add_option("--set", opt->overrides, "Override a key in every scenario: key.path=value; repeatable")->take_all();
  cmd->add_option("--variant", opt->variants,
                  "A controller variant of the first scenario, 'LABEL:key.path=value;key.path=value' (its own column, "
                  "run with the common --set overrides then these); repeatable")
      ->take_all();
  cmd->add_option("--kpi", opt->kpis,
                  "Show only KPIs starting with this prefix in the table (e.g. p. or qp.); repeatable");
  cmd->add_flag("--all", opt->all,
                "Show every KPI (default: the headline set: step indices, saturation, effort, QP failures, mission)");
  cmd->add_flag("--no-plot", opt->no_plot, "Do not draw the overlay plot");
  cmd->add_flag("-q,--quiet", opt->quiet, "No warnings");
  cmd->callback([opt, &ctx] {
    ctx.action = [opt, &ctx] {
      batch::CompareOptions co;
      co.files = opt->files;
      co.overrides = opt->overrides;
      co.dir = opt->dir;
      co.command_line = ctx.command_line;
      for (const auto& v : opt->variants) co.variants.push_back(batch::ParseVariant(v));
      const auto r = batch::RunCompare(co);
      std::size_t hidden = 0;
      const std::string table = batch::FormatCompareTable(r, opt->kpis, opt->all, &hidden);
      std::fwrite(table.data(), 1, table.size(), stdout);
      std::fflush(stdout);
      if (hidden > 0 && opt->kpis.empty() && !opt->quiet)
        fmt::print(stderr, "({} more KPIs: --all, or --kpi PREFIX; all of them are in compare.csv with -o DIR)\n",
                   hidden);
      for (const auto& e : r.entries)
        if (e.status != "ok" && !opt->quiet)
          fmt::print(stderr, "warning: {} ({}) failed: {}\n", e.label, e.file, e.error);
      if (!opt->dir.empty() && !opt->no_plot) {
        std::vector<batch::TraceInput> traces;
        for (const auto& e : r.entries)
          if (!e.trace_path.empty()) traces.push_back({e.trace_path, e.label});
        const std::string out = (std::filesystem::path(opt->dir) / "compare.svg").string();
        if (batch::FindOnPath("gnuplot").empty()) {
          if (!opt->quiet)
            fmt::print(stderr, "warning: gnuplot is not installed: no overlay plot (apt-get install gnuplot-nox)\n");
        } else if (!traces.empty()) {
          batch::PlotOptions po;
          po.title = "compare: " + [&] {
            std::string t;
            for (const auto& e : r.entries) t += (t.empty() ? "" : " vs ") + e.label;
            return t;
          }();
          for (const auto& w :
               batch::RenderPlot(out, [&](const std::string& tmp) { return batch::TracePlotScript(traces, tmp, po); }))
            if (!opt->quiet) fmt::print(stderr, "gnuplot: {}\n", w);
        }
      }
      return static_cast<int>(kOk);
    };
  });
}

}  // namespace uavmpc::app
