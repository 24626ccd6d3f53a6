#include "estimation/kalman_bucy.hpp"

#include "core/error.hpp"
#include "core/linalg.hpp"
#include "estimation/riccati.hpp"

namespace uavmpc::estimation {

KalmanBucyObserver::KalmanBucyObserver(KalmanBucySettings settings) : s_(std::move(settings)) {
  const auto& md = s_.model;
  n_ = md.num_states();
  const Index m = md.num_inputs(), p = md.num_outputs();
  UAVMPC_DEMAND(n_ >= 1 && p >= 1, "the model needs at least one state and one measured output");
  UAVMPC_DEMAND(s_.process_noise.rows() == n_ && s_.process_noise.cols() == n_, "W must be n×n");
  UAVMPC_DEMAND(s_.measurement_noise.rows() == p && s_.measurement_noise.cols() == p, "V must be p×p");
  UAVMPC_DEMAND(static_cast<Index>(s_.measured.size()) == p, "one measured-output index per row of C");
  UAVMPC_DEMAND(s_.sample_period > 0, "the sample period must be > 0");
  const Index na = n_ + (s_.output_disturbance ? p : 0);
  A_ = Matrix::Zero(na, na);
  A_.topLeftCorner(n_, n_) = md.A();
  Matrix B = Matrix::Zero(na, m);
  B.topRows(n_) = md.B();
  C_ = Matrix::Zero(p, na);
  C_.leftCols(n_) = md.C();
  D_ = md.D();
  Matrix W = Matrix::Zero(na, na);
  W.topLeftCorner(n_, n_) = s_.process_noise;
  if (s_.output_disturbance) {
    UAVMPC_DEMAND(s_.disturbance_noise.rows() == p && s_.disturbance_noise.cols() == p, "W_d must be p×p");
    C_.rightCols(p).setIdentity();
    W.bottomRightCorner(p, p) = s_.disturbance_noise;
  }
  const auto res = KalmanBucyGain(A_, C_, W, s_.measurement_noise);
  L_ = res.K;
  P_ = res.X;
  residual_ = res.residual;
  // exp([A − LC  B  L; 0 0 0] Δt) = [Φ_o Γ_u Γ_y; 0 I]
  const Index nw = m + p;
  Matrix M = Matrix::Zero(na + nw, na + nw);
  M.topLeftCorner(na, na) = (A_ - L_ * C_) * s_.sample_period;
  M.block(0, na, na, m) = B * s_.sample_period;
  M.block(0, na + m, na, p) = L_ * s_.sample_period;
  const Matrix E = linalg::Expm(M);
  Phi_o_ = E.topLeftCorner(na, na);
  Gamma_u_ = E.block(0, na, na, m);
  Gamma_y_ = E.block(0, na + m, na, p);
  x0_ = InitialEstimate(s_.initial_estimate, n_, na);
  xhat_.resize(na);
  xnext_.resize(na);
  xhat_out_.resize(n_);
  ybar_.resize(p);
  Reset();
}

void KalmanBucyObserver::Reset() {
  xhat_ = x0_;
  xhat_out_ = x0_.head(n_);
  ybar_.setZero();
  first_ = true;
}

const Vector& KalmanBucyObserver::Update(const Eigen::Ref<const Vector>& y, const Eigen::Ref<const Vector>& u_prev) {
  if (!first_) {  // x̂(t_{k−1}) → x̂(t_k) with u_{k−1} and ȳ_{k−1} held
    xnext_.noalias() = Phi_o_ * xhat_;
    xnext_.noalias() += Gamma_u_ * u_prev;
    xnext_.noalias() += Gamma_y_ * ybar_;
    xhat_.swap(xnext_);
  }
  first_ = false;
  for (std::size_t i = 0; i < s_.measured.size(); ++i) ybar_(static_cast<Index>(i)) = y(s_.measured[i]);
  ybar_.noalias() -= D_ * u_prev;  // ȳ_k = y_k − D u_{k−1}
  xhat_out_ = xhat_.head(n_);
  return xhat_out_;
}

void KalmanBucyObserver::TakeOver(const StateEstimator& other) {
  const auto* source = dynamic_cast<const KalmanBucyObserver*>(&other);
  UAVMPC_DEMAND(source != nullptr, "a Kalman-Bucy observer can only take over from a Kalman-Bucy observer");
  const KalmanBucyObserver& from = *source;
  UAVMPC_DEMAND(from.n_ == n_, "an observer can only take over from one of the same plant states");
  xhat_.setZero();
  xhat_.head(n_) = from.xhat_.head(n_);
  for (std::size_t j = 0; j < s_.measured.size(); ++j) {
    bool found = false;
    for (std::size_t i = 0; i < from.s_.measured.size() && !found; ++i)
      if (from.s_.measured[i] == s_.measured[j]) {
        found = true;
        ybar_(static_cast<Index>(j)) = from.ybar_(static_cast<Index>(i));
        if (s_.output_disturbance && from.s_.output_disturbance)
          xhat_(n_ + static_cast<Index>(j)) = from.xhat_(from.n_ + static_cast<Index>(i));
      }
    if (!found) ybar_(static_cast<Index>(j)) = C_.row(static_cast<Index>(j)).dot(xhat_);
  }
  xhat_out_ = xhat_.head(n_);
  first_ = from.first_;
}

LinearEstimatorModel KalmanBucyObserver::SteadyStateModel(Index q) const {
  const Index na = A_.rows(), p = C_.rows(), m = D_.cols(), ne = na + p;
  LinearEstimatorModel e;
  e.G1 = Matrix::Zero(ne, ne);
  e.G1.topLeftCorner(na, na) = Phi_o_;
  e.G1.topRightCorner(na, p) = Gamma_y_;
  e.G2 = Matrix::Zero(ne, m);
  e.G2.topRows(na) = Gamma_u_;
  e.G2.bottomRows(p) = -D_;
  e.G3 = Matrix::Zero(ne, q);
  for (Index i = 0; i < p; ++i) {
    const int o = s_.measured[static_cast<std::size_t>(i)];
    UAVMPC_DEMAND(o >= 0 && o < q, "a measured output is beyond the plant's outputs");
    e.G3(na + i, o) = 1.0;
  }
  return e;
}

}  // namespace uavmpc::estimation
