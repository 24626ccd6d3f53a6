#pragma once
/// Sampled linear-quadratic state feedback with integral action (LQR and receding-horizon LQ;
/// the design is in lq_design.hpp). At every sample t_k (n states, m inputs, nt tracked outputs):
///   e_k = r_t(k) − y_t(k)                        (tracked entries of the reference and measurement)
///   u_k = N_u r_t − K_x (x_k − N_x r_t) − K_z z_k  (K = [K_x K_z] m×na; time-varying K_k in the
///                                                 finite-horizon mode, the horizon restarting every T_p)
///   u_k ← clamp(u_k, u_min, u_max)               (if limits are set: saturation, not optimisation)
///   z_{k+1} = z_k + Δt e_k                        (conditional integration: frozen while an input is
///                                                 saturated and e would drive it further)
/// x_k is the plant model's state from ObservePlantState: the true state, or the Kalman estimate x̂
/// when the scenario configures an estimator (the simulator then passes x̂).
#include <string>
#include <vector>

#include "control/controller.hpp"
#include "control/lq/lq_design.hpp"

namespace uavmpc::control {

struct LqSettings {
  lq::TrackingModel model;
  Matrix K;                 ///< m×na constant gain (LQR, or RHLQ receding F(0))
  std::vector<Matrix> K_t;  ///< time-varying gains over one horizon (finite-horizon RHLQ); empty: constant K
  int num_outputs = 0;      ///< q, the plant's outputs (size of the measurement and reference)
  Vector u_min, u_max;      ///< m (±inf: none; empty: none)
  Vector initial_input;     ///< u before t = 0 (m)
  // The design, for the report (uavmpc info); not used by Step().
  std::string kind;                    ///< "lqr", "rhlq"
  bool discrete = true;                ///< lqr: DARE (true) or CARE
  bool finite_horizon = false;         ///< rhlq mode
  Matrix Q, R, S;                      ///< na×na, m×m, na×na (S: rhlq terminal weight)
  double horizon = 0.0;                ///< rhlq T_p [s]
  double riccati_residual = 0.0;       ///< lqr: relative residual of the CARE/DARE
  Matrix riccati_solution;             ///< lqr: P (na×na), the CARE/DARE solution behind K
  ode::IntegratorStats riccati_stats;  ///< rhlq: CVODE counters of the design
};

class LqController final : public Controller {
 public:
  explicit LqController(LqSettings settings);

  double sample_period() const override { return s_.model.dt; }
  Index num_inputs() const override { return s_.model.m; }
  Index num_outputs() const override { return s_.num_outputs; }
  int preview_length() const override { return 0; }
  const Vector& Step(const Eigen::Ref<const Vector>& measurement, const Eigen::Ref<const Matrix>& reference_preview,
                     const Eigen::Ref<const Vector>& measured_disturbance) override;
  const StepInfo& last_step() const override { return info_; }
  bool wants_plant_state() const override { return true; }
  void ObservePlantState(const Eigen::Ref<const Vector>& model_state) override { x_ = model_state; }
  /// ξ = [z; u(k−1)] (nt + m), "y" = the plant model's state (feeds_back_state); y_t = C_t x + D_t u(k−1).
  std::optional<LinearControllerModel> Linearize() const override;

  const LqSettings& settings() const { return s_; }

 private:
  LqSettings s_;
  Vector x_, z_, rt_, e_, u_, dx_, u_prev_;
  long k_ = 0;
  StepInfo info_;
};

}  // namespace uavmpc::control
