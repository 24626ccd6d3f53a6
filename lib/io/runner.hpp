#pragma once
/// One run of a scenario in process: build, simulate, summarise. Thread-safe (no shared state),
/// so batch tools may call it from several threads.
#include <optional>
#include <string>
#include <vector>

#include "io/geometry.hpp"
#include "scenario/scenario.hpp"
#include "sim/simulator.hpp"

namespace uavmpc::io {

struct RunOutput {
  std::string effective_yaml;         ///< the scenario as run (scenario::ToYaml); empty without summary
  sim::SimulationResult result;       ///< trace and statistics
  std::string summary_json;           ///< BuildSummary(...): the run summary as compact JSON text (or empty)
  std::vector<std::string> warnings;  ///< design review warnings (located)
  /// A flight-path mission's geometry (path, obstacles, intruder tracks at the trace's times), for
  /// the sidecar beside the trace (GeometrySidecarPath); empty without `mission:`.
  std::optional<MissionGeometry> geometry;
};

/// The geometry sidecar's content for a scenario with `mission:` (intruder tracks at the trace's times).
MissionGeometry MissionGeometryOf(const scenario::Scenario& s, const sim::Trace& trace);
/// What RunScenario computes beyond the simulation and the geometry.
struct RunParts {
  /// The effective scenario (its text and hash are the summary's provenance) and the summary: a
  /// third of a short run's instructions, skipped by `uavmpc run -o FILE` without --summary or -v.
  bool summary = true;
  /// The run is refused (ScenarioError) before it starts when its record (sim::RecordBytes) would
  /// exceed this; `--max-memory MB`. The default, 4 GiB, is far above a ten-minute mission (30 MB).
  std::size_t max_record_bytes = std::size_t{4} << 30;
};
/// Throws ScenarioError (design failures), NumericalError (integrator failures).
RunOutput RunScenario(const scenario::Scenario& s, const std::string& command_line, const RunParts& parts = {});

}  // namespace uavmpc::io
