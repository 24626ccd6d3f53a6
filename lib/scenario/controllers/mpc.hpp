#pragma once
/// `controller.type: mpc`: discrete state-space MPC (Wang 2009 ch. 1–4; lib/control/mpc),
/// classical, blocked or discrete-Laguerre moves. Keys, units and defaults:
/// docs/scenario-reference.md.
#include <map>
#include <string>
#include <vector>

#include "scenario/controllers/controller_row.hpp"

namespace uavmpc::scenario {

struct MpcSpec {
  static constexpr const char* kType = "mpc";
  int prediction_horizon = 10;                   ///< Np
  int control_horizon = 3;                       ///< Nc (classical)
  std::vector<int> move_blocks;                  ///< control_horizon as a list: block lengths (empty: Nc)
  std::map<std::string, double> laguerre_pole;   ///< a ∈ [0, 1) per input (empty: classical)
  std::map<std::string, int> terms;              ///< N per input (Laguerre)
  std::map<std::string, double> output_weight;   ///< q per output
  std::map<std::string, double> move_weight;     ///< r > 0 per input
  double exponential_weight = 1.0;               ///< α ≥ 1
  std::string exponential_weighting = "stable";  ///< stable | plain
  SignalLimitsMap constraints;                   ///< inputs: min, max, move_max; outputs: min, max
  int constraint_horizon = 0;                    ///< N_con (0: Np)
  SoftLimitsSpec soft;
  bool preview = true;
  TargetSpec target;  ///< target: the steady-state target layer
  QpSpec qp;
};

void Serialize(schema::Archive& a, MpcSpec& spec, const ControllerContext& c);
BuiltController BuildController(const MpcSpec& spec, const Scenario& s);
const SignalLimitsMap* EnforcedLimits(const MpcSpec& spec);
control::QpFallback FallbackPolicy(const MpcSpec& spec);
std::vector<std::string> DesignSummary(const MpcSpec& spec, const control::Controller& controller);

}  // namespace uavmpc::scenario
