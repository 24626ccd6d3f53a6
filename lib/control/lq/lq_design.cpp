#include "control/lq/lq_design.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "core/linalg.hpp"
#include "estimation/riccati.hpp"
#include "models/discretize.hpp"

namespace uavmpc::control::lq {

std::vector<std::complex<double>> Eigenvalues(const Matrix& M) {
  std::vector<std::complex<double>> out;
  if (M.rows() == 0) return out;
  const Eigen::VectorXcd ev = linalg::Eigenvalues(M);
  for (Index i = 0; i < M.rows(); ++i) out.push_back(ev(i));
  std::sort(out.begin(), out.end(),
            [](auto a, auto b) { return a.real() != b.real() ? a.real() < b.real() : a.imag() < b.imag(); });
  return out;
}

TrackingModel MakeTrackingModel(const models::ContinuousLti& plant, const std::vector<int>& tracked, double dt,
                                bool integral, bool feedforward) {
  UAVMPC_DEMAND(std::isfinite(dt) && dt > 0, "the sample period must be > 0");
  const int n = static_cast<int>(plant.num_states()), m = static_cast<int>(plant.num_inputs());
  const int q = static_cast<int>(plant.num_outputs());
  UAVMPC_DEMAND(n >= 1 && m >= 1, "the plant needs states and inputs");
  TrackingModel t;
  t.n = n;
  t.m = m;
  t.dt = dt;
  t.tracked = tracked;
  const int ntr = static_cast<int>(tracked.size());
  t.Ct.resize(ntr, n);
  t.Dt.resize(ntr, m);
  for (int i = 0; i < ntr; ++i) {
    UAVMPC_DEMAND(tracked[static_cast<std::size_t>(i)] >= 0 && tracked[static_cast<std::size_t>(i)] < q,
                  "tracked output index out of range");
    t.Ct.row(i) = plant.C().row(tracked[static_cast<std::size_t>(i)]);
    t.Dt.row(i) = plant.D().row(tracked[static_cast<std::size_t>(i)]);
  }
  t.nt = integral ? ntr : 0;
  const int na = t.na();
  t.A = Matrix::Zero(na, na);
  t.B = Matrix::Zero(na, m);
  t.A.topLeftCorner(n, n) = plant.A();
  t.B.topRows(n) = plant.B();
  const auto d = models::DiscretizeZoh(plant, dt);
  t.Phi = Matrix::Identity(na, na);
  t.Gamma = Matrix::Zero(na, m);
  t.Phi.topLeftCorner(n, n) = d.Phi;
  t.Gamma.topRows(n) = d.Gamma;
  if (integral) {
    t.A.bottomLeftCorner(ntr, n) = -t.Ct;
    t.B.bottomRows(ntr) = -t.Dt;
    t.Phi.bottomLeftCorner(ntr, n) = -dt * t.Ct;
    t.Gamma.bottomRows(ntr) = -dt * t.Dt;
  }
  t.Nx = Matrix::Zero(n, ntr);
  t.Nu = Matrix::Zero(m, ntr);
  if (feedforward && ntr > 0) {
    // [A B; C_t D_t] [N_x; N_u] = [0; I], least-norm (complete orthogonal decomposition).
    Matrix M(n + ntr, n + m);
    M << plant.A(), plant.B(), t.Ct, t.Dt;
    Matrix rhs = Matrix::Zero(n + ntr, ntr);
    rhs.bottomRows(ntr).setIdentity();
    const Eigen::CompleteOrthogonalDecomposition<Matrix> cod(M);
    const Matrix N = cod.solve(rhs);
    UAVMPC_DEMAND((M * N - rhs).norm() <= 1e-8 * (1 + M.norm() * N.norm()),
                  "the tracked outputs cannot be held at a steady state (no N_x, N_u with [A B; C_t D_t] N = [0; I]); "
                  "track fewer outputs or disable the reference feed-forward");
    t.Nx = N.topRows(n);
    t.Nu = N.bottomRows(m);
  }
  return t;
}

LqrDesign DesignLqr(const TrackingModel& t, const Matrix& Q, const Matrix& R, bool discrete) {
  UAVMPC_DEMAND(Q.rows() == t.na() && Q.cols() == t.na(), "Q must be na×na (plant states + integrators)");
  UAVMPC_DEMAND(R.rows() == t.m && R.cols() == t.m, "R must be m×m");
  LqrDesign d;
  d.discrete = discrete;
  const auto res = discrete ? estimation::SolveDare(t.Phi, t.Gamma, Q, R) : estimation::SolveCare(t.A, t.B, Q, R);
  d.K = res.K;
  d.P = res.X;
  d.residual = res.residual;
  d.sampled_eigenvalues = Eigenvalues(t.Phi - t.Gamma * d.K);
  return d;
}

ode::IntegratorSettings RiccatiIntegratorSettings() {
  ode::IntegratorSettings s;
  s.method = ode::Method::kAdams;
  s.relative_tolerance = 1e-10;
  s.absolute_tolerance = 1e-12;
  s.max_steps = 1000000;
  return s;
}

namespace {

/// dP/dτ = P A + Aᵀ P + Q − P G P, G = B R⁻¹ Bᵀ; state vec(P) (column-major n²).
class RiccatiOde final : public ode::OdeSystem {
 public:
  RiccatiOde(const Matrix& A, const Matrix& G, const Matrix& Q)
      : A_(A), G_(G), Q_(Q), P_(A.rows(), A.rows()), PG_(A.rows(), A.rows()), D_(A.rows(), A.rows()) {}
  int dimension() const override { return static_cast<int>(A_.rows() * A_.rows()); }
  void Derivative(double, const double* x, double* xdot) override {
    const Index n = A_.rows();
    const Eigen::Map<const Matrix> P(x, n, n);
    P_ = 0.5 * (P + P.transpose());
    D_.noalias() = P_ * A_;
    PG_.noalias() = P_ * G_;
    D_.noalias() -= 0.5 * PG_ * P_;  // half of P G P: the symmetric part is added below
    Eigen::Map<Matrix> dP(xdot, n, n);
    dP = D_ + D_.transpose() + Q_;
  }

