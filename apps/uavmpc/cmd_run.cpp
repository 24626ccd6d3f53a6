// uavmpc run SCENARIO [-o trace.csv] [--summary summary.json] [--set k=v]... [--print-config] [-v]
#include <fmt/format.h>

#include <algorithm>
#include <cstdio>
#include <memory>
#include <optional>

#include "app.hpp"
#include "core/deadline.hpp"
#include "exit_codes.hpp"
#include "io/csv.hpp"
#include "io/runner.hpp"
#include "io/trace_meta.hpp"
#include "scenario/loader.hpp"

namespace uavmpc::app {
namespace {

struct RunOptions {
  std::string scenario;
  std::vector<std::string> overrides;
  std::string trace_path, summary_path;
  bool print_config = false, verbose = false, json_lines = false;
  double timeout = 0.0, max_memory_mb = 0.0;
};

int Run(const RunOptions& o, const Context& ctx) {
  SetDeadline(o.timeout);
  const scenario::Scenario s = scenario::LoadScenarioFile(o.scenario, o.overrides);
  if (o.print_config) {
    Emit("-", scenario::ToYaml(s));
    return kOk;
  }
  // Every output is checked and opened before the run (an unwritable path fails now, not after a
  // ten-minute mission), written after it, and committed only when all are ready: on any error
  // nothing appears under a final name (io/staged_file.hpp).
  const bool trace_to_file = !o.trace_path.empty() && o.trace_path != "-";
  const std::string geometry_path =
      trace_to_file && s.flight_mission.enabled ? io::GeometrySidecarPath(o.trace_path) : std::string();
  const std::string meta_path = trace_to_file ? io::TraceMetaPath(o.trace_path) : std::string();
  io::CheckOutputs(s.input_files, {o.trace_path, o.summary_path, geometry_path, meta_path});
  std::optional<io::StagedFile> trace_file, summary_file, geometry_file, meta_file;
  if (!o.trace_path.empty()) trace_file.emplace(o.trace_path);
  if (!o.summary_path.empty()) summary_file.emplace(o.summary_path);
  if (!geometry_path.empty()) geometry_file.emplace(geometry_path);
  if (!meta_path.empty()) meta_file.emplace(meta_path);

  io::RunParts parts;
  parts.summary = summary_file.has_value() || o.verbose;  // else only the trace (and geometry) is written
  parts.summary_indent = o.json_lines ? -1 : 2;
  parts.run_report = o.verbose;
  parts.max_record_bytes = RecordBudgetBytes(o.max_memory_mb);
  // The trace goes into its staging file row by row as the run makes it, and the summary reads the
  // record back from a spill: memory does not grow with the mission's length (docs/performance.md).
  parts.stream = true;
  if (trace_file) parts.trace_file = &*trace_file;
  const io::RunOutput out = io::RunScenario(s, ctx.command_line, parts);
  for (const auto& w : out.warnings) fmt::print(stderr, "warning: {}\n", w);
  if (summary_file) summary_file->Write(out.summary_json + "\n");
  if (geometry_file && out.geometry) geometry_file->Write(io::GeometryJson(*out.geometry));
  if (meta_file) meta_file->Write(io::TraceMetaText(s, out.result.trace.columns()));
  for (auto* f : {&trace_file, &geometry_file, &meta_file, &summary_file})
    if (f->has_value()) (*f)->Commit();
  if (o.verbose) fmt::print(stderr, "{}", out.run_report);
  if (out.result.health.diverged) {  // the record up to the divergence is written: it shows how
    fmt::print(stderr, "diverged: {}: {}\n", s.source, out.result.health.message);
    return kDiverged;
  }
  return kOk;
}

}  // namespace

void RegisterRun(CLI::App& app, Context& ctx) {
  auto opt = std::make_shared<RunOptions>();
  auto* run = app.add_subcommand("run", "Simulate a scenario in closed loop and write its trace and summary");
  run->add_option("scenario", opt->scenario, "Scenario YAML file")->required();
  run->add_option("-o,--output", opt->trace_path, "Trace CSV to write ('-' for stdout)");
  run->add_option("--summary", opt->summary_path, "Summary JSON to write ('-' for stdout)");
  run->add_option("--set", opt->overrides, "Override a scenario key: key.path=value (YAML value); repeatable")
      ->take_all();
  run->add_flag("--print-config", opt->print_config, "Print the effective scenario (every default filled in) and exit");
  run->add_flag("--json-lines", opt->json_lines, "Write the summary as one line of JSON");
  run->add_flag("-v,--verbose", opt->verbose, "Print a short report on stderr");
  AddTimeoutOption(run, opt->timeout);
  AddMaxMemoryOption(run, opt->max_memory_mb);
  run->callback([opt, &ctx] { ctx.action = [opt, &ctx] { return Run(*opt, ctx); }; });
}

}  // namespace uavmpc::app
