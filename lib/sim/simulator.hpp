#pragma once
/// The closed-loop simulator (docs/simulator.md): at each sample t_k = kΔt, k = 0 … K − 1
/// (K = fix(T/Δt) + 1):
///   measure y(t_k) → sample hooks → estimate x̂(k|k) → controller u(t_k) → record the trace row →
///   hold u over [t_k, t_{k+1}) and integrate the plant to t_{k+1} (CVODE).
///
/// The plant is any sim::Plant (sim/plant.hpp) with inputs w = [u; d] (nu control inputs, nd
/// disturbance inputs): ẋ = f(t, x, w), y = g(t, x, w); sim::LtiPlant is ẋ = A x + B w,
/// y = C x + D w, its disturbance filters such as the paper's Y_d(s) being states of A. The
/// simulator appends one ODE state per actuator with a state (sim/mission.hpp).
/// Input dead times θ_c delay channel c of w: the plant sees w_c(t − θ_c), still piecewise
/// constant, so the integrator also stops exactly at every delayed switching instant.
///
/// Measurement convention (legacy cmpc): row k of the trace is t = kΔt; y(t_k) = g(t_k, x(t_k),
/// [u_applied(t_k⁻); d(t_k)]), for the LTI plant C x(t_k) + D_u u_applied(t_k⁻) + D_d d(t_k) —
/// exogenous disturbances act at the sample instant, the control input computed from y(t_k)
/// cannot; u_applied is the input after the dead times and the actuators; u is the command held
/// over [kΔt, (k+1)Δt); d(t) is sampled at t_k and held over the sample.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "control/controller.hpp"
#include "estimation/state_estimator.hpp"
#include "models/continuous_lti.hpp"
#include "models/transfer_matrix.hpp"
#include "ode/cvode_integrator.hpp"
#include "signals/signal.hpp"
#include "sim/fault.hpp"
#include "sim/mission.hpp"
#include "sim/plant.hpp"
#include "sim/record_sink.hpp"
#include "sim/trace.hpp"
#include "sim/trace_layout.hpp"

