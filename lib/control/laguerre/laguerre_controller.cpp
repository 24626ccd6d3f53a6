#include "control/laguerre/laguerre_controller.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/constants.hpp"
#include "core/error.hpp"
#include "core/linalg.hpp"
#include "estimation/riccati.hpp"

namespace uavmpc::control {
namespace {
bool Finite(double v) { return std::isfinite(v); }
Vector OrInf(const Vector& v, Index n, double inf) { return v.size() ? v : Vector::Constant(n, inf); }
}  // namespace

const char* ToString(LaguerreSolver solver) { return solver == LaguerreSolver::kHildreth ? "hildreth" : "active_set"; }

LaguerreController::LaguerreController(const models::ContinuousLti& plant, LaguerreSettings settings)
    : settings_(std::move(settings)), plant_(plant) {
  auto& s = settings_;
  UAVMPC_DEMAND(std::isfinite(s.sample_period) && s.sample_period > 0, "the sample period must be > 0");
  const auto model = laguerre::Augment(plant);
  design_ = laguerre::DesignLaguerre(model, s.design);
  const int m = model.m, q = model.q, n = model.n(), ne = design_.n_eta;
  const double dt = s.sample_period;
  s.du_min = OrInf(s.du_min, m, -kInf);
  s.du_max = OrInf(s.du_max, m, kInf);
  s.u_min = OrInf(s.u_min, m, -kInf);
  s.u_max = OrInf(s.u_max, m, kInf);
  s.y_min = OrInf(s.y_min, q, -kInf);
  s.y_max = OrInf(s.y_max, q, kInf);
  UAVMPC_DEMAND(s.du_min.size() == m && s.du_max.size() == m && s.u_min.size() == m && s.u_max.size() == m,
                "input limits need one entry per input");
  UAVMPC_DEMAND(s.y_min.size() == q && s.y_max.size() == q, "output limits need one entry per output");
  UAVMPC_DEMAND((s.du_min.array() <= s.du_max.array()).all() && (s.u_min.array() <= s.u_max.array()).all() &&
                    (s.y_min.array() <= s.y_max.array()).all(),
                "every min must not exceed its max");
  if (s.initial_input.size() == 0) s.initial_input = Vector::Zero(m);
  UAVMPC_DEMAND(s.initial_input.size() == m, "initial_input needs one entry per input");

  // Observer (paper eq. 47 corrected, eq. 20): K_ob from the dual CARE.
  if (s.observer) {
    UAVMPC_DEMAND(s.process_noise.rows() == n && s.process_noise.cols() == n,
                  "the process-noise intensity W must be n×n (n = plant states + outputs)");
    UAVMPC_DEMAND(s.measurement_noise.rows() == q && s.measurement_noise.cols() == q,
                  "the measurement-noise intensity V must be q×q");
    K_ob_ = estimation::KalmanBucyGain(model.A, model.C, s.process_noise, s.measurement_noise).K;
    const Matrix Ao = model.A - K_ob_ * model.C;
    if (s.discretisation == ObserverDiscretisation::kEuler) {
      Phi_ob_ = Matrix::Identity(n, n) + dt * Ao;
      Gamma_u_ob_ = dt * model.B;
      Gamma_y_ob_ = dt * K_ob_;
    } else {
      Matrix Mx = Matrix::Zero(n + m + q, n + m + q);
      Mx.topLeftCorner(n, n) = Ao * dt;
      Mx.block(0, n, n, m) = model.B * dt;
      Mx.block(0, n + m, n, q) = K_ob_ * dt;
      const Matrix E = linalg::Expm(Mx);
      Phi_ob_ = E.topLeftCorner(n, n);
      Gamma_u_ob_ = E.block(0, n, n, m);
      Gamma_y_ob_ = E.block(0, n + m, n, q);
    }
  }

  // Constraints at the lead times.
  const double alpha = design_.alpha;
  bool any_y = false;
  for (int o = 0; o < q; ++o) any_y = any_y || Finite(s.y_min(o)) || Finite(s.y_max(o));
  use_slack_ = s.soft_output_limits && any_y && s.solver == LaguerreSolver::kActiveSet;
  const int nv = ne + (use_slack_ ? 1 : 0);
  std::vector<RowVector> rows;
  std::vector<double> lo, hi;
  auto add = [&](RowVector r, double l, double h, int kind, int index, int tau) {
    rows.push_back(std::move(r));
    lo.push_back(l);
    hi.push_back(h);
    row_kind_.push_back(kind);
    row_index_.push_back(index);
    row_tau_.push_back(tau);
  };
  for (std::size_t j = 0; j < s.lead_times.size(); ++j) {
    const double tau = s.lead_times[j];
    UAVMPC_DEMAND(tau >= 0 && tau <= s.design.horizon, "lead times must lie in [0, Tp]");
    const double w = std::exp(alpha * tau);
    for (int k = 0; k < m; ++k) {
      const auto& b = design_.basis[static_cast<std::size_t>(k)];
      const int off = design_.offsets[static_cast<std::size_t>(k)];
      if (Finite(s.du_min(k)) || Finite(s.du_max(k))) {
        RowVector r = RowVector::Zero(nv);
        r.segment(off, b.terms) = w * laguerre::BasisAt(b, tau).transpose();
        add(r, s.du_min(k), s.du_max(k), 0, k, static_cast<int>(j));
      }
      if (Finite(s.u_min(k)) || Finite(s.u_max(k))) {
        RowVector r = RowVector::Zero(nv);
        r.segment(off, b.terms) = (laguerre::BasisIntegral(b, tau, alpha) + b.L0 * dt).transpose();
        add(r, s.u_min(k), s.u_max(k), 1, k, static_cast<int>(j));
      }
    }
    if (any_y) {
      const Matrix Cphi = model.C * laguerre::PhiTranspose(design_.A_design, model.B, design_.basis, tau) * w;
      CeA_.push_back(model.C * linalg::Expm(model.A * tau));
      for (int o = 0; o < q; ++o) {
        if (!Finite(s.y_min(o)) && !Finite(s.y_max(o))) continue;
        RowVector r = RowVector::Zero(nv);
        r.head(ne) = Cphi.row(o);
        if (!use_slack_) {
          add(r, s.y_min(o), s.y_max(o), 2, o, static_cast<int>(CeA_.size()) - 1);
          continue;
        }
        if (Finite(s.y_min(o))) {
          r(ne) = 1.0;
          add(r, s.y_min(o), kInf, 2, o, static_cast<int>(CeA_.size()) - 1);
        }
        if (Finite(s.y_max(o))) {
          r(ne) = -1.0;
          add(r, -kInf, s.y_max(o), 2, o, static_cast<int>(CeA_.size()) - 1);
        }
      }
    }
  }
  has_constraints_ = !rows.empty();
  M_.resize(static_cast<Index>(rows.size()), nv);
  for (std::size_t r = 0; r < rows.size(); ++r) M_.row(static_cast<Index>(r)) = rows[r];
  const Vector row_lo = Eigen::Map<const Vector>(lo.data(), static_cast<Index>(lo.size()));
  const Vector row_hi = Eigen::Map<const Vector>(hi.data(), static_cast<Index>(hi.size()));
  std::vector<int> row_input(rows.size(), -1);  // the u rows shift by u(t_{i−1})
  for (std::size_t r = 0; r < rows.size(); ++r)
    if (row_kind_[r] == 1) row_input[r] = row_index_[r];
  ShiftedRows shifted(row_lo, row_hi, std::move(row_input));
  f_ = Vector::Zero(nv);
  if (use_slack_) f_(ne) = s.soft_linear_penalty;
  if (has_constraints_) {
    if (s.solver == LaguerreSolver::kActiveSet) {
      Matrix H = Matrix::Zero(nv, nv);
      H.topLeftCorner(ne, ne) = design_.Omega;
      Vector lb = Vector::Constant(nv, -kInf), ub = Vector::Constant(nv, kInf);
      if (use_slack_) {
        H(ne, ne) = s.soft_quadratic_penalty;
        lb(ne) = 0.0;
      }
      FallbackPolicy fallback;  // on the rate u̇: u = u(t_{i−1}) + Δt·u̇
      fallback.mode = s.fallback;
      fallback.move_min = s.du_min;
      fallback.move_max = s.du_max;
      fallback.u_min = s.u_min;
      fallback.u_max = s.u_max;
      fallback.scale = dt;
      active_set_ = std::make_unique<ConstrainedStep>(H, M_, lb, ub, std::move(shifted), use_slack_ ? ne : -1,
                                                      std::move(fallback), s.qp);
    } else {
      std::vector<RowVector> st;
      for (Index r = 0; r < M_.rows(); ++r) {
        if (Finite(row_hi(r))) {
          st.push_back(M_.row(r));
          stacked_row_.push_back(static_cast<int>(r));
          stacked_sign_.push_back(1);
        }
        if (Finite(row_lo(r))) {
          st.push_back(-M_.row(r));
          stacked_row_.push_back(static_cast<int>(r));
          stacked_sign_.push_back(-1);
        }
      }
      M_stacked_.resize(static_cast<Index>(st.size()), ne);
      for (std::size_t r = 0; r < st.size(); ++r) M_stacked_.row(static_cast<Index>(r)) = st[r].head(ne);
      gamma_ = Vector::Zero(M_stacked_.rows());
      hildreth_ = std::make_unique<qp::HildrethSolver>(design_.Omega, M_stacked_, s.hildreth);
      hildreth_rows_ = std::move(shifted);
    }
  }
  xm_ = Vector::Zero(model.nm);
  x_ = Vector::Zero(n);
  xs_ = Vector::Zero(n);
  xhat_ = Vector::Zero(n);
  dx_ = Vector::Zero(n);
  F_ = Vector::Zero(ne);
  eta_ = Vector::Zero(ne);
  udot_ = Vector::Zero(m);
  u_prev_ = s.initial_input;
  u_ = u_prev_;
}

LaguerreController::~LaguerreController() = default;

const Vector& LaguerreController::Step(const Eigen::Ref<const Vector>& y, const Eigen::Ref<const Matrix>& r,
                                       const Eigen::Ref<const Vector>&) {
  const auto& mdl = design_.model;
  const int nm = mdl.nm, q = mdl.q;
  // The augmented state x = [ẋm; y] at t_i.
  if (settings_.observer) {
    if (!xhat_initialised_) {
      xhat_.setZero();
      xhat_.tail(q) = y;
      xhat_initialised_ = true;
    }
    x_ = xhat_;
  } else {
    x_.head(nm).noalias() = plant_.A() * xm_;
    x_.head(nm).noalias() += plant_.B() * u_prev_;
    x_.tail(q).noalias() = plant_.C() * xm_;
    x_.tail(q).noalias() += plant_.D() * u_prev_;
  }
  xs_.tail(q) = r.col(0);
  info_ = StepInfo{};
  if (!has_constraints_) {
    dx_ = x_ - xs_;
    udot_.noalias() = -design_.K * dx_;
  } else {
    SolveConstrained();
  }
  u_ = u_prev_ + settings_.sample_period * udot_;
  if (settings_.observer) {  // x̂(t_{i+1}) from x̂(t_i), u̇(t_i), y(t_i)
    x_.noalias() = Gamma_u_ob_ * udot_;
    x_.noalias() += Phi_ob_ * xhat_;
    x_.noalias() += Gamma_y_ob_ * y;
    xhat_.swap(x_);
  }
  u_prev_ = u_;
  return u_;
}

void LaguerreController::SolveConstrained() {
  const int ne = design_.n_eta;
  const auto& s = settings_;
  // F = Ψ (x − x_s); bounds of the u and y rows move with u(t_{i−1}) and x(t_i).
  dx_ = x_ - xs_;
  F_.noalias() = design_.Psi * dx_;
  f_.head(ne) = F_;
  ShiftedRows& rows = active_set_ ? active_set_->rows() : hildreth_rows_;
  for (Index r = 0; r < M_.rows(); ++r) {  // the y rows' shift C e^{Aτ_j} x(t_i)
    if (row_kind_[static_cast<std::size_t>(r)] != 2) continue;
    rows.shift()(r) = CeA_[static_cast<std::size_t>(row_tau_[static_cast<std::size_t>(r)])]
                          .row(row_index_[static_cast<std::size_t>(r)])
                          .dot(x_);
  }
  if (s.solver == LaguerreSolver::kHildreth) {
    rows.Update(u_prev_);
    for (Index i = 0; i < M_stacked_.rows(); ++i) {
      const int r = stacked_row_[static_cast<std::size_t>(i)];
      gamma_(i) = stacked_sign_[static_cast<std::size_t>(i)] > 0 ? rows.upper()(r) : -rows.lower()(r);
    }
    const bool ok = hildreth_->Solve(F_, gamma_);
    info_.iterations = hildreth_->sweeps();
    info_.active = hildreth_->num_active();
    info_.status = ok ? StepStatus::kSolved : StepStatus::kMaxIterations;  // Wang: the compromise is applied
    udot_.noalias() = design_.Lzero_t * hildreth_->solution();
    return;
  }
  if (active_set_->Solve(f_, u_prev_, info_)) {
    udot_.noalias() = design_.Lzero_t * active_set_->solution().head(ne);
    return;
  }
  if (s.fallback == QpFallback::kClip) udot_.noalias() = -design_.K * dx_;  // the unconstrained rate, clipped next
  active_set_->ApplyFallback(u_prev_, udot_);
}

std::optional<LinearControllerModel> LaguerreController::Linearize() const {
  const auto& mdl = design_.model;
  const int m = mdl.m, q = mdl.q, nm = mdl.nm, n = mdl.n();
  const double dt = settings_.sample_period;
  const Matrix& K = design_.K;
  Matrix Er = Matrix::Zero(n, q);
  Er.bottomRows(q) = Matrix::Identity(q, q);
  LinearControllerModel lc;
  lc.sample_period = dt;
  if (!settings_.observer) {
    // ξ = u(t_{i−1}); x − x_s = Tx xm + Tu ξ − Er r.
    Matrix Tx(n, nm), Tu(n, m);
    Tx << plant_.A(), plant_.C();
    Tu << plant_.B(), plant_.D();
    lc.feeds_back_state = true;
    lc.A = Matrix::Identity(m, m) - dt * K * Tu;
    lc.By = -dt * K * Tx;
    lc.Br = dt * K * Er;
    lc.C = lc.A;
    lc.Dy = lc.By;
    lc.Dr = lc.Br;
    return lc;
  }
  // ξ = [x̂; u(t_{i−1})].
  lc.A = Matrix::Zero(n + m, n + m);
  lc.A.topLeftCorner(n, n) = Phi_ob_ - Gamma_u_ob_ * K;
  lc.A.bottomLeftCorner(m, n) = -dt * K;
  lc.A.bottomRightCorner(m, m) = Matrix::Identity(m, m);
  lc.By = Matrix::Zero(n + m, q);
  lc.By.topRows(n) = Gamma_y_ob_;
  lc.Br = Matrix::Zero(n + m, q);
  lc.Br.topRows(n) = Gamma_u_ob_ * K * Er;
  lc.Br.bottomRows(m) = dt * K * Er;
  lc.C = Matrix::Zero(m, n + m);
  lc.C.leftCols(n) = -dt * K;
  lc.C.rightCols(m) = Matrix::Identity(m, m);
  lc.Dy = Matrix::Zero(m, q);
  lc.Dr = dt * K * Er;
  return lc;
}

}  // namespace uavmpc::control
