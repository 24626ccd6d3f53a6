#pragma once
/// MPC path follower with keep-out constraints (issue 11, items 3a and 4; docs/path-mpc.md).
///
/// Model (continuous, linearised about steady flight along a segment of curvature κ̄, no wind):
/// the lateral model ẋ_l = A_l x_l + B_l u (nl states, nu inputs: e.g. eq. 48, x_l = [v, p, r, φ],
/// u = [δa, δr], or a roll model) extended by the path-relative (Frenet) errors of
/// guidance/kinematics.hpp, x_m = [x_l; e_y; e_ψ] (nm = nl + 2):
///   ė_y = V sin e_ψ                       ≈ V e_ψ
///   ė_ψ = (g/V) tan φ − V κ/(1 − κ e_y)    ≈ −κ̄² V e_y + b (φ − φ_ff(κ)),   b = g / (V cos² φ̄)
/// with φ̄ = φ_ff(κ̄) = atan(V² κ̄ / g) (guidance::LinearisePathError about guidance::SteadyPathFlight)
/// and the previewed curvature κ(k+j) entering as the bank feed-forward w = φ_ff(κ(k+j)), a measured
/// disturbance: (g/V)(tan φ − tan φ_ff) ≈ b (φ − φ_ff) about φ̄. The model depends on |κ̄| only:
/// one design per distinct |κ| of the path's segments (straight legs, each arc radius), all made at
/// construction; each step uses the design of the active segment.
///
/// Wang's augmented (velocity-form) model of each design (Wang 2009 §1.2, mpc::DesignMpc), ZOH at Δt:
///   x(k) = [Δx_m(k); y(k)] (n = nm + ny),  x(k+1) = A x(k) + B Δu(k) + E Δw(k),  y = [e_y; e_ψ; (v)]
/// (y: ny = 2, or 3 with a sideslip state; references 0). E = [Γ_w; C Γ_w] is the augmented ZOH
/// column of w, Δw(k+i) = w(k+i) − w(k+i−1) from the path preview.
/// Prediction (Wang §1.3 with the affine disturbance term):
///   x(k+j) = A^j x(k) + S_j^u z + Ψ_j ΔW,  Ψ_j = [A^{j−1}E … E 0 … 0]  (n × Np),  ΔW = [Δw(k) … Δw(k+Np−1)]
/// so the QP's linear term is f = G_x x + G_w ΔW (G_w = Σ_j α^{−j} S_jᵀ Q̃ Ψ_j, nz × Np, designed
/// once) and every constraint row's bound is shifted by its own free + disturbance response.
///
/// Decision vector [z (nz); ε_x⁺, ε_x⁻ (state limits); ε_r⁺, ε_r⁻ per keep-out region r] (nv).
/// QP (one per design; H and the constraint matrix are fixed, only f and the row bounds change):
///   min ½ zᵀ H z + fᵀ z + Σ ρ ε + ½ σ ε²
///   s.t. Δu limits (simple bounds on the blocked moves: |Δu| ≤ rate·Δt),
///        u limits at every move sample,
///        |φ(k+j)|, |p(k+j)| within their limits ± ε_x at the state-constraint samples (soft),
///        keep-out: e_y(k+j) + ε_r⁺ − ε_r⁻ ≥ lo_rj (pass right) or ≤ hi_rj (pass left) at the
///        keep-out samples (soft, exact ℓ1 penalty across regions),  ε ≥ 0.
/// Keep-out rows: the supporting half-plane {p : nᵀp ≥ b} of region r at the linearisation point
/// p̄_j (the previous step's predicted position at the same time, on the pass side) with the
/// predicted position p_j = P(s_j) + e_y(k+j) n_R(s_j) (along-track s_j = s_k + ṡ_k jΔt frozen):
///   e_y(k+j) (nᵀn_R) ≥ b − nᵀP(s_j)   (a bound on e_y, lower for pass right, upper for pass left).
/// Pass side (deterministic): static regions guidance::PassSideFor(path, region) at construction;
/// intruders guidance::PassSideForOffset of the intruder's offset from the path one zone-crossing
/// time after its predicted closest approach to the aircraft's nominal motion along the path,
/// latched while that conflict lasts (head-on → right, crossing → behind it).
///
/// State layout given through ObservePlantState (the mission builder provides it):
///   [x_l (nl, the lateral model's states); north [m]; east [m]; ψ [rad]]   (nl + 3).
/// The measurement and the reference preview of Step() are not used (num_outputs() is whatever the
/// simulator's plant outputs are, settings.num_outputs); the path is the reference. The controller's
/// clock is t_k = start_time + kΔt (k = 0 at the first Step), used for the intruder predictions.
/// Step() is allocation-free.
#include <memory>
#include <vector>

