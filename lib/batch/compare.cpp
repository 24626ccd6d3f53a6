#include "batch/compare.hpp"
#include "batch/grid.hpp"

#include <fmt/format.h>

#include <yaml-cpp/yaml.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <optional>
#include <set>
#include <sstream>
#include <unordered_map>

#include "core/error.hpp"
#include "io/csv.hpp"
#include "io/runner.hpp"
#include "io/summary.hpp"
#include "io/trace_meta.hpp"
#include "scenario/loader.hpp"

namespace uavmpc::batch {
namespace fs = std::filesystem;
namespace {

/// The sections that make the task. The controller is what is compared, and so are `guidance:`
/// (the L1 outer loop is part of the cascade compared with, e.g., the path MPC, which has none) and
/// `faults:` (a failure-mode comparison: the nominal mission beside the degraded ones).
bool Compared(const std::string& section) {
  return section != "name" && section != "description" && section != "controller" && section != "guidance" &&
         section != "faults";
}

std::string Sanitize(const std::string& s) {
  std::string o;
  for (char c : s) o += (std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.') ? c : '_';
  if (o.empty() || o == "." || o == "..") o = "controller";
  return o;
}

std::string Fmt6(double v) { return std::isnan(v) ? "-" : fmt::format("{:.6g}", v); }

}  // namespace

namespace {
/// A node in YAML flow form, abbreviated past 100 characters.
std::string Flow(const YAML::Node& node) {
  if (node.IsMap() && node.size() > 3) return "(a map of " + std::to_string(node.size()) + " keys)";
  YAML::Node flow = YAML::Clone(node);  // a loaded node keeps its block style: force flow
  flow.SetStyle(YAML::EmitterStyle::Flow);
  YAML::Emitter e;
  e << flow;
  std::string text = e.c_str();
  return text.size() > 100 ? text.substr(0, 97) + "..." : text;
}

/// A sequence of scalars (a vector or a matrix row) is one value; maps and sequences of maps are
/// walked.
bool IsLeaf(const YAML::Node& n) {
  if (!n.IsSequence()) return !n.IsMap();
  for (const auto& item : n)
    if (item.IsMap()) return false;
  return true;
}

void Diff(const YAML::Node& a, const YAML::Node& b, const std::string& path, std::vector<std::string>& out) {
  if (IsLeaf(a) || IsLeaf(b) || a.IsMap() != b.IsMap()) {
    const std::string fa = Flow(a), fb = Flow(b);
    if (fa != fb) out.push_back(fmt::format("{}: {} vs {}", path, fa, fb));
    return;
  }
  if (a.IsSequence()) {
    const std::size_t n = std::max(a.size(), b.size());
    for (std::size_t i = 0; i < n; ++i) {
      const std::string p = fmt::format("{}[{}]", path, i);
      if (i >= b.size())
        out.push_back(fmt::format("{}: only in the first ({})", p, Flow(a[i])));
      else if (i >= a.size())
        out.push_back(fmt::format("{}: only in the second ({})", p, Flow(b[i])));
      else
        Diff(a[i], b[i], p, out);
    }
    return;
  }
  for (const auto& kv : a) {
    const std::string key = kv.first.as<std::string>(), p = path.empty() ? key : path + "." + key;
    if (path.empty() && !Compared(key)) continue;
    if (!b[key])
      out.push_back(fmt::format("{}: only in the first ({})", p, Flow(kv.second)));
    else
      Diff(kv.second, b[key], p, out);
  }
  for (const auto& kv : b) {
    const std::string key = kv.first.as<std::string>(), p = path.empty() ? key : path + "." + key;
    if (path.empty() && !Compared(key)) continue;
    if (!a[key]) out.push_back(fmt::format("{}: only in the second ({})", p, Flow(kv.second)));
  }
}
}  // namespace

std::vector<std::string> TaskDifferences(const std::string& yaml_a, const std::string& yaml_b) {
  std::vector<std::string> out;
  Diff(YAML::Load(yaml_a), YAML::Load(yaml_b), "", out);
  return out;
}

CompareVariant ParseVariant(const std::string& text) {
  const auto colon = text.find(':');
  const auto bad = [&](const std::string& why) {
    return UsageError("--variant '" + text + "': " + why + " (expected LABEL:key.path=value;key.path=value)");
  };
  if (colon == std::string::npos) throw bad("no ':' after the label");
  if (colon == 0) throw bad("no label");
  CompareVariant v;
  v.label = text.substr(0, colon);
  std::string rest = text.substr(colon + 1);
  std::size_t start = 0;
  while (start <= rest.size()) {
    const auto end = std::min(rest.find(';', start), rest.size());
    std::string item = rest.substr(start, end - start);
    const auto b = item.find_first_not_of(" \t"), e = item.find_last_not_of(" \t");
    item = b == std::string::npos ? std::string() : item.substr(b, e - b + 1);
    if (!item.empty()) {
      if (item.find('=') == std::string::npos || item.front() == '=') throw bad("'" + item + "' is not key.path=value");
      v.overrides.push_back(item);
    }
    start = end + 1;
  }
  if (v.overrides.empty()) throw bad("no override");
  return v;
}

CompareResult RunCompare(const CompareOptions& o) {
  if (o.files.empty()) throw InvalidArgument("RunCompare: no scenarios");
  std::vector<scenario::Scenario> scenarios;
  std::vector<std::string> yamls, sources, labels_wanted;
  for (const auto& f : o.files) {
    scenarios.push_back(scenario::LoadScenarioFile(f, o.overrides));
    yamls.push_back(scenario::ToYaml(scenarios.back()));
    sources.push_back(f);
    labels_wanted.push_back(scenarios.back().name);
  }
  for (const auto& v : o.variants) {
    std::vector<std::string> all = o.overrides;
    all.insert(all.end(), v.overrides.begin(), v.overrides.end());
    scenarios.push_back(scenario::LoadScenarioFile(o.files[0], all));
    yamls.push_back(scenario::ToYaml(scenarios.back()));
    std::string src = o.files[0];
    for (const auto& ov : v.overrides) src += " --set " + ov;
    sources.push_back(src);
    labels_wanted.push_back(v.label);
  }
  for (std::size_t i = 1; i < yamls.size(); ++i) {
    const std::vector<std::string> d = TaskDifferences(yamls[0], yamls[i]);
    if (d.empty()) continue;
    // Every difference, the first (this file) against the second (this one), up to eight.
    std::string list;
    for (std::size_t k = 0; k < d.size() && k < 8; ++k) list += "\n  " + d[k];
    if (d.size() > 8) list += fmt::format("\n  … and {} more", d.size() - 8);
    const std::string first = d.front().substr(0, d.front().find(": "));
    throw scenario::ScenarioError(
        sources[i], first,
        fmt::format("the task differs from that of {} in {} place{} (listed as \"first vs second\": its value vs "
                    "this file's); compare needs the same plant, disturbances, references, simulation and output "
                    "options, only the controller (its guidance) and the faults may differ:{}",
                    o.files[0], d.size(), d.size() == 1 ? "" : "s", list));
  }
  CompareResult r;
  for (const auto& x : scenarios[0].plant.outputs) r.signal_units.emplace_back(x.name, x.unit);
  for (const auto& x : scenarios[0].plant.inputs) r.signal_units.emplace_back(x.name, x.unit);
  std::set<std::string> labels;
  std::unordered_map<std::string, bool> known;
  if (!o.dir.empty()) {
    std::error_code ec;
    fs::create_directories(o.dir, ec);
    if (ec) throw IoError(o.dir + ": cannot create the directory: " + ec.message());
  }
  for (std::size_t i = 0; i < scenarios.size(); ++i) {
    CompareEntry e;
    e.file = sources[i];
    std::string label = Sanitize(labels_wanted[i]);
    for (int k = 2; labels.count(label); ++k) label = Sanitize(labels_wanted[i]) + "-" + std::to_string(k);
    labels.insert(label);
    e.label = label;
    const fs::path dir = o.dir.empty() ? fs::path() : fs::path(o.dir) / label;
    try {
      // The trace streams into its file when one is written (memory flat in the mission length).
      io::RunParts parts;
      parts.stream = true;
      parts.summary_indent = 2;  // summary.json as written
      parts.summary_kpis = true;
      std::optional<io::StagedFile> trace_file;
      if (!o.dir.empty()) {
        std::error_code ec;
        fs::create_directories(dir, ec);
        if (ec) throw IoError(dir.string() + ": cannot create the directory: " + ec.message());
        e.trace_path = (dir / "trace.csv").string();
        parts.trace_file = &trace_file.emplace(e.trace_path);
      }
      io::RunOutput out = io::RunScenario(scenarios[i], o.command_line, parts);
      e.status = "ok";
      if (out.result.health.diverged) {  // its indices cover a run cut short: not comparable
        e.status = "diverged", e.exit_code = 6, e.error = "diverged: " + out.result.health.message;
      } else {
        e.kpis = std::move(out.summary_kpis);
      }
      if (!o.dir.empty()) {
        io::WriteFileAtomic((dir / "scenario.yaml").string(), out.effective_yaml);
        trace_file->Commit();
        io::WriteFileAtomic(io::TraceMetaPath(e.trace_path),
                            io::TraceMetaText(scenarios[i], out.result.trace.columns()));
        io::WriteFileAtomic((dir / "summary.json").string(), out.summary_json + "\n");
      }
    } catch (const IoError&) {
      throw;
    } catch (const scenario::ScenarioError& x) {
      e.status = "failed", e.exit_code = 2, e.error = std::string("error: ") + x.what();
    } catch (const NumericalError& x) {
      e.status = "failed", e.exit_code = 3, e.error = std::string("numerical error: ") + x.what();
    } catch (const std::exception& x) {
      e.status = "failed", e.exit_code = 70, e.error = std::string("internal error (please report): ") + x.what();
    }
    for (const auto& kv : e.kpis)
      if (known.emplace(kv.first, true).second) r.kpi_names.push_back(kv.first);
    r.entries.push_back(std::move(e));
  }
  if (!o.dir.empty()) {
    // compare.csv: rows = KPIs, columns = controllers.
    std::vector<std::string> header{"kpi"};
    for (const auto& e : r.entries) header.push_back(e.label);
    std::string csv = CsvRow(header) + "\n";
    auto row = [&](const std::string& name, auto cell) {
      std::vector<std::string> c{name};
      for (const auto& e : r.entries) c.push_back(cell(e));
      csv += CsvRow(c) + "\n";
    };
    row("file", [](const CompareEntry& e) { return e.file; });
    row("status", [](const CompareEntry& e) { return e.status; });
    row("exit_code", [](const CompareEntry& e) { return std::to_string(e.exit_code); });
    nlohmann::json j;
    j["kpis"] = r.kpi_names;
    j["controllers"] = nlohmann::json::array();
    std::vector<std::unordered_map<std::string, double>> maps;
    for (const auto& e : r.entries) {
      maps.emplace_back(e.kpis.begin(), e.kpis.end());
      nlohmann::json k = nlohmann::json::object();
      for (const auto& [name, v] : e.kpis) k[name] = std::isnan(v) ? nlohmann::json(nullptr) : nlohmann::json(v);
      j["controllers"].push_back({{"label", e.label},
                                  {"file", e.file},
                                  {"status", e.status},
                                  {"exit_code", e.exit_code},
                                  {"error", e.error},
                                  {"kpis", k}});
    }
    for (const auto& name : r.kpi_names) {
      std::vector<std::string> c{name};
      for (const auto& m : maps) {
        const auto it = m.find(name);
        c.push_back(it == m.end() ? "" : CsvNumber(it->second));
      }
      csv += CsvRow(c) + "\n";
    }
    io::WriteFileAtomic((fs::path(o.dir) / "compare.csv").string(), csv);
    io::WriteFileAtomic((fs::path(o.dir) / "compare.json").string(), j.dump(2) + "\n");
  }
  return r;
}

bool IsHeadlineKpi(const std::string& name) {
  static const std::set<std::string> whole{"qp.infeasible", "qp.fallbacks", "qp.iterations_max",
                                           "controller_step_time_us.max"};
  if (whole.count(name)) return true;
  for (const char* group : {"qp.", "controller_step_time_us.", "integrator.", "dense_output.", "turbulence.",
                            "flying_qualities.", "divergence."})
    if (name.rfind(group, 0) == 0) return false;
  if (name.rfind("mission.", 0) == 0) return true;
  // <signal>.<index> (or outputs.<signal>.… / inputs.<signal>.… where a signal shares a group's name)
  std::string rest = name;
  for (const char* group : {"outputs.", "inputs."})
    if (rest.rfind(group, 0) == 0) rest = rest.substr(std::string(group).size());
  const auto dot = rest.find('.');
  if (dot == std::string::npos) return false;
  const std::string index = rest.substr(dot + 1);
  static const std::set<std::string> per_signal{
      "rise_time", "settling_time",      "overshoot_percent", "steady_state_error",
      "iae",       "time_in_saturation", "control_effort",    "total_variation"};
  if (per_signal.count(index)) return true;
  if (index.rfind("maneuvers.", 0) == 0) {
    const auto last = index.rfind('.');
    const std::string key = index.substr(last + 1);
    return key == "rise_time" || key == "settling_time" || key == "overshoot_percent";
  }
  return false;
}

std::string FormatCompareTable(const CompareResult& r, const std::vector<std::string>& prefixes, bool all,
                               std::size_t* hidden) {
  if (hidden) *hidden = 0;
  std::vector<std::vector<std::string>> rows;
  // The unit is the last column, so that scripts reading "KPI value value …" keep working.
  std::vector<std::string> header{"kpi"};
  for (const auto& e : r.entries) header.push_back(e.label);
  header.push_back("unit");
  rows.push_back(header);
  std::vector<std::string> status{"status"};
  for (const auto& e : r.entries)
    status.push_back(e.status == "ok" || e.status == "diverged" ? e.status : fmt::format("failed ({})", e.exit_code));
  status.push_back("");  // the unit column
  rows.push_back(status);
  std::vector<std::unordered_map<std::string, double>> maps;
  for (const auto& e : r.entries) maps.emplace_back(e.kpis.begin(), e.kpis.end());
  for (const auto& name : r.kpi_names) {
    const bool shown = !prefixes.empty() ? std::any_of(prefixes.begin(), prefixes.end(),
                                                       [&](const std::string& p) { return name.rfind(p, 0) == 0; })
                                         : all || IsHeadlineKpi(name);
    if (!shown) {
      if (hidden) ++*hidden;
      continue;
    }
    // The headline view leaves out what no controller has (e.g. the whole-run rise of a doublet).
    const bool headline = prefixes.empty() && !all;
    if (headline && std::all_of(maps.begin(), maps.end(), [&](const auto& m) {
          const auto it = m.find(name);
          return it == m.end() || std::isnan(it->second);
        })) {
      if (hidden) ++*hidden;
      continue;
    }
    std::vector<std::string> c{name};
    for (const auto& m : maps) {
      const auto it = m.find(name);
      c.push_back(it == m.end() ? "-" : Fmt6(io::ShownValue(name, it->second)));
    }
    c.push_back(KpiUnit(name, r.signal_units));
    rows.push_back(c);
  }
  // Widths in characters (a unit like "deg²·s" has multi-byte UTF-8 characters).
  auto chars = [](const std::string& t) {
    std::size_t n = 0;
    for (unsigned char c : t) n += (c & 0xC0) != 0x80;
    return n;
  };
  std::vector<std::size_t> width(header.size(), 0);
  for (const auto& row : rows)
    for (std::size_t k = 0; k < row.size(); ++k) width[k] = std::max(width[k], chars(row[k]));
  std::string out;
  for (const auto& row : rows) {
    std::string line;
    for (std::size_t k = 0; k < row.size(); ++k) {
      const std::string pad(width[k] - chars(row[k]), ' ');
      line += k == 0 || k + 1 == row.size() ? (k ? "  " : "") + row[k] + pad : "  " + pad + row[k];  // unit: left
    }
    while (!line.empty() && line.back() == ' ') line.pop_back();
    out += line + "\n";
  }
  return out;
}

}  // namespace uavmpc::batch
