#include "io/src/mission_summary.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

#include "core/constants.hpp"
#include "io/src/record_source.hpp"
#include "io/src/report_json.hpp"
#include "scenario/flight_mission.hpp"

namespace uavmpc::io {
namespace {

/// RMS and max |v| over a run of samples.
struct Magnitude {
  Index n = 0;
  double sum_sq = 0.0, max_abs = 0.0;
  void Add(double v) {
    sum_sq += v * v;
    max_abs = n == 0 ? std::abs(v) : std::max(max_abs, std::abs(v));
    ++n;
  }
  double rms() const { return n > 0 ? std::sqrt(sum_sq / static_cast<double>(n)) : kNaN; }
  double max() const { return n > 0 ? max_abs : kNaN; }
};

struct Separation {
  std::string name;
  Index col;
  double min = kInf, min_time = 0.0;
  Index inside = 0;
};
}  // namespace

nlohmann::json MissionSummary(const scenario::Scenario& s, const detail::RecordSource& rec) {
  using nlohmann::json;
  const Index tc = rec.Find("t");
  if (!s.flight_mission.enabled || rec.samples() == 0 || tc < 0) return json(nullptr);
  const double dt = s.simulation.sample_time;
  const guidance::Path path = scenario::BuildFlightPath(s);
  const Index ey_col = rec.Find("cross_track"), s_col = rec.Find("along_track");
  const Index bank_col = rec.Find("y_" + s.flight_mission.bank);
  std::vector<Separation> seps;
  for (const auto& o : s.flight_mission.obstacles) seps.push_back({o.name, rec.Find("separation_" + o.name)});
  for (const auto& i : s.flight_mission.intruders) seps.push_back({i.name, rec.Find("separation_" + i.name)});
  seps.erase(std::remove_if(seps.begin(), seps.end(), [](const Separation& x) { return x.col < 0; }), seps.end());

  // Capture: the first sample from which |e_y| ≤ the band to the end, i.e. after the last sample
  // outside it; the after-capture magnitudes restart at every sample outside.
  Magnitude ey_all, ey_tail, bank;
  Index k = 0, last_outside = -1;
  double s_prev = 0.0, s_last = kNaN, capture_time = kNaN;
  std::optional<double> completion;
  int laps = 0;
  Index inside_any = 0;
  rec.ForEachSample([&](const double* row) {
    const double t = row[tc];
    if (ey_col >= 0) {
      const double ey = row[ey_col];
      ey_all.Add(ey);
      if (!(std::abs(ey) <= kCaptureBand)) {
        last_outside = k;
        ey_tail = Magnitude{};
      } else {
        if (last_outside == k - 1) capture_time = t;  // the first sample of the last stay inside
        ey_tail.Add(ey);
      }
    }
    if (s_col >= 0) {
      const double sv = row[s_col];
      if (!path.closed() && !completion && sv >= path.length()) completion = t;
      if (path.closed() && k > 0 && sv < s_prev - 0.5 * path.length()) ++laps;
      s_prev = s_last = sv;
    }
    if (bank_col >= 0) bank.Add(row[bank_col]);
    bool any = false;
    for (auto& x : seps) {
      const double d = row[x.col];
      if (d < x.min || k == 0) {
        x.min = d;
        x.min_time = t;
      }
      if (d < 0) ++x.inside, any = true;
    }
    inside_any += any ? 1 : 0;
    ++k;
  });

  json j;
  j["airspeed"] = s.flight_mission.airspeed;
  if (ey_col >= 0) {
    const bool captured = last_outside + 1 < k;
    j["capture_band"] = kCaptureBand;
    j["capture_time"] = captured ? json(capture_time) : json(nullptr);
    j["cross_track"] = {{"rms", FiniteOrNull(ey_all.rms())},
                        {"max_abs", FiniteOrNull(ey_all.max())},
                        {"rms_after_capture", captured ? FiniteOrNull(ey_tail.rms()) : json(nullptr)},
                        {"max_abs_after_capture", captured ? FiniteOrNull(ey_tail.max()) : json(nullptr)}};
  }
  // Progress along the path: an open route is complete when the along-track position reaches its
  // length (the first such sample); a closed route or an orbit counts its laps (wraps of s).
  j["path_length"] = path.length();
  j["completion_time"] = nullptr;
  if (s_col >= 0) {
    j["along_track_final"] = FiniteOrNull(s_last);
    if (!path.closed()) {
      if (completion) j["completion_time"] = *completion;
    } else {
      j["laps"] = laps;
    }
  }
  if (bank_col >= 0) j["max_bank"] = FiniteOrNull(bank.max());
  j["separation"] = json::object();
  for (const auto& x : seps)
    j["separation"][x.name] = {
        {"min", FiniteOrNull(x.min)}, {"min_time", x.min_time}, {"time_inside", static_cast<double>(x.inside) * dt}};
  j["time_inside_keep_out"] = static_cast<double>(inside_any) * dt;
  return j;
}

}  // namespace uavmpc::io