 private:
  const Matrix &A_, &G_, &Q_;
  Matrix P_, PG_, D_;
};

}  // namespace

std::vector<Matrix> IntegrateRiccati(const Matrix& A, const Matrix& B, const Matrix& Q, const Matrix& R,
                                     const Matrix& S, const std::vector<double>& taus,
                                     const ode::IntegratorSettings& settings, ode::IntegratorStats* stats) {
  const Index n = A.rows(), m = B.cols();
  UAVMPC_DEMAND(A.cols() == n && B.rows() == n && Q.rows() == n && Q.cols() == n && S.rows() == n && S.cols() == n &&
                    R.rows() == m && R.cols() == m,
                "Riccati ODE: A n×n, B n×m, Q n×n, S n×n, R m×m");
  const Eigen::LLT<Matrix> llt(R);
  UAVMPC_DEMAND(llt.info() == Eigen::Success, "R must be positive definite");
  const Matrix G = B * llt.solve(B.transpose());
  RiccatiOde sys(A, G, Q);
  ode::IntegratorSettings st = settings;
  st.absolute_tolerance *= std::max({1.0, S.norm(), Q.norm()});
  ode::CvodeIntegrator integ(sys, st);
  const Matrix S_sym = 0.5 * (S + S.transpose());
  integ.Reset(0.0, Eigen::Map<const Vector>(S_sym.data(), n * n));
  std::vector<Matrix> out;
  out.reserve(taus.size());
  double last = 0.0;
  for (double tau : taus) {
    UAVMPC_DEMAND(std::isfinite(tau) && tau >= last, "the τ values must be non-decreasing and >= 0");
    const Vector& x = integ.AdvanceTo(tau);
    const Eigen::Map<const Matrix> P(x.data(), n, n);
    out.push_back(0.5 * (P + P.transpose()));
    last = tau;
  }
  if (stats) *stats = integ.stats();
  return out;
}

RhlqDesign DesignRhlq(const TrackingModel& t, const Matrix& Q, const Matrix& R, const Matrix& S, double horizon,
                      RhlqMode mode) {
  UAVMPC_DEMAND(std::isfinite(horizon) && horizon > 0, "the horizon T_p must be > 0");
  UAVMPC_DEMAND(Q.rows() == t.na() && S.rows() == t.na(), "Q and S must be na×na (plant states + integrators)");
  RhlqDesign d;
  d.mode = mode;
  d.horizon = horizon;
  const Eigen::LLT<Matrix> llt(R);
  UAVMPC_DEMAND(llt.info() == Eigen::Success, "R must be positive definite");
  std::vector<double> taus;
  int K = 0;
  if (mode == RhlqMode::kFiniteHorizon) {
    // t_k = kΔt, k = 0 … K−1 ↔ τ = T_p − t_k, increasing in τ: k from K−1 down to 0.
    K = std::max(1, static_cast<int>(std::lround(horizon / t.dt)));
    for (int k = K - 1; k >= 0; --k) taus.push_back(std::max(0.0, horizon - k * t.dt));
  } else {
    taus.push_back(horizon);
  }
  const auto P = IntegrateRiccati(t.A, t.B, Q, R, S, taus, RiccatiIntegratorSettings(), &d.stats);
  const Matrix RinvBt = llt.solve(t.B.transpose());
  d.P0 = P.back();
  d.F0 = RinvBt * d.P0;  // paper eq. 9 (u = −F x; eq. 8 drops the sign)
  if (mode == RhlqMode::kFiniteHorizon) {
    d.F.resize(static_cast<std::size_t>(K));
    for (int k = 0; k < K; ++k) d.F[static_cast<std::size_t>(k)] = RinvBt * P[static_cast<std::size_t>(K - 1 - k)];
  }
  d.sampled_eigenvalues = Eigenvalues(t.Phi - t.Gamma * d.F0);
  return d;
}

std::vector<double> GainConvergence(const TrackingModel& t, const Matrix& Q, const Matrix& R, const Matrix& S,
                                    const std::vector<double>& horizons, const Matrix& K_lqr) {
  const auto P = IntegrateRiccati(t.A, t.B, Q, R, S, horizons, RiccatiIntegratorSettings());
  const Eigen::LLT<Matrix> llt(R);
  const Matrix RinvBt = llt.solve(t.B.transpose());
  std::vector<double> err;
  for (const auto& p : P) {
    const Matrix F = RinvBt * p;
    err.push_back(linalg::Norm2(F - K_lqr));
  }
  return err;
}

}  // namespace uavmpc::control::lq