#include "control/controller.hpp"
#include "control/mpc/discrete_mpc_design.hpp"
#include "guidance/keep_out.hpp"
#include "guidance/path.hpp"
#include "models/continuous_lti.hpp"
#include "qp/dual_active_set.hpp"

namespace uavmpc::control {

struct PathMpcSettings {
  double sample_period = 0.02;  ///< Δt [s]
  double airspeed = 19.0;       ///< V [m/s]
  double gravity = guidance::kStandardGravity;
  int bank_state = -1;       ///< index of φ [rad] in x_l (required)
  int roll_rate_state = -1;  ///< index of p [rad/s] in x_l (−1: none; then no roll-rate limit)
  int sideslip_state = -1;   ///< index of v or β in x_l (−1: none): a third output, reference 0
  /// Horizon and move parameterisation (classical control_horizon or move_blocks; Laguerre is not
  /// supported here). Q and move_weight are filled by the controller when left empty: Q = Cᵀ diag(q) C
  /// with q = (cross_track_weight, heading_weight[, sideslip_weight]), move_weight = input_move_weight.
  mpc::DesignSettings design;
  double cross_track_weight = 1.0;  ///< q_ey [1/m²]
  double heading_weight = 30.0;     ///< q_eψ [1/rad²]
  double sideslip_weight = 10.0;    ///< q_v
  Vector input_move_weight;         ///< r_i per input (empty: 1)
  Vector u_min, u_max;              ///< surface limits (nu; empty: none) [rad]
  Vector rate_max;                  ///< surface rate limits [unit/s] (nu; empty: none)
  double max_bank = 0.0;            ///< |φ| ≤ φ_max [rad] (0: none)
  double max_roll_rate = 0.0;       ///< |p| ≤ p_max [rad/s] (0: none)
  std::vector<int>
      state_samples;  ///< horizon samples j ∈ [1, Np] of the φ, p rows (empty: 1…5, every 5th to 50, then every 10th)
  std::vector<int> keep_out_samples;  ///< horizon samples of the keep-out rows (empty: every 10th from 5)
  double state_penalty = 1e6, state_quadratic_penalty = 1.0;        ///< ρ_x, σ_x
  double keep_out_penalty = 1e5, keep_out_quadratic_penalty = 1.0;  ///< ρ_r, σ_r
  double min_normal = 0.1;  ///< rows with σ nᵀn_R < this are dropped (half-plane nearly along the path)
  std::vector<guidance::KeepOutRegion> regions;  ///< static keep-out regions (with their margins)
  std::vector<guidance::Intruder> intruders;     ///< predicted from their tracks
  double intruder_margin = 0.0;                  ///< added to each intruder's zone radius [m]
  qp::QpSettings qp;
  Vector initial_input;  ///< u(−1) (nu; empty: 0)
  double start_time = 0.0;
  int num_outputs = 1;  ///< the simulator's measurement size (unused by the controller)
};

class PathMpcController final : public Controller {
 public:
  /// lateral: the lateral model (nl states, nu inputs; only A and B are used). Throws
  /// InvalidArgument for bad settings.
  PathMpcController(const models::ContinuousLti& lateral, guidance::Path path, PathMpcSettings settings,
                    guidance::TrackerOptions tracker = {});
  ~PathMpcController() override;