namespace uavmpc::sim {

/// The command that channel c of the plant's control inputs carries, and the number of commands: with
/// sources the channels fan the commands out (a transfer matrix whose column has several dead times,
/// models/transfer_matrix.hpp): channels 0 … m−1 carry commands 0 … m−1, each further channel a copy of one of
/// them with its own dead time.
using models::CommandOf;
using models::NumCommands;

struct PlantModel {
  models::ContinuousLti model;       ///< inputs [w (nu); d (nd)], outputs y (ny)
  Index num_control_inputs = 0;      ///< nu: the first nu inputs of model, the control channels w
  Index num_model_states = -1;       ///< the first states are the plant model's (−1: all)
  std::vector<double> input_delays;  ///< per model input, [s] (empty: none)
  Vector initial_state;              ///< x(0) (empty: zero)
  Vector initial_input;              ///< u before t = 0, per command (empty: zero)
  /// Per command (empty: ideal actuators, the applied input is the held command). An actuator
  /// with a state adds one state to the ODE after the model's per channel it drives (sim/mission.hpp).
  std::vector<ActuatorModel> actuators;
  /// Per control channel: the command it carries (CommandOf; empty: channel c is command c, nu commands).
  std::vector<Index> input_sources;
  Index num_commands() const { return NumCommands(input_sources, num_control_inputs); }
};

/// Any plant (sim/plant.hpp) with the simulator's input chain: dead times, actuators, x(0), u(0⁻).
struct PlantSetup {
  std::shared_ptr<const Plant> plant;  ///< inputs [w (nu channels); d (nd)], outputs y (ny)
  Index num_model_states = -1;         ///< the first states are the plant model's (−1: all)
  std::vector<double> input_delays;    ///< per plant input, [s] (empty: none)
  Vector initial_state;                ///< x(0) (empty: zero)
  Vector initial_input;                ///< u before t = 0, per command (empty: zero)
  /// Per command (empty: ideal actuators); one ODE state per channel whose actuator has a state.
  std::vector<ActuatorModel> actuators;
  /// Per control channel: the command it carries (CommandOf; empty: one channel per command). The
  /// controller, the trace's u, du and the faults are per command; the dead times, the actuators and
  /// the plant per channel. A fault strikes channel u at t_f and each further channel c of u at
  /// t_f + θ_c − θ_u (simulator.cpp, Strike); ua_<u> and the dense record's u show channel u, the
  /// command at its smallest dead time.
  std::vector<Index> input_sources;
};

struct SimulationSettings {
  double duration = 0.0;       ///< T [s]
  double sample_period = 0.0;  ///< Δt [s], equal to the controller's
  ode::IntegratorSettings integrator;
  /// Dense output: each sample interval [t_k, t_{k+1}] is divided into this many equal parts and
  /// the plant is also recorded at the interior points (1: the samples only). ≥ 1.
  int dense_subdivisions = 1;
  /// false: the dense record keeps t and y only (x and u get no columns) — what the run summary
  /// needs, at a third of the memory of a long mission's record.
  bool dense_states_and_inputs = true;
  /// Per output (empty: ideal sensors, the controller sees y).
  std::vector<SensorModel> sensors;
  std::uint64_t seed = 1;  ///< sensor-noise seed
  /// Disturbance inputs are sampled at t_k + jΔt/m, j = 0 … m−1, and held (m ≥ 1; turbulence is
  /// injected at its noise sample period Δt/m). The integrator stops at each of these instants.
  int disturbance_substeps = 1;
  /// Optional state estimator (the scenario's `estimator:`): at every sample it is updated with the
  /// measurement y(t_k) and u(t_{k−1}); a full-state controller then receives x̂(k|k) instead of the
  /// true state. Reset at the start of every simulation.
  std::shared_ptr<estimation::StateEstimator> estimator;
  /// With an estimator: the plant model's state names; the trace then carries x_<s> (truth) and
  /// xhat_<s> (the estimate x̂(k|k)) after the qp columns.
  std::vector<std::string> estimated_states;
  /// Called at every sample after the measurement and before the controller (sim/plant.hpp), in
  /// this order; Reset at the start of every simulation. Their columns() come last in the trace.
  std::vector<std::shared_ptr<SampleHook>> hooks;
  /// The run-health guard (RunHealth): the run ends, diverged, when after a sample a plant state
  /// exceeds this in magnitude, or when anything in a step is not finite (a plant state or output,
  /// the estimate, the controller's input) — before inf or NaN reach the next QP. The scenario's
  /// `simulation.divergence_bound` (default 1e8); +inf disables the bound (NaN and inf still end it).
  double divergence_bound = 1e8;
  /// The plant model's state names, for the guard's message (may be empty or shorter than the
  /// plant's states: the others are named by their index).
  std::vector<std::string> state_names;
  /// Actuator and sensor faults from a time t_f, and the reconfigurations of the loop when the
  /// controller is told of them (sim/fault.hpp). Empty: a healthy run.
  FaultPlan faults;
  /// Where the record goes (sim/record_sink.hpp; not owned). nullptr: SimulationResult::trace and
  /// ::dense in memory. With a sink they stay empty (the trace has its columns and no row).
  RecordSink* sink = nullptr;
};

/// The plant recorded on the fine grid t = t_k + jΔt/n, j = 0 … n−1 (and the last sample):
/// P = (K−1)·n + 1 points. The interior points are read from CVODE's interpolating polynomial
/// (CvodeIntegrator::Interpolate: no stop and no re-initialisation there, so the steps and the
/// sample states are those of a run without dense output); the integrator still stops at the
/// switching instants of the input and of the actuators. At a sample instant the row equals the
/// trace's (y(t_k) with the measurement convention); at an interior point y(t) = g(t, x(t), w(t))
/// with the input w applied at t (held command, dead times and actuators included).
struct DenseRecord {
  int subdivisions = 1;  ///< n
  Vector t;              ///< P
  Matrix y;              ///< P × ny, plant outputs
  Matrix x;              ///< P × num_model_states, the plant model's states (not the disturbance filters');
                         ///< P × 0 without SimulationSettings::dense_states_and_inputs (as u)
  Matrix u;              ///< P × nu, the control input applied to the plant at t (after dead times
                         ///< and the actuator model; at a sample instant the value before the new
                         ///< command, u(t_k⁻))
};

/// The wall times of the Controller::Step calls [µs] in constant memory: count, mean and maximum
/// exact; quantiles from a histogram of 1 %-wide logarithmic bins from 0.01 µs to 10 s (a time
/// outside falls in the first or last bin), reported as the upper edge of the nearest-rank bin,
/// never above the maximum.
class StepTimes {
 public:
  void Add(double us);
  std::size_t count() const { return count_; }
  double mean() const { return count_ ? sum_ / static_cast<double>(count_) : 0.0; }
  double max() const { return max_; }
  /// The p-quantile (0 < p ≤ 1) by nearest rank, ceil(p·count); 0 without samples.
  double Quantile(double p) const;

