#pragma once
/// The scenario: plain, validated structs read from a YAML file (see README "Scenario reference").
/// Every field has its default filled in after loading; `uavmpc run --print-config` prints them.
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "control/dmc/dmc_controller.hpp"
#include "core/types.hpp"
#include "models/transfer_function.hpp"
#include "ode/cvode_integrator.hpp"
#include "scenario/mission_spec.hpp"
#include "scenario/scenario_lq.hpp"
#include "signals/signal.hpp"

namespace uavmpc::scenario {

struct SignalInfo {
  std::string name;
  std::string unit;
};

/// A linear model given as a transfer function (SISO, with dead time) or as state space.
struct ModelSpec {
  enum class Kind { kTransferFunction, kStateSpace };
  Kind kind = Kind::kTransferFunction;
  models::TransferFunction tf;
  Matrix A, B, C, D;
  std::vector<double> input_delays;  ///< state space: per input [s]
};

struct PlantSpec {
  ModelSpec model;
  std::vector<SignalInfo> inputs, outputs, states;
  Vector initial_state;  ///< nx
  Vector initial_input;  ///< nu, u before t = 0
};

struct DisturbanceSpec {
  std::string name, unit;
  std::string output;       ///< the output it enters
  bool has_filter = false;  ///< false: static gain 1 (an output step disturbance)
  ModelSpec filter;         ///< SISO, e.g. Y_d(s) = 0.1/(0.01 s + 1)
  bool measured = false;    ///< fed forward to the controller
  signals::Signal signal;
};

struct SimulationSpec {
  double duration = 0.0;     ///< [s]
  double sample_time = 0.0;  ///< [s]
  ode::IntegratorSettings integrator;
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

struct DmcSpec {
  int model_horizon = 0;
  int prediction_horizon = 0;
  std::vector<int> control_horizon{1};                 ///< one entry: M; several: block lengths
  std::map<std::string, HorizonValues> output_weight;  ///< per output name
  std::map<std::string, HorizonValues> move_weight;    ///< per input name
  std::map<std::string, SignalLimits> constraints;     ///< per input or output name (all present after loading)
  bool soft_output_limits = false;
  double soft_penalty = 1e5;
  double soft_quadratic_penalty = 1.0;
  std::map<std::string, double> noise_filter_time_constant;  ///< per output [s]
  std::map<std::string, double> disturbance_time_constant;   ///< per output [s]
  std::vector<std::string> integrating_outputs;
  bool preview = true;
  std::optional<ModelSpec> model;  ///< controller's model; empty: the plant's (no mismatch)
  int qp_max_iterations = 200;
  double qp_tolerance = 1e-9;
  control::QpFallback fallback = control::QpFallback::kHold;
};

/// Continuous-time Laguerre MPC (Wang 2009; paper section 6).
struct LaguerreSpec {
  std::map<std::string, double> pole;           ///< p_k > 0 [1/s] per input
  std::map<std::string, int> terms;             ///< N_k ≥ 1 per input
  double horizon = 0.0;                         ///< Tp [s]
  std::map<std::string, double> output_weight;  ///< Q_y per output (Q = Cᵀ diag(Q_y) C)
  Matrix state_weight;                          ///< full Q (n×n), overrides output_weight when given
  std::map<std::string, double> rate_weight;    ///< r_k > 0 per input
  double alpha = 0.0, beta = 0.0;
  std::map<std::string, SignalLimits>
      constraints;                 ///< inputs: min, max (u) and rate_min, rate_max (u̇); outputs: min, max
  std::vector<double> lead_times;  ///< [s]
  bool soft_output_limits = false;
  double soft_penalty = 1e5, soft_quadratic_penalty = 1.0;
  std::string solver = "active_set";  ///< active_set | hildreth
  int qp_max_iterations = 200;
  double qp_tolerance = 1e-9;
  control::QpFallback fallback = control::QpFallback::kHold;
  int hildreth_max_sweeps = 38;
  double hildreth_tolerance = 1e-7;
  std::string state = "measured";           ///< measured | observer
  Matrix process_noise, measurement_noise;  ///< W (n×n), V (q×q)
  std::string discretisation = "exact";     ///< exact | euler
  int quadrature_intervals = 0;
};

/// Discrete state-space MPC (Wang 2009 ch. 1–4), classical or discrete-Laguerre moves.
struct MpcSpec {
  int prediction_horizon = 10;                      ///< Np
  int control_horizon = 3;                          ///< Nc (classical)
  std::vector<int> move_blocks;                     ///< control_horizon as a list: block lengths (empty: Nc)
  std::map<std::string, double> laguerre_pole;      ///< a ∈ [0, 1) per input (empty: classical)
  std::map<std::string, int> terms;                 ///< N per input (Laguerre)
  std::map<std::string, double> output_weight;      ///< q per output
  std::map<std::string, double> move_weight;        ///< r > 0 per input
  double exponential_weight = 1.0;                  ///< α ≥ 1
  std::string exponential_weighting = "stable";     ///< stable | plain
  std::map<std::string, SignalLimits> constraints;  ///< inputs: min, max, move_max; outputs: min, max
  int constraint_horizon = 0;                       ///< N_con (0: Np)
  bool soft_output_limits = false;
  double soft_penalty = 1e5, soft_quadratic_penalty = 1.0;
  bool preview = true;
  int qp_max_iterations = 200;
  double qp_tolerance = 1e-9;
  control::QpFallback fallback = control::QpFallback::kHold;
};

struct ControllerSpec {
  std::string type = "dmc";
  DmcSpec dmc;
  LaguerreSpec laguerre;
  LqSpec lq;    ///< lqr, rhlq
  PidSpec pid;  ///< pid
  MpcSpec mpc;
};

struct OutputSpec {
  double settling_band = 0.02;  ///< fraction of the step
  double rise_low = 0.1, rise_high = 0.9;
  /// Dense output: each sample interval is divided into this many equal parts and the plant is
  /// recorded there too (CVODE stops exactly at each point); the time-domain indices use that
  /// record. 1: controller samples only.
  int dense_subdivisions = 10;
  /// Explicit step values per output name (absent: y(0), and the last reference value).
  std::map<std::string, double> initial_value, final_value;
};

/// `analysis:` — optional inputs of `uavmpc analyze` (lib/analysis/flying_qualities.hpp).
struct AnalysisSpec {
  bool flying_qualities = false;  ///< analysis.flying_qualities given
  std::string category = "B";     ///< MIL-F-8785C flight-phase category A, B or C (Class I)
  /// Lateral roles → plant state names: keys v, p, r, phi (all four). phi's unit is rad or deg.
  std::map<std::string, std::string> lateral_states;
};

struct Scenario {
  std::string source;  ///< the file it came from
  std::string name, description;
  PlantSpec plant;
  std::vector<DisturbanceSpec> disturbances;
  std::map<std::string, signals::Signal> references;  ///< per output (all outputs present)
  SimulationSpec simulation;
  ControllerSpec controller;
  OutputSpec output;
  AnalysisSpec analysis;
  MissionSpec mission;      ///< seed, actuators, sensors, turbulence (scenario/mission_spec.hpp)
  EstimatorSpec estimator;  ///< top-level `estimator:` (scenario_lq.hpp)
};

}  // namespace uavmpc::scenario
