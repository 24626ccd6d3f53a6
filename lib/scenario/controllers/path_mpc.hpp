#pragma once
/// `controller.type: path_mpc`: the MPC path follower with keep-out constraints (issue 11, items 3a
/// and 4; lib/control/path, docs/path-mpc.md). It replaces the L1 outer loop and the bank autopilot
/// together: from the lateral states and the mission plant's position and heading it computes the
/// surface deflections directly, keeping clear of the mission's obstacles and intruders. Needs a
/// `mission:` block and a state-space plant; no `guidance:` block, no `estimator:` (it feeds back
/// the true state). Keys, units and defaults: docs/scenario-reference.md.
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "scenario/controllers/controller_row.hpp"

namespace uavmpc::scenario {

/// Limits of one surface: min, max [unit of u], |u̇| ≤ rate_max [unit/s].
struct PathMpcInputLimits {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  double rate_max = std::numeric_limits<double>::infinity();
};

struct PathMpcSpec {
  static constexpr const char* kType = "path_mpc";
  int prediction_horizon = 300;                                  ///< Np [samples]
  int control_horizon = 0;                                       ///< Nc (0: the move_blocks below)
  std::vector<int> move_blocks{1, 1, 2, 4, 8, 16, 32, 64, 172};  ///< block lengths (when control_horizon is 0)
  std::string bank_state;                                        ///< φ [rad] (required)
  std::string roll_rate_state;                                   ///< p [rad/s] (empty: none)
  std::string sideslip_state;                                    ///< v or β (empty: none)
  double cross_track_weight = 1.0;                               ///< q_ey [1/m²]
  double heading_weight = 30.0;                                  ///< q_eψ [1/rad²]
  double sideslip_weight = 10.0;                                 ///< q_v
  std::map<std::string, double> move_weight;                     ///< r per input (default 1)
  std::map<std::string, PathMpcInputLimits> constraints;         ///< per input
  double max_bank = 45.0;                                        ///< |φ| ≤ φ_max [deg] (0: none)
  double max_roll_rate = 0.0;                                    ///< |p| ≤ p_max [deg/s] (0: none)
  std::vector<int> state_samples;                                ///< horizon samples of the φ, p rows (empty: default)
  std::vector<int> keep_out_samples;     ///< horizon samples of the keep-out rows (empty: default)
  double state_penalty = 1e6;            ///< ρ_x of the soft φ, p limits
  double keep_out_penalty = 1e5;         ///< ρ_r of the soft keep-out rows
  std::vector<double> prediction_times;  ///< [s]: predicted paths kept for the top view (sidecar)
  QpSpec qp;
};

void Serialize(schema::Archive& a, PathMpcSpec& spec, const ControllerContext& c);
BuiltController BuildController(const PathMpcSpec& spec, const Scenario& s);
const SignalLimitsMap* EnforcedLimits(const PathMpcSpec& spec);
control::QpFallback FallbackPolicy(const PathMpcSpec& spec);
std::vector<std::string> DesignSummary(const PathMpcSpec& spec, const control::Controller& controller);

}  // namespace uavmpc::scenario
