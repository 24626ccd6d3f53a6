#pragma once
/// Parameter sweeps: run one scenario over a grid of `--set` overrides, one directory per point,
/// one summary row per point (`uavmpc sweep`, `uavmpc collect`).
///
/// Layout of a sweep directory DIR:
///   DIR/sweep.json              the sweep: format, base scenario (path and FNV-1a hash of its text),
///                               fixed overrides, grid axes and values, number of points, whether
///                               traces are written, the command line. Written first.
///   DIR/points/<i>/             one per point, <i> the index zero-padded to max(4, digits(n-1)):
///       scenario.yaml           the scenario as run (`--print-config` form; `uavmpc run` reproduces it)
///       trace.csv               the trace (unless traces are off)
///       summary.json            the summary; written LAST, so its presence means "finished, ok"
///       warnings.txt            design-review warnings, if any
///       error.txt, exit_code    a failed point: the message and the exit code `uavmpc run` gives
///   DIR/summary.csv             one row per point, in index order (see SummaryColumns)
///
/// summary.csv columns: `index`, `point` (the directory name), one column per grid key (the value
/// as given), `status` (ok | failed | missing), `exit_code` (0, 2, 3, 4, 70; empty when missing),
/// `warnings` (count), the KPIs (batch::FlattenSummary; empty = undefined or absent), `error` (the
/// message of a failed point). During a sweep rows are streamed, in index order, to
/// DIR/summary.csv.partial, renamed to summary.csv at the end (memory does not grow with the
/// number of points). The KPI columns are those of the first point that succeeds; if a later
/// point has KPIs that are not among them, summary.csv is rebuilt at the end from the point
/// directories (Collect), so it always holds the union.
///
/// Point status (resume and collect): `ok` if summary.json exists and parses; `failed` if
/// exit_code exists; otherwise `missing` (not run, interrupted, or an external job that failed
/// without recording its exit code). --resume skips ok points and points that failed
/// deterministically (exit code 2: scenario, 3: numerical), and reruns the others.
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "batch/grid.hpp"
#include "batch/montecarlo.hpp"
#include "batch/table.hpp"

namespace uavmpc::batch {

/// Exit codes recorded for points: those of `uavmpc run` (README "Exit codes").
enum PointExitCode : int {
  kPointOk = 0,
  kPointScenario = 2,
  kPointNumerical = 3,
  kPointIo = 4,
  kPointDiverged = 6,  ///< the run ended diverged (status "diverged"; its summary.json is kept)
  kPointInternal = 70
};

struct SweepOptions {
  std::string scenario_path;
  std::vector<std::string> fixed_overrides;  ///< `--set`, applied to every point before the grid's
  std::vector<GridAxis> axes;
  /// `--uncertain`: drawn once per seed (montecarlo.hpp); needs a `seed` axis (`--seeds`).
  std::vector<UncertainParameter> uncertain;
  std::string dir;
  int jobs = 1;         ///< worker threads (≥ 1)
  bool resume = false;  ///< continue the sweep in a non-empty dir (it must be the same sweep)
  bool write_traces = true;
  std::size_t max_record_bytes = std::size_t{4} << 30;  ///< per point (io::RunParts, --max-memory)
  std::string command_line;                             ///< for sweep.json and each point's provenance
};

struct SweepProgress {
  std::size_t done = 0, total = 0, failed = 0, skipped = 0;
  double elapsed_s = 0.0;
};

struct SweepReport {
  std::size_t points = 0, ok = 0, failed = 0, skipped = 0;  ///< skipped: finished earlier (--resume)
  std::size_t diverged = 0;  ///< ran to a divergence (sim::RunHealth): neither ok nor failed
  std::size_t with_warnings = 0;
  double wall_s = 0.0;
  bool rebuilt = false;       ///< summary.csv rebuilt because KPI columns differed between points
  std::string summary_csv;    ///< its path
  std::string first_failure;  ///< "point 3 (key=v): message" of the lowest failed or diverged index
};

/// Runs the sweep. `progress` (may be empty) is called from the calling thread about every 100 ms
/// and once at the end. Throws UsageError (bad grid, non-empty dir without resume, resume of a
/// different sweep), scenario::ScenarioError when no point of the grid loads (nothing is written
/// then), IoError. A failing point is recorded and the sweep goes on.
SweepReport RunSweep(const SweepOptions& options, const std::function<void(const SweepProgress&)>& progress);

/// --emit-jobs: prepares DIR as RunSweep does (sweep.json, each point's scenario.yaml; points that
/// do not load are recorded as failed with exit code 2), and calls `emit` with one shell command
/// per point still to run:  EXE run DIR/points/<i>/scenario.yaml [-o .../trace.csv] --summary .../summary.json
/// (paths absolute, shell-quoted when needed). Returns the number of jobs emitted.
std::size_t EmitJobs(const SweepOptions& options, const std::string& executable,
                     const std::function<void(const std::string&)>& emit);

struct CollectReport {
  std::size_t points = 0, ok = 0, failed = 0, missing = 0, diverged = 0;
  std::vector<std::string> missing_points;  ///< their directory names, in index order
  std::string output;
};
/// Builds the summary table from the point directories: two streaming passes (KPI names, then
/// rows), so memory does not grow with the number of points. Written to `output` (empty:
/// DIR/summary.csv; via OUTPUT.partial and a rename), or, if `sink` is given, passed to it line by
/// line (stdout). Throws UsageError if DIR is not a sweep directory, IoError.
CollectReport Collect(const std::string& dir, const std::string& output,
                      const std::function<void(const std::string&)>& sink = {});

/// Quotes an argument for a POSIX shell if it needs it.
std::string ShellQuote(const std::string& arg);

/// The status of one point directory (for tests and tools).
struct PointStatus {
  std::string status;  ///< ok | failed | missing
  int exit_code = -1;  ///< -1 when missing
  std::string message;
  int warnings = 0;
  Kpis kpis;
};
PointStatus ReadPointStatus(const std::string& point_dir);
/// Whether --resume skips a point in this state.
bool ResumeSkips(const PointStatus& status);

}  // namespace uavmpc::batch
