#include "estimation/kalman_filter.hpp"

#include "core/error.hpp"
#include "core/linalg.hpp"
#include "estimation/riccati.hpp"

namespace uavmpc::estimation {

Matrix DiscretiseProcessNoise(const Matrix& A, const Matrix& W, double dt) {
  const Index n = A.rows();
  UAVMPC_DEMAND(A.cols() == n && W.rows() == n && W.cols() == n, "A and W must be n×n");
  UAVMPC_DEMAND(dt > 0, "the sample period must be > 0");
  Matrix M = Matrix::Zero(2 * n, 2 * n);
  M.topLeftCorner(n, n) = -A * dt;
  M.topRightCorner(n, n) = W * dt;
  M.bottomRightCorner(n, n) = A.transpose() * dt;
  const Matrix E = linalg::Expm(M);
  const Matrix Qd = E.bottomRightCorner(n, n).transpose() * E.topRightCorner(n, n);
  return 0.5 * (Qd + Qd.transpose());
}

Vector InitialEstimate(const Vector& given, Index n, Index na) {
  if (given.size() == 0) return Vector::Zero(na);
  UAVMPC_DEMAND(given.size() == n || given.size() == na, "the initial estimate must have n (or n + p) entries");
  Vector x0 = Vector::Zero(na);
  x0.head(given.size()) = given;
  return x0;
}

KalmanFilter::KalmanFilter(KalmanSettings settings) : s_(std::move(settings)) {
  const auto& md = s_.model;
  n_ = md.Phi.rows();
  const Index m = md.Gamma.cols(), p = md.C.rows();
  UAVMPC_DEMAND(n_ >= 1 && md.Phi.cols() == n_ && md.Gamma.rows() == n_ && md.C.cols() == n_ && p >= 1,
                "the model needs Φ n×n, Γ n×m, C p×n");
  UAVMPC_DEMAND(md.D.size() == 0 || (md.D.rows() == p && md.D.cols() == m), "D must be p×m");
  UAVMPC_DEMAND(s_.process_noise.rows() == n_ && s_.process_noise.cols() == n_, "Q_d must be n×n");
  UAVMPC_DEMAND(s_.measurement_noise.rows() == p && s_.measurement_noise.cols() == p, "R_d must be p×p");
  UAVMPC_DEMAND(static_cast<Index>(s_.measured.size()) == p, "one measured-output index per row of C");
  const Index na = n_ + (s_.output_disturbance ? p : 0);
  Phi_ = Matrix::Identity(na, na);
  Phi_.topLeftCorner(n_, n_) = md.Phi;
  Gamma_ = Matrix::Zero(na, m);
  Gamma_.topRows(n_) = md.Gamma;
  C_ = Matrix::Zero(p, na);
  C_.leftCols(n_) = md.C;
  D_ = md.D.size() ? md.D : Matrix::Zero(p, m);
  Qd_ = Matrix::Zero(na, na);
  Qd_.topLeftCorner(n_, n_) = s_.process_noise;
  if (s_.output_disturbance) {
    UAVMPC_DEMAND(s_.disturbance_noise.rows() == p && s_.disturbance_noise.cols() == p, "Q_dist must be p×p");
    C_.rightCols(p).setIdentity();
    Qd_.bottomRightCorner(p, p) = s_.disturbance_noise;
  }
  Rd_ = s_.measurement_noise;
  // Filter DARE as the dual control DARE: A → Φᵀ, B → Cᵀ.
  const auto res = SolveDare(Phi_.transpose(), C_.transpose(), Qd_, Rd_);
  X_ = res.X;
  residual_ = res.residual;
  const Matrix Sx = C_ * X_ * C_.transpose() + Rd_;
  M_ss_ = X_ * C_.transpose() * Sx.inverse();
  const Matrix IMC = Matrix::Identity(na, na) - M_ss_ * C_;
  Xpost_ = IMC * X_ * IMC.transpose() + M_ss_ * Rd_ * M_ss_.transpose();
  x0_ = InitialEstimate(s_.initial_estimate, n_, na);
  if (s_.initial_covariance.size())
    UAVMPC_DEMAND(s_.initial_covariance.rows() == na && s_.initial_covariance.cols() == na,
                  "the initial covariance must be n(+p)×n(+p)");
  // Per-step storage.
  Pprior_ = X_;
  Ppost_ = Xpost_;
  M_ = M_ss_;
  S_.resize(p, p);
  T1_.resize(na, p);
  MT_.resize(p, na);
  T2_.resize(na, na);
  IKC_.resize(na, na);
  // Sizes the factorisation workspace. Not Eigen::LLT<Matrix>(p): Eigen 3.4 leaves its status
  // uninitialised there, and moving it is undefined behaviour (UBSan: invalid ComputationInfo).
  llt_.compute(Matrix::Identity(p, p));
  xprior_.resize(na);
  xpost_.resize(na);
  xhat_out_.resize(n_);
  ym_.resize(p);
  innov_.resize(p);
  Reset();
}

void KalmanFilter::Reset() {
  xprior_ = x0_;
  xpost_ = x0_;
  xhat_out_ = x0_.head(n_);
  Pprior_ = s_.initial_covariance.size() ? s_.initial_covariance : X_;
  M_ = M_ss_;
  first_ = true;
}

LinearEstimatorModel KalmanFilter::SteadyStateModel(Index q) const {
  const Index nf = Phi_.rows(), p = C_.rows();
  Matrix Sm = Matrix::Zero(p, q);
  for (Index i = 0; i < p; ++i) {
    const int o = s_.measured[static_cast<std::size_t>(i)];
    UAVMPC_DEMAND(o >= 0 && o < q, "a measured output is beyond the plant's outputs");
    Sm(i, o) = 1.0;
  }
  const Matrix IMC = Matrix::Identity(nf, nf) - M_ss_ * C_;
  return {IMC * Phi_, IMC * Gamma_ - M_ss_ * D_, M_ss_ * Sm};
}

void KalmanFilter::TakeOver(const StateEstimator& other) {
  const auto* kalman = dynamic_cast<const KalmanFilter*>(&other);
  UAVMPC_DEMAND(kalman != nullptr, "a Kalman filter can only take over from a Kalman filter");
  const KalmanFilter& from = *kalman;
  UAVMPC_DEMAND(from.n_ == n_, "a filter can only take over from one of the same plant states");
  const Index na = Phi_.rows();
  // The source state of each of this filter's states (−1: none).
  std::vector<Index> source(static_cast<std::size_t>(na), -1);
  for (Index i = 0; i < n_; ++i) source[static_cast<std::size_t>(i)] = i;
  if (s_.output_disturbance)
    for (std::size_t j = 0; j < s_.measured.size(); ++j)
      for (std::size_t i = 0; from.s_.output_disturbance && i < from.s_.measured.size(); ++i)
        if (from.s_.measured[i] == s_.measured[j])
          source[static_cast<std::size_t>(n_) + j] = n_ + static_cast<Index>(i);
  const Matrix& P = from.s_.time_varying ? from.Ppost_ : from.Xpost_;
  for (Index i = 0; i < na; ++i) {
    const Index a = source[static_cast<std::size_t>(i)];
    xpost_(i) = a >= 0 ? from.xpost_(a) : 0.0;
    for (Index j = 0; j < na; ++j) {
      const Index b = source[static_cast<std::size_t>(j)];
      Ppost_(i, j) = a >= 0 && b >= 0 ? P(a, b) : (i == j ? Xpost_(i, i) : 0.0);
    }
  }
  xprior_ = xpost_;
  xhat_out_ = xpost_.head(n_);
  first_ = from.first_;
}

const Vector& KalmanFilter::Update(const Eigen::Ref<const Vector>& y, const Eigen::Ref<const Vector>& u_prev) {
  if (!first_) {
    xprior_.noalias() = Phi_ * xpost_;
    xprior_.noalias() += Gamma_ * u_prev;
    if (s_.time_varying) {
      T2_.noalias() = Phi_ * Ppost_;
      Pprior_.noalias() = T2_ * Phi_.transpose();
      Pprior_ += Qd_;
    }
  }
  first_ = false;
  for (std::size_t i = 0; i < s_.measured.size(); ++i) ym_(static_cast<Index>(i)) = y(s_.measured[i]);
  innov_ = ym_;
  innov_.noalias() -= C_ * xprior_;
  innov_.noalias() -= D_ * u_prev;
  if (s_.time_varying) {
    T1_.noalias() = Pprior_ * C_.transpose();  // P Cᵀ
    S_.noalias() = C_ * T1_;
    S_ += Rd_;
    llt_.compute(S_);
    MT_ = T1_.transpose();  // M = P Cᵀ S⁻¹  (S symmetric: solve S Mᵀ = C P)
    llt_.solveInPlace(MT_);
    M_ = MT_.transpose();
    IKC_.setIdentity();
    IKC_.noalias() -= M_ * C_;
    T2_.noalias() = IKC_ * Pprior_;
    Ppost_.noalias() = T2_ * IKC_.transpose();
    T1_.noalias() = M_ * Rd_;
    Ppost_.noalias() += T1_ * M_.transpose();
  }
  xpost_ = xprior_;
  xpost_.noalias() += M_ * innov_;
  xhat_out_ = xpost_.head(n_);
  return xhat_out_;
}

}  // namespace uavmpc::estimation
