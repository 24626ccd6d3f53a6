#pragma once
/// Continuous-time Laguerre MPC as a sampled controller (Wang 2009 ch. 6–8; paper section 6):
///   u̇(t_i) = Lzeroᵀ η,  η = argmin ½ηᵀΩη + ηᵀΨ(x(t_i) − x_s)  [s.t. constraints],  x_s = [0; r(t_i)]
///   u(t_i) = u(t_{i−1}) + u̇(t_i)·Δt, held for the plant over [t_i, t_i + Δt] (Wang's cssimuob)
/// Unconstrained this is u̇ = −K_mpc (x − x_s) with K_mpc = Lzeroᵀ Ω⁻¹ Ψ.
///
/// The augmented state x = [ẋm; y] comes either from the plant's model state (full-state
/// measurement: ẋm = Am xm + Bm u(t_{i−1}), y = Cm xm + Dm u(t_{i−1})) or from the observer
/// (paper eq. 47, corrected): d/dt x̂ = A x̂ + B u̇ + K_ob (y − C x̂), K_ob the steady-state
/// Kalman gain of the dual CARE (paper eq. 20) for process/measurement noise intensities W, V;
/// advanced over each sample by Euler (Wang) or exactly (ZOH of the observer ODE).
///
/// Constraints at lead times τ_j (docs/algorithms.md, with α-weighting, on unweighted signals):
///   u̇_min ≤ blockdiag(e^{ατ_j} L_k(τ_j)ᵀ) η ≤ u̇_max
///   u_min ≤ u(t_{i−1}) + [blockdiag(∫_0^{τ_j} e^{αγ} L_kᵀ dγ) + Lzeroᵀ Δt] η ≤ u_max
///   y_min ≤ C e^{Aτ_j} x(t_i) + C e^{ατ_j} φ_α(τ_j)ᵀ η ≤ y_max
/// solved by the dual active-set QP through the shared constrained step (constrained_step.hpp: status,
/// `hold`/`clip` fallback with the rate scaled by Δt) or by Hildreth's procedure (Wang's QPhild) on
/// the same shifted rows, whose non-convergence is kMaxIterations with its last iterate applied.
#include <memory>
#include <vector>

#include "control/constrained_step.hpp"
#include "control/controller.hpp"
#include "control/laguerre/laguerre_design.hpp"
#include "qp/dual_active_set.hpp"
#include "qp/hildreth.hpp"

namespace uavmpc::control {

enum class LaguerreSolver { kActiveSet, kHildreth };
enum class ObserverDiscretisation { kEuler, kExact };

struct LaguerreSettings {
  double sample_period = 0.01;
  laguerre::DesignSettings design;
  // Constraints (per input / output; ±inf: none).
  Vector du_min, du_max;           ///< u̇ limits [unit/s], m
  Vector u_min, u_max;             ///< m
  Vector y_min, y_max;             ///< q
  std::vector<double> lead_times;  ///< τ_j [s] in [0, Tp]
  bool soft_output_limits = false;
  double soft_linear_penalty = 1e5, soft_quadratic_penalty = 1.0;
  LaguerreSolver solver = LaguerreSolver::kActiveSet;
  qp::QpSettings qp;
  qp::HildrethSettings hildreth;
  QpFallback fallback = QpFallback::kHold;
  // State: observer or full-state measurement.
  bool observer = false;
  Matrix process_noise;      ///< W (n×n)
  Matrix measurement_noise;  ///< V (q×q)
  ObserverDiscretisation discretisation = ObserverDiscretisation::kExact;
  Vector initial_input;  ///< u(−1) (m)
};

class LaguerreController final : public Controller {
 public:
  LaguerreController(const models::ContinuousLti& plant, LaguerreSettings settings);
  ~LaguerreController() override;

  double sample_period() const override { return settings_.sample_period; }
  Index num_inputs() const override { return design_.model.m; }
  Index num_outputs() const override { return design_.model.q; }
  int preview_length() const override { return 0; }
  const Vector& Step(const Eigen::Ref<const Vector>& measurement, const Eigen::Ref<const Matrix>& reference_preview,
                     const Eigen::Ref<const Vector>& measured_disturbance) override;
  const StepInfo& last_step() const override { return info_; }
  bool wants_plant_state() const override { return !settings_.observer; }
  void ObservePlantState(const Eigen::Ref<const Vector>& model_state) override { xm_ = model_state; }
  std::optional<LinearControllerModel> Linearize() const override;

  const laguerre::Design& design() const { return design_; }
  const LaguerreSettings& settings() const { return settings_; }
  const Matrix& observer_gain() const { return K_ob_; }  ///< n×q (empty without observer)
  bool has_constraints() const { return has_constraints_; }
  int num_constraint_rows() const { return static_cast<int>(M_.rows()); }

 private:
  void SolveConstrained();
  LaguerreSettings settings_;
  laguerre::Design design_;
  models::ContinuousLti plant_;
  Matrix K_ob_, Phi_ob_, Gamma_u_ob_, Gamma_y_ob_;  // observer: x̂⁺ = Φ x̂ + Γ_u u̇ + Γ_y y
  // Constraint rows: lo − s ≤ M η ≤ hi − s (M fixed; the u rows shift by u(t_{i−1}), the y rows by
  // C e^{Aτ_j} x(t_i)).
  bool has_constraints_ = false, use_slack_ = false;
  Matrix M_;                    ///< rows × (nη [+1])
  std::vector<int> row_kind_;   ///< 0 u̇, 1 u (input index in row_index_), 2 y
  std::vector<int> row_index_;  ///< input or output index
  std::vector<int> row_tau_;    ///< lead-time index (y rows)
  std::vector<Matrix> CeA_;     ///< C e^{Aτ_j} (q×n) per lead time
  Matrix M_stacked_;            ///< Hildreth: [M; −M] finite sides only
  std::vector<int> stacked_row_, stacked_sign_;
  std::unique_ptr<ConstrainedStep> active_set_;
  ShiftedRows hildreth_rows_;  ///< Hildreth: the rows' bounds (the active set keeps its own)
  std::unique_ptr<qp::HildrethSolver> hildreth_;
  // Per-step storage.
  Vector xm_, x_, xs_, dx_, F_, f_, gamma_, eta_, udot_, u_, u_prev_, xhat_;
  bool xhat_initialised_ = false;
  StepInfo info_;
};

const char* ToString(LaguerreSolver solver);

}  // namespace uavmpc::control
