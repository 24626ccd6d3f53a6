#include "control/dmc/dmc_controller.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "control/conditioning.hpp"
#include "control/constrained_step.hpp"
#include "core/constants.hpp"
#include "core/error.hpp"
#include "models/discretize.hpp"
#include "models/transfer_matrix.hpp"

namespace uavmpc::control {
namespace {

/// Row r of a horizon-varying matrix: the last row repeats.
double RowValue(const Matrix& m, int row, int col) {
  const int r = std::min<int>(row, static_cast<int>(m.rows()) - 1);
  return m(r, col);
}

void CheckHorizonMatrix(const Matrix& m, Index cols, const char* name) {
  UAVMPC_DEMAND(m.rows() >= 1 && m.cols() == cols, std::string(name) + " must have at least one row and " +
                                                       std::to_string(cols) + " columns, got " +
                                                       std::to_string(m.rows()) + "x" + std::to_string(m.cols()));
}
}  // namespace

std::vector<int> BlocksFromControlHorizon(int control_horizon, int prediction_horizon) {
  UAVMPC_DEMAND(control_horizon >= 1, "the control horizon must be >= 1");
  UAVMPC_DEMAND(control_horizon <= prediction_horizon, "the control horizon must not exceed the prediction horizon");
  std::vector<int> blocks(static_cast<std::size_t>(control_horizon), 1);
  blocks.back() = prediction_horizon - control_horizon + 1;
  return blocks;
}

Vector DmcEstimatorGains(double dt, double tau_f, double tau_d, int N) {
  UAVMPC_DEMAND(tau_f >= 0.0 && tau_d >= 0.0, "filter time constants must be >= 0");
  const double fa = tau_f > 0.0 ? 1.0 - std::exp(-dt / tau_f) : 1.0;
  const double alpha = tau_d > 0.0 ? std::exp(-dt / tau_d) : 0.0;
  const double fb = alpha * fa * fa / (1.0 + alpha - alpha * fa);
  Vector K(N);
  double geometric = 0.0;  // Σ_{l=0}^{j−2} α^l
  double power = 1.0;
  for (int j = 1; j <= N; ++j) {
    K(j - 1) = fa + fb * geometric;
    geometric += power;
    power *= alpha;
  }
  return K;
}

namespace {
/// Checks the settings against the model's sizes (ny outputs, nu inputs) and fills the defaults of
/// the per-output vectors and the initial input and output.
void CompleteSettings(DmcSettings& s, int ny, int nu) {
  const int N = s.model_horizon, P = s.prediction_horizon;
  UAVMPC_DEMAND(ny >= 1 && nu >= 1, "the model needs at least one input and one output");
  UAVMPC_DEMAND(std::isfinite(s.sample_period) && s.sample_period > 0.0, "the sample period must be > 0");
  UAVMPC_DEMAND(N >= 1, "the model horizon must be >= 1");
  UAVMPC_DEMAND(P >= 1, "the prediction horizon must be >= 1");
  UAVMPC_DEMAND(!s.move_blocks.empty(), "at least one move block is needed");
  CheckHorizonMatrix(s.output_weight, ny, "output_weight");
  CheckHorizonMatrix(s.move_weight, nu, "move_weight");
  CheckHorizonMatrix(s.u_min, nu, "u_min");
  CheckHorizonMatrix(s.u_max, nu, "u_max");
  CheckHorizonMatrix(s.du_max, nu, "du_max");
  CheckHorizonMatrix(s.y_min, ny, "y_min");
  CheckHorizonMatrix(s.y_max, ny, "y_max");
  UAVMPC_DEMAND((s.output_weight.array() >= 0).all(), "output weights must be >= 0");
  UAVMPC_DEMAND((s.move_weight.array() >= 0).all(), "move weights must be >= 0");
  UAVMPC_DEMAND((s.du_max.array() >= 0).all(), "move limits must be >= 0");
  // Horizon lists may differ in length (the last row repeats): compared row by row as used.
  auto ordered = [](const Matrix& lo, const Matrix& hi) {
    for (int r = 0; r < static_cast<int>(std::max(lo.rows(), hi.rows())); ++r)
      for (int c = 0; c < static_cast<int>(lo.cols()); ++c)
        if (RowValue(lo, r, c) > RowValue(hi, r, c)) return false;
    return true;
  };
  UAVMPC_DEMAND(ordered(s.u_min, s.u_max), "u_min must not exceed u_max");
  UAVMPC_DEMAND(ordered(s.y_min, s.y_max), "y_min must not exceed y_max");
  if (s.noise_filter_time_constant.size() == 0) s.noise_filter_time_constant = Vector::Zero(ny);
  if (s.disturbance_time_constant.size() == 0) s.disturbance_time_constant = Vector::Zero(ny);
  if (s.integrating_outputs.empty()) s.integrating_outputs.assign(static_cast<std::size_t>(ny), false);
  if (s.initial_input.size() == 0) s.initial_input = Vector::Zero(nu);
  if (s.initial_output.size() == 0) s.initial_output = Vector::Zero(ny);
  UAVMPC_DEMAND(s.noise_filter_time_constant.size() == ny && s.disturbance_time_constant.size() == ny &&
                    static_cast<int>(s.integrating_outputs.size()) == ny && s.initial_output.size() == ny,
                "per-output settings must have one entry per output");
  UAVMPC_DEMAND(s.initial_input.size() == nu, "initial_input must have one entry per input");
  for (int o = 0; o < ny; ++o)
    UAVMPC_DEMAND(!s.integrating_outputs[static_cast<std::size_t>(o)] || N >= 2,
                  "an integrating output needs a model horizon >= 2");
}
}  // namespace

Index DmcModel::num_commands() const { return models::NumCommands(input_sources, plant.num_inputs()); }

DmcDesign DesignDmc(const DmcModel& model, const DmcSettings& settings) {
  DmcSettings s = settings;
  DmcDesign d;
  d.ny = static_cast<int>(model.plant.num_outputs());
  d.nu = static_cast<int>(model.num_commands());
  UAVMPC_DEMAND(
      model.input_sources.empty() || static_cast<Index>(model.input_sources.size()) == model.plant.num_inputs(),
      "input_sources must have one entry per input of the plant model");
  d.nd = static_cast<int>(model.measured.size());
  d.N = s.model_horizon;
  d.P = s.prediction_horizon;
  const int ny = d.ny, nu = d.nu, N = d.N, P = d.P;
  CompleteSettings(s, ny, nu);

  // Move times from the blocks (extended or truncated to P).
  int t = 0;
  for (std::size_t b = 0; b < s.move_blocks.size() && t < P; ++b) {
    UAVMPC_DEMAND(s.move_blocks[b] >= 1, "move blocks must be >= 1 sample long");
    d.move_times.push_back(t);
    t += s.move_blocks[b];
  }
  d.nb = static_cast<int>(d.move_times.size());
  const int nmove = nu * d.nb;

  // Step-response coefficients S_0 … S_N (S_0 = D), and the measured-disturbance ones; each channel's
  // column added into its command's.
  {
    const auto coeffs = models::StepResponseCoefficients(model.plant, s.sample_period, N, model.input_delays);
    d.S = Matrix::Zero((N + 1) * ny, nu);
    for (Index c = 0; c < model.plant.num_inputs(); ++c) {
      const Index j = models::CommandOf(model.input_sources, c);
      UAVMPC_DEMAND(j >= 0 && j < nu, "an input source is out of range");
      d.S.block(0, j, ny, 1) += model.plant.D().col(c);
      for (int k = 1; k <= N; ++k) d.S.block(k * ny, j, ny, 1) += coeffs[static_cast<std::size_t>(k - 1)].col(c);
    }
  }
  d.Sd = Matrix::Zero(N * ny, d.nd);
  for (int m = 0; m < d.nd; ++m) {
    const auto& md = model.measured[static_cast<std::size_t>(m)];
    UAVMPC_DEMAND(md.num_outputs() == ny && md.num_inputs() == 1,
                  "each measured-disturbance model must map one input to every output");
    d.Sd.block(0, m, ny, 1) = md.D();
    if (N >= 2) {
      const auto coeffs = models::StepResponseCoefficients(md, s.sample_period, N - 1);
      for (int k = 1; k < N; ++k) d.Sd.block(k * ny, m, ny, 1) = coeffs[static_cast<std::size_t>(k - 1)];
    }
  }
  // S_m for any m ≥ 1 (held or extrapolated beyond N).
  auto coefficient = [&](int m, int o, int i) {
    if (m <= 0) return 0.0;
    if (m <= N) return d.S(m * ny + o, i);
    const double last = d.S(N * ny + o, i);
    if (!s.integrating_outputs[static_cast<std::size_t>(o)]) return last;
    const double prev = d.S((N - 1) * ny + o, i);
    return last + (m - N) * (last - prev);
  };

  // Dynamic matrix S_u (P·ny × nu·nb).
  d.Su = Matrix::Zero(P * ny, nmove);
  for (int j = 1; j <= P; ++j)
    for (int o = 0; o < ny; ++o)
      for (int b = 0; b < d.nb; ++b)
        for (int i = 0; i < nu; ++i)
          d.Su((j - 1) * ny + o, b * nu + i) = coefficient(j - d.move_times[static_cast<std::size_t>(b)], o, i);

  // Cost: H = S_uᵀΓ²S_u + Λ², G = S_uᵀΓ².
  Vector wy(P * ny), wu(nmove);
  for (int j = 1; j <= P; ++j)
    for (int o = 0; o < ny; ++o) wy((j - 1) * ny + o) = std::pow(RowValue(s.output_weight, j - 1, o), 2);
  for (int b = 0; b < d.nb; ++b)
    for (int i = 0; i < nu; ++i) wu(b * nu + i) = std::pow(RowValue(s.move_weight, b, i), 2);
  d.G = d.Su.transpose() * wy.asDiagonal();
  Matrix Hmove = d.G * d.Su;
  Hmove.diagonal() += wu;
  {
    const SymmetricSpectrum sv = SymmetricSingularValues(Hmove);  // Hmove is symmetric (semi-definite)
    const double smax = sv.sigma_max, smin = sv.sigma_min;
    d.hessian_condition = sv.condition();
    // A zero move weight (legacy uwt = 0) leaves H = S_uᵀΓ²S_u: accepted while it is numerically
    // positive definite, before the legacy regularisation below could hide a singular one.
    if ((wu.array() == 0).any()) DemandDefiniteWithZeroMoveWeight(d.hessian_condition, "the move Hessian");
    if (smin < 1e-6) {  // as the legacy cmpc: tiny regularisation of a near-singular Hessian
      Hmove.diagonal().array() += std::max(smax, 1.0) * 1e-8;
      d.hessian_regularised = true;
    }
  }
  d.K_unconstrained = Hmove.llt().solve(d.G).topRows(nu);
  // The tail: the gains continue beyond K_N (one more element of the same sequence); the state z
  // adds the difference the held (or extrapolated) last element misses at every shift.
  d.tail_gain = Vector::Zero(ny);
  d.tail_decay = Vector::Zero(ny);
  for (int o = 0; o < ny; ++o) {
    const double tau_d = s.disturbance_time_constant(o);
    if (!(tau_d > 0.0)) continue;
    const Vector K = DmcEstimatorGains(s.sample_period, s.noise_filter_time_constant(o), tau_d, N + 1);
    const bool integrating = s.integrating_outputs[static_cast<std::size_t>(o)];
    d.tail_gain(o) = integrating ? K(N) - 2.0 * K(N - 1) + K(N - 2) : K(N) - K(N - 1);
    d.tail_decay(o) = std::exp(-s.sample_period / tau_d);
    if (d.tail_gain(o) != 0.0) d.has_tail = true;
  }
  // Beyond the model horizon the free response also carries the tail: Y_f += T_z z, column o the
  // last element's growth from z_o = 1 through the shifts (held, or extrapolated, plus z α^i).
  d.T_tail = Matrix::Zero(P * ny, ny);
  if (d.has_tail)
    for (int o = 0; o < ny; ++o) {
      const bool integrating = s.integrating_outputs[static_cast<std::size_t>(o)];
      double last = 0.0, prev = 0.0, z = 1.0;
      for (int j = N; j <= P; ++j) {
        const double next = last + (integrating ? last - prev : 0.0) + z;
        prev = last;
        last = next;
        z *= d.tail_decay(o);
        d.T_tail((j - 1) * ny + o, o) = last;
      }
    }
  d.K_tail = d.K_unconstrained * d.T_tail;
  // The free response is linear in Y: Y_f = T Y (held or extrapolated beyond N − 1), so the
  // unconstrained move is Δu_0 = K (R − T Y) = K R − K_Y Y, with K_Y = K T computed once.
  {
    Matrix Tmap = Matrix::Zero(P * ny, N * ny);
    for (int j = 1; j <= P; ++j)
      for (int o = 0; o < ny; ++o) {
        const int row = (j - 1) * ny + o;
        if (j <= N - 1) {
          Tmap(row, j * ny + o) = 1.0;
        } else if (s.integrating_outputs[static_cast<std::size_t>(o)]) {
          Tmap(row, (N - 1) * ny + o) = 1.0 + (j - N + 1);
          Tmap(row, (N - 2) * ny + o) = -(j - N + 1);
        } else {
          Tmap(row, (N - 1) * ny + o) = 1.0;
        }
      }
    d.K_free = d.K_unconstrained * Tmap;
    d.K_free_t = d.K_free.transpose();
    d.K_unconstrained_t = d.K_unconstrained.transpose();
    d.K_reference_now = Matrix::Zero(nu, ny);
    for (int j = 1; j <= P; ++j) d.K_reference_now += d.K_unconstrained.middleCols((j - 1) * ny, ny);
  }

  d.estimator_gain.resize(N, ny);
  for (int o = 0; o < ny; ++o)
    d.estimator_gain.col(o) =
        DmcEstimatorGains(s.sample_period, s.noise_filter_time_constant(o), s.disturbance_time_constant(o), N);
  d.estimator_gain_flat = Eigen::Map<const Vector>(Matrix(d.estimator_gain.transpose()).data(), N * ny);
  d.S_step = d.S.bottomRows(N * ny);

  // The settled horizon (DmcSettledFold): per output, the step J from which S_u's row, the weight
  // and the limits stop changing; folded when at least two steps lie beyond it.
  if (s.fold_settled_horizon) {
    d.settled.assign(static_cast<std::size_t>(ny), DmcSettledFold{P + 1, false, false});
    bool any = false;
    const int moves_settle = N + d.move_times.back();  // j − t_b ≥ N for every move b
    for (int o = 0; o < ny; ++o) {
      const bool integrating = s.integrating_outputs[static_cast<std::size_t>(o)];
      const bool tail = d.tail_gain(o) != 0.0;
      if (integrating && tail) continue;  // neither affine nor monotone in j
      const int J = std::max({moves_settle, static_cast<int>(s.output_weight.rows()), static_cast<int>(s.y_min.rows()),
                              static_cast<int>(s.y_max.rows())});
      if (J >= P) continue;
      d.settled[static_cast<std::size_t>(o)] = DmcSettledFold{J, integrating, integrating || tail};
      any = true;
    }
    if (!any) d.settled.clear();
  }
  if (d.folded()) {
    for (int j = 1; j <= P; ++j)
      for (int o = 0; o < ny; ++o)
        if (j < d.settled[static_cast<std::size_t>(o)].from) d.cost_elements.push_back((j - 1) * ny + o);
    Index extra = 0;
    for (const auto& f : d.settled) extra += f.from > P ? 0 : (f.affine ? 2 : 1);
    d.G_folded.resize(nmove, static_cast<Index>(d.cost_elements.size()) + extra);
    Index c = 0;
    for (const int e : d.cost_elements) d.G_folded.col(c++) = d.G.col(e);
    for (int o = 0; o < ny; ++o) {
      const auto& f = d.settled[static_cast<std::size_t>(o)];
      if (f.from > P) continue;
      const int eJ = (f.from - 1) * ny + o;
      d.G_folded.col(c++) = d.G.col(eJ);                                   // g_J
      if (f.affine) d.G_folded.col(c++) = d.G.col(eJ + ny) - d.G.col(eJ);  // Δg = g_{J+1} − g_J
    }
    d.settled_ramp = Vector::LinSpaced(P, 0.0, P - 1.0);
  }

  // Constraints.
  const bool soft = s.soft_output_limits;
  bool any_u = false, any_du = false, any_y = false;
  for (int b = 0; b < d.nb; ++b)
    for (int i = 0; i < nu; ++i) {
      if (std::isfinite(RowValue(s.u_min, b, i)) || std::isfinite(RowValue(s.u_max, b, i))) any_u = true;
      if (std::isfinite(RowValue(s.du_max, b, i))) any_du = true;
    }
  for (int j = 1; j <= P; ++j)
    for (int o = 0; o < ny; ++o)
      if (std::isfinite(RowValue(s.y_min, j - 1, o)) || std::isfinite(RowValue(s.y_max, j - 1, o))) any_y = true;
  d.has_constraints = any_u || any_du || any_y;
  const bool use_slack = soft && any_y;
  d.nv = nmove + (use_slack ? 1 : 0);
  if (d.has_constraints) {  // the QP's Hessian: [H_move 0; 0 σ] (σ: soft limits)
    d.H = Matrix::Zero(d.nv, d.nv);
    d.H.topLeftCorner(nmove, nmove) = Hmove;
    if (use_slack) d.H(nmove, nmove) = s.soft_quadratic_penalty;
  }
  return d;
}

DmcController::DmcController(DmcModel model, DmcSettings settings) : settings_(std::move(settings)) {
  auto& s = settings_;
  CompleteSettings(s, static_cast<int>(model.plant.num_outputs()), static_cast<int>(model.num_commands()));
  design_ = DesignDmc(model, s);
  const auto& d = design_;
  const int ny = d.ny, nu = d.nu, N = d.N, P = d.P;
  const int nmove = nu * d.nb;
  const bool use_slack = d.nv > nmove;

  Y_ = Vector::Zero(N * ny);
  for (int k = 0; k < N; ++k) Y_.segment(k * ny, ny) = s.initial_output;
  Yf_ = Vector::Zero(P * ny);
  E_ = Vector::Zero(P * ny);
  E_folded_ = Vector::Zero(d.G_folded.cols());
  du_ = Vector::Zero(nu);
  u_prev_ = s.initial_input;
  u_ = u_prev_;
  d_prev_ = Vector::Zero(d.nd);
  shift_tmp_ = Vector::Zero(ny);
  e_ = Vector::Zero(ny);
  tail_ = Vector::Zero(ny);
  yhat_ = Y_.head(ny);

  if (s.target.enabled) {  // the steady-state target layer (control/steady_state_target.hpp)
    for (int o = 0; o < ny; ++o)
      UAVMPC_DEMAND(!s.integrating_outputs[static_cast<std::size_t>(o)],
                    "the steady-state target needs every output stable (an integrating output has no steady state)");
    Vector u_lo(nu), u_hi(nu), y_lo(ny), y_hi(ny);
    for (int i = 0; i < nu; ++i) {  // the limits of the last move and prediction step: the steady state's
      u_lo(i) = RowValue(s.u_min, d.nb - 1, i);
      u_hi(i) = RowValue(s.u_max, d.nb - 1, i);
    }
    for (int o = 0; o < ny; ++o) {
      y_lo(o) = RowValue(s.y_min, P - 1, o);
      y_hi(o) = RowValue(s.y_max, P - 1, o);
    }
    target_ =
        std::make_unique<SteadyStateTarget>(d.S.bottomRows(ny), s.target.output_weight, u_lo, u_hi, y_lo, y_hi, s.qp);
    target_yinf_ = Vector::Zero(ny);
    target_R_ = Matrix::Zero(ny, P + 1);
    target_now_ = Vector::Zero(ny);
  }

  if (!d.has_constraints) return;

  // Bounds on the moves; rows [u rows; y rows] (u: u_min ≤ u(k−1) + Σ_{bb≤b} Δu_bb ≤ u_max,
  // y: y_min ≤ Y_f + S_u ΔU (± ε) ≤ y_max).
  Vector lb(d.nv), ub(d.nv);
  for (int b = 0; b < d.nb; ++b)
    for (int i = 0; i < nu; ++i) {
      const double m = RowValue(s.du_max, b, i);
      lb(b * nu + i) = -m;
      ub(b * nu + i) = m;
    }
  if (use_slack) {
    lb(nmove) = 0.0;
    ub(nmove) = kInf;
  }
  std::vector<RowVector> rows;
  std::vector<double> lo, hi;
  std::vector<int> row_input;
  for (int b = 0; b < d.nb; ++b)
    for (int i = 0; i < nu; ++i) {
      const double l = RowValue(s.u_min, b, i), h = RowValue(s.u_max, b, i);
      if (!std::isfinite(l) && !std::isfinite(h)) continue;
      RowVector r = RowVector::Zero(d.nv);
      for (int bb = 0; bb <= b; ++bb) r(bb * nu + i) = 1.0;
      rows.push_back(r);
      lo.push_back(l);
      hi.push_back(h);
      row_input.push_back(i);
    }
  n_u_rows_ = static_cast<int>(rows.size());
  for (int j = 1; j <= P; ++j)
    for (int o = 0; o < ny; ++o) {
      if (d.folded()) {  // the settled horizon: the rows at J (and P) imply those between
        const auto& f = d.settled[static_cast<std::size_t>(o)];
        if (j > f.from && !(j == P && f.keep_last)) continue;
      }
      const int e = (j - 1) * ny + o;
      const double l = RowValue(s.y_min, j - 1, o), h = RowValue(s.y_max, j - 1, o);
      RowVector r = RowVector::Zero(d.nv);
      r.head(nmove) = d.Su.row(e);
      auto add = [&](double row_lo, double row_hi) {
        rows.push_back(r);
        lo.push_back(row_lo);
        hi.push_back(row_hi);
        row_input.push_back(-1);
        y_row_index_.push_back(e);
      };
      if (!use_slack) {
        if (std::isfinite(l) || std::isfinite(h)) add(l, h);
        continue;
      }
      if (std::isfinite(l)) {  // Y_f + S_u ΔU + ε ≥ y_min
        r(nmove) = 1.0;
        add(l, kInf);
      }
      if (std::isfinite(h)) {  // Y_f + S_u ΔU − ε ≤ y_max
        r(nmove) = -1.0;
        add(-kInf, h);
      }
    }
  Matrix A(static_cast<Index>(rows.size()), d.nv);
  for (std::size_t r = 0; r < rows.size(); ++r) A.row(static_cast<Index>(r)) = rows[r];
  FallbackPolicy fallback;
  fallback.mode = s.fallback;
  fallback.move_min.resize(nu);
  fallback.move_max.resize(nu);
  fallback.u_min.resize(nu);
  fallback.u_max.resize(nu);
  for (int i = 0; i < nu; ++i) {
    fallback.move_min(i) = -RowValue(s.du_max, 0, i);
    fallback.move_max(i) = RowValue(s.du_max, 0, i);
    fallback.u_min(i) = RowValue(s.u_min, 0, i);
    fallback.u_max(i) = RowValue(s.u_max, 0, i);
  }
  fallback.keep_warm_start_after_hold = true;
  f_ = Vector::Zero(d.nv);
  if (use_slack) f_(nmove) = s.soft_linear_penalty;
  qp_ = std::make_unique<ConstrainedStep>(
      d.H, A, lb, ub,
      ShiftedRows(Eigen::Map<const Vector>(lo.data(), static_cast<Index>(lo.size())),
                  Eigen::Map<const Vector>(hi.data(), static_cast<Index>(hi.size())), std::move(row_input)),
      use_slack ? nmove : -1, std::move(fallback), s.qp);
}

DmcController::~DmcController() = default;

Index DmcController::num_qp_rows() const { return qp_ ? qp_->rows().size() : 0; }

std::optional<LinearControllerModel> DmcController::Linearize() const {
  // With the target layer the law below holds when the target is r itself: r reachable (rank
  // W S_N = ny) and no limit active. Otherwise y_s depends on the prediction: no linear model.
  if (target_ && !target_->reaches_every_output()) return std::nullopt;
  const auto& d = design_;
  const Index ny = d.ny, nu = d.nu, N = d.N, nY = N * ny;
  // Estimator gains as a matrix G_e (nY × ny) and M = I − G_e E_0 (Y' = M Y + G_e y).
  Matrix Ge = Matrix::Zero(nY, ny);
  for (Index j = 0; j < N; ++j)
    for (Index o = 0; o < ny; ++o) Ge(j * ny + o, o) = d.estimator_gain(j, o);
  Matrix M = Matrix::Identity(nY, nY);
  M.leftCols(ny) -= Ge;
  // Shift T_sh: Y⁺_j = Y'_{j+1} (j < N−1); Y⁺_{N−1} = Y'_{N−1} (+ Y'_{N−1} − Y'_{N−2} if integrating).
  Matrix Tsh = Matrix::Zero(nY, nY);
  for (Index j = 0; j + 1 < N; ++j) Tsh.block(j * ny, (j + 1) * ny, ny, ny).setIdentity();
  for (Index o = 0; o < ny; ++o) {
    const Index last = (N - 1) * ny + o;
    if (settings_.integrating_outputs[static_cast<std::size_t>(o)]) {
      Tsh(last, last) = 2.0;
      Tsh(last, (N - 2) * ny + o) = -1.0;
    } else {
      Tsh(last, last) = 1.0;
    }
  }
  const Matrix KM = d.K_free * M;   // nu × nY
  const Matrix KG = d.K_free * Ge;  // nu × ny
  // The tail z (ny states, with design().has_tail): z' = z + G_z (y − Y_0), Δu −= K_tail z',
  // the last element of each output + z' at the shift, z⁺ = diag(α) z'.
  const Index nz = d.has_tail ? ny : 0;
  const Matrix Gz = d.tail_gain.asDiagonal();
  const Matrix Da = d.tail_decay.asDiagonal();
  Matrix L = Matrix::Zero(nY, ny);  // adds z' to the last element of each output
  for (Index o = 0; o < ny; ++o) L((N - 1) * ny + o, o) = 1.0;
  Matrix GzE0 = Matrix::Zero(ny, nY);  // G_z Y_0
  GzE0.leftCols(ny) = Gz;
  // Δu = K_ref r − KY Y − Kz z − Ky y
  const Matrix KY = nz ? Matrix(KM - d.K_tail * GzE0) : KM;
  const Matrix Ky = nz ? Matrix(KG + d.K_tail * Gz) : KG;
  const Matrix& Kz = d.K_tail;
  LinearControllerModel lin;
  lin.sample_period = settings_.sample_period;
  const Index n = nY + nz + nu;
  lin.A = Matrix::Zero(n, n);
  lin.By = Matrix::Zero(n, ny);
  lin.Br = Matrix::Zero(n, ny);
  lin.C = Matrix::Zero(nu, n);
  // Y⁺ = T_sh Y' + L z' + S Δu
  lin.A.topLeftCorner(nY, nY) = Tsh * M - d.S_step * KY;
  lin.By.topRows(nY) = Tsh * Ge - d.S_step * Ky;
  lin.Br.topRows(nY) = d.S_step * d.K_reference_now;
  if (nz) {
    lin.A.topLeftCorner(nY, nY) -= L * GzE0;
    lin.A.block(0, nY, nY, nz) = L - d.S_step * Kz;
    lin.By.topRows(nY) += L * Gz;
    // z⁺ = diag(α)(z − G_z Y_0 + G_z y)
    lin.A.block(nY, 0, nz, nY) = -Da * GzE0;
    lin.A.block(nY, nY, nz, nz) = Da;
    lin.By.middleRows(nY, nz) = Da * Gz;
    lin.A.block(nY + nz, nY, nu, nz) = -Kz;
    lin.C.middleCols(nY, nz) = -Kz;
  }
  // u_prev⁺ = u = u_prev + Δu
  lin.A.block(nY + nz, 0, nu, nY) = -KY;
  lin.A.bottomRightCorner(nu, nu).setIdentity();
  lin.By.bottomRows(nu) = -Ky;
  lin.Br.bottomRows(nu) = d.K_reference_now;
  lin.C.leftCols(nY) = -KY;
  lin.C.rightCols(nu).setIdentity();
  lin.Dy = -Ky;
  lin.Dr = d.K_reference_now;
  return lin;
}

const Vector& DmcController::Step(const Eigen::Ref<const Vector>& y, const Eigen::Ref<const Matrix>& reference,
                                  const Eigen::Ref<const Vector>& measured_disturbance) {
  const auto& d = design_;
  const int ny = d.ny, N = d.N, P = d.P;
  // 1. Measured disturbances: feed the change forward, Y_j += S^d_j Δd.
  if (d.nd > 0) {
    for (int m = 0; m < d.nd; ++m) {
      const double dd = measured_disturbance(m) - d_prev_(m);
      if (dd != 0.0) Y_.noalias() += d.Sd.col(m) * dd;
    }
    d_prev_ = measured_disturbance;
  }
  // 2. DMC correction: e = y(k) − ŷ(k|k), Y_j += K_j e (gains stored time-major like Y).
  yhat_ = Y_.head(ny);  // the model's estimate of y(k) before the correction
  if (ny == 1) {
    const double e = y(0) - Y_(0);
    if (e != 0.0) Y_.noalias() += d.estimator_gain_flat * e;
    e_(0) = e;
  } else {
    for (int o = 0; o < ny; ++o) e_(o) = y(o) - Y_(o);
    Y_.array() += d.estimator_gain_flat.array() * e_.replicate(N, 1).array();
  }
  if (d.has_tail) tail_.array() += d.tail_gain.array() * e_.array();  // the correction beyond K_N
  // The target layer (control/steady_state_target.hpp): the dynamic layer below tracks y_s, not r.
  if (target_) {  // y_∞: settled N samples after the last move, plus what the tail still adds (z/(1 − α))
    for (int o = 0; o < ny; ++o) {
      target_yinf_(o) = Y_((N - 1) * ny + o);
      if (d.has_tail) target_yinf_(o) += tail_(o) / (1.0 - d.tail_decay(o));
    }
    target_->SolveColumns(target_yinf_, u_prev_, reference, settings_.preview ? P + 1 : 1, target_R_);
    target_now_ = target_R_.col(0);
  }
  const Eigen::Ref<const Matrix> r = target_ ? Eigen::Ref<const Matrix>(target_R_) : reference;
  info_ = StepInfo{};
  if (!d.has_constraints) {
    // 3–4 unconstrained: Δu_0 = K R − K_Y Y (the free response folded into K_Y at design time).
    // Row dots on the transposed gains (contiguous columns) beat a general GEMV at these sizes.
    const bool contiguous = r.outerStride() == ny;
    if (settings_.preview && !contiguous)
      for (int j = 1; j <= P; ++j) E_.segment((j - 1) * ny, ny) = r.col(j);
    for (int i = 0; i < d.nu; ++i) {
      double v;
      if (!settings_.preview)
        v = d.K_reference_now.row(i).dot(r.col(0));
      else if (contiguous)
        v = d.K_unconstrained_t.col(i).dot(Eigen::Map<const Vector>(r.data() + ny, P * ny));
      else
        v = d.K_unconstrained_t.col(i).dot(E_);
      du_(i) = v - d.K_free_t.col(i).dot(Y_);
      if (d.has_tail) du_(i) -= d.K_tail.row(i).dot(tail_);
    }
  } else {
    // 3. Free response over the prediction horizon, and the error E = R − Y_f.
    const int held = std::min(P, N - 1);  // prediction steps read directly from Y
    Yf_.head(held * ny) = Y_.segment(ny, held * ny);
    if (P > held)
      for (int o = 0; o < ny; ++o) {  // beyond N − 1: the last element held, or extrapolated
        const double last = Y_((N - 1) * ny + o);
        Eigen::Map<Vector, 0, Eigen::InnerStride<>> beyond(Yf_.data() + held * ny + o, P - held,
                                                           Eigen::InnerStride<>(ny));
        if (!settings_.integrating_outputs[static_cast<std::size_t>(o)]) {
          beyond.setConstant(last);
        } else {
          const double slope = last - Y_((N - 2) * ny + o);
          for (int j = held + 1; j <= P; ++j) beyond(j - held - 1) = last + (j - N + 1) * slope;
        }
      }
    if (d.has_tail && P >= N) Yf_.tail((P - N + 1) * ny).noalias() += d.T_tail.bottomRows((P - N + 1) * ny) * tail_;
    if (settings_.preview && r.outerStride() == ny) {
      E_ = Eigen::Map<const Vector>(r.data() + ny, P * ny) - Yf_;
    } else {
      for (int j = 1; j <= P; ++j)
        for (int o = 0; o < ny; ++o) E_((j - 1) * ny + o) = r(o, settings_.preview ? j : 0) - Yf_((j - 1) * ny + o);
    }
    // 4. The QP.
    SolveConstrained();
  }
  // 5. Apply and update the prediction: Y⁺_j = Y_{j+1} + S_{j+1} Δu_0 (last element held/extrapolated).
  u_ = u_prev_ + du_;
  for (int o = 0; o < ny; ++o) {
    double last = Y_((N - 1) * ny + o);
    if (settings_.integrating_outputs[static_cast<std::size_t>(o)]) last += last - Y_((N - 2) * ny + o);
    shift_tmp_(o) = last + tail_(o);
  }
  if (d.has_tail) tail_.array() *= d.tail_decay.array();
  double* Y = Y_.data();
  const int shifted = (N - 1) * ny;
  if (d.nu == 1) {  // shift and update in one pass (the SISO case of the paper)
    const double* S = d.S_step.data();
    const double du0 = du_(0);
    for (int i = 0; i < shifted; ++i) Y[i] = Y[i + ny] + S[i] * du0;
    for (int o = 0; o < ny; ++o) Y[shifted + o] = shift_tmp_(o) + S[shifted + o] * du0;
  } else {
    std::copy(Y + ny, Y + N * ny, Y);
    Y_.segment(shifted, ny) = shift_tmp_;
    for (int i = 0; i < d.nu; ++i)
      if (du_(i) != 0.0) Y_.noalias() += d.S_step.col(i) * du_(i);
  }
  u_prev_ = u_;
  return u_;
}

void DmcController::SolveConstrained() {
  const auto& d = design_;
  const int nu = d.nu;
  const int nmove = nu * d.nb;
  if (!d.folded()) {
    f_.head(nmove).noalias() = -d.G * E_;
  } else {  // f = −G E with the settled steps folded (DmcSettledFold): Σ_{j≥J} E_j (, Σ (j−J) E_j)
    const int ny = d.ny, P = d.P;
    Index c = 0;
    for (const int e : d.cost_elements) E_folded_(c++) = E_(e);
    for (int o = 0; o < ny; ++o) {
      const auto& fold = d.settled[static_cast<std::size_t>(o)];
      if (fold.from > P) continue;
      const int count = P - fold.from + 1;
      const Eigen::Map<const Vector, 0, Eigen::InnerStride<>> settled(E_.data() + (fold.from - 1) * ny + o, count,
                                                                      Eigen::InnerStride<>(ny));
      E_folded_(c++) = settled.sum();
      if (fold.affine) E_folded_(c++) = settled.dot(d.settled_ramp.head(count));  // Σ (j − J) E_j
    }
    f_.head(nmove).noalias() = -d.G_folded * E_folded_;
  }
  Vector& shift = qp_->rows().shift();  // the y rows: Y_f (the u rows' u(k−1) is set by Solve)
  for (std::size_t r = 0; r < y_row_index_.size(); ++r) shift(n_u_rows_ + static_cast<Index>(r)) = Yf_(y_row_index_[r]);
  if (qp_->Solve(f_, u_prev_, info_)) {
    du_ = qp_->solution().head(nu);
    return;
  }
  if (settings_.fallback == QpFallback::kClip) du_.noalias() = d.K_unconstrained * E_;  // clipped next
  qp_->ApplyFallback(u_prev_, du_);
}

}  // namespace uavmpc::control
