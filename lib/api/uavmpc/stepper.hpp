#pragma once
/// uavmpc's C++ stepping API (docs/api.md): the controller and estimator of a scenario, designed
/// once, stepped by the caller's own loop (a flight-software task, a Gazebo / JSBSim / PX4 SITL
/// plugin, a co-simulation) — the MPC Toolbox's `mpcmove`, acados' and TinyMPC's solve calls.
///
///   uavmpc::Stepper ctl = uavmpc::Stepper::FromFile("configs/paper_fig4.yaml");
///   for (long k = 0; k < ctl.num_samples(); ++k) {
///     const Eigen::VectorXd& u = ctl.Step(y, ctl.ReferencePreview());   // u(t_k)
///     ...hold u over [t_k, t_k + Δt), advance the plant, measure y(t_{k+1})...
///   }
///
/// Step is exactly the simulator's per-sample path (lib/sim/control_path.hpp, the same object the
/// closed loop of `uavmpc run` calls): the fault detections due at t_k = k·Δt, the estimator's
/// update x̂(k|k) from y(t_k) and u(t_{k−1}), the controller's step. A loop that feeds Step what
/// `uavmpc run` measures reproduces its trace (tests/unit/api; examples/closed_loop.cpp).
///
/// Sizes (names in the scenario's order): y ny outputs, u nu control inputs, R ny × (1 + P) with
/// column j the reference at t_k + jΔt (P = preview_length()), d_m the measured disturbances,
/// x the plant model's n states (only for a full-state controller without an estimator).
/// This header needs Eigen only; errors are uavmpc::Error.
#include <Eigen/Core>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace uavmpc {

/// Every error of the API. what() is the whole message; for a scenario error it is located as the
/// command line's are: `file:line:col: key.path: what is wrong (got X)`.
class Error : public std::runtime_error {
 public:
  enum class Kind {
    kScenario,         ///< the scenario file, an override or its design (uavmpc's exit code 2)
    kInvalidArgument,  ///< a call with wrong sizes, NaN or inf, or out of order
    kNumerical,        ///< a numerical failure (design or step)
  };
  Error(Kind kind, const std::string& what, std::string location = {}, std::string key = {});
  Kind kind() const { return kind_; }
  const std::string& location() const { return location_; }  ///< file:line:col (scenario errors)
  const std::string& key() const { return key_; }            ///< the key path (scenario errors)

 private:
  Kind kind_;
  std::string location_, key_;
};

/// What the optimisation did at a step (uavmpc run's qp_status column: the numbers are its values).
enum class StepStatus {
  kUnconstrained = 0,  ///< no constraint configured: closed-form gain, no QP
  kSolved = 1,         ///< the QP was solved
  kMaxIterations = 2,  ///< the QP hit its iteration limit: the documented fallback was applied
  kInfeasible = 3,     ///< the QP was infeasible: the documented fallback was applied
};
const char* ToString(StepStatus status);

struct StepReport {
  long index = -1;    ///< k of the last step (−1: none yet)
  double time = 0.0;  ///< t_k = k·Δt [s]
  StepStatus status = StepStatus::kUnconstrained;
  int iterations = 0;          ///< QP iterations
  int active = 0;              ///< active constraints at the solution
  double slack = 0.0;          ///< soft output-limit slack (0: hard or none)
  bool fallback = false;       ///< the QP failed and the fallback input was applied
  double solve_time_us = 0.0;  ///< wall time of the controller's step [µs]
};

/// The plant of the scenario as one LTI system with inputs w = [u; d] (the disturbance filters, such
/// as the paper's Y_d, are states of A): ẋ = A x + B w, y = C x + D w. For the caller's own plant
/// integrator. Sizes: A nx × nx, B nx × (nu + nd), C ny × nx, D ny × (nu + nd). Where the plant's
/// transfer matrix has a column with several dead times, the nu control inputs of w are channels that fan
/// the m commands out: channel c carries command input_sources[c] with dead time input_delays[c]
/// (channels 0 … m−1 carry commands 0 … m−1); otherwise nu = m and input_sources is empty.
struct LinearPlant {
  Eigen::MatrixXd A, B, C, D;
  int num_control_inputs = 0;        ///< nu (control channels)
  int num_model_states = 0;          ///< the first states are the plant model's (then the filters')
  Eigen::VectorXd initial_state;     ///< x(0) (nx)
  Eigen::VectorXd initial_input;     ///< u(0⁻) (m, one per command)
  std::vector<double> input_delays;  ///< per input of w [s] (empty: none)
  std::vector<int> input_sources;    ///< per control channel: the command it carries (empty: channel c is command c)
};

