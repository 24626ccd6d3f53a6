// uavmpc analyze SCENARIO [--set k=v]... [--json]: time-domain indices of the simulated run (dense
// output), linear analysis of the unconstrained loop (margins per plant input with the MIL-F-9490D
// requirement, closed-loop modes) and MIL-F-8785C flying-qualities levels when the scenario
// declares its lateral states (analysis.flying_qualities).
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>

#include "app.hpp"
#include "exit_codes.hpp"
#include "io/src/report_json.hpp"
#include "scenario/loader.hpp"

namespace uavmpc::app {
namespace {

using nlohmann::json;

std::string Fmt(double v, const char* spec = "{:.4g}") {
  if (std::isnan(v)) return "-";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return fmt::format(fmt::runtime(spec), v);
}

struct Options {
  std::string scenario;
  std::vector<std::string> overrides;
  bool json_output = false;
  bool loop_matrices = false;
};

std::string Val(const json& j, const char* key, const char* spec = "{:.4g}") {
  if (!j.contains(key) || j[key].is_null()) return "-";
  if (j[key].is_string()) return j[key].get<std::string>();
  if (j[key].is_boolean()) return j[key].get<bool>() ? "yes" : "no";
  return Fmt(j[key].get<double>(), spec);
}

void PrintTables(const json& r) {
  fmt::print("{} ({})\n\n", r["scenario"]["name"].get<std::string>(), r["scenario"]["file"].get<std::string>());
  const auto& td = r["time_domain"];
  fmt::print("Time-domain indices (on the {}, {} points, step {} s)\n", td["metrics_computed_on"].get<std::string>(),
             td["dense_output"]["points"].get<long>(), Fmt(td["dense_output"]["step"].get<double>()));
  fmt::print("  {:<10} {:>9} {:>9} {:>9} {:>9} {:>9} {:>9} {:>9} {:>10} {:>9} {:>9}\n", "output", "initial", "final",
             "rise[s]", "settle[s]", "overshoot%", "undershoot%", "peak", "peak_t[s]", "sse", "IAE");
  for (auto it = td["outputs"].begin(); it != td["outputs"].end(); ++it) {
    const auto& o = it.value();
    fmt::print("  {:<10} {:>9} {:>9} {:>9} {:>9} {:>9} {:>9} {:>9} {:>10} {:>9} {:>9}\n", it.key(),
               Val(o, "initial_value"), Val(o, "final_value"), Val(o, "rise_time"), Val(o, "settling_time"),
               Val(o, "overshoot_percent"), Val(o, "undershoot_percent"), Val(o, "peak"), Val(o, "peak_time"),
               Val(o, "steady_state_error"), Val(o, "iae"));
    fmt::print("  {:<10} ISE {}  ITAE {}  ITSE {}  transient {} s  settling min/max {} / {}  (band {} %)\n", "",
               Val(o, "ise"), Val(o, "itae"), Val(o, "itse"), Val(o, "transient_time"), Val(o, "settling_min"),
               Val(o, "settling_max"), Fmt(100 * o["settling_band"].get<double>()));
    for (auto l = o["limits"].begin(); l != o["limits"].end(); ++l)
      fmt::print("  {:<10} limit {} {}: largest violation {}, for {} s\n", "", l.key(), Val(l.value(), "limit"),
                 Val(l.value(), "largest_violation"), Val(l.value(), "violation_duration"));
  }
  for (auto it = td["inputs"].begin(); it != td["inputs"].end(); ++it) {
    const auto& u = it.value();
    fmt::print("  input {:<6} effort {}  total variation {}  largest move {}  in saturation {} s  range [{}, {}]\n",
               it.key(), Val(u, "control_effort"), Val(u, "total_variation"), Val(u, "largest_move"),
               Val(u, "time_in_saturation"), Val(u, "min"), Val(u, "max"));
    for (auto l = u["limits"].begin(); l != u["limits"].end(); ++l)
      fmt::print("  {:<12} limit {} {}: largest violation {}{}\n", "", l.key(), Val(l.value(), "limit"),
                 Val(l.value(), "largest_violation"),
                 l.value().contains("violation_duration")
                     ? ", for " + Val(l.value(), "violation_duration") + " s"
                     : ", in " + Val(l.value(), "violation_samples", "{:.0f}") + " samples");
  }
  fmt::print("\n");
  const auto& lin = r["linear"];
  if (!lin["available"].get<bool>()) {
    fmt::print("Linear analysis: not available ({})\n", lin["reason"].get<std::string>());
  } else {
    fmt::print("Loop margins (loop broken at each plant input, others closed; {}; Δt = {} s)\n",
               lin["note"].get<std::string>(), Fmt(lin["sample_time"].get<double>()));
    fmt::print("  {:<10} {:>8} {:>10} {:>8} {:>10} {:>9} {:>8} {:>7} {:>10} {:>16}  {}\n", "input", "GM[dB]",
               "at[rad/s]", "PM[deg]", "at[rad/s]", "DM[s]", "DM[smp]", "Ms[dB]", "disk GM/PM", "MIL-F-9490D", "");
    for (const auto& l : lin["loops"]) {
      const auto& d = l["disk_margin"];
      fmt::print("  {:<10} {:>8} {:>10} {:>8} {:>10} {:>9} {:>8} {:>7} {:>10} {:>16}\n", l["input"].get<std::string>(),
                 Val(l, "gain_margin_db", "{:.2f}"), Val(l, "gain_margin_frequency"),
                 Val(l, "phase_margin_deg", "{:.1f}"), Val(l, "phase_margin_frequency"), Val(l, "delay_margin_s"),
                 Val(l, "delay_margin_samples", "{:.2f}"), Val(l, "sensitivity_peak_db", "{:.2f}"),
                 Val(d, "gain_high_db", "{:.1f}") + "/" + Val(d, "phase_deg", "{:.0f}"),
                 l["mil_f_9490d"]["met"].get<bool>() ? "met (6dB/45°)" : "NOT met (6dB/45°)");
    }
    fmt::print("\nClosed-loop poles ({} states; {} at the origin not listed; s = ln(z)/Δt)\n",
               lin["states"]["closed_loop"].get<long>(), lin["closed_loop_poles_at_origin"].get<long>());
    fmt::print("  {:>24} {:>9} {:>22} {:>8} {:>11} {:>10}\n", "z", "|z|", "s [1/s]", "zeta", "wn[rad/s]", "tau[s]");
    for (const auto& p : lin["closed_loop_poles"]) {
      if (p["at_origin"].get<bool>()) continue;
      const double zi = p["z_imag"].get<double>();
      if (zi < 0) continue;  // conjugate shown with ±
      const double si = p["s_imag"].is_null() ? 0.0 : p["s_imag"].get<double>();
      const std::string z = zi > 0 ? fmt::format("{:.6g} ± {:.6g}j", p["z_real"].get<double>(), zi)
                                   : fmt::format("{:.6g}", p["z_real"].get<double>());
      const std::string s =
          si != 0 ? fmt::format("{} ± {:.5g}j", Val(p, "s_real", "{:.5g}"), std::abs(si)) : Val(p, "s_real", "{:.5g}");
      fmt::print("  {:>24} {:>9} {:>22} {:>8} {:>11} {:>10}{}\n", z, Val(p, "magnitude", "{:.6f}"), s,
                 Val(p, "damping", "{:.4f}"), Val(p, "natural_frequency"), Val(p, "time_constant"),
                 p["stable"].get<bool>() ? "" : "  UNSTABLE");
    }
  }
  if (r.contains("flying_qualities")) {
    const auto& fq = r["flying_qualities"];
    fmt::print("\nFlying qualities ({}, category {}; caveat: {})\n", fq["standard"].get<std::string>(),
               fq["category"].get<std::string>(), fq["caveat"].get<std::string>());
    auto row = [](const char* loop, const json& f) {
      if (f.is_null()) return;
      fmt::print("  {:<12} Dutch roll zeta {} wn {} zeta*wn {}: {}\n", loop, Val(f["dutch_roll"], "damping"),
                 Val(f["dutch_roll"], "natural_frequency"), Val(f["dutch_roll"], "zeta_wn"),
                 f["dutch_roll"]["grade"].get<std::string>());
      fmt::print("  {:<12} roll mode tau_R {} s: {}\n", "", Val(f["roll_mode"], "time_constant"),
                 f["roll_mode"]["grade"].get<std::string>());
      fmt::print("  {:<12} spiral root {} 1/s, T2 {} s: {}\n", "", Val(f["spiral"], "root"),
                 Val(f["spiral"], "time_to_double"), f["spiral"]["grade"].get<std::string>());
    };
    row("open loop", fq["open_loop"]);
    row("closed loop", fq["closed_loop"]);
    const auto& tb = fq["time_to_bank"];
    fmt::print("  time to bank {}° (simulated run): {} s: {}\n", Val(tb, "angle_deg", "{:.0f}"), Val(tb, "time"),
               tb["grade"].get<std::string>());
  }
}

}  // namespace

void RegisterAnalyze(CLI::App& app, Context& ctx) {
  auto opt = std::make_shared<Options>();
  auto* cmd = app.add_subcommand(
      "analyze", "Performance indices, loop margins, closed-loop modes and flying-qualities levels of a scenario");
  cmd->add_option("scenario", opt->scenario, "Scenario YAML file")->required();
  cmd->add_option("--set", opt->overrides, "Override a scenario key: key.path=value; repeatable")->take_all();
  cmd->add_flag("--json", opt->json_output, "Print the report as JSON instead of tables");
  cmd->add_flag("--loop-matrices", opt->loop_matrices,
                "With --json: add each broken loop L_i(z) as discrete state space (A, B, C, D, sample_time) and the "
                "closed-loop matrix, e.g. to check the margins in MATLAB or Octave");
  cmd->callback([opt, &ctx] {
    ctx.action = [opt, &ctx] {
      const scenario::Scenario s = scenario::LoadScenarioFile(opt->scenario, opt->overrides);
      std::vector<std::string> warnings;
      const json report = io::AnalyzeScenarioJson(s, ctx.command_line, opt->loop_matrices, &warnings);
      for (const auto& w : warnings) fmt::print(stderr, "warning: {}\n", w);
      if (opt->json_output)
        Emit("-", report.dump(2) + "\n");
      else
        PrintTables(report);
      return static_cast<int>(kOk);
    };
  });
}

}  // namespace uavmpc::app
