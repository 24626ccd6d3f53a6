// uavmpc sweep SCENARIO --grid key=values... [--sweep-file F] [--set k=v]... -o DIR [-j N] [--resume]
//              [--quiet] [-v] [--no-traces] [--emit-jobs]
// One run per point of the Cartesian product of the grids, each in DIR/points/<i>/, and
// DIR/summary.csv (lib/batch/sweep.hpp has the layout and the formats).
#include <fmt/format.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <sstream>
#include <thread>

#include "app.hpp"
#include "batch/grid.hpp"
#include "batch/sweep.hpp"
#include "core/deadline.hpp"
#include "exit_codes.hpp"
#include "io/staged_file.hpp"

namespace uavmpc::app {
namespace {

struct SweepCliOptions {
  std::string scenario, dir, sweep_file, seeds;
  std::vector<std::string> grids, overrides, uncertain;
  std::string uncertain_file;
  int jobs = 0;
  double timeout = 0.0, max_memory_mb = 0.0;
  bool resume = false, quiet = false, verbose = false, no_traces = false, emit_jobs = false, slurm = false;
};

std::string Duration(double s) {
  if (s < 60) return fmt::format("{:.1f} s", s);
  if (s < 3600) return fmt::format("{}:{:02d} min", static_cast<int>(s) / 60, static_cast<int>(s) % 60);
  return fmt::format("{}:{:02d} h", static_cast<int>(s) / 3600, static_cast<int>(s) / 60 % 60);
}

/// "[=========>          ]  523/1000  52%  812 runs/s  ETA 0.6 s  2 failed", redrawn in place.
void DrawProgress(const batch::SweepProgress& p, bool final) {
  constexpr int kWidth = 30;
  const double frac = p.total ? static_cast<double>(p.done) / p.total : 1.0;
  const int filled = static_cast<int>(frac * kWidth);
  std::string bar(filled, '=');
  if (filled < kWidth) bar += '>' + std::string(kWidth - filled - 1, ' ');
  const double rate = p.elapsed_s > 0 ? (p.done - p.skipped) / p.elapsed_s : 0.0;
  const double eta = rate > 0 ? (p.total - p.done) / rate : 0.0;
  std::string line = fmt::format("\r[{}] {}/{} {:3.0f}%  {:.0f} runs/s  {} {}", bar, p.done, p.total, frac * 100, rate,
                                 final ? "took" : "ETA", Duration(final ? p.elapsed_s : eta));
  if (p.failed) line += fmt::format("  {} failed", p.failed);
  if (p.skipped) line += fmt::format("  {} resumed", p.skipped);
  line += "\x1b[K";  // clear to the end of the line
  if (final) line += "\n";
  std::fputs(line.c_str(), stderr);
  std::fflush(stderr);
}

/// A Slurm job array over the n lines of jobs_path (docs/batch.md, "Campaigns on a cluster"): at
/// most 1000 array tasks (Slurm's default MaxArraySize is 1001), each running a chunk of
/// consecutive lines; the collect step as a dependent job.
std::string SlurmScript(const std::string& dir, const std::string& jobs_path, std::size_t n, const std::string& exe) {
  const std::size_t chunk = std::max<std::size_t>(1, (n + 999) / 1000);
  const std::size_t tasks = (n + chunk - 1) / chunk;
  const std::string q = batch::ShellQuote(jobs_path);
  std::string s = "#!/bin/bash\n";
  s += fmt::format("# uavmpc sweep {}: {} run(s) as a Slurm job array of {} task(s), {} run(s) each.\n", dir, n, tasks,
                   chunk);
  s += "# Submit and collect when every task has ended (whatever its outcome):\n";
  s += "#   id=$(sbatch --parsable THIS_SCRIPT)\n";
  s += fmt::format("#   sbatch --dependency=afterany:$id --wrap {}\n",
                   batch::ShellQuote(batch::ShellQuote(exe) + " collect --require-complete " + batch::ShellQuote(dir)));
  s += "# A point that did not finish is named by collect; rerun the sweep command with --resume --emit-jobs.\n";
  s += "#SBATCH --job-name=uavmpc-sweep\n";
  if (tasks > 0) s += fmt::format("#SBATCH --array=1-{}\n", tasks);
  s += "#SBATCH --ntasks=1\n#SBATCH --cpus-per-task=1\n";
  s += fmt::format("#SBATCH --output={}\n", batch::ShellQuote(dir + "/slurm-%A_%a.out"));
  s += "set -u\n";
  s += fmt::format("first=$(( (SLURM_ARRAY_TASK_ID - 1) * {} + 1 )); last=$(( SLURM_ARRAY_TASK_ID * {} ))\n", chunk,
                   chunk);
  s += fmt::format("sed -n \"${{first}},${{last}}p\" {} | while IFS= read -r job; do eval \"$job\" || true; done\n", q);
  return s;
}

std::string SelfExecutable() {
  std::error_code ec;
  const auto p = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::string("uavmpc") : p.string();
}

int Sweep(const SweepCliOptions& o, const Context& ctx) {
  if (o.dir.empty()) throw batch::UsageError("-o: the sweep directory must not be empty");
  SetDeadline(o.timeout);
  batch::SweepOptions so;
  so.scenario_path = o.scenario;
  so.fixed_overrides = o.overrides;
  so.dir = o.dir;
  so.resume = o.resume;
  so.max_record_bytes = RecordBudgetBytes(o.max_memory_mb);
  so.write_traces = !o.no_traces;
  so.command_line = ctx.command_line;
  so.jobs = o.jobs > 0 ? o.jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  if (!o.sweep_file.empty())
    so.axes = batch::ParseSweepFile(ReadOptionFile(o.sweep_file, "--sweep-file"), o.sweep_file);
  for (const auto& g : o.grids) so.axes.push_back(batch::ParseGridSpec(g));
  if (!o.seeds.empty()) {  // a Monte Carlo campaign: the seed axis last (fastest), statistics.csv over it
    for (const auto& a : so.axes)
      if (a.key == "seed") throw batch::UsageError("--seeds: the grid already has a seed axis");
    const auto seeds = batch::ParseSeedRange(o.seeds);
    so.axes.push_back(batch::ParseGridSpec(fmt::format("seed={}:1:{}", seeds.front(), seeds.back())));
  }
  so.uncertain = UncertainParameters(o.uncertain, o.uncertain_file, !o.seeds.empty());
  if (so.axes.empty()) throw batch::UsageError("sweep: give at least one --grid key=values, a --sweep-file or --seeds");

  if (o.slurm && !o.emit_jobs) throw batch::UsageError("--slurm goes with --emit-jobs");
  if (o.emit_jobs && o.slurm) {  // the job lines into DIR/jobs.txt, the sbatch script on stdout
    std::string jobs;
    const std::size_t n = batch::EmitJobs(so, SelfExecutable(), [&jobs](const std::string& line) {
      jobs += line;
      jobs += '\n';
    });
    const std::string dir = std::filesystem::absolute(o.dir).string();
    const std::string jobs_path = (std::filesystem::path(dir) / "jobs.txt").string();
    io::WriteFileAtomic(jobs_path, jobs);
    const std::string script = SlurmScript(dir, jobs_path, n, SelfExecutable());
    std::fwrite(script.data(), 1, script.size(), stdout);
    std::fflush(stdout);
    if (!o.quiet)
      fmt::print(stderr, "{} job(s) in {}; submit the script printed (sbatch), then its collect step\n", n, jobs_path);
    return kOk;
  }
  if (o.emit_jobs) {
    const std::size_t n = batch::EmitJobs(so, SelfExecutable(), [](const std::string& line) {
      std::fwrite(line.data(), 1, line.size(), stdout);
      std::fputc('\n', stdout);
    });
    std::fflush(stdout);
    if (!o.quiet)
      fmt::print(stderr, "{} job(s) for {}; when they have run: uavmpc collect {}\n", n, o.dir,
                 batch::ShellQuote(o.dir));
    return kOk;
  }

  const bool bar = !o.quiet && ::isatty(STDERR_FILENO);
  bool drew = false;
  batch::SweepReport report;
  try {
    report = batch::RunSweep(so, [&](const batch::SweepProgress& p) {
      if (!bar) return;
      const bool final = p.done == p.total && drew;
      if (p.done == p.total && !drew && p.elapsed_s < 0.2) return;  // too quick to be worth a bar
      DrawProgress(p, final);
      drew = !final;
    });
  } catch (const TimeLimitExceeded& e) {
    if (drew) fmt::print(stderr, "\n");
    fmt::print(stderr, "error: {}; the finished points are kept in {}: --resume continues the sweep\n", e.what(),
               o.dir);
    return kTimeLimit;
  }
  if (drew) DrawProgress({report.points, report.points, report.failed, report.skipped, report.wall_s}, true);
  if (!o.quiet) {
    if (report.failed || report.diverged)
      fmt::print(stderr, "warning: of {} point(s), {} failed and {} diverged (marked in {}); the first: {}\n",
                 report.points, report.failed, report.diverged, report.summary_csv, report.first_failure);
    if (report.with_warnings)
      fmt::print(stderr, "warning: {} point(s) have design warnings ({}/points/*/warnings.txt)\n", report.with_warnings,
                 o.dir);
  }
  if (o.verbose)
    fmt::print(stderr,
               "sweep: {} point(s), {} ok, {} failed, {} diverged, {} resumed, in {:.3f} s ({:.0f} runs/s, {} "
               "thread(s)): {}\n",
               report.points, report.ok, report.failed, report.diverged, report.skipped, report.wall_s,
               (report.points - report.skipped) / std::max(report.wall_s, 1e-9), so.jobs, report.summary_csv);
  return kOk;
}

}  // namespace

void RegisterSweep(CLI::App& app, Context& ctx) {
  auto opt = std::make_shared<SweepCliOptions>();
  auto* cmd = app.add_subcommand(
      "sweep", "Run a scenario over a grid of parameters, one directory and one summary row per point");
  cmd->add_option("scenario", opt->scenario, "Scenario YAML file")->required();
  cmd->add_option("--grid", opt->grids,
                  "key.path=v1,v2,... or key.path=start:step:stop (inclusive), values as YAML; ';' separates "
                  "values that contain commas; repeatable (Cartesian product, the last varies fastest)")
      ->take_all();
  cmd->add_option("--sweep-file", opt->sweep_file, "File with one grid spec per line ('#' comments)");
  cmd->add_option("--seeds", opt->seeds,
                  "FIRST:LAST: a Monte Carlo campaign, every grid point once per seed (the last axis); "
                  "statistics.csv holds mean, std, p5, p50, p95, max of every KPI over the seeds");
  AddUncertainOptions(cmd, opt->uncertain_file, opt->uncertain);
  cmd->add_option("--set", opt->overrides, "Override a scenario key for every point: key.path=value; repeatable")
      ->take_all();
  cmd->add_option("-o,--output", opt->dir, "Sweep directory (must be new or empty, unless --resume)")->required();
  cmd->add_option("-j,--jobs", opt->jobs, "Parallel runs (threads); 0: one per core")->check(CLI::NonNegativeNumber);
  AddTimeoutOption(cmd, opt->timeout);
  AddMaxMemoryOption(cmd, opt->max_memory_mb);
  cmd->add_flag("--resume", opt->resume,
                "Continue the sweep in DIR: skip finished points (ok, or failed for the scenario or numerically)");
  cmd->add_flag("-q,--quiet", opt->quiet, "No progress bar, no warnings");
  cmd->add_flag("-v,--verbose", opt->verbose, "Report counts, time and rate at the end");
  cmd->add_flag("--no-traces", opt->no_traces, "Do not write trace.csv per point (summaries only)");
  cmd->add_flag("--slurm", opt->slurm,
                "With --emit-jobs: write the job lines to DIR/jobs.txt and print a Slurm job-array script (sbatch) "
                "with its collect step");
  cmd->add_flag("--emit-jobs", opt->emit_jobs,
                "Prepare DIR and print one `uavmpc run` command per point (GNU parallel, Slurm arrays) instead of "
                "running; then `uavmpc collect DIR`");
  cmd->callback([opt, &ctx] { ctx.action = [opt, &ctx] { return Sweep(*opt, ctx); }; });
}

}  // namespace uavmpc::app