class Stepper {
 public:
  /// Loads, validates (overrides "key.path=value" as `uavmpc run --set`) and designs. Throws Error.
  static Stepper FromFile(const std::string& path, const std::vector<std::string>& overrides = {});
  /// The same from YAML text; source_name locates its errors.
  static Stepper FromYaml(const std::string& yaml, const std::string& source_name = "<yaml>",
                          const std::vector<std::string>& overrides = {});
  ~Stepper();
  Stepper(Stepper&&) noexcept;
  Stepper& operator=(Stepper&&) noexcept;
  Stepper(const Stepper&) = delete;
  Stepper& operator=(const Stepper&) = delete;

  // --- what the loop is -------------------------------------------------------------------------
  const std::string& name() const;
  double sample_period() const;  ///< Δt [s]
  double duration() const;       ///< the scenario's simulation.duration [s]
  long num_samples() const;      ///< samples of the scenario's run: fix(T/Δt) + 1
  int num_inputs() const;        ///< nu
  int num_outputs() const;       ///< ny
  int num_states() const;        ///< n, the plant model's states
  int num_measured_disturbances() const;
  int preview_length() const;  ///< P: the reference preview has 1 + P columns
  const std::vector<std::string>& input_names() const;
  const std::vector<std::string>& output_names() const;
  const std::vector<std::string>& state_names() const;
  const std::vector<std::string>& measured_disturbance_names() const;
  /// True for a full-state controller without an estimator: Step then needs the plant state x.
  bool needs_plant_state() const;
  bool has_estimator() const;

  // --- stepping ---------------------------------------------------------------------------------
  /// u(t_k) for the next sample k (0, 1, …): valid until the next Step or Reset. Throws Error
  /// (kInvalidArgument) on wrong sizes or a non-finite argument, and (kNumerical) when the
  /// estimate or the input is not finite; the step is then not taken (k does not advance).
  const Eigen::VectorXd& Step(const Eigen::Ref<const Eigen::VectorXd>& measurement,
                              const Eigen::Ref<const Eigen::MatrixXd>& reference_preview,
                              const Eigen::Ref<const Eigen::VectorXd>& measured_disturbance = Eigen::VectorXd(),
                              const Eigen::Ref<const Eigen::VectorXd>& plant_state = Eigen::VectorXd());
  const StepReport& last_step() const;
  long next_index() const;  ///< k of the next Step
  /// The scenario's reference signals at t_k … t_{k+P} for the next step's k (ny × (1 + P); a
  /// reference to internal storage, valid until the next call).
  const Eigen::MatrixXd& ReferencePreview();
  /// The scenario's disturbance inputs d(t) (nd; signals and turbulence as `uavmpc run` samples them
  /// at its sample instants).
  Eigen::VectorXd DisturbanceInputs(double t) const;
  /// The measured disturbances d_m(t) (num_measured_disturbances()).
  Eigen::VectorXd MeasuredDisturbances(double t) const;
  /// x̂(k|k) of the last step (n); empty without an estimator or before the first step.
  Eigen::VectorXd estimate() const;
  /// The applied input of control channel c is gain·u_c + offset (an actuator fault the caller's
  /// plant has; 1, 0 healthy): the estimator is fed it once a detection of the scenario's
  /// `faults:` names the channel, as the simulator does.
  void SetAppliedInputMap(int channel, double gain, double offset);
  /// Back to k = 0: the controller is designed again (its memory cleared), the estimator reset.
  void Reset();

  // --- the design -------------------------------------------------------------------------------
  /// `uavmpc info --json`: gains, horizons, eigenvalues, Riccati checks, warnings.
  std::string DesignReportJson() const;
  /// The design review's warnings (located, one sentence each).
  const std::vector<std::string>& warnings() const;
  /// The effective scenario as YAML, every default filled in.
  std::string EffectiveScenarioYaml() const;
  /// The scenario's plant for the caller's integrator; throws Error for a flight-path mission plant.
  LinearPlant Plant() const;

 private:
  struct Impl;
  explicit Stepper(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

/// The library's version, "0.1.0 (git revision)".
std::string Version();

}  // namespace uavmpc
