// uavmpc tune: its parameters, requirements and metrics (batch/tune.hpp); the search itself, the
// only part that needs NLopt, is tune_search.cpp.
#include "batch/tune.hpp"
#include "batch/src/margin_metrics.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <map>
#include <sstream>

#include "batch/grid.hpp"
#include "batch/table.hpp"
#include "core/error.hpp"
#include "io/analyze.hpp"
#include "io/runner.hpp"
#include "io/src/report_json.hpp"
#include "io/summary.hpp"
#include "scenario/loader.hpp"

namespace uavmpc::batch {
namespace {
using nlohmann::json;
}  // namespace

Kpis MarginMetrics(const json& linear) {
  Kpis out;
  if (!linear.value("available", false)) return out;
  const auto& loops = linear["loops"];
  for (const auto& f : kMarginFields) {
    double worst = std::nan("");
    bool any_nan = false;
    for (const auto& l : loops) {
      const double v = io::ReportValue(f.subkey ? l[f.key][f.subkey] : l[f.key]);
      if (std::isnan(v))
        any_nan = true;
      else if (std::isnan(worst) || (f.peak ? v > worst : v < worst))
        worst = v;
    }
    out.emplace_back(std::string("margins.") + f.name, any_nan ? std::nan("") : worst);
  }
  out.emplace_back("margins.spectral_radius", io::ReportValue(linear["spectral_radius"]));
  out.emplace_back("margins.closed_loop_stable", io::ReportValue(linear["closed_loop_stable"]));
  for (const auto& l : loops) {
    const std::string in = l["input"].get<std::string>();
    for (const auto& f : kMarginFields)
      out.emplace_back("margins." + in + "." + f.name, io::ReportValue(f.subkey ? l[f.key][f.subkey] : l[f.key]));
  }
  return out;
}

double ToOptimizer(const TuneParameter& p, double value) { return p.log ? std::log10(value) : value; }
double FromOptimizer(const TuneParameter& p, double x) {
  return std::clamp(p.log ? std::pow(10.0, x) : x, p.lower, p.upper);
}

bool IsMarginMetric(const std::string& name) { return name.rfind("margins.", 0) == 0; }

TuneParameter ParseTuneParameter(const std::string& spec) {
  auto fail = [&](const std::string& what) -> TuneParameter {
    throw UsageError("--param " + spec + ": " + what + " (expected KEY=LO:HI, KEY=LO:HI:log, optionally @X0)");
  };
  TuneParameter p;
  p.spec = spec;
  const auto eq = spec.find('=');
  if (eq == std::string::npos || eq == 0) return fail("no KEY=");
  p.key = Trim(spec.substr(0, eq));
  if (p.key.empty()) return fail("empty key");
  std::string rest = spec.substr(eq + 1);
  const auto at = rest.find('@');
  if (at != std::string::npos) {
    const auto x0 = ParseNumber(rest.substr(at + 1));
    if (!x0) return fail("the start after '@' is not a number");
    p.start = *x0;
    rest = rest.substr(0, at);
  }
  std::vector<std::string> parts;
  std::stringstream ss(rest);
  for (std::string item; std::getline(ss, item, ':');) parts.push_back(item);
  if (!rest.empty() && rest.back() == ':') parts.push_back("");
  if (parts.size() != 2 && parts.size() != 3) return fail("the bounds must read LO:HI or LO:HI:log");
  const auto lo = ParseNumber(parts[0]), hi = ParseNumber(parts[1]);
  if (!lo || !hi) return fail("LO and HI must be finite numbers");
  p.lower = *lo;
  p.upper = *hi;
  if (parts.size() == 3) {
    if (Trim(parts[2]) != "log") return fail("the scale must be 'log' (or absent: linear)");
    p.log = true;
  }
  if (!(p.lower < p.upper)) return fail("LO must be below HI");
  if (p.log && p.lower <= 0) return fail("a log scale needs LO > 0");
  if (p.start && (*p.start < p.lower || *p.start > p.upper)) return fail("the start X0 is outside [LO, HI]");
  return p;
}

Requirement ParseRequirement(const std::string& spec) {
  Requirement r;
  r.spec = spec;
  const auto le = spec.find("<="), ge = spec.find(">=");
  if ((le == std::string::npos) == (ge == std::string::npos))
    throw UsageError("--require " + spec + ": must read METRIC<=VALUE or METRIC>=VALUE");
  const auto pos = le != std::string::npos ? le : ge;
  r.at_most = le != std::string::npos;
  r.metric = Trim(spec.substr(0, pos));
  const auto v = ParseNumber(spec.substr(pos + 2));
  if (r.metric.empty()) throw UsageError("--require " + spec + ": no metric name before the comparison");
  if (!v) throw UsageError("--require " + spec + ": the bound after the comparison is not a finite number");
  r.bound = *v;
  return r;
}

Kpis EvaluateMetrics(const std::string& scenario_text, const std::string& source,
                     const std::vector<std::string>& overrides, bool with_margins, std::string* diverged) {
  const scenario::Scenario s = scenario::LoadScenarioText(scenario_text, source, overrides);
  io::RunParts parts;
  parts.stream = true;  // only the summary is read
  const io::RunOutput run = io::RunScenario(s, "", parts);
  if (diverged && run.result.health.diverged) *diverged = run.result.health.message;
  Kpis metrics = FlattenSummary(run.summary_json);
  if (with_margins) {
    std::vector<std::string> warnings;
    const json report = io::AnalyzeScenarioJson(s, "", false, &warnings);
    for (auto& m : MarginMetrics(report["linear"])) metrics.push_back(std::move(m));
  }
  return metrics;
}

Kpis EvaluateCampaignMetrics(const std::string& scenario_text, const std::string& source,
                             const std::vector<std::string>& overrides, const std::vector<std::uint64_t>& seeds,
                             const std::vector<UncertainParameter>& uncertain, bool with_margins, std::string* error) {
  std::vector<std::string> names;
  std::map<std::string, std::vector<double>> values;
  for (const std::uint64_t seed : seeds) {
    std::vector<std::string> ov = overrides;
    ov.push_back("seed=" + std::to_string(seed));
    for (std::size_t j = 0; j < uncertain.size(); ++j)
      ov.push_back(uncertain[j].key + "=" + CsvNumber(DrawUncertain(uncertain[j], j, seed)));
    std::string diverged;
    Kpis run;
    try {
      run = EvaluateMetrics(scenario_text, source, ov, with_margins, &diverged);
    } catch (const scenario::ScenarioError& x) {
      if (error) *error = fmt::format("seed {}: error: {}", seed, x.what());
      return {};
    } catch (const NumericalError& x) {
      if (error) *error = fmt::format("seed {}: numerical error: {}", seed, x.what());
      return {};
    }
    if (!diverged.empty()) {
      if (error) *error = fmt::format("diverged at seed {}: {}", seed, diverged);
      return {};
    }
    for (const auto& [name, v] : run) {
      auto [it, fresh] = values.emplace(name, std::vector<double>());
      if (fresh) names.push_back(name);
      if (!std::isnan(v)) it->second.push_back(v);
    }
  }
  Kpis out;
  const double nan = std::nan("");
  for (const auto& name : names) {
    const KpiStatistics s = ComputeStatistics(values[name]);
    const bool any = s.n > 0;
    for (const auto& [stat, v] : std::vector<std::pair<const char*, double>>{{"mean", s.mean},
                                                                             {"std", s.std},
                                                                             {"min", s.min},
                                                                             {"p5", s.p5},
                                                                             {"p50", s.p50},
                                                                             {"p95", s.p95},
                                                                             {"max", s.max}})
      out.emplace_back(name + ":" + stat, any ? v : nan);
  }
  return out;
}

}  // namespace uavmpc::batch
