#pragma once
/// Where the simulator puts its record (docs/simulator.md, "The record"): the trace rows and the
/// dense points, handed over sample by sample as they become final, so that a consumer may write
/// them to a file and fold them into the run summary without the run ever holding its record
/// (io::RunScenario with a trace file: memory flat in the mission length). Without a sink the
/// simulator fills SimulationResult::trace and ::dense in memory, as a sink of its own would.
#include <string>
#include <vector>

#include "core/types.hpp"

namespace uavmpc::sim {

/// The dense grid's shape: n subdivisions per sample interval; per point t, then y (ny values),
/// the plant model's states (nx, 0 without SimulationSettings::dense_states_and_inputs) and the
/// applied control input (nu, idem).
struct DenseLayout {
  int subdivisions = 1;
  Index ny = 0, nx = 0, nu = 0;
};

class RecordSink {
 public:
  virtual ~RecordSink() = default;
  /// Once, before any point: the trace's columns, the samples planned (K) and the dense layout.
  virtual void Begin(const std::vector<std::string>& columns, Index samples, const DenseLayout& dense) = 0;
  /// A dense point at t, in time order: y (ny), x (nx), u (nu) as in the layout. The points of
  /// sample k (the interior points of (t_{k−1}, t_k), then t_k itself) come just before Sample(k).
  virtual void Dense(double t, const double* y, const double* x, const double* u) = 0;
  /// Trace row k, final: columns.size() values.
  virtual void Sample(Index k, const double* row) = 0;
  /// Once, after the last row: the rows handed over (fewer than planned when the run diverged:
  /// SimulationResult::health). Not called when the run throws.
  virtual void End(Index rows) = 0;
};

}  // namespace uavmpc::sim