  double sample_period() const override { return settings_.sample_period; }
  Index num_inputs() const override { return nu_; }
  Index num_outputs() const override { return settings_.num_outputs; }
  int preview_length() const override { return 0; }
  const Vector& Step(const Eigen::Ref<const Vector>& measurement, const Eigen::Ref<const Matrix>& reference_preview,
                     const Eigen::Ref<const Vector>& measured_disturbance) override;
  const StepInfo& last_step() const override { return info_; }
  bool wants_plant_state() const override { return true; }
  void ObservePlantState(const Eigen::Ref<const Vector>& state) override;

  // ---- inspection (tests, traces, plots) ----
  int num_designs() const { return static_cast<int>(modes_.size()); }
  int active_design() const { return mode_; }
  double design_curvature(int design) const;  ///< |κ̄| of a design [1/m]
  const mpc::Design& design(int design) const;
  int num_variables() const { return nv_; }
  int num_constraint_rows() const;
  const guidance::TrackPoint& track() const { return tracker_.last(); }
  double cross_track() const { return xm_(nl_); }        ///< e_y at the last Step [m]
  double heading_error() const { return xm_(nl_ + 1); }  ///< e_ψ at the last Step [rad]
  /// Pass side of region r (static regions first, then intruders; an unlatched intruder: right).
  guidance::PassSide pass_side(int region) const { return side_[static_cast<std::size_t>(region)]; }
  /// Predicted positions (north, east) at the keep-out samples after the last Step (2 × |J|).
  const Eigen::Matrix2Xd& predicted_positions() const { return predicted_; }
  const std::vector<int>& keep_out_samples() const { return ko_samples_; }
  double keep_out_slack() const { return ko_slack_; }  ///< Σ_r (ε_r⁺ + ε_r⁻) of the last solve
  double state_slack() const { return x_slack_; }

 private:
  struct Mode;
  void BuildMode(Mode& mode, double curvature);
  void Preview(double s0, double ds);
  void KeepOutBounds(const Mode& mode, Index first_row);
  guidance::PassSide IntruderSide(int intruder, double t);

  PathMpcSettings settings_;
  models::ContinuousLti lateral_;
  guidance::PathTracker tracker_;
  int nl_ = 0, nu_ = 0, nm_ = 0, ny_ = 0, n_ = 0, nz_ = 0, Np_ = 0, nv_ = 0;
  int n_regions_ = 0;  // static + intruders
  std::vector<int> x_samples_, ko_samples_, x_states_;
  std::vector<double> x_lo_, x_hi_;
  std::vector<std::unique_ptr<Mode>> modes_;
  int mode_ = 0;
  std::vector<guidance::PassSide> side_;
  std::vector<char> latched_;
  std::vector<double> extent_;  // static regions: centre-to-boundary bound (+ margin)
  guidance::KeepOutRegion zone_ = guidance::KeepOutRegion::Disc(guidance::Vec2::Zero(), 1.0);  // scratch
  // Per-step storage.
  Vector state_, xm_, xm_prev_, x_, f_, lbA_, ubA_, du_, u_, u_prev_, z_, dw_, ey_prev_, shift_;
  std::vector<int> dw_index_;
  int dw_count_ = 0;
  Eigen::Matrix2Xd path_points_, path_normals_, predicted_;
  Vector pos_prev_;
  double psi_prev_ = 0.0, w_prev_ = 0.0, w_prev_next_ = 0.0;
  int segment_prev_ = -1;
  long k_ = 0;
  bool first_ = true, have_state_ = false;
  double ko_slack_ = 0.0, x_slack_ = 0.0;
  StepInfo info_;
};

}  // namespace uavmpc::control
