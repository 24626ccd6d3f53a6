#pragma once
/// Step-response (DMC) model predictive controller with the semantics of the legacy MATLAB MPC
/// Toolbox `cmpc` (Morari & Ricker) used for the paper's section 7 / Fig. 4. See
/// docs/algorithms.md ("DMC") and docs/paper.md (the two algorithms behind the name "cmpc").
///
/// Sizes: ny outputs, nu inputs, nd measured disturbances, N model horizon, P prediction horizon,
/// nb free moves per input (from the control horizon / blocking), nv = nu·nb (+1 with soft limits).
///
/// Prediction state (time-major, ny·N):  Y(k) = [ŷ(k|k); ŷ(k+1|k); …; ŷ(k+N−1|k)], the free response
/// with u held at u(k−1). Each sample:
///   1. feed-forward  Y_j += S^d_j Δd(k)                (measured disturbances, S^d_0 = D_d)
///   2. correction    e = y(k) − ŷ(k|k);  Y_j += K_j e  (DMC output-disturbance estimate)
///   3. free response Y_f = [ŷ(k+1|k) … ŷ(k+P|k)] (beyond N−1: held, or extrapolated for integrating outputs)
///   4. QP            min ½ΔUᵀHΔU + fᵀΔU,  H = S_uᵀΓ²S_u + Λ²,  f = −S_uᵀΓ²(R − Y_f)
///                    s.t. |Δu_j| ≤ Δu_max, u_min ≤ u(k−1) + Σ_{i≤j}Δu_i ≤ u_max, y_min ≤ Y_f + S_uΔU ≤ y_max
///   5. update        u(k) = u(k−1) + Δu_0;  Y⁺_j = Y_{j+1} + S_{j+1} Δu_0
/// Weights Γ (outputs) and Λ (moves) are square-root weights, squared in the cost, as in cmpc.
#include <memory>
#include <vector>

#include "control/constrained_step.hpp"  // QpFallback
#include "control/controller.hpp"
#include "control/steady_state_target.hpp"
#include "models/continuous_lti.hpp"
#include "qp/dual_active_set.hpp"

