#pragma once
/// The plant seam of the simulator (issue 12, item 3): any continuous-time plant
///
///   ẋ = f(t, x, w),   y = g(t, x, w),   w = [u; d]
///
/// x: nx states; u: nu control inputs, the input *applied* to the plant (after dead times and the
/// actuator models of sim/mission.hpp, which the simulator owns; channels that fan the controller's
/// commands out where a transfer matrix has several dead times in a column, PlantSetup::input_sources); d: nd
/// disturbance inputs (held on the simulator's disturbance grid: turbulence, the paper's Y_d filter input, steps); y:
/// ny outputs. The simulator integrates f with CVODE (BDF with the analytic Jacobian when the plant gives one,
/// difference quotients otherwise), appending one state per actuator with a state.
///
/// Implementations: sim::LtiPlant (ẋ = A x + B w, y = C x + D w: every scenario of wave 1, its
/// disturbance filters being states of A) and the flight-path mission plant (the lateral model
/// coupled with the nonlinear horizontal kinematics of a coordinated turn).
///
/// Rules for implementers: the callbacks are const, allocation-free and called many times per
/// sample (CVODE's right-hand side); they may throw (the integrator rethrows); a non-finite
/// derivative makes CVODE retry with a smaller step.
#include <memory>
#include <string>
#include <vector>

#include "core/types.hpp"
#include "models/continuous_lti.hpp"

namespace uavmpc::sim {

/// A plant's own propagation over an interval on which its input w is held: what the simulator
/// uses instead of CVODE with the integrator method `zoh` (ode::Method::kZoh; docs/simulator.md).
/// LtiPlant: x(t + h) = Φ(h) x + Γ(h) w, exact (Van Loan); the mission plant: its lateral part
/// exact, the kinematics by classical RK4 on that exact solution (mission/flight_plant.hpp).
/// Advance allocates only the first time it meets an interval length (models::ZohCache).
class StepPropagator {
 public:
  virtual ~StepPropagator() = default;
  /// x (nx) ← x(t + h) for ẋ = f(t, x, w) with w (nu + nd) held over [t, t + h], h > 0.
  virtual void Advance(double t, double h, const Eigen::Ref<const Vector>& w, Eigen::Ref<Vector> x) = 0;
  /// Propagation steps taken (RK4 sub-steps, or exact steps) since construction.
  virtual long steps() const = 0;
  /// Matrix exponentials evaluated since construction (one per distinct interval length).
  virtual long exponentials() const = 0;
  /// True when Advance is the exact solution (up to rounding): method auto then prefers it to CVODE.
  virtual bool exact() const = 0;
};

class Plant {
 public:
  virtual ~Plant() = default;

  virtual Index num_states() const = 0;              ///< nx
  virtual Index num_control_inputs() const = 0;      ///< nu (the first nu entries of w: the control channels)
  virtual Index num_disturbance_inputs() const = 0;  ///< nd (the last nd entries of w)
  virtual Index num_outputs() const = 0;             ///< ny
  Index num_inputs() const { return num_control_inputs() + num_disturbance_inputs(); }

  /// xdot (nx) = f(t, x (nx), w (nu + nd)). x and xdot do not alias.
  virtual void Derivative(double t, const Eigen::Ref<const Vector>& x, const Eigen::Ref<const Vector>& w,
                          Eigen::Ref<Vector> xdot) const = 0;
  /// y (ny) = g(t, x, w).
  virtual void Output(double t, const Eigen::Ref<const Vector>& x, const Eigen::Ref<const Vector>& w,
                      Eigen::Ref<Vector> y) const = 0;

  /// Optional analytic Jacobians ∂f/∂x (nx × nx) and ∂f/∂w (nx × (nu + nd)); both arrive zeroed.
  virtual bool has_jacobian() const { return false; }
  virtual void Jacobian(double t, const Eigen::Ref<const Vector>& x, const Eigen::Ref<const Vector>& w,
                        Eigen::Ref<Matrix> dfdx, Eigen::Ref<Matrix> dfdw) const {
    (void)t, (void)x, (void)w, (void)dfdx, (void)dfdw;
  }

  /// The plant as an LTI model when it is one (nullptr otherwise): what design-time tools
  /// (analysis, the Kalman filter's model) may use instead of f and g.
  virtual const models::ContinuousLti* linear_model() const { return nullptr; }

  /// The plant's own propagator for the integrator method `zoh`, or nullptr when it has none (the
  /// simulator then refuses that method). max_step [s]: the largest sub-step a propagator that is
  /// not exact may take (0: its own default); an exact one ignores it.
  virtual std::unique_ptr<StepPropagator> MakeStepPropagator(double max_step) const {
    (void)max_step;
    return nullptr;
  }

  /// Extra signals the plant records in every trace row, after the simulator's own columns
  /// (e.g. north, east, heading, course of a mission plant). Names are trace column names.
  virtual std::vector<std::string> recorded_names() const { return {}; }
  /// out (recorded_names().size()) at (t, x, w).
  virtual void Record(double t, const Eigen::Ref<const Vector>& x, const Eigen::Ref<const Vector>& w,
                      Eigen::Ref<Vector> out) const {
    (void)t, (void)x, (void)w, (void)out;
  }
};

/// Runs at every sample t_k after the measurement and before the controller: an outer loop (the
/// L1 guidance of a mission rewrites the bank reference) and a recorder of mission quantities
/// (cross-track error, separations). Sees the plant's true state (navigation is ideal).
class SampleHook {
 public:
  virtual ~SampleHook() = default;
  /// Trace columns this hook records, appended after the plant's recorded_names().
  virtual std::vector<std::string> columns() const { return {}; }
  /// Called once before the first sample of every simulation.
  virtual void Reset() {}
  /// k, t_k; x: the plant's states at t_k (nx, actuator states excluded); reference: the window
  /// r(t_k … t_{k+P}) the controller is about to receive (ny × (P + 1)), writable — the trace's
  /// r_<y> columns record what the hook leaves in column 0; out: columns().size() values.
  virtual void OnSample(Index k, double t, const Eigen::Ref<const Vector>& x, Eigen::Ref<Matrix> reference,
                        Eigen::Ref<Vector> out) = 0;
};

}  // namespace uavmpc::sim
