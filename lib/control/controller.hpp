#pragma once
/// The sampled controller interface used by the closed-loop simulator.
/// One instance per run; all design-time work (gains, factorisations) happens in the constructor,
/// Step() is small and allocation-free.
#include <optional>
#include <string>

#include "core/types.hpp"

namespace uavmpc::control {

/// Outcome of the optimisation at one sample (numbers, never exceptions).
enum class StepStatus {
  kUnconstrained = 0,  ///< no constraint configured: closed-form gain, no QP
  kSolved = 1,         ///< QP solved
  kMaxIterations = 2,  ///< QP hit its iteration limit: fallback applied
  kInfeasible = 3,     ///< QP infeasible: fallback applied
};
const char* ToString(StepStatus status);

struct StepInfo {
  StepStatus status = StepStatus::kUnconstrained;
  int iterations = 0;     ///< QP iterations (0 without a QP)
  int active = 0;         ///< active constraints at the solution
  double slack = 0.0;     ///< soft-output-limit slack ε ≥ 0 (0 when hard or none)
  bool fallback = false;  ///< the QP failed and the documented fallback was applied
};

/// The controller as a discrete LTI system when no constraint is active (for linear analysis:
/// margins, closed-loop poles), sampled at Δt, with the reference held constant:
///   ξ(k+1) = A ξ(k) + B_y y(k) + B_r r,   u(k) = C ξ(k) + D_y y(k) + D_r r
/// Sizes: A nξ×nξ, B_y nξ×ny, B_r nξ×ny, C nu×nξ, D_y nu×ny, D_r nu×ny. For a controller that
/// feeds back the plant's model state instead of y (full-state MPC/LQ), "y" is that state and
/// ny is its size (then `feeds_back_state` is true).
struct LinearControllerModel {
  Matrix A, By, Br, C, Dy, Dr;
  double sample_period = 0.0;
  bool feeds_back_state = false;
};

class Controller {
 public:
  virtual ~Controller() = default;
  virtual double sample_period() const = 0;
  virtual Index num_inputs() const = 0;
  virtual Index num_outputs() const = 0;
  /// How many future reference samples Step() reads (columns of the preview after the current one).
  virtual int preview_length() const = 0;
  /// u(t_k) from the measurement y(t_k) (ny), the reference preview (ny × (1 + preview_length()):
  /// column j is r(t_k + jΔt)), and the measured disturbances d(t_k) (size of the measured set).
  /// Returns a reference to internal storage, valid until the next call.
  virtual const Vector& Step(const Eigen::Ref<const Vector>& measurement,
                             const Eigen::Ref<const Matrix>& reference_preview,
                             const Eigen::Ref<const Vector>& measured_disturbance) = 0;
  virtual const StepInfo& last_step() const = 0;

  /// Full-state controllers: the simulator calls ObservePlantState(x_m(t_k)) (the plant model's
  /// states, not the disturbance filters') just before every Step().
  virtual bool wants_plant_state() const { return false; }
  /// The controller's own model prediction ŷ(k|k−1) of the outputs (ny) at the last Step, before
  /// that step's correction (DMC: the first element of its prediction state, the legacy cmpc's
  /// `ym`); nullptr for a controller without one.
  virtual const Vector* model_prediction() const { return nullptr; }
  /// The steady-state target the controller tracked at the last Step (ny, the target calculation
  /// of the two-layer structure for the current reference r(t_k)); nullptr without one.
  virtual const Vector* setpoint_target() const { return nullptr; }
  virtual void ObservePlantState(const Eigen::Ref<const Vector>& model_state) { (void)model_state; }

  /// The equivalent linear controller when no constraint is active; empty if not available.
  virtual std::optional<LinearControllerModel> Linearize() const { return std::nullopt; }

  /// Reconfiguration after a detected actuator fault (sim/fault.hpp). At design time: a variant of
  /// the design for the input effectiveness `input_gains` (nu; 1 healthy, 0 lost, k ∈ (0, 1)
  /// reduced), its index returned, or −1 when the controller cannot reconfigure (the default).
  virtual int PrepareReconfiguration(const Vector& input_gains) {
    (void)input_gains;
    return -1;
  }
  /// At a sample, before ObservePlantState and Step: the variant `index` takes over bumplessly (the
  /// last input and the controller's memory carry over). Allocation-free.
  virtual void Reconfigure(int index) { (void)index; }
};

}  // namespace uavmpc::control
