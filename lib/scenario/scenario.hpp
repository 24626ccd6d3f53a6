#pragma once
/// The scenario: plain, validated structs read from a YAML file (docs/scenario-reference.md).
/// Every field has its default filled in after loading; `uavmpc run --print-config` prints them.
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/types.hpp"
#include "ode/cvode_integrator.hpp"
#include "scenario/common_spec.hpp"
#include "scenario/controller_spec.hpp"
#include "scenario/flight_mission_spec.hpp"
#include "scenario/mission_spec.hpp"
#include "scenario/scenario_lq.hpp"
#include "signals/signal.hpp"

namespace uavmpc::scenario {

struct PlantSpec {
  ModelSpec model;
  std::vector<SignalInfo> inputs, outputs, states;
  Vector initial_state;  ///< nx
  Vector initial_input;  ///< nu, u before t = 0
};

struct DisturbanceSpec {
  std::string name, unit;
  /// Where it enters: exactly one of these is set (docs/scenario-reference.md, `disturbances[]`).
  std::string output;       ///< adds (through the filter) to this output
  std::string input;        ///< adds to this input as applied to the plant (e.g. an aileron bias)
  std::string state;        ///< adds to the derivative of this state (state space; e.g. a rolling moment into ṗ)
  bool has_filter = false;  ///< false: static gain 1 (an output step disturbance)
  ModelSpec filter;         ///< SISO, e.g. Y_d(s) = 0.1/(0.01 s + 1)
  bool measured = false;    ///< fed forward to the controller
  signals::Signal signal;
};

struct SimulationSpec {
  double duration = 0.0;     ///< [s]
  double sample_time = 0.0;  ///< [s]
  /// method auto by default: the exact ZOH for an LTI plant without actuator states, CVODE's BDF
  /// otherwise (sim::SimulationStats::integrator_method says which ran).
  ode::IntegratorSettings integrator{ode::Method::kAuto};
  /// The run-health guard (sim::SimulationSettings::divergence_bound): a plant state beyond this in
  /// magnitude ends the run as diverged.
  double divergence_bound = 1e8;
};

struct OutputSpec {
  double settling_band = 0.02;  ///< fraction of the step
  double rise_low = 0.1, rise_high = 0.9;
  /// Dense output: each sample interval is divided into this many equal parts and the plant is
  /// recorded there too, from CVODE's interpolating polynomial (no stop, no re-initialisation: the
  /// steps and the sample states are those of a run without dense output); the time-domain indices
  /// use that record. 1: controller samples only.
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
  std::string source;                    ///< the file it came from
  std::vector<std::string> input_files;  ///< source and every file it reads (signal and track tables)
  std::string name, description;
  PlantSpec plant;
  std::vector<DisturbanceSpec> disturbances;
  std::map<std::string, signals::Signal> references;  ///< per output (all outputs present)
  SimulationSpec simulation;
  ControllerSpec controller;
  /// `controller.model`: the model the controller and the top-level estimator are designed on,
  /// when it differs from the plant (plant/model mismatch, issue 13); empty: the plant's model.
  /// Same inputs and outputs as the plant; for a controller or estimator that reads the plant's
  /// states, also the same states (build.hpp: DesignModel).
  std::optional<ModelSpec> controller_model;
  OutputSpec output;
  AnalysisSpec analysis;
  MissionSpec mission;      ///< seed, actuators, sensors, turbulence (scenario/mission_spec.hpp)
  EstimatorSpec estimator;  ///< top-level `estimator:` (scenario_lq.hpp)
  /// Top-level `mission:` and `guidance:` (scenario/flight_mission_spec.hpp).
  FlightMissionSpec flight_mission;
  GuidanceSpec guidance;
};

}  // namespace uavmpc::scenario
