#include "io/src/mission_summary.hpp"

#include <algorithm>
#include <cmath>

#include "io/src/report_json.hpp"
#include "scenario/flight_mission.hpp"

namespace uavmpc::io {
namespace {

double Rms(const Vector& v, Index from) {
  const Index n = v.size() - from;
  return n > 0 ? std::sqrt(v.tail(n).squaredNorm() / static_cast<double>(n)) : NAN;
}
double MaxAbs(const Vector& v, Index from) {
  const Index n = v.size() - from;
  return n > 0 ? v.tail(n).cwiseAbs().maxCoeff() : NAN;
}
}  // namespace

nlohmann::json MissionSummary(const scenario::Scenario& s, const sim::Trace& trace) {
  using nlohmann::json;
  if (!s.flight_mission.enabled || trace.num_rows() == 0 || !trace.has_column("t")) return json(nullptr);
  const double dt = s.simulation.sample_time;
  const Vector t = trace.Column("t");
  json j;
  j["airspeed"] = s.flight_mission.airspeed;
  if (trace.has_column("cross_track")) {
    const Vector ey = trace.Column("cross_track");
    Index capture = -1;
    for (Index k = ey.size() - 1; k >= 0 && std::abs(ey(k)) <= kCaptureBand; --k) capture = k;
    j["capture_band"] = kCaptureBand;
    j["capture_time"] = capture >= 0 ? json(t(capture)) : json(nullptr);
    j["cross_track"] = {{"rms", FiniteOrNull(Rms(ey, 0))},
                        {"max_abs", FiniteOrNull(MaxAbs(ey, 0))},
                        {"rms_after_capture", capture >= 0 ? FiniteOrNull(Rms(ey, capture)) : json(nullptr)},
                        {"max_abs_after_capture", capture >= 0 ? FiniteOrNull(MaxAbs(ey, capture)) : json(nullptr)}};
  }
  // Progress along the path: an open route is complete when the along-track position reaches its
  // length (the first such sample); a closed route or an orbit counts its laps (wraps of s).
  const guidance::Path path = scenario::BuildFlightPath(s);
  j["path_length"] = path.length();
  j["completion_time"] = nullptr;
  if (trace.has_column("along_track")) {
    const Vector sv = trace.Column("along_track");
    j["along_track_final"] = FiniteOrNull(sv(sv.size() - 1));
    if (!path.closed()) {
      for (Index k = 0; k < sv.size(); ++k)
        if (sv(k) >= path.length()) {
          j["completion_time"] = t(k);
          break;
        }
    } else {
      int laps = 0;
      for (Index k = 1; k < sv.size(); ++k)
        if (sv(k) < sv(k - 1) - 0.5 * path.length()) ++laps;
      j["laps"] = laps;
    }
  }
  const std::string bank = "y_" + s.flight_mission.bank;
  if (trace.has_column(bank)) j["max_bank"] = FiniteOrNull(MaxAbs(trace.Column(bank), 0));
  j["separation"] = json::object();
  std::vector<std::string> names;
  for (const auto& o : s.flight_mission.obstacles) names.push_back(o.name);
  for (const auto& i : s.flight_mission.intruders) names.push_back(i.name);
  std::vector<bool> inside_any(static_cast<std::size_t>(trace.num_rows()), false);
  for (const auto& name : names) {
    const std::string col = "separation_" + name;
    if (!trace.has_column(col)) continue;
    const Vector d = trace.Column(col);
    Index k_min = 0;
    d.minCoeff(&k_min);
    Index inside = 0;
    for (Index k = 0; k < d.size(); ++k)
      if (d(k) < 0) ++inside, inside_any[static_cast<std::size_t>(k)] = true;
    j["separation"][name] = {
        {"min", FiniteOrNull(d(k_min))}, {"min_time", t(k_min)}, {"time_inside", static_cast<double>(inside) * dt}};
  }
  j["time_inside_keep_out"] = static_cast<double>(std::count(inside_any.begin(), inside_any.end(), true)) * dt;
  return j;
}

}  // namespace uavmpc::io