namespace uavmpc::control {

/// The controller's internal model: step responses from u (with per-input dead times) and from
/// the measured disturbances (fed forward). With input_sources the plant's inputs are channels that
/// fan the nu commands out (models/transfer_matrix.hpp, a column with several dead times): command j's
/// step response is the sum of its channels', S_k[:, j] = Σ_{c: s_c = j} s_c(kΔt − θ_c).
struct DmcModel {
  models::ContinuousLti plant;                  ///< ny outputs × nc inputs (channels; nc = nu without sources)
  std::vector<double> input_delays;             ///< per input of plant, [s] (empty: none)
  std::vector<models::ContinuousLti> measured;  ///< one ny-output, 1-input model per measured disturbance
  std::vector<Index> input_sources;             ///< per input of plant: its command (empty: input c is command c)
  /// nu: the largest source + 1, or the plant's inputs without sources.
  Index num_commands() const;
};

struct DmcSettings {
  double sample_period = 0.1;             ///< Δt [s]
  int model_horizon = 60;                 ///< N: step coefficients S_1 … S_N
  int prediction_horizon = 10;            ///< P
  std::vector<int> move_blocks;           ///< block lengths (sum extended/truncated to P); see BlocksFromControlHorizon
  Matrix output_weight;                   ///< rows × ny, row i for prediction step i (last repeats); √-weights
  Matrix move_weight;                     ///< rows × nu, row j for move j (last repeats); √-weights
  Matrix u_min, u_max;                    ///< rows × nu, row j for move j (±inf: none)
  Matrix du_max;                          ///< rows × nu, |Δu_j| ≤ du_max (inf: none), ≥ 0
  Matrix y_min, y_max;                    ///< rows × ny, row i for prediction step i
  bool soft_output_limits = false;        ///< output limits softened by one slack ε ≥ 0
  double soft_linear_penalty = 1e5;       ///< ρ in ρ·ε (exact penalty)
  double soft_quadratic_penalty = 1;      ///< ½σ ε² (keeps the Hessian positive definite)
  Vector noise_filter_time_constant;      ///< τf per output [s] (0: no filter)
  Vector disturbance_time_constant;       ///< τd per output [s] (0: step disturbance)
  std::vector<bool> integrating_outputs;  ///< per output: extrapolate the step response linearly beyond N
  bool preview = true;                    ///< use r(k+j) for prediction step j; otherwise r(k) over the horizon
  Vector initial_input;                   ///< u(−1), nu (default 0)
  Vector initial_output;                  ///< ŷ(0|−1) for every prediction element, ny (default 0)
  qp::QpSettings qp;
  QpFallback fallback = QpFallback::kHold;
  /// Fold the settled horizon (DmcDesign::settled): the same QP solution with fewer rows and cost
  /// columns when P reaches beyond N + the last move. false: every prediction step its own row
  /// and column (the textbook formulation; kept as the reference of the tests and benchmarks).
  bool fold_settled_horizon = true;
  /// The steady-state target layer (control/steady_state_target.hpp; off by default) with
  /// y_∞ = Y_{N−1} (+ z/(1 − α) with the disturbance-lag tail), S = S_N, the limits of the last
  /// move and of the last prediction step; every output must be stable (not integrating).
  TargetSettings target;
};

/// Scalar control horizon M → blocks [1, …, 1, P−M+1] (free moves at the first M samples).
std::vector<int> BlocksFromControlHorizon(int control_horizon, int prediction_horizon);

/// Estimator gains K_1 … K_N for one output (docs/algorithms.md, DMC, the prediction state and estimator):
///   f_a = 1 − e^{−Δt/τf}, α = e^{−Δt/τd}, f_b = α f_a² / (1 + α − α f_a), K_j = f_a + f_b Σ_{l=0}^{j−2} α^l.
/// τf = 0 → f_a = 1; τd = 0 → α = 0. K_j multiplies element j−1 of Y, i.e. ŷ(k+j−1|k).
Vector DmcEstimatorGains(double sample_period, double noise_filter_tc, double disturbance_tc, int model_horizon);

/// The settled horizon of one output (docs/algorithms.md, DMC, "The settled horizon"). From the
/// prediction step J = `from` on (J ≥ N + the last move time, and past the last listed row of the
/// output's weight and limits) every move has reached the end of the step response, so for j ≥ J
///   stable output:       the row S_u(j) is S_u(J) and the weight and limits are constant;
///                        Y_f(j) is constant (held), or monotone in j with the disturbance-lag tail;
///   integrating output:  S_u(j) and Y_f(j) are affine in j (without the tail).
/// Hence ŷ(j) = Y_f(j) + S_u(j)ΔU is constant, monotone or affine in j, and the limits at the steps
/// J+1 … P−1 are implied by those at J and P (at J alone when constant): the QP keeps one row (or
/// two). The cost Σ_{j≥J} w² (S_u(j)ΔU − E_j)² enters f through G = S_uᵀΓ² only, whose columns are
/// constant (or affine) in j there: f's part is g_J Σ_j E_j (+ Δg Σ_j (j−J)E_j), so one (two)
/// folded columns replace P − J + 1. `from` = P + 1: not folded (P too short, or an integrating
/// output with the tail, whose prediction is neither affine nor monotone in j).
struct DmcSettledFold {
  int from = 0;            ///< J (1-based prediction step), P + 1 when not folded
  bool affine = false;     ///< integrating output: two cost columns (Σ E_j and Σ (j−J) E_j)
  bool keep_last = false;  ///< the limit rows at J and at P (affine or monotone), else at J only
};

/// Everything that depends only on the design, computed once.
struct DmcDesign {
  int ny = 0, nu = 0, nd = 0, N = 0, P = 0, nb = 0, nv = 0;
  std::vector<int> move_times;         ///< nb sample offsets at which a move may occur
  Matrix S;                            ///< (N+1)·ny × nu: S_0 … S_N (S_0 = D, unused in the prediction)
  Matrix Sd;                           ///< N·ny × nd: S^d_0 … S^d_{N−1}
  Matrix Su;                           ///< P·ny × nu·nb dynamic matrix
  Matrix H;                            ///< nv × nv
  Matrix G;                            ///< nu·nb × P·ny: S_uᵀΓ²
  Matrix K_unconstrained;              ///< nu × P·ny: first nu rows of H⁻¹G (unconstrained gain)
  Matrix K_free;                       ///< nu × N·ny: K_unconstrained·T with Y_f = T·Y
  Matrix K_free_t, K_unconstrained_t;  ///< transposes, for contiguous row dots in Step()
  Matrix K_reference_now;              ///< nu × ny: Σ_j of K_unconstrained's blocks (preview off)
  Matrix estimator_gain;               ///< N × ny
  Vector estimator_gain_flat;          ///< N·ny, time-major like Y
  /// The disturbance-lag tail (docs/algorithms.md, DMC): per output, the gain g and the decay α of
  /// the state z that carries the correction beyond the model horizon — z += g e at each
  /// correction, the last element of Y gets + z at each shift, then z ← α z. Stable output:
  /// g = K_{N+1} − K_N = f_b α^{N−1}; integrating output (last element extrapolated):
  /// g = K_{N+1} − 2K_N + K_{N−1} = f_b α^{N−2}(α − 1). Zero without a disturbance lag (τd = 0).
  Vector tail_gain, tail_decay;  ///< ny each
  bool has_tail = false;         ///< some tail_gain ≠ 0
  Matrix T_tail;                 ///< P·ny × ny: Y_f += T_tail z (prediction steps j ≥ N)
  Matrix K_tail;                 ///< nu × ny: K_unconstrained T_tail (Δu_0 −= K_tail z)
  Matrix S_step;                 ///< N·ny × nu: S_1 … S_N (the prediction update)
  /// The folded settled horizon (DmcSettledFold), ny entries (empty when no output is folded).
  std::vector<DmcSettledFold> settled;
  bool folded() const { return !settled.empty(); }  ///< some output folded: the QP's f uses G_folded
  std::vector<int> cost_elements;                   ///< the prediction elements (j−1)·ny + o whose G columns stay
  Matrix G_folded;  ///< nu·nb × (|cost_elements| + folded columns): G's kept columns, then per folded output g_J (, Δg)
  Vector settled_ramp;  ///< P: 0, 1, 2, … (the weights j − J of the affine fold's moment)
  bool has_constraints = false;
  bool hessian_regularised = false;
  double hessian_condition = 0;  ///< σ_max/σ_min of the move Hessian
};

/// The design of the controller below (everything but the QP's constraint rows), from the model and
/// the settings as DmcController takes them (per-output defaults filled the same way). Throws
/// InvalidArgument for inconsistent settings, as the controller's constructor.
DmcDesign DesignDmc(const DmcModel& model, const DmcSettings& settings);

class DmcController final : public Controller {
 public:
  DmcController(DmcModel model, DmcSettings settings);
  ~DmcController() override;