 private:
  static constexpr double kLow = 0.01, kRatio = 1.01;
  static constexpr int kBins = 2084;  // ln(1e9) / ln(1.01): 0.01 µs … 1e7 µs
  std::vector<std::uint32_t> bins_ = std::vector<std::uint32_t>(kBins, 0);
  std::size_t count_ = 0;
  double sum_ = 0.0, max_ = 0.0;
};

struct SimulationStats {
  StepTimes step_time_us;  ///< wall time of every Controller::Step call of the recorded samples [µs]
  int qp_solved = 0, qp_max_iterations = 0, qp_infeasible = 0, qp_soft_active = 0, fallbacks = 0, unconstrained = 0;
  long qp_iterations_total = 0;
  int qp_iterations_max = 0;
  ode::IntegratorStats integrator;
  /// The method that ran: SimulationSettings::integrator.method, with kAuto resolved to kZoh (an
  /// exact propagator and no actuator state) or kBdf.
  ode::Method integrator_method = ode::Method::kBdf;
};

/// How a run ended. A diverged run keeps its record up to the last sample at which everything was
/// finite and bounded (the trace's rows, the dense record's points up to that sample).
struct RunHealth {
  bool diverged = false;
  double time = 0.0;    ///< [s] where the guard tripped: the sample after the integration, or the step's
  std::string signal;   ///< what: "plant state p", "output phi", "estimate of v", "controller input delta_a"
  double value = 0.0;   ///< its value there (beyond the bound, inf or NaN)
  double bound = 0.0;   ///< SimulationSettings::divergence_bound
  std::string message;  ///< one sentence naming the time, the signal and the value
};

struct SimulationResult {
  Index samples = 0;  ///< the trace rows recorded (in trace, or handed to SimulationSettings::sink)
  Trace trace;
  SimulationStats stats;
  DenseRecord dense;  ///< the fine-grid record (SimulationSettings::dense_subdivisions)
  RunHealth health;   ///< ok, or diverged (then trace and dense end early)
};

/// t_k = k·Δt rounded to 1e-12 s (the trace's time column and the signals' sample instants).
double SampleTime(Index k, double sample_period);

/// Number of rows for a run: fix(T/Δt) + 1 (with a 1e-9 tolerance so that 6/0.1 gives 61 rows).
Index NumSamples(double duration, double sample_period);

/// The bytes a run holds that grow with its length, 8 bytes a value: the disturbance inputs
/// sampled over the run (nd × K·m) and, unless settings.sink takes the record as it is made, the
/// trace (samples × columns, TraceLayout with the plant's recorded columns and the hooks' columns)
/// and the dense record ((K−1)·n + 1 points of t and y, and x, u unless dense_states_and_inputs is
/// false). For a budget check before Simulate (io::RunScenario, `--max-memory`).
std::size_t RecordBytes(Index num_states, Index num_inputs, Index num_outputs, std::size_t recorded_columns,
                        const SignalNames& names, const SimulationSettings& settings);

/// Runs the closed loop. references: one Signal per output; disturbances: one per disturbance
/// input; measured: indices (into disturbances) passed to the controller. A run whose state
/// diverges, or in which a step yields NaN or inf, ends early with result.health.diverged (no
/// throw; only when not even the first sample is healthy it throws NumericalError). Throws
/// NumericalError if the integrator fails, InvalidArgument for inconsistent sizes.
SimulationResult Simulate(const PlantModel& plant, control::Controller& controller,
                          const std::vector<signals::Signal>& references,
                          const std::vector<signals::Signal>& disturbances, const std::vector<int>& measured,
                          const SignalNames& names, const SimulationSettings& settings);
/// The same closed loop for any plant (the PlantModel overload runs an LtiPlant through it). The
/// trace has TraceColumns(names, settings.estimated_states), then plant->recorded_names(), then
/// each hook's columns().
SimulationResult Simulate(const PlantSetup& plant, control::Controller& controller,
                          const std::vector<signals::Signal>& references,
                          const std::vector<signals::Signal>& disturbances, const std::vector<int>& measured,
                          const SignalNames& names, const SimulationSettings& settings);

/// Column names of the trace without plant-recorded or hook columns: TraceLayout(names,
/// estimated_states).columns (sim/trace_layout.hpp).
std::vector<std::string> TraceColumns(const SignalNames& names, const std::vector<std::string>& estimated_states = {});

}  // namespace uavmpc::sim
