#include "control/laguerre/laguerre_design.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "control/conditioning.hpp"
#include "core/deadline.hpp"
#include "core/error.hpp"
#include "core/linalg.hpp"
#include "core/text.hpp"
#include "estimation/riccati.hpp"

namespace uavmpc::control::laguerre {
namespace {
constexpr double kMaxQuadratureIntervals = 1e5;  ///< automatic Gauss–Legendre sub-intervals over [0, Tp]

/// Gauss–Legendre nodes and weights on [−1, 1] by Golub–Welsch (eigenvalues of the Jacobi matrix).
struct GaussLegendre {
  Vector nodes, weights;
  explicit GaussLegendre(int g) {
    Matrix J = Matrix::Zero(g, g);
    for (int k = 1; k < g; ++k) J(k, k - 1) = J(k - 1, k) = k / std::sqrt(4.0 * k * k - 1.0);
    const linalg::SymmetricDecomposition es = linalg::SymmetricEigenDecompose(J);
    nodes = es.values;
    weights = 2.0 * es.vectors.row(0).transpose().array().square();
  }
};
const GaussLegendre& Gauss8() {
  static const GaussLegendre g(8);
  return g;
}

double SpectralRadius(const Matrix& A) {
  if (A.rows() == 0) return 0.0;
  return linalg::Eigenvalues(A).cwiseAbs().maxCoeff();
}

}  // namespace

LaguerreBasis MakeBasis(double pole, int terms) {
  UAVMPC_DEMAND(std::isfinite(pole) && pole > 0.0, "the Laguerre pole p must be > 0");
  UAVMPC_DEMAND(terms >= 1, "the number of Laguerre terms N must be >= 1");
  LaguerreBasis b;
  b.pole = pole;
  b.terms = terms;
  b.Ap = Matrix::Zero(terms, terms);
  for (int i = 0; i < terms; ++i) {
    b.Ap(i, i) = -pole;
    for (int j = 0; j < i; ++j) b.Ap(i, j) = -2.0 * pole;
  }
  b.L0 = Vector::Constant(terms, std::sqrt(2.0 * pole));
  return b;
}

Vector BasisAt(const LaguerreBasis& b, double tau) { return linalg::Expm(b.Ap * tau) * b.L0; }

Vector BasisIntegral(const LaguerreBasis& b, double tau, double alpha) {
  const Matrix Apa = b.Ap + alpha * Matrix::Identity(b.terms, b.terms);
  UAVMPC_DEMAND(std::abs(alpha - b.pole) > 1e-12 * b.pole, "the weighting α must differ from the Laguerre pole p");
  return Apa.partialPivLu().solve((linalg::Expm(Apa * tau) - Matrix::Identity(b.terms, b.terms)) * b.L0);
}

AugmentedModel Augment(const models::ContinuousLti& plant) {
  AugmentedModel a;
  a.nm = static_cast<int>(plant.num_states());
  a.m = static_cast<int>(plant.num_inputs());
  a.q = static_cast<int>(plant.num_outputs());
  const int n = a.n();
  a.A = Matrix::Zero(n, n);
  a.A.topLeftCorner(a.nm, a.nm) = plant.A();
  a.A.bottomLeftCorner(a.q, a.nm) = plant.C();
  a.B = Matrix::Zero(n, a.m);
  a.B.topRows(a.nm) = plant.B();
  a.B.bottomRows(a.q) = plant.D();
  a.C = Matrix::Zero(a.q, n);
  a.C.rightCols(a.q) = Matrix::Identity(a.q, a.q);
  return a;
}

Matrix PhiTranspose(const Matrix& A_d, const Matrix& B, const std::vector<LaguerreBasis>& basis, double tau) {
  const Index n = A_d.rows();
  Index n_eta = 0;
  for (const auto& b : basis) n_eta += b.terms;
  Matrix phi_t(n, n_eta);
  const Matrix E = linalg::Expm(A_d * tau);
  Index off = 0;
  for (std::size_t k = 0; k < basis.size(); ++k) {
    const auto& b = basis[k];
    const Eigen::PartialPivLU<Matrix> lu(A_d + b.pole * Matrix::Identity(n, n));
    const Vector Lt = linalg::Expm(b.Ap * tau) * b.L0;
    const Vector Bk = B.col(static_cast<Index>(k));
    const Matrix Y = -Bk * Lt.transpose() + (E * Bk) * b.L0.transpose();
    Vector acc = Vector::Zero(n);
    for (int i = 0; i < b.terms; ++i) {
      const Vector col = lu.solve(Y.col(i) - 2.0 * b.pole * acc);
      phi_t.col(off + i) = col;
      acc += col;
    }
    off += b.terms;
  }
  return phi_t;
}

double SylvesterSeparation(const AugmentedModel& model, const std::vector<double>& poles, double alpha) {
  const Matrix Ad = model.A - alpha * Matrix::Identity(model.n(), model.n());
  const Eigen::VectorXcd ev = linalg::Eigenvalues(Ad);
  double sep = std::numeric_limits<double>::infinity();
  for (double p : poles)
    for (Index i = 0; i < ev.size(); ++i) sep = std::min(sep, std::abs(ev(i) + p) / std::max(1.0, p));
  return sep;
}

Design DesignLaguerre(const AugmentedModel& model, const DesignSettings& s) {
  const int m = model.m, n = model.n();
  UAVMPC_DEMAND(static_cast<int>(s.poles.size()) == m && static_cast<int>(s.terms.size()) == m,
                "one Laguerre pole and one number of terms per input are needed");
  UAVMPC_DEMAND(std::isfinite(s.horizon) && s.horizon > 0.0, "the prediction horizon Tp must be > 0");
  UAVMPC_DEMAND(s.Q.rows() == n && s.Q.cols() == n, "Q must be n×n with n = plant states + outputs");
  UAVMPC_DEMAND(s.rate_weight.size() == m && (s.rate_weight.array() > 0).all(), "the input-rate weights must be > 0");
  UAVMPC_DEMAND(s.alpha >= 0.0 && s.beta >= 0.0, "α and β must be >= 0");
  UAVMPC_DEMAND(!(s.plain_weighting && s.beta > 0.0),
                "the plain weighting applies to α alone: with β > 0 the design is Q + 2(α+β)P_β");
  Design d;
  d.model = model;
  d.alpha = s.alpha;
  d.beta = s.beta;
  d.horizon = s.horizon;
  d.offsets.resize(static_cast<std::size_t>(m));
  for (int k = 0; k < m; ++k) {
    d.basis.push_back(MakeBasis(s.poles[static_cast<std::size_t>(k)], s.terms[static_cast<std::size_t>(k)]));
    d.offsets[static_cast<std::size_t>(k)] = d.n_eta;
    d.n_eta += d.basis.back().terms;
    UAVMPC_DEMAND(s.alpha == 0.0 || s.alpha < s.poles[static_cast<std::size_t>(k)],
                  "the weighting α must be smaller than every Laguerre pole p (so the weighted basis decays)");
  }
  if (SylvesterSeparation(model, s.poles, s.alpha) < 1e-9)
    throw NumericalError("−p is an eigenvalue of A − αI: the Sylvester equation of the prediction is singular");

  const Matrix I = Matrix::Identity(n, n);
  d.A_design = model.A - s.alpha * I;
  d.Q_design = s.Q;
  const Matrix R = s.rate_weight.asDiagonal();
  if (s.beta > 0.0) {  // Q + 2(α+β) P_β, P_β from the CARE of (A + βI, B, Q, R)
    const auto care = estimation::SolveCare(model.A + s.beta * I, model.B, s.Q, R);
    d.Q_design = s.Q + 2.0 * (s.alpha + s.beta) * care.X;
  } else if (s.alpha > 0.0 && !s.plain_weighting) {  // Q + 2α P∞ keeps the LQR limit
    const auto care = estimation::SolveCare(model.A, model.B, s.Q, R);
    d.Q_design = s.Q + 2.0 * s.alpha * care.X;
  }

  // Gauss–Legendre over sub-intervals: e^{A_d τ} and L(τ) by running products, φ by Sylvester.
  const double scale = std::max({SpectralRadius(d.A_design), *std::max_element(s.poles.begin(), s.poles.end()), 1.0});
  // Two intervals per unit of Tp·max(|λ(A)|, p): bounded, since it sets the design time and the
  // node count must fit an int (a pole of 1e12 1/s asked for more than 2^31).
  const double intervals = std::ceil(s.horizon * scale / 2.0);
  UAVMPC_DEMAND(s.quadrature_intervals > 0 || intervals <= kMaxQuadratureIntervals,
                "the horizon Tp times the fastest pole or eigenvalue is " + MessageNumber(s.horizon * scale) +
                    ": the quadrature would need more than 10^5 intervals; shorten Tp or slow the poles");
  const int S = s.quadrature_intervals > 0 ? s.quadrature_intervals : std::max(4, static_cast<int>(intervals));
  const double h = s.horizon / S;
  const auto& gl = Gauss8();
  const int G = static_cast<int>(gl.nodes.size());
  d.quadrature_nodes = S * G;
  std::vector<Matrix> E_node(static_cast<std::size_t>(G));
  for (int g = 0; g < G; ++g)
    E_node[static_cast<std::size_t>(g)] = linalg::Expm(d.A_design * (0.5 * h * (1.0 + gl.nodes(g))));
  const Matrix E_h = linalg::Expm(d.A_design * h);
  // Per input: e^{Ap τ_g} L(0)-type stepping on vectors, L(s·h + τ_g) = e^{Ap τ_g} (e^{Ap s h} L(0)).
  std::vector<std::vector<Matrix>> L_node(static_cast<std::size_t>(m));
  std::vector<Matrix> L_h(static_cast<std::size_t>(m));
  std::vector<Vector> L_start(static_cast<std::size_t>(m)), Lt(static_cast<std::size_t>(m));
  std::vector<Eigen::PartialPivLU<Matrix>> lus;
  for (int k = 0; k < m; ++k) {
    const auto& b = d.basis[static_cast<std::size_t>(k)];
    for (int g = 0; g < G; ++g)
      L_node[static_cast<std::size_t>(k)].push_back(linalg::Expm(b.Ap * (0.5 * h * (1.0 + gl.nodes(g)))));
    L_h[static_cast<std::size_t>(k)] = linalg::Expm(b.Ap * h);
    L_start[static_cast<std::size_t>(k)] = b.L0;
    Lt[static_cast<std::size_t>(k)] = b.L0;
    lus.emplace_back(d.A_design + b.pole * I);
  }
  d.Omega = Matrix::Zero(d.n_eta, d.n_eta);
  d.Psi = Matrix::Zero(d.n_eta, n);
  Matrix E_start = I, E(n, n), QphiT(n, d.n_eta), phi_t(n, d.n_eta), tmp(n, n);
  Vector EBk(n), rhs(n), acc(n), next(n);
  for (int sub = 0; sub < S; ++sub) {
    CheckDeadline();  // --timeout (up to 10^5 intervals)
    for (int g = 0; g < G; ++g) {
      E.noalias() = E_start * E_node[static_cast<std::size_t>(g)];
      for (int k = 0; k < m; ++k) {
        const auto ks = static_cast<std::size_t>(k);
        const auto& b = d.basis[ks];
        Lt[ks].noalias() = L_node[ks][static_cast<std::size_t>(g)] * L_start[ks];
        const auto Bk = model.B.col(k);
        EBk.noalias() = E * Bk;
        acc.setZero();
        for (int i = 0; i < b.terms; ++i) {
          rhs = EBk * b.L0(i) - Bk * Lt[ks](i) - 2.0 * b.pole * acc;
          auto col = phi_t.col(d.offsets[ks] + i);
          col = lus[ks].solve(rhs);
          acc += col;
        }
      }
      const double w = 0.5 * h * gl.weights(g);
      QphiT.noalias() = d.Q_design * phi_t;  // n×nη
      d.Omega.noalias() += w * phi_t.transpose() * QphiT;
      d.Psi.noalias() += w * QphiT.transpose() * E;
    }
    tmp.noalias() = E_start * E_h;
    E_start.swap(tmp);
    for (int k = 0; k < m; ++k) {
      const auto ks = static_cast<std::size_t>(k);
      next.resize(L_start[ks].size());
      next.noalias() = L_h[ks] * L_start[ks];
      L_start[ks].swap(next);
    }
  }
  d.Omega = 0.5 * (d.Omega + d.Omega.transpose());
  for (int k = 0; k < m; ++k) {
    const auto& b = d.basis[static_cast<std::size_t>(k)];
    d.Omega.block(d.offsets[static_cast<std::size_t>(k)], d.offsets[static_cast<std::size_t>(k)], b.terms, b.terms)
        .diagonal()
        .array() += s.rate_weight(k);
  }
  d.Lzero_t = Matrix::Zero(m, d.n_eta);
  for (int k = 0; k < m; ++k)
    d.Lzero_t.block(k, d.offsets[static_cast<std::size_t>(k)], 1, d.basis[static_cast<std::size_t>(k)].terms) =
        d.basis[static_cast<std::size_t>(k)].L0.transpose();
  const Eigen::LLT<Matrix> llt(d.Omega);
  if (llt.info() != Eigen::Success) throw NumericalError("Ω is not positive definite");
  d.K = d.Lzero_t * llt.solve(d.Psi);
  d.omega_condition = SymmetricSingularValues(d.Omega).condition();  // Ω is symmetric positive definite
  return d;
}

}  // namespace uavmpc::control::laguerre
