#include "batch/compare.hpp"
#include "batch/grid.hpp"

#include <fmt/format.h>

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
#include "scenario/loader.hpp"

namespace uavmpc::batch {
namespace fs = std::filesystem;
namespace {

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> v;
  std::stringstream ss(text);
  for (std::string l; std::getline(ss, l);) v.push_back(l);
  return v;
}

/// Top-level sections of emitted YAML: key → [first line, end line).
std::vector<std::pair<std::string, std::pair<std::size_t, std::size_t>>> Sections(
    const std::vector<std::string>& lines) {
  std::vector<std::pair<std::string, std::pair<std::size_t, std::size_t>>> s;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const auto& l = lines[i];
    if (l.empty() || l[0] == ' ' || l[0] == '-' || l[0] == '#') continue;
    const auto colon = l.find(':');
    if (!s.empty()) s.back().second.second = i;
    s.push_back({l.substr(0, colon), {i, lines.size()}});
  }
  return s;
}

/// The sections that make the task. The controller is what is compared, and so are `guidance:`
/// (the L1 outer loop is part of the cascade compared with, e.g., the path MPC, which has none) and
/// `faults:` (a failure-mode comparison: the nominal mission beside the degraded ones).
bool Compared(const std::string& section) {
  return section != "name" && section != "description" && section != "controller" && section != "guidance" &&
         section != "faults";
}

/// The value on a line of emitted YAML: after "key: ", or the whole item for a "- " line.
std::string ValueOf(const std::string& line) {
  const auto b = line.find_first_not_of(' ');
  std::string t = b == std::string::npos ? "" : line.substr(b);
  if (t.rfind("- ", 0) == 0) return "'" + t + "'";
  const auto colon = t.find(": ");
  if (colon != std::string::npos && t[0] != '{' && t[0] != '[')
    t = t.substr(colon + 2);
  else if (!t.empty() && t.back() == ':')
    t = "(a map)";
  return t.empty() ? "(nothing)" : t;
}

std::string Sanitize(const std::string& s) {
  std::string o;
  for (char c : s) o += (std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.') ? c : '_';
  if (o.empty() || o == "." || o == "..") o = "controller";
  return o;
}

std::string Fmt6(double v) { return std::isnan(v) ? "-" : fmt::format("{:.6g}", v); }

}  // namespace

std::string YamlLinePath(const std::string& yaml, std::size_t target) {
  struct Frame {
    std::size_t indent;
    std::string label;
    int next_item = 0;
  };
  std::vector<Frame> stack;
  const auto lines = Lines(yaml);
  std::string path;
  for (std::size_t i = 0; i <= target && i < lines.size(); ++i) {
    const std::string& l = lines[i];
    std::size_t indent = l.find_first_not_of(' ');
    if (indent == std::string::npos) continue;
    std::string rest = l.substr(indent);
    while (rest.rfind("- ", 0) == 0 || rest == "-") {
      while (!stack.empty() && stack.back().indent >= indent && stack.back().label[0] != '[') stack.pop_back();
      int k = 0;
      if (!stack.empty() && stack.back().label[0] == '[' && stack.back().indent == indent) {
        k = stack.back().next_item;
        stack.pop_back();
      } else {
        while (!stack.empty() && stack.back().indent >= indent) stack.pop_back();
      }
      stack.push_back({indent, "[" + std::to_string(k) + "]", k + 1});
      indent += 2;
      rest = rest.size() > 2 ? rest.substr(2) : "";
    }
    const auto colon = rest.find(':');
    if (colon != std::string::npos && !rest.empty() && rest[0] != '{' && rest[0] != '[' &&
        (colon + 1 == rest.size() || rest[colon + 1] == ' ')) {
      while (!stack.empty() && stack.back().indent >= indent) stack.pop_back();
      stack.push_back({indent, rest.substr(0, colon)});
    }
    if (i == target) {
      path.clear();
      for (const auto& f : stack) path += (f.label[0] == '[' || path.empty() ? "" : ".") + f.label;
    }
  }
  return path;
}

