// uavmpc collect DIR [-o FILE|-] [-q]: build DIR/summary.csv from the point directories of a sweep
// (after `sweep --emit-jobs` jobs ran elsewhere, or to rebuild it). Format: lib/batch/sweep.hpp.
#include <fmt/format.h>

#include <cstdio>
#include <memory>

#include "app.hpp"
#include "batch/sweep.hpp"
#include "exit_codes.hpp"

namespace uavmpc::app {

void RegisterCollect(CLI::App& app, Context& ctx) {
  struct Options {
    std::string dir, output;
    bool quiet = false, require_complete = false;
  };
  auto opt = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("collect", "Build a sweep's summary.csv from its point directories");
  cmd->add_option("dir", opt->dir, "Sweep directory")->required();
  cmd->add_option("-o,--output", opt->output, "Where to write the table ('-' for stdout; default DIR/summary.csv)");
  cmd->add_flag("-q,--quiet", opt->quiet, "No warning about failed or missing points");
  cmd->add_flag("--require-complete", opt->require_complete,
                "Exit 7 when a point is missing (not run, or killed): for a campaign's final collect step");
  cmd->callback([opt, &ctx] {
    ctx.action = [opt] {
      const bool to_stdout = opt->output == "-";
      const auto r = batch::Collect(opt->dir, to_stdout ? "" : opt->output,
                                    to_stdout ? std::function<void(const std::string&)>([](const std::string& s) {
                                      std::fwrite(s.data(), 1, s.size(), stdout);
                                    })
                                              : std::function<void(const std::string&)>());
      std::fflush(stdout);
      if (!opt->quiet && (r.failed || r.missing || r.diverged))
        fmt::print(stderr,
                   "warning: {} of {} point(s): {} failed, {} diverged, {} missing (not run, or failed without an "
                   "exit code)\n",
                   r.failed + r.missing + r.diverged, r.points, r.failed, r.diverged, r.missing);
      if (!r.missing_points.empty()) {  // name them: a cluster campaign must know what to rerun
        std::string names;
        for (std::size_t i = 0; i < r.missing_points.size() && i < 20; ++i)
          names += (i ? ", " : "") + r.missing_points[i];
        if (r.missing_points.size() > 20) names += fmt::format(", … ({} in all)", r.missing_points.size());
        fmt::print(stderr,
                   "missing: {}/points/{{{}}}; the same sweep command with --resume --emit-jobs lists their jobs\n",
                   opt->dir, names);
        return static_cast<int>(opt->require_complete ? kIncomplete : kOk);
      }
      return static_cast<int>(kOk);
    };
  });
}

}  // namespace uavmpc::app
