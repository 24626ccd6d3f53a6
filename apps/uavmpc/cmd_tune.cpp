// uavmpc tune SCENARIO --param KEY=LO:HI[:log][@X0]... --minimize|--maximize METRIC [--require "METRIC<=V"]...
//             [--algorithm cobyla|bobyqa|neldermead|sbplx] [--max-evals N] [--xtol T]
//             [-o TUNED.yaml] [--report R.json] [--history H.csv] [--set k=v]... [--quiet]
// Controller design by time- and frequency-domain indices (lib/batch/tune.hpp has the specs and
// the metrics, lib/batch/optimize.hpp the algorithms and their references).
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <memory>
#include <optional>

#include "app.hpp"
#include "batch/grid.hpp"
#include "batch/optimize.hpp"
#include "batch/tune.hpp"
#include "core/deadline.hpp"
#include "exit_codes.hpp"
#include "io/staged_file.hpp"

namespace uavmpc::app {
namespace {

struct TuneCliOptions {
  std::string scenario, minimize, maximize, algorithm = "cobyla", output, report, history, seeds;
  std::vector<std::string> params, requirement_specs, overrides, uncertain;
  std::string uncertain_file;
  int max_evals = 60;
  double xtol = 1e-6;
  double timeout = 0.0;
  bool quiet = false;
};

std::string Show(const nlohmann::json& v) {
  if (v.is_null()) return "undefined";
  if (v.is_string()) return v.get<std::string>();
  return fmt::format("{:.6g}", v.get<double>());
}

int Tune(const TuneCliOptions& c, const Context& ctx) {
  SetDeadline(c.timeout);
  batch::TuneOptions o;
  o.scenario_path = c.scenario;
  o.fixed_overrides = c.overrides;
  if (!c.seeds.empty()) o.seeds = batch::ParseSeedRange(c.seeds);
  o.uncertain = UncertainParameters(c.uncertain, c.uncertain_file, !o.seeds.empty());
  for (const auto& p : c.params) o.parameters.push_back(batch::ParseTuneParameter(p));
  for (const auto& r : c.requirement_specs) o.requirements.push_back(batch::ParseRequirement(r));
  if (c.minimize.empty() == c.maximize.empty())
    throw batch::UsageError("tune: give exactly one of --minimize METRIC and --maximize METRIC");
  o.objective = c.minimize.empty() ? c.maximize : c.minimize;
  o.maximize = !c.maximize.empty();
  o.algorithm = batch::ParseAlgorithm(c.algorithm);
  if (c.max_evals < 1) throw batch::UsageError("--max-evals must be at least 1");
  if (!(c.xtol > 0) || !std::isfinite(c.xtol)) throw batch::UsageError("--xtol must be a positive number");
  o.max_evals = c.max_evals;
  o.xtol = c.xtol;
  o.command_line = ctx.command_line;
  // Outputs: checked and opened before the optimisation, committed together after it.
  io::CheckOutputs({c.scenario}, {c.report, c.history, c.output});
  std::optional<io::StagedFile> report_file, history_file, tuned_file;
  if (!c.report.empty()) report_file.emplace(c.report);
  if (!c.history.empty()) history_file.emplace(c.history);
  if (!c.output.empty()) tuned_file.emplace(c.output);
  const batch::TuneResult r = batch::RunTune(o);

  const nlohmann::json report = nlohmann::json::parse(r.report_json);
  if (report_file) report_file->Write(report.dump(2) + "\n");
  if (history_file) history_file->Write(r.history_csv);
  if (tuned_file && r.tuned_yaml.empty()) tuned_file.reset();  // no evaluation succeeded: nothing to write
  if (tuned_file) tuned_file->Write(r.tuned_yaml);
  for (auto* f : {&report_file, &history_file, &tuned_file})
    if (f->has_value()) (*f)->Commit();

  if (!c.quiet) {
    const auto& j = report;
    fmt::print("tune {}: {} ({}), {} evaluation(s), {}\n", c.scenario, j["algorithm"]["name"].get<std::string>(),
               j["algorithm"]["nlopt"].get<std::string>(), j["evaluations"].get<long>(),
               j["nlopt_result"]["name"].get<std::string>());
    if (j["best_evaluation"].is_null()) {
      fmt::print("no evaluation succeeded; the first error: {}\n",
                 j["history"].empty() ? std::string("-") : Show(j["history"][0]["error"]));
    } else {
      fmt::print("best: evaluation {}{}\n", j["best_evaluation"].get<long>(),
                 r.feasible ? "" : " (NO evaluated point meets every requirement; this one violates them least)");
      for (const auto& p : j["parameters"])
        fmt::print("  {} = {}   ({} in [{}, {}], start {})\n", p["key"].get<std::string>(), Show(p["best"]),
                   p["scale"].get<std::string>(), Show(p["lower"]), Show(p["upper"]), Show(p["start"]));
      fmt::print("  {} {} = {}\n", j["objective"]["sense"] == "maximize" ? "maximise" : "minimise",
                 j["objective"]["metric"].get<std::string>(), Show(j["objective"]["best"]));
      for (const auto& q : j["requirements"])
        fmt::print("  require {}: {} = {}  {}\n", q["requirement"].get<std::string>(), q["metric"].get<std::string>(),
                   Show(q["value"]), q["met"].get<bool>() ? "met" : "NOT met");
    }
  }
  return r.feasible ? static_cast<int>(kOk) : static_cast<int>(kNoFeasiblePoint);
}

}  // namespace

TuneForwarder TuneRunsElsewhere() { return nullptr; }  // this executable has the search

void RegisterTune(CLI::App& app, Context& ctx) {
  auto opt = std::make_shared<TuneCliOptions>();
  auto* cmd = app.add_subcommand("tune", kTuneDescription);
  cmd->add_option("scenario", opt->scenario, "Scenario YAML file")->required();
  cmd->add_option("--param", opt->params,
                  "KEY=LO:HI or KEY=LO:HI:log (optimise log10), optionally @X0 (start; default: the scenario's value "
                  "clipped into the bounds); whole-number keys are rounded; repeatable")
      ->required()
      ->take_all();
  cmd->add_option("--minimize", opt->minimize,
                  "Metric to minimise: a summary KPI as sweep names it (p.iae, delta_a.control_effort, ...) or a loop "
                  "margin (margins.gain_margin_db, margins.<input>.phase_margin_deg, ...)");
  cmd->add_option("--maximize", opt->maximize, "Metric to maximise instead (e.g. margins.phase_margin_deg)");
  cmd->add_option("--require", opt->requirement_specs, "Requirement METRIC<=V or METRIC>=V (cobyla only); repeatable")
      ->take_all();
  cmd->add_option("--algorithm", opt->algorithm,
                  "cobyla (NLOPT_LN_COBYLA, takes requirements), bobyqa, neldermead, sbplx (bounds only)")
      ->capture_default_str();
  cmd->add_option("--max-evals", opt->max_evals, "Maximum number of evaluations (runs)")->capture_default_str();
  AddTimeoutOption(cmd, opt->timeout);
  cmd->add_option("--xtol", opt->xtol, "Stop when a step is below XTOL times each parameter's range (in its scale)")
      ->capture_default_str();
  cmd->add_option("-o,--output", opt->output,
                  "Write the best point's scenario (effective YAML; `uavmpc run` reproduces it)");
  cmd->add_option("--report", opt->report, "Write the report JSON (parameters, best point, requirements, history)");
  cmd->add_option("--history", opt->history, "Write every evaluation as CSV");
  cmd->add_option("--seeds", opt->seeds,
                  "FIRST:LAST: every evaluation runs once per seed; the metrics become KPI:mean, KPI:std, KPI:min, "
                  "KPI:p5, KPI:p50, KPI:p95, KPI:max (e.g. --minimize p.iae:p95); a failed or diverged seed fails "
                  "the evaluation");
  AddUncertainOptions(cmd, opt->uncertain_file, opt->uncertain);
  cmd->add_option("--set", opt->overrides, "Override a scenario key for every evaluation: key.path=value; repeatable")
      ->take_all();
  cmd->add_flag("-q,--quiet", opt->quiet, "No report on stdout");
  cmd->callback([opt, &ctx] { ctx.action = [opt, &ctx] { return Tune(*opt, ctx); }; });
}

}  // namespace uavmpc::app
