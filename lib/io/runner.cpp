#include "io/runner.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <optional>

#include "io/csv.hpp"
#include "io/src/index_text.hpp"
#include "io/src/record_source.hpp"
#include "io/src/report_json.hpp"
#include "io/summary.hpp"
#include "mission/path_mpc_loop.hpp"
#include "scenario/build.hpp"
#include "scenario/flight_mission.hpp"
#include "scenario/loader.hpp"
#include "uavmpc_version.hpp"

namespace uavmpc::io {
namespace {

std::string RunReport(const scenario::Scenario& s, const RunOutput& out, const nlohmann::json& json) {
  const auto& columns = out.result.trace.columns();  // the rows may have been streamed: out.last_row
  std::string text = fmt::format(
      "{}: {} samples of {} s, QP solved {} / infeasible {} / fallbacks {}, controller step mean {:.3g} us\n", s.name,
      out.result.samples, s.simulation.sample_time, out.result.stats.qp_solved, out.result.stats.qp_infeasible,
      out.result.stats.fallbacks, json["controller_step_time_us"]["mean"].get<double>());
  for (const auto& o : s.plant.outputs) {
    const auto& m = json["outputs"][o.name];
    const double final_y = out.last_row.at(
        static_cast<std::size_t>(std::find(columns.begin(), columns.end(), "y_" + o.name) - columns.begin()));
    if (m.contains("rise_time") && m["rise_time"].is_number())
      text += fmt::format("  {} [{}]: rise {}, settling {}, overshoot {}, final {:.4g}\n", o.name, o.unit,
                          IndexText(m, "rise_time", "s"), IndexText(m, "settling_time", "s"),
                          IndexText(m, "overshoot_percent", ""), final_y);
    else  // the whole run is not one step (a doublet, a regulated output): say why, once
      text += fmt::format("  {} [{}]: final {:.4g}; whole-run step indices {}\n", o.name, o.unit, final_y,
                          IndexText(m, "rise_time", "s"));
    // The manoeuvres, when there is more than the whole run's one step.
    const auto lines = ManeuverLines(m, o.unit);
    if (lines.size() > 1)
      for (const auto& line : lines) text += "    " + line + "\n";
  }
  return text;
}

}  // namespace

MissionGeometry MissionGeometryOf(const scenario::Scenario& s, Index samples) {
  MissionGeometry g;
  g.path = PathGeometry(scenario::BuildFlightPath(s));
  for (const auto& o : scenario::BuildObstacles(s)) g.obstacles.push_back(ObstacleGeometry(o.name, o.region));
  const auto intruders = scenario::BuildIntruders(s);
  if (intruders.empty()) return g;
  // An intruder's track at every sample: the one part of a streamed run's output that is held
  // whole (8 bytes per sample and coordinate) before it is written.
  std::vector<double> times(static_cast<std::size_t>(samples));
  for (Index k = 0; k < samples; ++k) times[static_cast<std::size_t>(k)] = sim::SampleTime(k, s.simulation.sample_time);
  for (const auto& i : intruders) g.intruders.push_back(IntruderGeometry(i.name, i.intruder, times, i.margin));
  return g;
}

RunOutput RunScenario(const scenario::Scenario& s, const std::string& command_line, const RunParts& parts) {
  RunOutput out;
  if (parts.summary) out.effective_yaml = scenario::ToYaml(s);
  auto setup = scenario::BuildRun(s);
  out.warnings = setup.warnings;
  setup.settings.dense_states_and_inputs = false;  // the summary reads the dense t and y only
  // Streamed: the trace CSV and the summary's spill take the record as it is made.
  std::optional<TraceCsvSink> csv;
  std::optional<detail::RecordSpill> spill;
  std::vector<sim::RecordSink*> sinks;
  if (parts.stream && parts.trace_file) sinks.push_back(&csv.emplace(*parts.trace_file));
  if (parts.stream && parts.summary) sinks.push_back(&spill.emplace());
  detail::RecordTee tee(sinks);
  if (parts.stream) setup.settings.sink = &tee;
  {
    const bool flight = setup.flight.plant != nullptr;
    const Index nx = flight ? setup.flight.plant->num_states() : setup.plant.model.num_states();
    const Index nu = flight ? sim::NumCommands(setup.flight.input_sources, setup.flight.plant->num_control_inputs())
                            : setup.plant.num_commands();
    const Index ny = flight ? setup.flight.plant->num_outputs() : setup.plant.model.num_outputs();
    const std::size_t recorded = flight ? setup.flight.plant->recorded_names().size() : 0;
    const std::size_t bytes = sim::RecordBytes(nx, nu, ny, recorded, setup.names, setup.settings);
    if (bytes > parts.max_record_bytes)
      throw scenario::ScenarioError(
          s.source, "simulation",
          fmt::format("the run would hold {:.0f} MB of {} in memory, above the budget of {:.0f} MB (--max-memory "
                      "MB; docs/reliability.md): shorten the duration{}",
                      static_cast<double>(bytes) / 1e6,
                      parts.stream ? "disturbance samples" : "trace, dense record and disturbance samples",
                      static_cast<double>(parts.max_record_bytes) / 1e6,
                      parts.stream ? " or lengthen the sample time"
                                   : ", lengthen the sample time or lower output.dense_subdivisions"));
  }
  out.result = setup.flight.plant ? sim::Simulate(setup.flight, *setup.controller, setup.references, setup.disturbances,
                                                  setup.measured, setup.names, setup.settings)
                                  : sim::Simulate(setup.plant, *setup.controller, setup.references, setup.disturbances,
                                                  setup.measured, setup.names, setup.settings);
  const detail::MemoryRecord memory(out.result);
  const detail::RecordSource& record = spill ? static_cast<const detail::RecordSource&>(*spill) : memory;
  out.last_row = record.last_row();
  if (parts.summary) {
    const Provenance prov{UAVMPC_VERSION, UAVMPC_GIT_REVISION, command_line, Fnv1a64(out.effective_yaml)};
    const nlohmann::json summary = BuildSummaryJson(s, out.result, record, prov);
    if (parts.summary_kpis) out.summary_kpis = FlattenSummaryDocument(summary);
    if (parts.run_report) out.run_report = RunReport(s, out, summary);
    out.summary_json = summary.dump(parts.summary_indent);
  }
  if (s.flight_mission.enabled) {
    out.geometry = MissionGeometryOf(s, out.result.samples);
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
