#include "io/trace_meta.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "core/constants.hpp"
#include "core/error.hpp"
#include "io/staged_file.hpp"
#include "scenario/controller_spec.hpp"

namespace uavmpc::io {
namespace {

bool StartsWith(const std::string& s, const char* prefix) { return s.rfind(prefix, 0) == 0; }

const scenario::SignalInfo* Find(const std::vector<scenario::SignalInfo>& v, const std::string& name) {
  for (const auto& x : v)
    if (x.name == name) return &x;
  return nullptr;
}

/// The prefixed column families: prefix, which signal list, and the label's suffix.
struct Family {
  const char* prefix;
  enum { kOutput, kInput, kState, kDisturbance } list;
  const char* label;
};
constexpr Family kFamilies[] = {
    {"r_", Family::kOutput, " reference"},
    {"y_", Family::kOutput, ""},
    {"ym_", Family::kOutput, " measured"},
    {"yhat_", Family::kOutput, " predicted"},
    {"target_", Family::kOutput, " target"},
    {"ua_", Family::kInput, " applied"},
    {"u_", Family::kInput, ""},
    {"du_", Family::kInput, " move"},
    {"xhat_", Family::kState, " estimate"},
    {"x_", Family::kState, ""},
    {"d_", Family::kDisturbance, ""},
};

/// The family of a column and its signal name, or nullptr.
const Family* FamilyOf(const std::string& column, std::string& name) {
  for (const Family& f : kFamilies)
    if (StartsWith(column, f.prefix)) {
      name = column.substr(std::string(f.prefix).size());
      return &f;
    }
  return nullptr;
}

std::string BankUnit(const scenario::Scenario& s) {
  const auto* b = Find(s.plant.outputs, s.flight_mission.bank);
  return b ? b->unit : "rad";
}

}  // namespace

std::string TraceMetaPath(const std::string& trace_path) { return SidecarPath(trace_path, ".meta.json"); }

std::string ColumnUnit(const scenario::Scenario& s, const std::string& column) {
  if (column == "t") return "s";
  if (column == "qp_status" || column == "qp_iterations" || column == "qp_active" || StartsWith(column, "fault_"))
    return "";  // codes and counts
  if (column == "north" || column == "east" || column == "along_track" || column == "cross_track" ||
      StartsWith(column, "separation_"))
    return "m";
  if (column == "heading" || column == "course" || column == "heading_error") return "rad";
  if (column == "bank_command") return BankUnit(s);
  std::string name;
  if (const Family* f = FamilyOf(column, name)) {
    const scenario::SignalInfo* info = nullptr;
    switch (f->list) {
      case Family::kOutput:
        info = Find(s.plant.outputs, name);
        break;
      case Family::kInput:
        info = Find(s.plant.inputs, name);
        break;
      case Family::kState:
        info = Find(s.plant.states, name);
        break;
      case Family::kDisturbance:
        for (const auto& d : s.disturbances)
          if (d.name == name) return d.unit;
        if (name == "gust_u" || name == "gust_v" || name == "gust_w") return "m/s";
        if (name == "gust_p" || name == "gust_q" || name == "gust_r") return "rad/s";
        break;
    }
    if (info) return info->unit;
  }
  throw InvalidArgument("TraceMeta: no unit known for the trace column '" + column + "'");
}

TraceMeta MakeTraceMeta(const scenario::Scenario& s, const std::vector<std::string>& columns) {
  TraceMeta m;
  m.found = true;
  m.name = s.name;
  m.description = s.description;
  m.file = s.source;
  m.sample_time = s.simulation.sample_time;
  for (const auto& c : columns) {
    m.units[c] = ColumnUnit(s, c);
    std::string name;
    const Family* f = FamilyOf(c, name);
    m.signals[c] = f ? name + f->label : c;
  }
  auto add = [&](const std::string& name, double lo, double hi) {
    if (std::isfinite(lo) || std::isfinite(hi))
      m.limits[name] = TraceLimit{std::isfinite(lo) ? lo : -kInf, std::isfinite(hi) ? hi : kInf};
  };
  for (const auto& i : s.plant.inputs) {
    scenario::InputRange r = scenario::CommandLimits(s.controller, i.name);
    if (const auto a = s.mission.actuators.find(i.name); a != s.mission.actuators.end()) {
      r.min = std::max(r.min, a->second.min);
      r.max = std::min(r.max, a->second.max);
    }
    add(i.name, r.min, r.max);
  }
  const auto& enforced = scenario::ControllerLimits(s.controller);
  for (const auto& o : s.plant.outputs)
    if (const auto it = enforced.find(o.name); it != enforced.end())
      add(o.name, it->second.min.front(), it->second.max.front());
  return m;
}

std::string TraceMetaText(const TraceMeta& m) {
  using nlohmann::json;
  json limits = json::object();
  for (const auto& [name, l] : m.limits) {
    json j = json::object();
    if (std::isfinite(l.min)) j["min"] = l.min;
    if (std::isfinite(l.max)) j["max"] = l.max;
    if (!j.empty()) limits[name] = j;
  }
  const json doc = {{"format", "uavmpc trace metadata"},
                    {"version", 1},
                    {"scenario", {{"name", m.name}, {"description", m.description}, {"file", m.file}}},
                    {"sample_time", m.sample_time},
                    {"units", m.units},
                    {"signals", m.signals},
                    {"limits", limits}};
  return doc.dump(2) + "\n";
}

TraceMeta ReadTraceMeta(const std::string& trace_path) {
  using nlohmann::json;
  TraceMeta m;
  const std::string path = TraceMetaPath(trace_path);
  if (!std::filesystem::exists(path)) return m;
  json j;
  try {
    j = json::parse(ReadTextFile(path));
  } catch (const json::exception& e) {
    throw IoError(path + ": not valid JSON: " + e.what());
  }
  if (!j.is_object()) throw IoError(path + ": not a trace metadata object");
  m.found = true;
  auto text = [](const json& obj, const char* key, std::string& out) {
    if (const auto v = obj.find(key); v != obj.end() && v->is_string()) out = v->get<std::string>();
  };
  if (const auto sc = j.find("scenario"); sc != j.end() && sc->is_object()) {
    text(*sc, "name", m.name);
    text(*sc, "description", m.description);
    text(*sc, "file", m.file);
  }
  if (const auto dt = j.find("sample_time"); dt != j.end() && dt->is_number()) m.sample_time = dt->get<double>();
  for (const char* group : {"units", "signals"})
    if (const auto g = j.find(group); g != j.end() && g->is_object())
      for (auto it = g->begin(); it != g->end(); ++it)
        if (it->is_string()) (group[0] == 'u' ? m.units : m.signals)[it.key()] = it->get<std::string>();
  if (const auto g = j.find("limits"); g != j.end() && g->is_object())
    for (auto it = g->begin(); it != g->end(); ++it) {
      if (!it->is_object()) continue;
      TraceLimit l;
      if (const auto lo = it->find("min"); lo != it->end() && lo->is_number()) l.min = lo->get<double>();
      if (const auto hi = it->find("max"); hi != it->end() && hi->is_number()) l.max = hi->get<double>();
      m.limits[it.key()] = l;
    }
  return m;
}

}  // namespace uavmpc::io
