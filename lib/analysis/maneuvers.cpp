#include "analysis/maneuvers.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "core/error.hpp"

namespace uavmpc::analysis {

std::vector<Maneuver> FindManeuvers(const Eigen::Ref<const Vector>& t, const Eigen::Ref<const Vector>& r,
                                    const Eigen::Ref<const Vector>& y) {
  const Index K = t.size();
  if (K < 2) throw InvalidArgument("FindManeuvers: the time vector needs at least 2 samples, got " + std::to_string(K));
  if (r.size() != K || y.size() != K) throw InvalidArgument("FindManeuvers: r and y need as many samples as t");
  if (!t.allFinite() || !r.allFinite() || !y.allFinite()) throw InvalidArgument("FindManeuvers: non-finite samples");
  for (Index k = 0; k + 1 < K; ++k)
    if (!(t(k + 1) > t(k)))
      throw InvalidArgument("FindManeuvers: the time vector is not strictly increasing at index " +
                            std::to_string(k + 1));
  const double tol = 1e-9 * std::max(1.0, r.cwiseAbs().maxCoeff());
  auto changed = [&](Index k) { return std::abs(r(k) - r(k - 1)) > tol; };

  std::vector<Maneuver> out;
  for (Index k = 1; k < K; ++k) {
    if (!changed(k)) continue;
    const Index a = k - 1;
    Index b = k;
    while (b + 1 < K && changed(b + 1)) ++b;
    Maneuver m;
    m.kind = b == a + 1 ? "step" : "ramp";
    m.first = m.kind == "step" ? b : a;
    m.from = r(a);
    m.to = r(b);
    m.change_end = t(b);
    m.settles = b < K - 1;  // a level is a level only once r has stayed there for an interval
    out.push_back(m);
    k = b;
  }
  const double y_tol = 1e-9 * std::max({1.0, r.cwiseAbs().maxCoeff(), std::abs(y(0))});
  if ((out.empty() || out.front().first > 0) && std::abs(r(0) - y(0)) > y_tol) {
    Maneuver m;
    m.kind = "initial";
    m.first = 0;
    m.from = y(0);
    m.to = r(0);
    m.change_end = t(0);
    m.settles = true;
    out.insert(out.begin(), m);
  }
  for (std::size_t i = 0; i < out.size(); ++i) out[i].last = i + 1 < out.size() ? out[i + 1].first : K - 1;
  // A change at the record's last sample leaves a one-sample piece: nothing to measure.
  out.erase(std::remove_if(out.begin(), out.end(), [](const Maneuver& m) { return m.last <= m.first; }), out.end());
  return out;
}

std::map<std::string, std::string> UndefinedStepIndices(const StepInfo& info, double y_init, double y_final,
                                                        const StepInfoOptions& options) {
  std::map<std::string, std::string> why;
  const bool no_step = y_final - y_init == 0.0;
  const std::string none = "no net step: the final value equals the initial value";
  const std::string band =
      fmt::format("the output is outside the {:g} % band at the end of the record", 100 * options.settling_threshold);
  const std::string rise =
      fmt::format("the output does not reach {:g} % of the step within the record", 100 * options.rise_high);
  auto mark = [&](const char* key, double v, const std::string& reason) {
    if (std::isnan(v)) why[key] = reason;
  };
  mark("rise_time", info.rise_time, no_step ? none : rise);
  mark("transient_time", info.transient_time, band);
  mark("settling_time", info.settling_time, no_step ? none : band);
  mark("settling_min", info.settling_min, no_step ? none : rise);
  mark("settling_max", info.settling_max, no_step ? none : rise);
  mark("overshoot_percent", info.overshoot, none);
  mark("undershoot_percent", info.undershoot, none);
  return why;
}

}  // namespace uavmpc::analysis
