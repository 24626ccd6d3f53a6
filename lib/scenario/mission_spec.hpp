#pragma once
/// Scenario blocks of realistic missions (issue 5; docs/scenario-reference.md): `seed`,
/// `actuators:` (per input), `sensors:` (per output), `turbulence:` and `faults:` (per input or output).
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

/// `faults.<signal>`: a fault of an actuator (keyed by input) or a sensor (keyed by output) from
/// `time` on (issue 13, item 4; sim/fault.hpp, docs/robustness.md "Faults").
struct FaultSpec {
  std::string type;              ///< input: stuck, hold, float, effectiveness; output: dropout, freeze, bias
  double time = 0.0;             ///< t_f [s] ≥ 0
  double position = 0.0;         ///< stuck: the jammed position [input unit]
  double factor = 0.0;           ///< effectiveness: k ∈ [0, 1]
  double bias = 0.0;             ///< bias: the jump [output unit]
  double reading = 0.0;          ///< dropout: what the lost sensor reads [output unit]
  bool detected = false;         ///< the controller is told and reconfigures
  double detection_delay = 0.0;  ///< [s] ≥ 0, from t_f to the reconfiguration
};

struct MissionSpec {
  std::uint64_t seed = 1;
  std::map<std::string, ActuatorSpec> actuators;  ///< by input name (only those given)
  std::map<std::string, SensorSpec> sensors;      ///< by output name (only those given)
  std::optional<TurbulenceSpec> turbulence;
  std::map<std::string, FaultSpec> faults;  ///< by input or output name (only those given)
};

}  // namespace uavmpc::scenario
