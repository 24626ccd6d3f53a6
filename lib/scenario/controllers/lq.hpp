#pragma once
/// `controller.type: lqr` and `rhlq`: linear-quadratic state feedback with integral action
/// (lib/control/lq). Keys, units and defaults: docs/scenario-reference.md.
#include <map>
#include <string>
#include <vector>

#include "scenario/controllers/controller_row.hpp"

namespace uavmpc::scenario {

/// The keys lqr and rhlq share.
struct LqSpec {
  std::vector<std::string> tracked_outputs;  ///< default: every output
  bool integral_action = true;
  bool reference_feedforward = true;
  Matrix state_weight;                            ///< n×n on the plant states (empty: none)
  std::map<std::string, double> output_weight;    ///< per output, Q_x += Cᵀ diag C (default 1)
  std::map<std::string, double> integral_weight;  ///< per tracked output (default 1)
  std::map<std::string, double> input_weight;     ///< R = diag, per input (default 1)
  std::map<std::string, double> u_min, u_max;     ///< per input (default ∓inf)
};

/// controller.type lqr: the algebraic Riccati equation.
struct LqrSpec : LqSpec {
  static constexpr const char* kType = "lqr";
  std::string design = "discrete";  ///< discrete (DARE on the ZOH model) | continuous (CARE)
};

/// controller.type rhlq: receding-horizon LQ (the paper's eqs. 5–9), the Riccati ODE over T_p.
struct RhlqSpec : LqSpec {
  static constexpr const char* kType = "rhlq";
  double horizon = 0.0;           ///< T_p [s]
  std::string mode = "receding";  ///< receding | finite_horizon
  Matrix terminal_weight;         ///< S (na×na; empty: 0)
};

void Serialize(schema::Archive& a, LqrSpec& spec, const ControllerContext& c);
void Serialize(schema::Archive& a, RhlqSpec& spec, const ControllerContext& c);
BuiltController BuildController(const LqrSpec& spec, const Scenario& s);
BuiltController BuildController(const RhlqSpec& spec, const Scenario& s);
const SignalLimitsMap* EnforcedLimits(const LqSpec& spec);
control::QpFallback FallbackPolicy(const LqSpec& spec);
std::vector<std::string> DesignSummary(const LqSpec& spec, const control::Controller& controller);

}  // namespace uavmpc::scenario