  double sample_period() const override { return settings_.sample_period; }
  Index num_inputs() const override { return design_.nu; }
  Index num_outputs() const override { return design_.ny; }
  int preview_length() const override { return design_.P; }
  const Vector& Step(const Eigen::Ref<const Vector>& measurement, const Eigen::Ref<const Matrix>& reference_preview,
                     const Eigen::Ref<const Vector>& measured_disturbance) override;
  const StepInfo& last_step() const override { return info_; }
  /// ŷ(k|k−1) (ny): Y_0 after the measured feed-forward and before the correction of the last Step.
  const Vector* model_prediction() const override { return &yhat_; }
  /// The steady-state target for r(t_k) (settings().target.enabled), else nullptr.
  const Vector* setpoint_target() const override { return settings_.target.enabled ? &target_now_ : nullptr; }
  /// The unconstrained control law as a discrete LTI system (Controller::Linearize), state
  /// ξ = [Y (N·ny, time-major as prediction()); z (ny, only with design().has_tail); u_prev (nu)],
  /// for a constant reference r (with or without preview: K_ref = design().K_reference_now):
  ///   Y' = Y + G_e (y − Y_0)          G_e: N·ny × ny, row j·ny+o = K_j of output o times e_oᵀ
  ///   z' = z + G_z (y − Y_0)          G_z = diag(tail_gain)
  ///   Δu = K_ref r − K_free Y'        (step 4 without constraints)
  ///   u = u_prev + Δu,  Y⁺ = T_sh Y' + L z' + S_step Δu,  z⁺ = diag(α) z',  u_prev⁺ = u
  /// with T_sh the shift (last element held, or extrapolated for integrating outputs) and L the
  /// ny columns that add z' to the last element of each output. Measured
  /// disturbances are fed forward outside this loop and do not appear. Valid whenever the QP's
  /// constraints are inactive (then Step() computes exactly this u).
  std::optional<LinearControllerModel> Linearize() const override;

  const DmcDesign& design() const { return design_; }
  const DmcSettings& settings() const { return settings_; }
  /// The prediction state Y(k) after the last update (ny·N, time-major).
  const Vector& prediction() const { return Y_; }
  /// The QP's constraint rows (input rows, then output-limit rows; 0 without constraints).
  Index num_qp_rows() const;

 private:
  void SolveConstrained();

  DmcSettings settings_;
  DmcDesign design_;
  // The QP (constrained_step.hpp): rows [u rows (n_u_rows_); y rows], the y rows shifted by Y_f.
  std::unique_ptr<ConstrainedStep> qp_;
  int n_u_rows_ = 0;
  std::vector<int> y_row_index_;  ///< per y row: prediction element (j−1)·ny + o
  // Per-step storage (allocation-free Step()).
  Vector Y_, Yf_, E_, E_folded_, f_, du_, u_, u_prev_, d_prev_, shift_tmp_, e_;
  Vector tail_;  ///< z (ny): the disturbance-lag tail beyond the model horizon
  Vector yhat_;  ///< ŷ(k|k−1) (ny), model_prediction()
  StepInfo info_;
  // The target layer (TargetSettings).
  std::unique_ptr<SteadyStateTarget> target_;
  Vector target_yinf_;  ///< ny: y_∞
  Matrix target_R_;     ///< ny × (P+1): the targets of the preview columns
  Vector target_now_;   ///< ny: the target of column 0 (setpoint_target())
};

}  // namespace uavmpc::control
