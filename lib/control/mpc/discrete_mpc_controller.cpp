#include "control/mpc/discrete_mpc_controller.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include <fmt/format.h>

#include "core/constants.hpp"
#include "core/error.hpp"

namespace uavmpc::control {
namespace {
Vector OrInf(const Vector& v, Index n, double inf) { return v.size() ? v : Vector::Constant(n, inf); }
bool Finite(double v) { return std::isfinite(v); }
}  // namespace

DiscreteMpcController::DiscreteMpcController(const models::ContinuousLti& plant, DiscreteMpcSettings settings)
    : settings_(std::move(settings)), plant_(plant) {
  auto& s = settings_;
  UAVMPC_DEMAND(std::isfinite(s.sample_period) && s.sample_period > 0, "the sample period must be > 0");
  zoh_ = models::DiscretizeZoh(plant, s.sample_period);
  design_ = mpc::DesignMpc(zoh_, s.design);
  const auto& d = design_;
  const auto& mdl = d.model;
  const int nu = mdl.nu, ny = mdl.ny, n = mdl.n(), nm = mdl.nm, nz = d.nz, Np = d.Np;
  s.du_max = OrInf(s.du_max, nu, kInf);
  s.u_min = OrInf(s.u_min, nu, -kInf);
  s.u_max = OrInf(s.u_max, nu, kInf);
  s.y_min = OrInf(s.y_min, ny, -kInf);
  s.y_max = OrInf(s.y_max, ny, kInf);
  UAVMPC_DEMAND(s.du_max.size() == nu && s.u_min.size() == nu && s.u_max.size() == nu,
                "input limits need one entry per input");
  UAVMPC_DEMAND(s.y_min.size() == ny && s.y_max.size() == ny, "output limits need one entry per output");
  UAVMPC_DEMAND((s.du_max.array() > 0).all(), "move limits must be > 0");
  UAVMPC_DEMAND((s.u_min.array() <= s.u_max.array()).all() && (s.y_min.array() <= s.y_max.array()).all(),
                "every min must not exceed its max");
  UAVMPC_DEMAND(s.constraint_horizon >= 0 && s.constraint_horizon <= Np,
                "the constraint horizon must lie in [0, Np] (0: Np)");
  if (s.initial_input.size() == 0) s.initial_input = Vector::Zero(nu);
  UAVMPC_DEMAND(s.initial_input.size() == nu, "initial_input needs one entry per input");
  Phi_inv_ = zoh_.Phi.inverse();
  if (s.target.enabled) {  // the steady-state target layer (control/steady_state_target.hpp)
    const double radius = zoh_.Phi.eigenvalues().cwiseAbs().maxCoeff();
    UAVMPC_DEMAND(radius < 1.0 - 1e-9, fmt::format("the steady-state target needs a stable model (the discrete model's "
                                                   "spectral radius is {:.6g}, an integrator has no steady state)",
                                                   radius));
    const Eigen::PartialPivLU<Matrix> lu(Matrix::Identity(nm, nm) - zoh_.Phi);
    const Matrix gain = zoh_.C * lu.solve(zoh_.Gamma);  // C_m (I − Φ)⁻¹ Γ
    target_free_ = zoh_.C * lu.solve(zoh_.Phi);         // C_m (I − Φ)⁻¹ Φ = C_m Φ (I − Φ)⁻¹
    target_ =
        std::make_unique<SteadyStateTarget>(gain, s.target.output_weight, s.u_min, s.u_max, s.y_min, s.y_max, s.qp);
    target_yinf_ = Vector::Zero(ny);
    target_now_ = Vector::Zero(ny);
    target_R_ = Matrix::Zero(ny, Np + 1);
  }

  const int Ncon = s.constraint_horizon > 0 ? s.constraint_horizon : Np;
  // Samples j < Nmove that carry Δu and u rows: Laguerre every j < N_con; classical/blocked only the
  // move samples s_b < N_con (T_j = 0 elsewhere), with move_of[j] = b (−1: no move at j).
  std::vector<int> move_of(static_cast<std::size_t>(Np), d.laguerre ? 0 : -1);
  if (!d.laguerre)
    for (int b = 0; b < d.Nc; ++b) move_of[static_cast<std::size_t>(d.move_samples[static_cast<std::size_t>(b)])] = b;
  const int Nmove = d.laguerre ? Ncon : std::min(Ncon, d.move_samples.back() + 1);
  bool any_du = false, any_u = false, any_y = false;
  for (int i = 0; i < nu; ++i) {
    any_du = any_du || Finite(s.du_max(i));
    any_u = any_u || Finite(s.u_min(i)) || Finite(s.u_max(i));
  }
  for (int o = 0; o < ny; ++o) any_y = any_y || Finite(s.y_min(o)) || Finite(s.y_max(o));
  has_constraints_ = any_du || any_u || any_y;
  use_slack_ = s.soft_output_limits && any_y;
  nv_ = nz + (use_slack_ ? 1 : 0);

  // Rows: [Δu rows (Laguerre)] [u rows] [y rows], bounds fixed except for the shifts (Δu of the
  // classical/blocked moves are simple bounds on z).
  std::vector<RowVector> rows;
  std::vector<double> lo, hi;
  std::vector<int> row_input;  // the input of each u row, −1 for the others
  std::vector<RowVector> yfree;
  Vector lb = Vector::Constant(nv_, -kInf), ub = Vector::Constant(nv_, kInf);
  auto add = [&](const RowVector& r, double l, double h, int input = -1) {
    RowVector full = RowVector::Zero(nv_);
    full.head(nz) = r.head(nz);
    if (r.size() > nz && nv_ > nz) full(nz) = r(nz);  // the slack column (y rows, soft limits only)
    rows.push_back(full);
    lo.push_back(l);
    hi.push_back(h);
    row_input.push_back(input);
  };
  double aj = 1.0;  // α^j
  for (int j = 0; j < Nmove; ++j, aj *= d.alpha)
    for (int i = 0; i < nu; ++i) {
      const int b = move_of[static_cast<std::size_t>(j)];
      if (!Finite(s.du_max(i)) || b < 0) continue;
      if (!d.laguerre) {  // Δu(k+s_b) = α^{s_b} z_b: a simple bound
        lb(b * nu + i) = -s.du_max(i) / aj;
        ub(b * nu + i) = s.du_max(i) / aj;
      } else {
        add(aj * d.T.row(j * nu + i), -s.du_max(i), s.du_max(i));
      }
    }
  {
    std::vector<RowVector> cum(static_cast<std::size_t>(nu), RowVector::Zero(nz));
    aj = 1.0;
    for (int j = 0; j < Nmove; ++j, aj *= d.alpha)
      for (int i = 0; i < nu; ++i) {
        if (move_of[static_cast<std::size_t>(j)] < 0) continue;  // u(k+j) = u(k+s_b): the row at s_b covers it
        cum[static_cast<std::size_t>(i)] += aj * d.T.row(j * nu + i);
        if (!Finite(s.u_min(i)) && !Finite(s.u_max(i))) continue;
        add(cum[static_cast<std::size_t>(i)], s.u_min(i), s.u_max(i), i);
      }
  }
  aj = 1.0;
  for (int j = 1; j <= Ncon && any_y; ++j) {
    aj *= d.alpha;
    const Matrix& Sj = d.S[static_cast<std::size_t>(j - 1)];
    for (int o = 0; o < ny; ++o) {
      const double l = s.y_min(o), h = s.y_max(o);
      if (!Finite(l) && !Finite(h)) continue;
      RowVector r = RowVector::Zero(nz + 1);
      r.head(nz) = aj * Sj.row(nm + o);
      const RowVector free = d.CA[static_cast<std::size_t>(j - 1)].row(o);
      if (!use_slack_) {
        add(r, l, h);
        yfree.push_back(free);
        continue;
      }
      if (Finite(l)) {  // y + ε ≥ y_min
        r(nz) = 1.0;
        add(r, l, kInf);
        yfree.push_back(free);
      }
      if (Finite(h)) {  // y − ε ≤ y_max
        r(nz) = -1.0;
        add(r, -kInf, h);
        yfree.push_back(free);
      }
    }
  }
  if (use_slack_) lb(nz) = 0.0;
  M_.resize(static_cast<Index>(rows.size()), nv_);
  for (std::size_t r = 0; r < rows.size(); ++r) M_.row(static_cast<Index>(r)) = rows[r];
  Yfree_.resize(static_cast<Index>(yfree.size()), n);
  for (std::size_t r = 0; r < yfree.size(); ++r) Yfree_.row(static_cast<Index>(r)) = yfree[r];
  yshift_ = Vector::Zero(Yfree_.rows());
  f_ = Vector::Zero(nv_);
  if (use_slack_) f_(nz) = s.soft_linear_penalty;
  if (has_constraints_) {
    Matrix H = Matrix::Zero(nv_, nv_);
    H.topLeftCorner(nz, nz) = d.H;
    if (use_slack_) H(nz, nz) = s.soft_quadratic_penalty;
    FallbackPolicy fallback;
    fallback.mode = s.fallback;
    fallback.move_min = -s.du_max;
    fallback.move_max = s.du_max;
    fallback.u_min = s.u_min;
    fallback.u_max = s.u_max;
    qp_ = std::make_unique<ConstrainedStep>(
        H, M_, lb, ub,
        ShiftedRows(Eigen::Map<const Vector>(lo.data(), static_cast<Index>(lo.size())),
                    Eigen::Map<const Vector>(hi.data(), static_cast<Index>(hi.size())), std::move(row_input)),
        use_slack_ ? nz : -1, std::move(fallback), s.qp);
  }
  Kxr_.resize(nu, n + ny);
  Kxr_ << -d.K_x, d.K_r0;
  Gxr_.resize(nz, n + ny);
  Gxr_ << d.Gx, -d.Gr0;
  xr_ = Vector::Zero(n + ny);
  xm_ = Vector::Zero(nm);
  xm_prev_ = Vector::Zero(nm);
  scratch_ = Vector::Zero(nm);
  x_ = Vector::Zero(n);
  R_ = Vector::Zero(Np * ny);
  du_ = Vector::Zero(nu);
  u_prev_ = s.initial_input;
  u_ = u_prev_;
  z_ = Vector::Zero(nz);
}

DiscreteMpcController::~DiscreteMpcController() = default;

int DiscreteMpcController::PrepareReconfiguration(const Vector& input_gains) {
  UAVMPC_DEMAND(input_gains.size() == design_.model.nu, "one effectiveness per input is needed");
  UAVMPC_DEMAND((input_gains.array() >= 0).all() && (input_gains.array() <= 1).all(),
                "an input effectiveness must lie in [0, 1]");
  Matrix B = plant_.B(), D = plant_.D();
  for (Index c = 0; c < input_gains.size(); ++c) {
    B.col(c) *= input_gains(c);
    D.col(c) *= input_gains(c);
  }
  variants_.push_back(
      std::make_unique<DiscreteMpcController>(models::ContinuousLti(plant_.A(), B, plant_.C(), D), settings_));
  return static_cast<int>(variants_.size()) - 1;
}

void DiscreteMpcController::Reconfigure(int index) {
  UAVMPC_DEMAND(index >= 0 && index < static_cast<int>(variants_.size()), "no such reconfiguration");
  DiscreteMpcController& next = *variants_[static_cast<std::size_t>(index)];
  const DiscreteMpcController& now = *active_;
  next.xm_ = now.xm_;
  next.xm_prev_ = now.xm_prev_;
  next.u_prev_ = now.u_prev_;
  next.u_ = now.u_;
  next.first_ = now.first_;
  active_ = &next;
}

const Vector& DiscreteMpcController::Step(const Eigen::Ref<const Vector>& y, const Eigen::Ref<const Matrix>& reference,
                                          const Eigen::Ref<const Vector>& measured_disturbance) {
  if (active_ != this) return active_->Step(y, reference, measured_disturbance);
  const auto& d = design_;
  const int nm = d.model.nm, ny = d.model.ny, Np = d.Np;
  if (first_) {  // x_m(−1) = Φ⁻¹ (x_m(0) − Γ u(−1))
    scratch_ = xm_;
    scratch_.noalias() -= zoh_.Gamma * u_prev_;
    xm_prev_.noalias() = Phi_inv_ * scratch_;
    first_ = false;
  }
  // 1. Augmented state [Δx_m; y] (Wang §1.2), followed by the reference: xr = [x; r].
  const int n = nm + ny;
  x_.head(nm) = xm_ - xm_prev_;
  x_.tail(ny) = y;  // the measured output (= C_m x_m without output disturbances or noise)
  xr_.head(n) = x_;
  // The target layer: the free response summed to infinity, y_∞ = y + C_m Φ (I − Φ)⁻¹ Δx_m, and
  // the closest reachable steady state for each distinct preview column, tracked instead of r.
  if (target_) {
    target_yinf_ = y;
    target_yinf_.noalias() += target_free_ * x_.head(nm);
    target_->SolveColumns(target_yinf_, u_prev_, reference, settings_.preview ? Np + 1 : 1, target_R_);
    target_now_ = target_R_.col(0);
  }
  const Eigen::Ref<const Matrix> r = target_ ? Eigen::Ref<const Matrix>(target_R_) : reference;
  // 2. Reference over the horizon: a preview that is constant (the usual case) takes the folded
  // gains K_r0, G_r0 (exactly K_r R = K_r0 r); otherwise R = [r(k+1); …; r(k+Np)].
  bool constant = true;
  if (settings_.preview) {
    for (int j = 2; j <= Np && constant; ++j) constant = r.col(j) == r.col(1);
    xr_.tail(ny) = r.col(1);
    if (!constant)
      for (int j = 1; j <= Np; ++j) R_.segment((j - 1) * ny, ny) = r.col(j);
  } else {
    xr_.tail(ny) = r.col(0);
  }
  constant_reference_ = constant;
  info_ = StepInfo{};
  if (!has_constraints_) {  // Δu(k) = K_r R − K_x x (Wang §1.4, receding-horizon law)
    if (constant) {
      du_.noalias() = Kxr_ * xr_;
    } else {
      du_.noalias() = d.K_r * R_;
      du_.noalias() -= d.K_x * x_;
    }
  } else {
    SolveConstrained();
  }
  u_ = u_prev_ + du_;
  u_prev_ = u_;
  xm_prev_ = xm_;
  return u_;
}

void DiscreteMpcController::SolveConstrained() {
  const auto& d = design_;
  const int nz = d.nz;
  if (constant_reference_) {
    f_.head(nz).noalias() = Gxr_ * xr_;
  } else {
    f_.head(nz).noalias() = d.Gx * x_;
    f_.head(nz).noalias() -= d.Gr * R_;
  }
  const Index n_y = Yfree_.rows();  // the y rows (last): shifted by C A^j x (u rows: by u(k−1), in Solve)
  if (n_y > 0) {
    yshift_.noalias() = Yfree_ * x_;
    qp_->rows().shift().tail(n_y) = yshift_;
  }
  if (qp_->Solve(f_, u_prev_, info_)) {
    z_ = qp_->solution().head(nz);
    du_.noalias() = d.T.topRows(d.model.nu) * z_;
    return;
  }
  if (settings_.fallback == QpFallback::kClip) {  // the unconstrained move, clipped next
    if (constant_reference_) {
      du_.noalias() = Kxr_ * xr_;
    } else {
      du_.noalias() = d.K_r * R_;
      du_.noalias() -= d.K_x * x_;
    }
  }
  qp_->ApplyFallback(u_prev_, du_);
}

std::optional<LinearControllerModel> DiscreteMpcController::Linearize() const {
  // With the target layer the law below holds when the target is r itself (r reachable, no limit
  // active); a target that depends on the state (rank W S < ny) has no linear model here.
  if (target_ && !target_->reaches_every_output()) return std::nullopt;
  const auto& d = design_;
  const int nm = d.model.nm, nu = d.model.nu, ny = d.model.ny;
  const Matrix Kdx = d.K_x.leftCols(nm);
  const Matrix Ky = d.K_x.rightCols(ny);
  const Matrix Dy = -Kdx - Ky * zoh_.C;  // nu×nm
  LinearControllerModel lc;
  lc.sample_period = settings_.sample_period;
  lc.feeds_back_state = true;
  const int nxi = nm + nu;
  lc.A = Matrix::Zero(nxi, nxi);
  lc.A.bottomLeftCorner(nu, nm) = Kdx;
  lc.A.bottomRightCorner(nu, nu).setIdentity();
  lc.By = Matrix::Zero(nxi, nm);
  lc.By.topRows(nm).setIdentity();
  lc.By.bottomRows(nu) = Dy;
  lc.Br = Matrix::Zero(nxi, ny);
  lc.Br.bottomRows(nu) = d.K_r0;
  lc.C = Matrix::Zero(nu, nxi);
  lc.C.leftCols(nm) = Kdx;
  lc.C.rightCols(nu).setIdentity();
  lc.Dy = Dy;
  lc.Dr = d.K_r0;
  return lc;
}

}  // namespace uavmpc::control
