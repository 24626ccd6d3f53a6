// --print-config of the mission blocks: seed, actuators, sensors (every default filled in).
#include <fmt/format.h>

#include <cmath>

#include "loader_detail.hpp"

namespace uavmpc::scenario::detail {
void EmitMission(YAML::Emitter& e, const Scenario& s) {
  const auto& m = s.mission;
  e << YAML::Key << "seed" << YAML::Value << m.seed;
  if (!m.actuators.empty()) {
    e << YAML::Key << "actuators" << YAML::Value << YAML::BeginMap;
    for (const auto& [name, a] : m.actuators) {
      e << YAML::Key << name << YAML::Value << YAML::Flow << YAML::BeginMap;
      e << YAML::Key << "min" << YAML::Value << Num(a.min) << YAML::Key << "max" << YAML::Value << Num(a.max);
      e << YAML::Key << "rate_max" << YAML::Value << Num(a.rate_max);
      e << YAML::Key << "time_constant" << YAML::Value << Num(a.time_constant);
      e << YAML::Key << "computation_delay" << YAML::Value << a.computation_delay;
      e << YAML::EndMap;
    }
    e << YAML::EndMap;
  }
  if (!m.sensors.empty()) {
    e << YAML::Key << "sensors" << YAML::Value << YAML::BeginMap;
    for (const auto& [name, sn] : m.sensors) {
      e << YAML::Key << name << YAML::Value << YAML::Flow << YAML::BeginMap;
      e << YAML::Key << "noise_std" << YAML::Value << Num(sn.noise_std) << YAML::Key << "bias" << YAML::Value
        << Num(sn.bias) << YAML::Key << "quantization" << YAML::Value << Num(sn.quantization);
      e << YAML::EndMap;
    }
    e << YAML::EndMap;
  }
  if (m.turbulence) {
    const auto& t = *m.turbulence;
    const auto& c = t.conditions;
    e << YAML::Key << "turbulence" << YAML::Value << YAML::BeginMap;
    e << YAML::Key << "model" << YAML::Value << signals::ToString(c.model);
    e << YAML::Key << "severity" << YAML::Value << signals::ToString(c.severity);
    if (c.wind_speed_6m >= 0) e << YAML::Key << "wind_speed_6m" << YAML::Value << Num(c.wind_speed_6m);
    e << YAML::Key << "altitude" << YAML::Value << Num(c.altitude);
    e << YAML::Key << "airspeed" << YAML::Value << Num(c.airspeed);
    e << YAML::Key << "wingspan" << YAML::Value << Num(c.wingspan);
    e << YAML::Key << "noise_sample_time" << YAML::Value << Num(t.noise_sample_time);
    e << YAML::Key << "fade_in" << YAML::Value << Num(t.fade_in);
    if (!t.coupling.empty()) {
      e << YAML::Key << "coupling" << YAML::Value << YAML::BeginMap;
      for (const auto& [gust, g] : t.coupling) {
        e << YAML::Key << gust << YAML::Value << YAML::Flow << YAML::BeginMap;
        e << YAML::Key << "state" << YAML::Value << g.state;
        e << YAML::Key << "exclude" << YAML::Value << YAML::Flow << YAML::BeginSeq;
        for (const auto& x : g.exclude) e << x;
        e << YAML::EndSeq;
        e << YAML::Key << "gain" << YAML::Value << Num(g.gain);
        e << YAML::EndMap;
      }
      e << YAML::EndMap;
    }
    e << YAML::EndMap;
  }
}

}  // namespace uavmpc::scenario::detail
