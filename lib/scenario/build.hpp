#pragma once
/// From a validated Scenario to the objects of one run: the plant ODE model, the controller (its
/// design-time work happens here), the signals and the simulation settings.
#include <memory>
#include <string>
#include <vector>

#include "control/controller.hpp"
#include "control/dmc/dmc_controller.hpp"
#include "control/laguerre/laguerre_controller.hpp"
#include "control/lq/lq_controller.hpp"
#include "control/mpc/discrete_mpc_controller.hpp"
#include "control/pid/pid_controller.hpp"
#include "estimation/kalman_bucy.hpp"
#include "estimation/kalman_filter.hpp"
#include "scenario/scenario.hpp"
#include "sim/simulator.hpp"

namespace uavmpc::scenario {

struct LtiWithDelays {
  models::ContinuousLti model;
  std::vector<double> input_delays;  ///< per input of model [s]
  std::vector<Index> input_sources;  ///< per input of model: the scenario input it carries (empty: input i is i)
};
/// The model from the scenario's inputs (m); input_delays per input (a fanned-out input: its smallest).
LtiWithDelays ToLti(const ModelSpec& spec);
/// The model with every dead time: over the input channels where a transfer matrix fans out
/// (ModelSpec::channels: m_c inputs, input_sources set), else ToLti.
LtiWithDelays ToDelayedLti(const ModelSpec& spec);

/// The model the controller and the top-level estimator are designed on: `controller.model` when
/// given, else the plant's model (no mismatch).
const ModelSpec& DesignModel(const Scenario& s);

/// The plant as one LTI ODE with inputs [u; d]: the model plus every disturbance filter, each
/// filter's output added to the output it enters (a missing filter is a static gain 1).
sim::PlantModel BuildPlant(const Scenario& s);

/// The DMC model and settings of a "dmc" controller (exposed for tests and benchmarks).
control::DmcModel BuildDmcModel(const Scenario& s);
control::DmcSettings BuildDmcSettings(const Scenario& s);
/// The Laguerre settings of a "laguerre" controller.
control::LaguerreSettings BuildLaguerreSettings(const Scenario& s);
/// The design of an "lqr" or "rhlq" controller (src/controllers/lq.cpp); throws InvalidArgument/NumericalError.
control::LqSettings BuildLqSettings(const Scenario& s);
/// The settings of a "pid" controller (src/controllers/pid.cpp).
control::PidSettings BuildPidSettings(const Scenario& s);
/// The estimator of the top-level `estimator:` (src/build_lq.cpp: a KalmanFilter or a
/// KalmanBucyObserver); nullptr without one.
std::shared_ptr<estimation::StateEstimator> BuildEstimator(const Scenario& s);
/// The settings of an "mpc" controller (discrete state-space MPC; src/controllers/mpc.cpp).
control::DiscreteMpcSettings BuildDiscreteMpcSettings(const Scenario& s);

struct RunSetup {
  sim::PlantModel plant;
  /// A flight-path mission (`mission:`): the mission plant wrapping `plant`'s model, with its delays,
  /// actuators and initial state (scenario/flight_mission.hpp); the run integrates it instead of
  /// `plant`, and settings.hooks holds its sample hooks. flight.plant is null otherwise.
  sim::PlantSetup flight;
  std::unique_ptr<control::Controller> controller;
  std::vector<signals::Signal> references, disturbances;
  std::vector<int> measured;
  sim::SignalNames names;
  sim::SimulationSettings settings;
  std::vector<std::string> warnings;  ///< design review: located, one sentence each
};

/// Throws ScenarioError (located at the scenario file's controller) if the design fails.
RunSetup BuildRun(const Scenario& s);

/// One line per `faults:` entry for `uavmpc validate`, in the order of their detections: the fault,
/// when it strikes, and what the loop does when it is told (src/build_faults.cpp).
std::vector<std::string> FaultSummary(const Scenario& s);

/// Lines describing the built controller's design for `uavmpc validate` (the row's DesignSummary;
/// empty for most types).
std::vector<std::string> ControllerDesignSummary(const ControllerSpec& spec, const control::Controller& controller);

}  // namespace uavmpc::scenario
