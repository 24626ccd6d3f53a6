#pragma once
/// Discrete state-space MPC as a sampled full-state controller (Wang 2009 ch. 1–4; the design in
/// discrete_mpc_design.hpp). Each sample k (allocation-free):
///   1. x(k) = [x_m(k) − x_m(k−1); y(k)] from the plant-model state given by ObservePlantState
///      (the true state, or an estimate fed the same way) and the measured output y(k) (Wang §1.2:
///      the embedded integrator acts on the measurement, so a constant output disturbance is
///      rejected without offset; y(k) = C_m x_m(k) when there is none);
///   2. R = [r(k+1); …; r(k+Np)] from the reference preview (or r(k) held without preview); a
///      preview constant over the horizon uses the folded gains (K_r R = K_r0 r, G_r R = G_r0 r);
///   3. unconstrained: Δu(k) = K_r R − K_x x(k) (Wang §1.4, receding-horizon law); constrained: the QP
///        min ½ zᵀ H z + (G_x x − G_r R)ᵀ z  [+ ρ ε + ½ σ ε²]
///        s.t. the Δu, u and y rows of discrete_mpc_design.hpp over the first N_con samples
///        (Wang ch. 2), soft output rows y ± ε with ε ≥ 0,
///      solved by the project's dual active-set solver; Δu(k) = T_0 z;
///   4. u(k) = u(k−1) + Δu(k).
/// The QP, its status and, on an infeasible QP or the iteration limit, the documented fallback
/// (StepInfo.fallback: `hold` Δu = 0, or `clip` the unconstrained Δu clipped to the first move's Δu
/// and u limits) are the shared constrained step (constrained_step.hpp).
/// x_m(−1) = Φ⁻¹(x_m(0) − Γ u(−1)): the state one sample earlier under the initial input, so that
/// Δx_m(0) is the plant's own motion (0 at an equilibrium).
/// Reconfiguration after an actuator fault (sim/fault.hpp): PrepareReconfiguration(g) designs, once,
/// the same controller on the model with B_c, D_c scaled by g_c (a lost surface, g_c = 0, leaves the
/// prediction: its moves change no predicted output and cost R, so the QP holds it; a constant
/// position it is jammed at is an unmeasured input disturbance, which the embedded integrator
/// rejects); Reconfigure hands x_m(k−1), u(k−1) over to that variant, which runs every later Step.
/// Sizes: nm plant states, nu inputs, ny outputs, nz decision variables (+1 slack).
#include <memory>
#include <vector>

#include "control/constrained_step.hpp"
#include "control/controller.hpp"
#include "control/mpc/discrete_mpc_design.hpp"
#include "control/steady_state_target.hpp"
#include "qp/dual_active_set.hpp"

namespace uavmpc::control {

struct DiscreteMpcSettings {
  double sample_period = 0.01;
  mpc::DesignSettings design;
  Vector du_max;               ///< |Δu| per sample, nu (inf: none)
  Vector u_min, u_max;         ///< nu
  Vector y_min, y_max;         ///< ny
  int constraint_horizon = 0;  ///< N_con samples with constraints; 0: Np
  bool soft_output_limits = false;
  double soft_linear_penalty = 1e5, soft_quadratic_penalty = 1.0;
  bool preview = true;
  qp::QpSettings qp;
  QpFallback fallback = QpFallback::kHold;
  Vector initial_input;  ///< u(−1), nu
  /// The steady-state target layer (control/steady_state_target.hpp; off by default) with
  /// y_∞ = y(k) + C_m Φ (I − Φ)⁻¹ Δx_m(k) (the free response with u held, summed to infinity),
  /// S = C_m (I − Φ)⁻¹ Γ and the limits u_min/u_max, y_min/y_max; the model must be stable.
  TargetSettings target;
};

class DiscreteMpcController final : public Controller {
 public:
  DiscreteMpcController(const models::ContinuousLti& plant, DiscreteMpcSettings settings);
  ~DiscreteMpcController() override;

  double sample_period() const override { return settings_.sample_period; }
  Index num_inputs() const override { return design_.model.nu; }
  Index num_outputs() const override { return design_.model.ny; }
  int preview_length() const override { return settings_.preview ? design_.Np : 0; }
  const Vector& Step(const Eigen::Ref<const Vector>& measurement, const Eigen::Ref<const Matrix>& reference_preview,
                     const Eigen::Ref<const Vector>& measured_disturbance) override;
  const StepInfo& last_step() const override { return active_->info_; }
  /// The steady-state target for r(t_k) (settings().target.enabled), else nullptr.
  const Vector* setpoint_target() const override { return active_->target_ ? &active_->target_now_ : nullptr; }
  bool wants_plant_state() const override { return true; }
  void ObservePlantState(const Eigen::Ref<const Vector>& model_state) override { active_->xm_ = model_state; }
  int PrepareReconfiguration(const Vector& input_gains) override;
  void Reconfigure(int index) override;
  /// Unconstrained law for the nominal loop (y = C_m x_m), ξ = [x_m(k−1); u(k−1)] (nm + nu), input
  /// the plant state x_m(k):
  ///   Δu = K_r0 r − K_dx (x_m − x_m(k−1)) − K_y C_m x_m,  u = u(k−1) + Δu,  ξ⁺ = [x_m; u].
  std::optional<LinearControllerModel> Linearize() const override;

  const mpc::Design& design() const { return design_; }
  const DiscreteMpcSettings& settings() const { return settings_; }
  const models::DiscreteLti& discrete_plant() const { return zoh_; }
  bool has_constraints() const { return has_constraints_; }
  int num_constraint_rows() const { return static_cast<int>(M_.rows()); }
  int num_variables() const { return nv_; }
  /// The decision vector of the last solve (nz; empty before), for tests.
  const Vector& last_solution() const { return z_; }

 private:
  void SolveConstrained();
  DiscreteMpcSettings settings_;
  models::ContinuousLti plant_;  ///< the design model (for the reconfigured variants)
  std::vector<std::unique_ptr<DiscreteMpcController>> variants_;
  DiscreteMpcController* active_ = this;  ///< the design that runs Step (this, or a variant)
  models::DiscreteLti zoh_;
  mpc::Design design_;
  Matrix Phi_inv_;    // Φ⁻¹ for x_m(−1)
  Matrix Kxr_, Gxr_;  // [−K_x, K_r0] (nu × (n+ny)), [G_x, −G_r0] (nz × (n+ny)): one product for [x; r]
  // Constraints: rows [Δu rows (Laguerre); u rows; y rows] of M [z; ε], bounds lb ≤ [z; ε] ≤ ub.
  bool has_constraints_ = false, use_slack_ = false;
  int nv_ = 0;
  Matrix M_;
  Matrix Yfree_;  ///< (y rows) × n: C A^j, so that the y-row shift is Yfree x
  std::unique_ptr<ConstrainedStep> qp_;
  // Per-step storage.
  Vector xm_, xm_prev_, scratch_, xr_, x_, R_, f_, yshift_, du_, u_, u_prev_, z_;
  bool first_ = true, constant_reference_ = true;
  StepInfo info_;
  // The target layer (TargetSettings).
  std::unique_ptr<SteadyStateTarget> target_;
  Matrix target_free_;  ///< ny × nm: C_m Φ (I − Φ)⁻¹, y_∞ = y + target_free_ Δx_m
  Vector target_yinf_, target_now_;
  Matrix target_R_;  ///< ny × (Np+1): the targets of the preview columns
};

}  // namespace uavmpc::control
