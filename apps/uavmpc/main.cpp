// uavmpc: model predictive control of small fixed-wing UAVs, from YAML scenarios.
// This file builds the command line from the subcommands (cmd_*.cpp) and maps every error to its
// exit code (exit_codes.hpp).
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <exception>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <utility>

#include "app.hpp"
#include "batch/grid.hpp"
#include "batch/plot.hpp"
#include "core/deadline.hpp"
#include "core/error.hpp"
#include "exit_codes.hpp"
#include "io/staged_file.hpp"
#include "scenario/loader.hpp"
#include "uavmpc_version.hpp"

namespace uavmpc::app {
std::string DidYouMean(const std::string& word, const std::vector<std::string>& candidates,
                       const std::string& otherwise) {
  std::string best;
  int best_d = 1 << 30;
  for (const auto& c : candidates) {
    const int d = scenario::EditDistance(word, c);
    if (d < best_d) best_d = d, best = c;
  }
  if (!best.empty() && best_d <= std::max<int>(2, static_cast<int>(word.size()) / 3))
    return "; did you mean '" + best + "'?";
  return otherwise;
}

void Emit(const std::string& path, const std::string& content) { io::WriteFileAtomic(path, content); }

std::string ReadOptionFile(const std::string& path, const char* option) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw batch::UsageError(std::string(option) + " " + path + ": cannot read");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<batch::UncertainParameter> UncertainParameters(const std::vector<std::string>& specs,
                                                           const std::string& file, bool have_seeds) {
  std::vector<batch::UncertainParameter> out;
  for (const auto& u : specs) out.push_back(batch::ParseUncertainParameter(u));
  if (!file.empty())
    for (auto& u : batch::ParseUncertainFile(ReadOptionFile(file, "--uncertain-file"), file))
      out.push_back(std::move(u));
  if (!out.empty() && !have_seeds)
    throw batch::UsageError("--uncertain needs --seeds FIRST:LAST (one draw of every parameter per seed)");
  return out;
}
}  // namespace uavmpc::app

