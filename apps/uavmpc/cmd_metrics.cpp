// uavmpc metrics TRACE.csv --output y_p [--input u_x]... [--reference r_p | --final V] [--initial V]
//   [--settling-band F] [--rise-limits LO HI] [--json]: the time-domain indices of any CSV with a
// `t` column (a uavmpc trace, or one exported from MATLAB/Simulink), with the definitions of
// lib/analysis/step_metrics.hpp (MATLAB stepinfo/lsiminfo names).
#include <fmt/format.h>

#include <cmath>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>

#include "analysis/step_metrics.hpp"
#include "analysis/time_domain.hpp"
#include "app.hpp"
#include "batch/table.hpp"
#include "exit_codes.hpp"
#include "io/csv.hpp"
#include "io/src/index_text.hpp"
#include "io/src/report_json.hpp"
#include "io/trace_meta.hpp"

namespace uavmpc::app {
namespace {

using nlohmann::json;
json Num(double v) { return io::FiniteOrNull(v); }

struct MetricsOptions {
  std::string path, output, reference;
  std::vector<std::string> inputs;
  std::optional<double> final_value, initial_value, from, to;
  double settling_band = 0.02;
  std::vector<double> rise_limits{0.1, 0.9};
  bool json_output = false;
};

/// The column `name`, or `<prefix>name` (so `--output p` finds y_p); empty if neither exists.
std::string FindColumn(const sim::Trace& trace, const std::string& name, const char* prefix) {
  if (trace.has_column(name)) return name;
  if (trace.has_column(prefix + name)) return prefix + name;
  return "";
}

std::string Available(const sim::Trace& trace) {
  std::string s;
  for (const auto& c : trace.columns()) s += (s.empty() ? "" : ", ") + c;
  return s;
}

int Metrics(const MetricsOptions& o) {
  const sim::Trace trace = io::ReadTraceCsv(o.path);  // IoError: exit 4
  auto usage = [&](const std::string& message) {
    fmt::print(stderr, "error: {}: {}\n", o.path, message);
    return static_cast<int>(kUsageError);
  };
  if (!trace.has_column("t")) return usage("no 't' column (columns: " + Available(trace) + ")");
  if (trace.num_rows() < 2) return usage("needs at least 2 rows");
  const std::string ycol = FindColumn(trace, o.output, "y_");
  if (ycol.empty()) return usage("no column '" + o.output + "' (columns: " + Available(trace) + ")");
  std::string rcol;
  if (!o.reference.empty()) {
    rcol = FindColumn(trace, o.reference, "r_");
    if (rcol.empty()) return usage("no column '" + o.reference + "' (columns: " + Available(trace) + ")");
  } else if (!o.final_value) {
    // A uavmpc trace: the output's reference column, if there is one.
    const std::string base = ycol.rfind("y_", 0) == 0 ? ycol.substr(2) : ycol;
    if (trace.has_column("r_" + base)) rcol = "r_" + base;
  }
  const Vector t_all = trace.Column("t");
  for (Index k = 0; k + 1 < t_all.size(); ++k)
    if (!(t_all(k + 1) > t_all(k)))
      return usage(fmt::format("the t column is not strictly increasing at row {}", k + 2));
  // The window [--from, --to]: the rows with from <= t <= to (the whole record by default).
  if (o.from && o.to && !(*o.from < *o.to)) return usage("--from must be below --to");
  Index k0 = 0, k1 = t_all.size() - 1;
  while (o.from && k0 < t_all.size() && t_all(k0) < *o.from) ++k0;
  while (o.to && k1 >= 0 && t_all(k1) > *o.to) --k1;
  if (k1 - k0 + 1 < 2)
    return usage(fmt::format("the window [{}, {}] s holds {} rows of the trace (t from {} to {} s); it needs 2",
                             o.from ? *o.from : t_all(0), o.to ? *o.to : t_all(t_all.size() - 1),
                             std::max<Index>(0, k1 - k0 + 1), t_all(0), t_all(t_all.size() - 1)));
  const Index rows = k1 - k0 + 1;
  auto column = [&](const std::string& name) -> Vector { return trace.Column(name).segment(k0, rows); };
  const Vector t = column("t"), y = column(ycol);
  // The indices need finite data (a diverged run's trace ends at its last healthy sample).
  std::vector<std::string> finite_columns{"t", ycol};
  if (!rcol.empty()) finite_columns.push_back(rcol);
  for (const auto& name : o.inputs)
    if (const std::string c = FindColumn(trace, name, "u_"); !c.empty()) finite_columns.push_back(c);
  for (const auto& c : finite_columns) {
    const Vector v = column(c);
    for (Index k = 0; k < v.size(); ++k)
      if (!std::isfinite(v(k)))
        return usage(fmt::format("column {} is not finite at row {} (t = {}): {}", c, k0 + k + 2, t(k), v(k)));
  }
  if (o.initial_value && !std::isfinite(*o.initial_value)) return usage("--initial must be a finite number");
  if (o.final_value && !std::isfinite(*o.final_value)) return usage("--final must be a finite number");
  const double y_init = o.initial_value ? *o.initial_value : y(0);
  double y_final = y(y.size() - 1);
  std::string final_source = "last sample of the output";
  Vector r = Vector::Constant(t.size(), y_final);
  if (o.final_value) {
    y_final = *o.final_value;
    final_source = "--final";
    r.setConstant(y_final);
  } else if (!rcol.empty()) {
    r = column(rcol);
    y_final = r(r.size() - 1);
    final_source = "last value of " + rcol;
  }
  analysis::StepInfoOptions opt;
  opt.settling_threshold = o.settling_band;
  opt.rise_low = o.rise_limits[0];
  opt.rise_high = o.rise_limits[1];
  json out = io::StepIndicesJson(t, r, y, y_init, y_final, opt);
  // The output's unit: from the trace's metadata sidecar, if it has one (io/trace_meta.hpp).
  const io::TraceMeta meta = io::ReadTraceMeta(o.path);
  std::string unit;
  if (const auto u = meta.units.find(ycol); u != meta.units.end()) unit = u->second;
  out["file"] = o.path;
  out["column"] = ycol;
  out["unit"] = meta.found ? json(unit) : json(nullptr);
  out["rows"] = t.size();
  out["window"] = {{"from", t(0)}, {"to", t(t.size() - 1)}, {"first_row", k0 + 2}, {"last_row", k1 + 2}};
  if (!rcol.empty()) out["maneuvers"] = io::ManeuversJson(t, r, y, opt);
  out["initial_value"] = y_init;
  out["initial_value_source"] = o.initial_value ? "--initial" : "first sample of the output";
  out["final_value"] = y_final;
  out["final_value_source"] = final_source;
  out["error_reference"] = rcol.empty() ? "final value" : rcol;
  out["settling_band"] = o.settling_band;
  out["rise_limits"] = o.rise_limits;
  json inputs = json::object();
  for (const auto& name : o.inputs) {
    const std::string ucol = FindColumn(trace, name, "u_");
    if (ucol.empty()) return usage("no column '" + name + "' (columns: " + Available(trace) + ")");
    const Vector u = column(ucol);
    inputs[ucol] = {{"control_effort", Num(analysis::ControlEffort(t, u, true))},
                    {"total_variation", Num(analysis::TotalVariation(u))},
                    {"min", u.minCoeff()},
                    {"max", u.maxCoeff()},
                    {"final_value", u(u.size() - 1)}};
  }
  out["inputs"] = inputs;
  if (o.json_output) {
    Emit("-", out.dump(2) + "\n");
    return kOk;
  }
  fmt::print("{}: {}{} ({} rows, t {:.6g} to {:.6g} s), initial {:.6g} ({}), final {:.6g} ({})\n", o.path, ycol,
             unit.empty() ? "" : " [" + unit + "]", t.size(), t(0), t(t.size() - 1), y_init,
             out["initial_value_source"].get<std::string>(), y_final, final_source);
  // Units from the trace's sidecar (TRACE.meta.json) when it is there.
  auto unit_of = [&](const std::string& key) { return batch::KpiUnit(ycol + "." + key, {{ycol, unit}}); };
  for (const char* key :
       {"rise_time", "transient_time", "settling_time", "settling_min", "settling_max", "overshoot_percent",
        "undershoot_percent", "peak", "peak_time", "steady_state_error", "iae", "ise", "itae", "itse"})
    fmt::print("  {:<20} {}\n", key, io::IndexText(out, key, unit_of(key)));
  if (out.contains("maneuvers")) {
    fmt::print("  manoeuvres of {} ({}):\n", rcol, out["maneuvers"].size());
    for (const auto& line : io::ManeuverLines(out, unit)) fmt::print("    {}\n", line);
  }
  for (auto it = inputs.begin(); it != inputs.end(); ++it)
    fmt::print("  {}: control effort {:.6g}, total variation {:.6g}, range [{:.6g}, {:.6g}]\n", it.key(),
               it.value()["control_effort"].get<double>(), it.value()["total_variation"].get<double>(),
               it.value()["min"].get<double>(), it.value()["max"].get<double>());
  return kOk;
}

}  // namespace

void RegisterMetrics(CLI::App& app, Context& ctx) {
  auto opt = std::make_shared<MetricsOptions>();
  auto* cmd = app.add_subcommand("metrics", "Step and integral indices of a column of any CSV with a 't' column");
  cmd->add_option("trace", opt->path, "CSV file: one header line, numeric rows, a 't' column")->required();
  cmd->add_option("--output", opt->output, "The response column (e.g. y_p; 'p' finds y_p)")->required();
  cmd->add_option("--input", opt->inputs, "Input columns for control effort and total variation; repeatable");
  auto* ref = cmd->add_option("--reference", opt->reference, "Reference column: final value = its last value");
  cmd->add_option("--final", opt->final_value, "Final value y_final (default: the reference, else the last sample)")
      ->excludes(ref);
  cmd->add_option("--initial", opt->initial_value, "Initial value y_init (default: the first sample)");
  cmd->add_option("--from", opt->from, "Start of the time window T1 [s] (rows with t >= T1)")->check(kFiniteNumber);
  cmd->add_option("--to", opt->to, "End of the time window T2 [s] (rows with t <= T2)")->check(kFiniteNumber);
  cmd->add_option("--settling-band", opt->settling_band, "Settling band, fraction of the step")
      ->check(CLI::Range(1e-6, 0.999999));
  cmd->add_option("--rise-limits", opt->rise_limits, "Rise-time limits LO HI (fractions)")->expected(2);
  cmd->add_flag("--json", opt->json_output, "Print JSON");
  cmd->callback([opt, &ctx] {
    (void)ctx;
    ctx.action = [opt] {
      if (!(opt->rise_limits[0] >= 0 && opt->rise_limits[0] < opt->rise_limits[1] && opt->rise_limits[1] <= 1)) {
        fmt::print(stderr, "error: --rise-limits must be LO HI with 0 <= LO < HI <= 1\n");
        return static_cast<int>(kUsageError);
      }
      return Metrics(*opt);
    };
  });
}

}  // namespace uavmpc::app
