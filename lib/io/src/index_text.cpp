#include "io/src/index_text.hpp"

#include <fmt/format.h>

#include <cmath>

namespace uavmpc::io {

std::string IndexText(const nlohmann::json& indices, const std::string& key, const std::string& unit) {
  const auto it = indices.find(key);
  if (it == indices.end() || !it->is_number()) {
    const auto why = indices.find("not_defined");
    if (why != indices.end() && why->contains(key)) return "not defined (" + (*why)[key].get<std::string>() + ")";
    return "not defined";
  }
  const double v = ShownValue(key, it->get<double>());
  const std::string u = IsPercent(key) ? "%" : unit;
  return u.empty() ? fmt::format("{:.4g}", v) : fmt::format("{:.4g} {}", v, u);
}

std::vector<std::string> ManeuverLines(const nlohmann::json& output, const std::string& unit) {
  std::vector<std::string> lines;
  const auto list = output.find("maneuvers");
  if (list == output.end() || !list->is_array()) return lines;
  int i = 0;
  for (const auto& m : *list) {
    const std::string u = unit.empty() ? "" : " " + unit;
    const std::string what =
        m["kind"] == "initial"
            ? fmt::format("initial {:.4g} -> {:.4g}{}", m["from"].get<double>(), m["to"].get<double>(), u)
            : fmt::format("{} {:.4g} -> {:.4g}{} at {:.4g} s", m["kind"].get<std::string>(), m["from"].get<double>(),
                          m["to"].get<double>(), u, m["start_time"].get<double>());
    lines.push_back(fmt::format("#{} {}: rise {}, settling {}, overshoot {}, steady-state error {}", ++i, what,
                                IndexText(m, "rise_time", "s"), IndexText(m, "settling_time", "s"),
                                IndexText(m, "overshoot_percent", ""), IndexText(m, "steady_state_error", unit)));
  }
  return lines;
}

}  // namespace uavmpc::io