int main(int argc, char** argv) {
  using namespace uavmpc;
  const std::string version = std::string("uavmpc ") + UAVMPC_VERSION + " (" + UAVMPC_GIT_REVISION + ")";
  // A bare --version is answered before the command line is built: CLI11 reports its version flag
  // by throwing, and the unwinding reads pages of the binary nothing else of this answer needs
  // (issue 16: the start-up alone against /bin/true; docs/performance.md, "Whole process").
  if (argc == 2 && std::string(argv[1]) == "--version") {
    std::fputs((version + "\n").c_str(), stdout);
    return std::fflush(stdout) == 0 ? 0 : 1;
  }
  // A tool without tune's search (the static PIE) hands `tune` over before CLI11 sees anything, so
  // that the helper parses exactly what the user typed (apps/uavmpc/tune_helper.cpp).
  if (argc > 1 && std::string(argv[1]) == "tune")
    if (const app::TuneForwarder forward = app::TuneRunsElsewhere()) return forward(argv);
  CLI::App app{"uavmpc: model predictive control of small fixed-wing UAVs in flight-path tracking missions"};
  app.set_version_flag("--version", version);
  app.require_subcommand(1);
  app.footer(
      "Exit codes: 0 ok, 2 invalid scenario, 3 numerical failure, 4 I/O error, 5 no feasible point (tune),\n"
      "6 the closed loop diverged (run; trace and summary written), 7 points missing (collect --require-complete),\n"
      "8 a requirement not met (report; the report is written), "
      "64 usage error, 69 gnuplot or uavmpc-tune missing (plot, tune), "
      "70 internal error, 124 --timeout reached.");

  app::Context ctx;
  ctx.argv = argv;
  for (int i = 0; i < argc; ++i) ctx.command_line += (i ? " " : "") + std::string(argv[i]);
  // Registering a subcommand's options costs more than the rest of a short run (CLI11 parses every
  // option name; 1.1 M instructions for all ten): register only the one invoked when argv[1] names
  // it, all of them otherwise (help, usage errors; a bare --version is answered above).
  using Register = void (*)(CLI::App&, app::Context&);
  const std::pair<const char*, Register> commands[] = {
      {"run", app::RegisterRun},     {"validate", app::RegisterValidate}, {"info", app::RegisterInfo},
      {"sweep", app::RegisterSweep}, {"collect", app::RegisterCollect},   {"compare", app::RegisterCompare},
      {"plot", app::RegisterPlot},   {"analyze", app::RegisterAnalyze},   {"metrics", app::RegisterMetrics},
      {"tune", app::RegisterTune},   {"report", app::RegisterReport}};
  const std::string first = argc > 1 ? argv[1] : "";
  const auto invoked = std::find_if(std::begin(commands), std::end(commands),
                                    [&first](const auto& command) { return first == command.first; });
  if (invoked != std::end(commands))
    invoked->second(app, ctx);
  else
    for (const auto& [name, add] : commands) add(app, ctx);

  // A command name that is none of them: say so in the `error:` form of every other error, with
  // the nearest command (CLI11 would only say "A subcommand is required").
  if (invoked == std::end(commands)) {
    std::vector<std::string> names;
    for (const auto& command : commands) names.emplace_back(command.first);
    if (argc < 2) {
      fmt::print(stderr, "error: a command is required: one of {}\nRun 'uavmpc --help' for more information.\n",
                 fmt::join(names, ", "));
      return app::kUsageError;
    }
    if (first[0] != '-') {
      fmt::print(stderr, "error: unknown command '{}'{}\nRun 'uavmpc --help' for more information.\n", first,
                 app::DidYouMean(first, names, fmt::format("; the commands are {}", fmt::join(names, ", "))));
      return app::kUsageError;
    }
  }

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    // The `error:` form, naming the command, with the nearest option for a mistyped one.
    const CLI::App* sub = app.get_subcommands().empty() ? &app : app.get_subcommands().front();
    std::string message = e.what(), hint;
    if (dynamic_cast<const CLI::ExtrasError*>(&e) != nullptr) {
      std::vector<std::string> options;
      for (const CLI::Option* o : sub->get_options())
        for (const auto& name : o->get_lnames()) options.push_back("--" + name);
      for (const auto& extra : sub->remaining())
        if (extra.rfind("--", 0) == 0) {
          hint = app::DidYouMean(extra.substr(0, extra.find('=')), options, "");
          break;
        }
    }
    const std::string who = sub == &app ? "uavmpc" : "uavmpc " + sub->get_name();
    fmt::print(stderr, "error: {}: {}{}\nRun '{} --help' for more information.\n", who, message, hint, who);
    return app::kUsageError;
  }

  try {
    return ctx.action ? ctx.action() : app::kUsageError;
  } catch (const batch::UsageError& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return app::kUsageError;
  } catch (const batch::ToolMissing& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return app::kUnavailable;
  } catch (const batch::PlotFailed& e) {
    fmt::print(stderr, "internal error (please report): {}\n", e.what());
    return app::kInternalError;
  } catch (const TimeLimitExceeded& e) {
    fmt::print(stderr, "error: {}; no output was written\n", e.what());
    return app::kTimeLimit;
  } catch (const io::OutputConflict& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return app::kScenarioError;
  } catch (const scenario::ScenarioError& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return app::kScenarioError;
  } catch (const NumericalError& e) {
    fmt::print(stderr, "numerical error: {}\n", e.what());
    return app::kNumericalError;
  } catch (const IoError& e) {
    fmt::print(stderr, "I/O error: {}\n", e.what());
    return app::kIoError;
  } catch (const std::exception& e) {
    fmt::print(stderr, "internal error (please report): {}\n", e.what());
    return app::kInternalError;
  }
}
