#pragma once
/// `controller.type: pid`: the classical bank/roll autopilot (lib/control/pid). Keys, units and
/// defaults: docs/scenario-reference.md.
#include <limits>
#include <map>
#include <string>

#include "scenario/controllers/controller_row.hpp"

namespace uavmpc::scenario {

/// One PID loop: u = kp e + ki ∫e − kd d/dt(y) filtered by 1/(tf s + 1).
struct PidLoopSpec {
  bool enabled = false;
  std::string output;  ///< the measured output
  std::string input;   ///< the input it drives (inner loop, yaw damper)
  double kp = 0.0, ki = 0.0, kd = 0.0, tf = 0.0;
  double washout = 0.0;                                    ///< yaw damper: washout time constant τ_w [s] (0: none)
  double limit = std::numeric_limits<double>::infinity();  ///< |output of the loop| (outer: the rate command)
};

/// Bank-angle (outer) → roll-rate (inner) → aileron, optional yaw damper.
struct PidSpec {
  static constexpr const char* kType = "pid";
  PidLoopSpec outer, inner, yaw_damper;
  std::map<std::string, double> u_min, u_max;  ///< per input
  std::string anti_windup = "clamping";        ///< clamping | back_calculation | none
  double tracking_time = 0.0;                  ///< back-calculation T_t [s] (0: sqrt(Ti·Td) or Ti)
  std::string discretisation = "tustin";       ///< tustin | backward_euler
};

void Serialize(schema::Archive& a, PidSpec& spec, const ControllerContext& c);
BuiltController BuildController(const PidSpec& spec, const Scenario& s);
const SignalLimitsMap* EnforcedLimits(const PidSpec& spec);
control::QpFallback FallbackPolicy(const PidSpec& spec);
std::vector<std::string> DesignSummary(const PidSpec& spec, const control::Controller& controller);

}  // namespace uavmpc::scenario