std::string FirstTaskDifference(const std::string& yaml_a, const std::string& yaml_b) {
  const auto la = Lines(yaml_a), lb = Lines(yaml_b);
  const auto sa = Sections(la), sb = Sections(lb);
  std::set<std::string> seen;
  for (const auto& [key, range] : sa) {
    if (!Compared(key)) continue;
    seen.insert(key);
    const auto it = std::find_if(sb.begin(), sb.end(), [&](const auto& s) { return s.first == key; });
    if (it == sb.end()) return fmt::format("{}: present vs absent", key);
    const auto [a0, a1] = range;
    const auto [b0, b1] = it->second;
    for (std::size_t k = 0;; ++k) {
      const bool ea = a0 + k >= a1, eb = b0 + k >= b1;
      if (ea && eb) break;
      if (!ea && !eb && la[a0 + k] == lb[b0 + k]) continue;
      const std::string path = !ea ? YamlLinePath(yaml_a, a0 + k) : YamlLinePath(yaml_b, b0 + k);
      return fmt::format("{}: {} vs {}", path, ea ? "(nothing)" : ValueOf(la[a0 + k]),
                         eb ? "(nothing)" : ValueOf(lb[b0 + k]));
    }
  }
  for (const auto& [key, range] : sb)
    if (Compared(key) && !seen.count(key)) return fmt::format("{}: absent vs present", key);
  return "";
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
    const std::string d = FirstTaskDifference(yamls[0], yamls[i]);
    if (d.empty()) continue;
    const auto colon = d.find(": ");
    throw scenario::ScenarioError(
        sources[i], d.substr(0, colon),
        fmt::format("differs from {} ({}); compare needs the same plant, disturbances, references, simulation and "
                    "output options, only the controller (its guidance) and the faults may differ",
                    o.files[0], d.substr(colon + 2)));
  }
  CompareResult r;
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
      std::optional<io::StagedFile> trace_file;
      if (!o.dir.empty()) {
        std::error_code ec;
        fs::create_directories(dir, ec);
        if (ec) throw IoError(dir.string() + ": cannot create the directory: " + ec.message());
        e.trace_path = (dir / "trace.csv").string();
        parts.trace_file = &trace_file.emplace(e.trace_path);
      }
      const io::RunOutput out = io::RunScenario(scenarios[i], o.command_line, parts);
      e.status = "ok";
      if (out.result.health.diverged) {  // its indices cover a run cut short: not comparable
        e.status = "diverged", e.exit_code = 6, e.error = "diverged: " + out.result.health.message;
      } else {
        e.kpis = FlattenSummary(out.summary_json);
      }
      if (!o.dir.empty()) {
        io::WriteFileAtomic((dir / "scenario.yaml").string(), out.effective_yaml);
        trace_file->Commit();
        io::WriteFileAtomic((dir / "summary.json").string(), nlohmann::json::parse(out.summary_json).dump(2) + "\n");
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

std::string FormatCompareTable(const CompareResult& r, const std::vector<std::string>& prefixes) {
  std::vector<std::vector<std::string>> rows;
  std::vector<std::string> header{"kpi"};
  for (const auto& e : r.entries) header.push_back(e.label);
  rows.push_back(header);
  std::vector<std::string> status{"status"};
  for (const auto& e : r.entries)
    status.push_back(e.status == "ok" || e.status == "diverged" ? e.status : fmt::format("failed ({})", e.exit_code));
  rows.push_back(status);
  std::vector<std::unordered_map<std::string, double>> maps;
  for (const auto& e : r.entries) maps.emplace_back(e.kpis.begin(), e.kpis.end());
  for (const auto& name : r.kpi_names) {
    if (!prefixes.empty() &&
        std::none_of(prefixes.begin(), prefixes.end(), [&](const std::string& p) { return name.rfind(p, 0) == 0; }))
      continue;
    std::vector<std::string> c{name};
    for (const auto& m : maps) {
      const auto it = m.find(name);
      c.push_back(it == m.end() ? "-" : Fmt6(it->second));
    }
    rows.push_back(c);
  }
  std::vector<std::size_t> width(header.size(), 0);
  for (const auto& row : rows)
    for (std::size_t k = 0; k < row.size(); ++k) width[k] = std::max(width[k], row[k].size());
  std::string out;
  for (const auto& row : rows) {
    std::string line;
    for (std::size_t k = 0; k < row.size(); ++k)
      line += k == 0 ? fmt::format("{:<{}}", row[k], width[k]) : fmt::format("  {:>{}}", row[k], width[k]);
    out += line + "\n";
  }
  return out;
}

}  // namespace uavmpc::batch
