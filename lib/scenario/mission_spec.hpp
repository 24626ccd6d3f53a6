#pragma once
/// Scenario blocks of realistic missions (issue 5; docs/scenario-reference.md): `seed`,
/// `actuators:` (per input), `sensors:` (per output) and `turbulence:`.
#include <cstdint>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "signals/turbulence.hpp"

namespace uavmpc::scenario {

struct ActuatorSpec {
  double min = -std::numeric_limits<double>::infinity();  ///< position limit [input unit]
  double max = std::numeric_limits<double>::infinity();
  double rate_max = std::numeric_limits<double>::infinity();  ///< [input unit/s]
  double time_constant = 0.0;                                 ///< servo lag [s], 0: none
  bool computation_delay = false;                             ///< one sample (Δt) of extra dead time
};

struct SensorSpec {
  double noise_std = 0.0;     ///< [output unit]
  double bias = 0.0;          ///< [output unit]
  double quantization = 0.0;  ///< [output unit], 0: none
};

/// How one gust enters a state-space plant through the air-relative terms (docs/missions.md,
/// "Gusts on a state-space plant"): B column −gain·A[:, state], the rows of the `exclude` states (kinematic terms)
/// zeroed.
struct GustCoupling {
  std::string state;
  std::vector<std::string> exclude;
  double gain = 1.0;  ///< plant unit per gust unit (m/s or rad/s)
};

struct TurbulenceSpec {
  signals::TurbulenceConditions conditions;
  double noise_sample_time = 0.0;                ///< T_n [s]: Δt/m (m ≥ 1 integer)
  double fade_in = 0.0;                          ///< [s]: gusts scaled by min(1, t/fade_in) (0: full from t = 0)
  std::map<std::string, GustCoupling> coupling;  ///< by gust name u, v, w, p, r
};

struct MissionSpec {
  std::uint64_t seed = 1;
  std::map<std::string, ActuatorSpec> actuators;  ///< by input name (only those given)
  std::map<std::string, SensorSpec> sensors;      ///< by output name (only those given)
  std::optional<TurbulenceSpec> turbulence;
};

}  // namespace uavmpc::scenario
