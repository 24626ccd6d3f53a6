#pragma once
#include <map>
#include <string>
/// Scenario structs shared by several blocks: signal names, linear models, per-signal limits and the
/// QP and soft-limit settings of the predictive controllers.
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "control/dmc/dmc_controller.hpp"
#include "core/types.hpp"
#include "models/transfer_function.hpp"
#include "models/transfer_matrix.hpp"

namespace uavmpc::scenario {

struct SignalInfo {
  std::string name;
  std::string unit;
};

/// A linear model given as a transfer function (SISO, with dead time) or as state space.
struct ModelSpec {
  /// kTransferMatrix: `transfer_function` in the matrix form (models/transfer_matrix.hpp); its minimal
  /// realisation fills A, B, C, D and input_delays at load time, so it reads as a state space everywhere but in
  /// emission and state naming (its states are x1 … xn, in the realisation's coordinates). When a column has
  /// several dead times, the realisation over the input channels is `channels`, and A, B, C, D are its fold
  /// onto the inputs (models::FoldChannels: the model without its dead times).
  enum class Kind { kTransferFunction, kStateSpace, kTransferMatrix };
  Kind kind = Kind::kTransferFunction;
  models::TransferFunction tf;
  models::TransferMatrix tf_matrix;  ///< kTransferMatrix: the elements as written
  Matrix A, B, C, D;
  std::vector<double> input_delays;  ///< state space and transfer matrix: per input [s] (fanned out: its smallest)
  /// A transfer matrix whose inputs fan out (m_c > m channels): B n×m_c, D p×m_c over the channels, their
  /// delays and sources. Empty otherwise. The plant and `dmc` use it; every other reader of the model sees
  /// A, B, C, D, which ignore dead times as a state space's input_delays do.
  std::optional<models::DelayedRealization> channels;
};

/// Horizon-varying weight or limit for one signal: values[i] applies to prediction step / move i,
/// the last repeats.
using HorizonValues = std::vector<double>;

struct SignalLimits {
  HorizonValues min{-std::numeric_limits<double>::infinity()};
  HorizonValues max{std::numeric_limits<double>::infinity()};
  HorizonValues move_max{std::numeric_limits<double>::infinity()};  ///< inputs only, |Δu| per sample
  double rate_min = -std::numeric_limits<double>::infinity();       ///< Laguerre: u̇ limits [unit/s]
  double rate_max = std::numeric_limits<double>::infinity();
};

/// `qp:` of the predictive controllers: the active-set solver's limits and the fallback policy.
struct QpSpec {
  int max_iterations = 200;
  double tolerance = 1e-9;  ///< primal feasibility
  control::QpFallback fallback = control::QpFallback::kHold;
};

/// `target:` of dmc and mpc: the steady-state target layer (control/steady_state_target.hpp).
struct TargetSpec {
  bool enabled = false;
  std::map<std::string, double> output_weight;  ///< per output, > 0
};

/// Output limits softened by one slack ε ≥ 0 with cost ρ ε + ½σ ε².
struct SoftLimitsSpec {
  bool soft_output_limits = false;
  double soft_penalty = 1e5;          ///< ρ
  double soft_quadratic_penalty = 1;  ///< σ
};

}  // namespace uavmpc::scenario
