#include "io/runner.hpp"

#include <fmt/format.h>

#include "io/summary.hpp"
#include "mission/path_mpc_loop.hpp"
#include "scenario/build.hpp"
#include "scenario/flight_mission.hpp"
#include "scenario/loader.hpp"
#include "uavmpc_version.hpp"

namespace uavmpc::io {

MissionGeometry MissionGeometryOf(const scenario::Scenario& s, const sim::Trace& trace) {
  MissionGeometry g;
  g.path = PathGeometry(scenario::BuildFlightPath(s));
  for (const auto& o : scenario::BuildObstacles(s)) g.obstacles.push_back(ObstacleGeometry(o.name, o.region));
  const Vector t = trace.num_rows() > 0 ? trace.Column("t") : Vector();
  const std::vector<double> times(t.data(), t.data() + t.size());
  for (const auto& i : scenario::BuildIntruders(s))
    g.intruders.push_back(IntruderGeometry(i.name, i.intruder, times, i.margin));
  return g;
}

RunOutput RunScenario(const scenario::Scenario& s, const std::string& command_line, const RunParts& parts) {
  RunOutput out;
  if (parts.summary) out.effective_yaml = scenario::ToYaml(s);
  auto setup = scenario::BuildRun(s);
  out.warnings = setup.warnings;
  setup.settings.dense_states_and_inputs = false;  // the summary reads the dense t and y only
  {
    const bool flight = setup.flight.plant != nullptr;
    const Index nx = flight ? setup.flight.plant->num_states() : setup.plant.model.num_states();
    const Index nu = flight ? setup.flight.plant->num_control_inputs() : setup.plant.num_control_inputs;
    const Index ny = flight ? setup.flight.plant->num_outputs() : setup.plant.model.num_outputs();
    const std::size_t recorded = flight ? setup.flight.plant->recorded_names().size() : 0;
    const std::size_t bytes = sim::RecordBytes(nx, nu, ny, recorded, setup.names, setup.settings);
    if (bytes > parts.max_record_bytes)
      throw scenario::ScenarioError(
          s.source, "simulation",
          fmt::format("the run would hold {:.0f} MB of trace and dense record in memory, above the budget of {:.0f} "
                      "MB (--max-memory MB; docs/reliability.md): shorten the duration, lengthen the sample time "
                      "or lower output.dense_subdivisions",
                      static_cast<double>(bytes) / 1e6, static_cast<double>(parts.max_record_bytes) / 1e6));
  }
  out.result = setup.flight.plant ? sim::Simulate(setup.flight, *setup.controller, setup.references, setup.disturbances,
                                                  setup.measured, setup.names, setup.settings)
                                  : sim::Simulate(setup.plant, *setup.controller, setup.references, setup.disturbances,
                                                  setup.measured, setup.names, setup.settings);
  if (parts.summary) {
    const Provenance prov{UAVMPC_VERSION, UAVMPC_GIT_REVISION, command_line, Fnv1a64(out.effective_yaml)};
    out.summary_json = BuildSummary(s, out.result, prov);
  }
  if (s.flight_mission.enabled) {
    out.geometry = MissionGeometryOf(s, out.result.trace);
    // The path MPC's predicted paths at its `prediction_times`, for the top view.
    if (const auto* loop = dynamic_cast<const mission::PathMpcLoopController*>(setup.controller.get()))
      for (const auto& p : loop->predictions()) {
        GeometryPrediction g;
        g.t = p.t;
        g.positions.north = p.north;
        g.positions.east = p.east;
        out.geometry->predictions.push_back(std::move(g));
      }
  }
  return out;
}

}  // namespace uavmpc::io
