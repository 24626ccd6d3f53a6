#pragma once
/// One run of a scenario in process: build, simulate, summarise. Thread-safe (no shared state),
/// so batch tools may call it from several threads.
#include <optional>
#include <string>
#include <vector>

#include "io/geometry.hpp"
#include "io/staged_file.hpp"
#include "io/summary.hpp"
#include "scenario/scenario.hpp"
#include "sim/simulator.hpp"

namespace uavmpc::io {

struct RunOutput {
  std::string effective_yaml;    ///< the scenario as run (scenario::ToYaml); empty without summary
  sim::SimulationResult result;  ///< trace and statistics (with RunParts::stream: no trace rows)
  std::vector<double> last_row;  ///< the trace's last row (empty when streamed without a summary)
  std::string summary_json;      ///< BuildSummary(...): the run summary as JSON text (or empty)
  /// With RunParts::summary_kpis: the summary flattened to named numbers (io::FlattenSummary of
  /// summary_json, taken from the document before it became text).
  SummaryKpis summary_kpis;
  /// With RunParts::run_report: the short report `uavmpc run -v` prints on stderr — the run's
  /// counts, then per output its step indices (rise, settling, overshoot) and final value, and its
  /// manoeuvres when there is more than one step. Lines ending in '\n'.
  std::string run_report;
  std::vector<std::string> warnings;  ///< design review warnings (located)
  /// A flight-path mission's geometry (path, obstacles, intruder tracks at the trace's times), for
  /// the sidecar beside the trace (GeometrySidecarPath); empty without `mission:`.
  std::optional<MissionGeometry> geometry;
};

/// The geometry sidecar's content for a scenario with `mission:` (intruder tracks at the times of
/// the trace's `samples` rows, t_k = sim::SampleTime(k, Δt)).
MissionGeometry MissionGeometryOf(const scenario::Scenario& s, Index samples);
/// What RunScenario computes beyond the simulation and the geometry.
struct RunParts {
  /// The effective scenario (its text and hash are the summary's provenance) and the summary: a
  /// third of a short run's instructions, skipped by `uavmpc run -o FILE` without --summary or -v.
  bool summary = true;
  /// The run is refused (ScenarioError) before it starts when what it holds that grows with its
  /// length (sim::RecordBytes: the disturbance samples, and the trace and dense record unless
  /// streamed) would exceed this; `--max-memory MB`. The default, 4 GiB, is far above a ten-minute
  /// mission held in memory (30 MB).
  std::size_t max_record_bytes = std::size_t{4} << 30;
  /// false: the record is held in RunOutput::result (trace, dense), for a caller that reads it.
  /// true: nothing grows with the run's length — the trace goes into `trace_file` (if given) row by
  /// row as each becomes final, the summary reads the record back from a spill (memory, then an
  /// anonymous temporary file beyond 1 MB: io/src/record_source.hpp), and result.trace keeps its
  /// columns and no row.
  bool stream = false;
  StagedFile* trace_file = nullptr;  ///< with stream: where the trace CSV goes (not committed here)
  /// The summary text's indentation: -1 compact, 2 as the summary files of a sweep or `run
  /// --summary` are written.
  int summary_indent = -1;
  /// Also fill RunOutput::summary_kpis. A sweep point needs both the text and the numbers:
  /// parsing its own text back was a tenth of the point (docs/performance.md, "Sweeps").
  bool summary_kpis = false;
  /// Also fill RunOutput::run_report (`uavmpc run -v`); needs `summary`.
  bool run_report = false;
};
/// Throws ScenarioError (design failures), NumericalError (integrator failures).
RunOutput RunScenario(const scenario::Scenario& s, const std::string& command_line, const RunParts& parts = {});

}  // namespace uavmpc::io
