#pragma once
/// The LTI plant of every wave-1 scenario as a sim::Plant (sim/plant.hpp):
///
///   ẋ = A x + B w,   y = C x + D w,   w = [u; d]
///
/// A: nx × nx, B: nx × (nu + nd), C: ny × nx, D: ny × (nu + nd), u the nu control channels (the
/// commands, or their fan-out: sim::PlantSetup::input_sources). Disturbance filters such as the
/// paper's Y_d(s) are states of A. Analytic Jacobian: ∂f/∂x = A, ∂f/∂w = B.
#include "models/continuous_lti.hpp"
#include "sim/plant.hpp"

namespace uavmpc::sim {

class LtiPlant final : public Plant {
 public:
  /// model: inputs [u (nu); d (nd)], outputs y (ny); num_control_inputs = nu ∈ [0, model inputs].
  /// Throws InvalidArgument otherwise.
  LtiPlant(models::ContinuousLti model, Index num_control_inputs);

  Index num_states() const override { return model_.num_states(); }
  Index num_control_inputs() const override { return nu_; }
  Index num_disturbance_inputs() const override { return model_.num_inputs() - nu_; }
  Index num_outputs() const override { return model_.num_outputs(); }

  void Derivative(double t, const Eigen::Ref<const Vector>& x, const Eigen::Ref<const Vector>& w,
                  Eigen::Ref<Vector> xdot) const override;
  void Output(double t, const Eigen::Ref<const Vector>& x, const Eigen::Ref<const Vector>& w,
              Eigen::Ref<Vector> y) const override;
  bool has_jacobian() const override { return true; }
  void Jacobian(double t, const Eigen::Ref<const Vector>& x, const Eigen::Ref<const Vector>& w, Eigen::Ref<Matrix> dfdx,
                Eigen::Ref<Matrix> dfdw) const override;
  const models::ContinuousLti* linear_model() const override { return &model_; }
  /// Exact: x(t + h) = Φ(h) x + Γ(h) w (models::ZohCache); max_step is not used.
  std::unique_ptr<StepPropagator> MakeStepPropagator(double max_step) const override;

 private:
  models::ContinuousLti model_;
  Index nu_;
};

}  // namespace uavmpc::sim
