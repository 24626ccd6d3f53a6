// uavmpc tune: the search itself (RunTune, batch/tune.hpp): the scenario's parameters optimised by
// NLopt (batch/optimize.hpp) against the run's indices. Apart from tune.cpp (parsing, metrics) so that
// only the targets that tune link NLopt (lib/batch/CMakeLists.txt, apps/uavmpc/CMakeLists.txt).
#include "batch/src/margin_metrics.hpp"
#include "batch/tune.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "batch/grid.hpp"
#include "batch/table.hpp"
#include "core/error.hpp"
#include "io/src/report_json.hpp"
#include "io/summary.hpp"
#include "scenario/loader.hpp"
#include "uavmpc_version.hpp"

namespace uavmpc::batch {
namespace {

using nlohmann::json;

std::string ValueText(double v, bool integer) { return integer ? fmt::format("{}", std::llround(v)) : CsvNumber(v); }

/// What one evaluation produced, beside what the optimiser sees.
struct PointRecord {
  std::vector<double> values;  ///< the parameter values as run (rounded for integer keys)
  double objective = std::nan("");
  std::vector<double> requirement_values;
  std::string error;
};

std::string MetricList(const Kpis& metrics) {
  std::string s;
  for (const auto& m : metrics) s += (s.empty() ? "" : ", ") + m.first;
  return s;
}

}  // namespace

TuneResult RunTune(const TuneOptions& o) {
  // --- validation: nothing is optimised before every input is known to be good ---
  const std::string text = scenario::ReadScenarioText(o.scenario_path);
  const scenario::Scenario base = scenario::LoadScenarioText(text, o.scenario_path, o.fixed_overrides);
  const std::string base_yaml = scenario::ToYaml(base);
  if (o.parameters.empty()) throw UsageError("tune: give at least one --param KEY=LO:HI[:log]");
  if (o.objective.empty()) throw UsageError("tune: give the metric to optimise (--minimize NAME or --maximize NAME)");
  if (o.max_evals < 1) throw UsageError("--max-evals must be at least 1");
  if (!o.requirements.empty() && !TakesConstraints(o.algorithm))
    throw UsageError("--algorithm " + AlgorithmName(o.algorithm) +
                     " takes no constraints (bounds only); use --algorithm cobyla with --require");

  const std::size_t n = o.parameters.size();
  std::vector<bool> integer(n, false);
  std::vector<double> lower(n), upper(n), start(n), start_value(n);
  std::set<std::string> keys;
  for (std::size_t i = 0; i < n; ++i) {
    const auto& p = o.parameters[i];
    if (!keys.insert(p.key).second) throw UsageError("--param " + p.spec + ": the key " + p.key + " is given twice");
    // The current value: a fixed override of the key, else the file's, else the effective scenario's
    // (which spells out defaults, and per-signal maps such as controller.move_weight.delta_a).
    std::optional<std::string> current_text;
    for (const auto& ov : o.fixed_overrides)
      if (ov.rfind(p.key + "=", 0) == 0) current_text = ov.substr(p.key.size() + 1);
    // The effective scenario first: a fixed --set of a parent key (plant...numerator=[-0.5]) wins
    // over the file's value; the file's text only for what the emitter does not spell out.
    if (!current_text) current_text = scenario::ScalarAtKeyPath(base_yaml, p.key);
    if (!current_text) current_text = scenario::ScalarAtKeyPath(text, p.key);
    const double midpoint = p.log ? std::sqrt(p.lower * p.upper) : 0.5 * (p.lower + p.upper);
    std::optional<double> current;
    if (current_text) {
      current = ParseNumber(*current_text);
      if (!current)
        throw UsageError("--param " + p.spec + ": " + p.key + " is not numeric (its value is '" + *current_text + "')");
    }
    // The key must take a number: load once with it (the midpoint when the scenario has no scalar
    // there). A whole-number key: the loader rejects a fractional value there.
    auto load_with = [&](double v) {
      std::vector<std::string> ov = o.fixed_overrides;
      ov.push_back(p.key + "=" + CsvNumber(v));
      (void)scenario::LoadScenarioText(text, o.scenario_path, ov);
    };
    const double probe_value = current ? *current : midpoint;
    try {
      load_with(probe_value);
    } catch (const scenario::ScenarioError& e) {
      throw UsageError("--param " + p.spec + ": " + p.key + " does not take a number here: " + e.what() +
                       " (see `uavmpc run " + o.scenario_path + " --print-config` for the key paths)");
    }
    try {
      load_with(std::floor(probe_value) + 0.5);
    } catch (const scenario::ScenarioError& e) {
      integer[i] = e.message().find("whole number") != std::string::npos;
    }
    const double x0 = p.start ? *p.start : current ? std::clamp(*current, p.lower, p.upper) : midpoint;
    start_value[i] = x0;
    lower[i] = ToOptimizer(p, p.lower);
    upper[i] = ToOptimizer(p, p.upper);
    start[i] = std::clamp(ToOptimizer(p, x0), lower[i], upper[i]);
  }

  bool needs_margins = IsMarginMetric(o.objective);
  for (const auto& r : o.requirements) needs_margins = needs_margins || IsMarginMetric(r.metric);
  {
    // The names, from a run of the base scenario (with the analysis only if a margin is asked for:
    // it costs far more than the run).
    std::string base_error;
    const Kpis names = o.seeds.empty() ? EvaluateMetrics(text, o.scenario_path, o.fixed_overrides, needs_margins)
                                       : EvaluateCampaignMetrics(text, o.scenario_path, o.fixed_overrides, o.seeds,
                                                                 o.uncertain, needs_margins, &base_error);
    if (!base_error.empty())
      throw UsageError("--seeds: the scenario as given fails, so its metric names are unknown: " + base_error);
    auto check = [&](const std::string& name, const std::string& where) {
      for (const auto& m : names)
        if (m.first == name) return;
      std::string list = MetricList(names);
      if (!needs_margins) {
        for (const auto& f : kMarginFields) list += std::string(", margins.") + f.name;
        list += ", margins.spectral_radius, margins.closed_loop_stable, margins.<input>.<margin>";
      }
      throw UsageError(where + ": unknown metric '" + name + "' (available: " + list + ")");
    };
    check(o.objective, o.maximize ? "--maximize" : "--minimize");
    for (const auto& r : o.requirements) check(r.metric, "--require " + r.spec);
  }

  // --- the optimisation ---
  std::vector<PointRecord> records;
  auto overrides_of = [&](const std::vector<double>& values) {
    std::vector<std::string> ov = o.fixed_overrides;
    for (std::size_t i = 0; i < n; ++i) ov.push_back(o.parameters[i].key + "=" + ValueText(values[i], integer[i]));
    return ov;
  };
  auto values_of = [&](const std::vector<double>& x) {
    std::vector<double> v(n);
    for (std::size_t i = 0; i < n; ++i) {
      v[i] = FromOptimizer(o.parameters[i], x[i]);
      if (integer[i]) v[i] = static_cast<double>(std::llround(v[i]));
    }
    return v;
  };
  const auto f = [&](const std::vector<double>& x) {
    PointRecord rec;
    rec.values = values_of(x);
    rec.requirement_values.assign(o.requirements.size(), std::nan(""));
    Evaluation e;
    try {
      std::string diverged;
      const Kpis m = o.seeds.empty()
                         ? EvaluateMetrics(text, o.scenario_path, overrides_of(rec.values), needs_margins, &diverged)
                         : EvaluateCampaignMetrics(text, o.scenario_path, overrides_of(rec.values), o.seeds,
                                                   o.uncertain, needs_margins, &diverged);
      auto value = [&](const std::string& name) {
        for (const auto& kv : m)
          if (kv.first == name) return kv.second;
        return std::nan("");  // a KPI this point's summary lacks
      };
      rec.objective = value(o.objective);
      for (std::size_t k = 0; k < o.requirements.size(); ++k)
        rec.requirement_values[k] = value(o.requirements[k].metric);
      if (!diverged.empty()) {
        rec.error = o.seeds.empty() ? "diverged: " + diverged : diverged;
      } else if (std::isnan(rec.objective)) {
        rec.error = "the objective " + o.objective + " is undefined at this point";
      } else if (std::isinf(rec.objective)) {
        rec.error = "the objective " + o.objective + " is infinite at this point";
      } else {
        for (std::size_t k = 0; k < o.requirements.size() && rec.error.empty(); ++k)
          if (std::isnan(rec.requirement_values[k]))
            rec.error = "the metric " + o.requirements[k].metric + " of requirement " + o.requirements[k].spec +
                        " is undefined at this point";
      }
      e.objective = o.maximize ? -rec.objective : rec.objective;
      for (std::size_t k = 0; k < o.requirements.size(); ++k) {
        const auto& r = o.requirements[k];
        const double v = rec.requirement_values[k];
        e.constraints.push_back(r.at_most ? v - r.bound : r.bound - v);
      }
    } catch (const scenario::ScenarioError& x) {
      rec.error = std::string("error: ") + x.what();
    } catch (const NumericalError& x) {
      rec.error = std::string("numerical error: ") + x.what();
    }
    e.ok = rec.error.empty();
    e.error = rec.error;
    if (!e.ok) e.constraints.assign(o.requirements.size(), std::nan(""));
    records.push_back(rec);
    return e;
  };
  OptimizeOptions oo;
  oo.algorithm = o.algorithm;
  oo.lower = lower;
  oo.upper = upper;
  oo.start = start;
  oo.num_constraints = o.requirements.size();
  oo.max_evals = o.max_evals;
  oo.xtol = o.xtol;
  const OptimizeResult res = Optimize(oo, f);

  // --- the results ---
  TuneResult out;
  out.feasible = res.best_feasible;
  json j;
  j["format"] = "uavmpc-tune-1";
  j["scenario"] = {{"name", base.name}, {"file", o.scenario_path}, {"hash_fnv1a64", io::Fnv1a64(base_yaml)}};
  j["provenance"] = {{"tool", "uavmpc"},
                     {"version", UAVMPC_VERSION},
                     {"git_revision", UAVMPC_GIT_REVISION},
                     {"command_line", o.command_line}};
  j["fixed_overrides"] = o.fixed_overrides;
  if (!o.seeds.empty()) {
    j["seeds"] = {{"first", o.seeds.front()}, {"last", o.seeds.back()}, {"count", o.seeds.size()}};
    json u = json::array();
    for (const auto& p : o.uncertain) u.push_back(p.spec);
    j["uncertain"] = u;
  }
  j["algorithm"] = {{"name", AlgorithmName(o.algorithm)},
                    {"nlopt", AlgorithmNloptName(o.algorithm)},
                    {"max_evals", o.max_evals},
                    {"xtol", o.xtol}};
  j["nlopt_result"] = {{"code", res.nlopt_code}, {"name", res.nlopt_code_name}};
  j["evaluations"] = res.history.size();
  const PointRecord* best = res.best >= 0 ? &records[static_cast<std::size_t>(res.best)] : nullptr;
  json params = json::array();
  for (std::size_t i = 0; i < n; ++i) {
    const auto& p = o.parameters[i];
    params.push_back({{"key", p.key},
                      {"lower", p.lower},
                      {"upper", p.upper},
                      {"scale", p.log ? "log10" : "linear"},
                      {"integer", static_cast<bool>(integer[i])},
                      {"start", integer[i] ? static_cast<double>(std::llround(start_value[i])) : start_value[i]},
                      {"best", best ? json(best->values[i]) : json(nullptr)}});
  }
  j["parameters"] = params;
  j["objective"] = {{"metric", o.objective},
                    {"sense", o.maximize ? "maximize" : "minimize"},
                    {"best", best ? io::ReportNumber(best->objective) : json(nullptr)}};
  json reqs = json::array();
  for (std::size_t k = 0; k < o.requirements.size(); ++k) {
    const auto& r = o.requirements[k];
    const double v = best ? best->requirement_values[k] : std::nan("");
    const bool met = r.Met(v);
    reqs.push_back({{"requirement", r.spec},
                    {"metric", r.metric},
                    {"comparison", r.at_most ? "<=" : ">="},
                    {"bound", r.bound},
                    {"value", io::ReportNumber(v)},
                    {"met", met}});
  }
  j["requirements"] = reqs;
  j["feasible"] = res.best_feasible;
  j["best_evaluation"] = res.best >= 0 ? json(res.best + 1) : json(nullptr);
  json hist = json::array();
  std::vector<std::string> header{"evaluation"};
  for (const auto& p : o.parameters) header.push_back(p.key);
  header.push_back(o.objective);
  for (const auto& r : o.requirements) header.push_back(r.spec);
  header.insert(header.end(), {"feasible", "error"});
  out.history_csv = CsvRow(header) + "\n";
  for (std::size_t h = 0; h < res.history.size(); ++h) {
    const auto& rec = records[h];
    json e;
    e["evaluation"] = h + 1;
    json values = json::object();
    for (std::size_t i = 0; i < n; ++i) values[o.parameters[i].key] = rec.values[i];
    e["parameters"] = values;
    e["objective"] = io::ReportNumber(rec.objective);
    json rv = json::array();
    for (double v : rec.requirement_values) rv.push_back(io::ReportNumber(v));
    e["requirements"] = rv;
    e["feasible"] = res.history[h].feasible;
    e["error"] = rec.error.empty() ? json(nullptr) : json(rec.error);
    hist.push_back(e);
    std::vector<std::string> row{std::to_string(h + 1)};
    for (double v : rec.values) row.push_back(CsvNumber(v));
    row.push_back(CsvNumber(rec.objective));
    for (double v : rec.requirement_values) row.push_back(CsvNumber(v));
    row.push_back(res.history[h].feasible ? "1" : "0");
    row.push_back(rec.error);
    out.history_csv += CsvRow(row) + "\n";
  }
  j["history"] = hist;
  if (best) {
    out.best_overrides = overrides_of(best->values);
    out.tuned_yaml = scenario::ToYaml(scenario::LoadScenarioText(text, o.scenario_path, out.best_overrides));
    json bo = json::array();
    for (std::size_t i = o.fixed_overrides.size(); i < out.best_overrides.size(); ++i)
      bo.push_back(out.best_overrides[i]);
    j["best_overrides"] = bo;
  }
  out.report_json = j.dump();
  return out;
}

}  // namespace uavmpc::batch
