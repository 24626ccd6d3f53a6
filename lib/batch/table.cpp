#include "batch/table.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>

#include "core/constants.hpp"
#include "core/error.hpp"
#include "io/summary.hpp"

namespace uavmpc::batch {
namespace {

nlohmann::json ParseSummary(const std::string& text) {
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw InvalidArgument(std::string("the run summary is not valid JSON: ") + e.what());
  }
}

}  // namespace

std::string KpiUnit(const std::string& name, const std::vector<std::pair<std::string, std::string>>& signal_units) {
  auto ends = [&](const char* suffix) {
    const std::string x(suffix);
    return name.size() >= x.size() && name.compare(name.size() - x.size(), x.size(), x) == 0;
  };
  const std::string last = name.substr(name.rfind('.') == std::string::npos ? 0 : name.rfind('.') + 1);
  if (name.rfind("controller_step_time_us.", 0) == 0) return "us";
  if (ends("_percent")) return "%";
  if (last == "fraction" || last == "intervals" || last == "violation_samples") return "";
  if (ends("_time") || last == "time" || last == "time_in_saturation" || last == "violation_duration" ||
      last == "time_inside_keep_out" || last == "time_to_double")
    return "s";
  if (name.rfind("mission.", 0) == 0) {
    if (last == "max_bank") return "deg";
    if (last == "airspeed") return "m/s";
    if (last == "capture_band" || name.find("cross_track") != std::string::npos || ends("length") ||
        ends("along_track_final") || name.find("separation") != std::string::npos)
      return "m";
    return "";
  }
  // <signal>.…: the signal's unit (outputs./inputs. prefixes where a name collides with a group).
  std::string rest = name;
  for (const char* group : {"outputs.", "inputs."})
    if (rest.rfind(group, 0) == 0) rest = rest.substr(std::string(group).size());
  std::string u;
  for (const auto& [signal, unit] : signal_units)
    if (rest.rfind(signal + ".", 0) == 0) u = unit;
  if (u.empty()) return "";
  if (last == "iae") return u + "·s";
  if (last == "ise" || last == "control_effort") return u + "²·s";
  if (last == "itae") return u + "·s²";
  if (last == "itse") return u + "²·s²";
  static const char* const kSame[] = {"peak", "steady_state_error", "settling_min", "settling_max",     "min",
                                      "max",  "final_value",        "largest_move", "total_variation",  "from",
                                      "to",   "initial_value",      "limit",        "largest_violation"};
  for (const char* k : kSame)
    if (last == k) return u;
  return "";
}

std::vector<std::pair<std::string, std::string>> SignalUnits(const std::string& summary_json) {
  const nlohmann::json summary = ParseSummary(summary_json);
  std::vector<std::pair<std::string, std::string>> out;
  for (const char* group : {"outputs", "inputs"})
    if (summary.contains(group) && summary[group].is_object())
      for (auto it = summary[group].begin(); it != summary[group].end(); ++it)
        if (it->is_object() && it->contains("unit") && (*it)["unit"].is_string())
          out.emplace_back(it.key(), (*it)["unit"].get<std::string>());
  return out;
}

Kpis FlattenSummary(const std::string& summary_json) { return io::FlattenSummary(summary_json); }

std::string KpiName(const std::string& summary_json, const std::string& full_path) {
  const nlohmann::json summary = ParseSummary(summary_json);
  for (const char* group : {"outputs.", "inputs."}) {
    const std::string g(group);
    if (full_path.rfind(g, 0) != 0) continue;
    const std::string rest = full_path.substr(g.size());
    const std::string signal = rest.substr(0, rest.find('.'));
    if (!summary.contains(signal)) return rest;
  }
  return full_path;
}

std::string CsvCell(const std::string& text) {
  if (text.find_first_of(",\"\r\n") == std::string::npos) return text;
  std::string q = "\"";
  for (char c : text) {
    if (c == '"') q += '"';
    q += c;
  }
  return q + "\"";
}

std::string CsvNumber(double v) { return std::isnan(v) ? std::string() : fmt::format("{}", v); }

std::string CsvRow(const std::vector<std::string>& cells) {
  std::string line;
  for (std::size_t i = 0; i < cells.size(); ++i) {
    if (i) line += ',';
    line += CsvCell(cells[i]);
  }
  return line;
}

std::vector<std::string> ParseCsvRow(const std::string& line) {
  std::vector<std::string> cells;
  std::string cur;
  bool quoted = false, was_quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"') {
        if (i + 1 < line.size() && line[i + 1] == '"') {
          cur += '"';
          ++i;
        } else {
          quoted = false;
        }
      } else {
        cur += c;
      }
    } else if (c == '"' && cur.empty() && !was_quoted) {
      quoted = was_quoted = true;
    } else if (c == ',') {
      cells.push_back(cur);
      cur.clear();
      was_quoted = false;
    } else if (c != '\r') {
      cur += c;
    }
  }
  if (quoted) throw std::invalid_argument("unterminated quote");
  cells.push_back(cur);
  return cells;
}

}  // namespace uavmpc::batch
