#pragma once
/// Shared by the subcommands of the uavmpc command-line tool (apps/uavmpc/cmd_*.cpp).
/// Each subcommand file defines one Register<Name>(CLI::App&, Context&) that adds its subcommand
/// and sets a callback returning an exit code; main.cpp calls them all and maps exceptions to the
/// exit codes of exit_codes.hpp.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdlib>
#include <functional>
#include <string>
#include <vector>

#include "batch/montecarlo.hpp"

namespace uavmpc::app {

struct Context {
  std::string command_line;     ///< the whole command line, for provenance
  char** argv = nullptr;        ///< main's argv (a command run by a helper executable passes it on)
  std::function<int()> action;  ///< set by the chosen subcommand's callback
};

/// Writes content to path atomically, or to stdout for "-".
void Emit(const std::string& path, const std::string& content);
/// "; did you mean 'X'?" for the candidate nearest to word (edit distance ≤ max(2, |word|/3)),
/// else `otherwise`.
std::string DidYouMean(const std::string& word, const std::vector<std::string>& candidates,
                       const std::string& otherwise);

/// The text of a file named by an option (--sweep-file, --uncertain-file); a usage error (exit 64)
/// naming the option if it cannot be read (main.cpp).
std::string ReadOptionFile(const std::string& path, const char* option);

/// --uncertain-file FILE and --uncertain SPEC... (sweep, tune; batch/montecarlo.hpp).
inline void AddUncertainOptions(CLI::App* command, std::string& file, std::vector<std::string>& specs) {
  command->add_option("--uncertain-file", file,
                      "YAML list of {key, distribution: normal, mean, std} or {key, distribution: uniform, min, max}, "
                      "drawn per seed as --uncertain");
  command
      ->add_option("--uncertain", specs,
                   "KEY=normal:MEAN:STD or KEY=uniform:LO:HI: a scenario key drawn once per seed (with --seeds); "
                   "repeatable")
      ->take_all();
}
/// The parameters of those options (the specs, then the file's entries); a usage error without --seeds.
std::vector<batch::UncertainParameter> UncertainParameters(const std::vector<std::string>& specs,
                                                           const std::string& file, bool have_seeds);

/// A number option's value must be finite (CLI11's range validators let nan and inf through).
inline const CLI::Validator kFiniteNumber(
    [](std::string& text) {
      char* end = nullptr;
      const double v = std::strtod(text.c_str(), &end);
      return end != text.c_str() && *end == '\0' && std::isfinite(v) ? std::string()
                                                                     : std::string("must be a finite number");
    },
    "FINITE");

/// --timeout SECONDS (run, sweep, tune): the command ends with exit 124 and writes nothing once the
/// limit has passed (core/deadline.hpp). 0: no limit.
inline void AddTimeoutOption(CLI::App* command, double& seconds) {
  command->add_option("--timeout", seconds, "Stop with exit code 124 and write nothing after this many seconds")
      ->check(kFiniteNumber)
      ->check(CLI::NonNegativeNumber);
}

/// --max-memory MB (run, sweep): the budget of a run's record (io::RunParts::max_record_bytes).
inline void AddMaxMemoryOption(CLI::App* command, double& megabytes) {
  command
      ->add_option("--max-memory", megabytes,
                   "Refuse a run whose trace and dense record would exceed this many MB (default 4295)")
      ->check(kFiniteNumber)
      ->check(CLI::PositiveNumber);
}
inline std::size_t RecordBudgetBytes(double megabytes) {
  return megabytes > 0 ? static_cast<std::size_t>(std::min(megabytes, 1e12) * 1e6) : std::size_t{4} << 30;
}

/// `uavmpc --help`'s line for tune, in both registrations of it (cmd_tune.cpp, tune_helper.cpp).
inline constexpr const char* kTuneDescription =
    "Tune numeric scenario parameters: minimise a run metric subject to requirements (NLopt, derivative-free)";

/// How this executable runs `tune`: null if it tunes by itself (cmd_tune.cpp); otherwise the
/// hand-over of the whole command line (main's argv) to uavmpc-tune, which main calls before
/// parsing anything (tune_helper.cpp, the static-PIE tool). Returns only on failure (an exit code).
using TuneForwarder = int (*)(char** argv);
TuneForwarder TuneRunsElsewhere();

void RegisterRun(CLI::App& app, Context& context);
void RegisterValidate(CLI::App& app, Context& context);
void RegisterInfo(CLI::App& app, Context& context);
void RegisterSweep(CLI::App& app, Context& context);
void RegisterCollect(CLI::App& app, Context& context);
void RegisterCompare(CLI::App& app, Context& context);
void RegisterPlot(CLI::App& app, Context& context);
void RegisterAnalyze(CLI::App& app, Context& context);
void RegisterMetrics(CLI::App& app, Context& context);
void RegisterTune(CLI::App& app, Context& context);
void RegisterReport(CLI::App& app, Context& context);

/// 69 (EX_UNAVAILABLE): a required external program (gnuplot, for `plot`) is not installed.
/// (Belongs in exit_codes.hpp; kept here until that file is edited.)
inline constexpr int kUnavailable = 69;

}  // namespace uavmpc::app
