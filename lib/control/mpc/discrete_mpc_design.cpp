#include "control/mpc/discrete_mpc_design.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "control/conditioning.hpp"
#include "core/error.hpp"
#include "estimation/riccati.hpp"

namespace uavmpc::control::mpc {

AugmentedModel Augment(const models::DiscreteLti& p) {
  const Index nm = p.Phi.rows(), nu = p.Gamma.cols(), ny = p.C.rows();
  UAVMPC_DEMAND(nm >= 1 && nu >= 1 && ny >= 1, "the model needs states, inputs and outputs");
  UAVMPC_DEMAND(p.D.size() == 0 || p.D.isZero(0.0),
                "the discrete state-space MPC needs a strictly proper model (D = 0)");
  AugmentedModel m;
  m.nm = static_cast<int>(nm);
  m.nu = static_cast<int>(nu);
  m.ny = static_cast<int>(ny);
  const Index n = nm + ny;
  m.A = Matrix::Zero(n, n);
  m.A.topLeftCorner(nm, nm) = p.Phi;
  m.A.bottomLeftCorner(ny, nm) = p.C * p.Phi;
  m.A.bottomRightCorner(ny, ny).setIdentity();
  m.B.resize(n, nu);
  m.B.topRows(nm) = p.Gamma;
  m.B.bottomRows(ny) = p.C * p.Gamma;
  m.C = Matrix::Zero(ny, n);
  m.C.rightCols(ny).setIdentity();
  return m;
}

Matrix DiscreteLaguerreBasis(double a, int N, int length) {
  UAVMPC_DEMAND(a >= 0.0 && a < 1.0, "the discrete Laguerre pole a must lie in [0, 1)");
  UAVMPC_DEMAND(N >= 1 && length >= 0, "the number of Laguerre terms must be >= 1");
  const double beta = 1.0 - a * a;
  Matrix Al = Matrix::Zero(N, N);
  for (int i = 0; i < N; ++i) {
    Al(i, i) = a;
    double w = beta;  // (−a)^{i−j−1} β
    for (int j = i - 1; j >= 0; --j) {
      Al(i, j) = w;
      w *= -a;
    }
  }
  Vector L(N);
  double v = std::sqrt(beta);
  for (int i = 0; i < N; ++i) {
    L(i) = v;
    v *= -a;
  }
  Matrix out(length, N);
  for (int m = 0; m < length; ++m) {
    out.row(m) = L.transpose();
    L = (Al * L).eval();
  }
  return out;
}

Design DesignMpc(const models::DiscreteLti& plant, const DesignSettings& s) {
  Design d;
  d.model = Augment(plant);
  const auto& mdl = d.model;
  const int n = mdl.n(), nu = mdl.nu, ny = mdl.ny;
  d.Np = s.prediction_horizon;
  d.alpha = s.alpha;
  d.laguerre = !s.laguerre_pole.empty();
  const int Np = d.Np;
  UAVMPC_DEMAND(Np >= 1, "the prediction horizon must be >= 1");
  UAVMPC_DEMAND(std::isfinite(s.alpha) && s.alpha >= 1.0, "the exponential weight alpha must be >= 1");
  UAVMPC_DEMAND(s.Q.rows() == n && s.Q.cols() == n, "the state weight Q must be n×n (n = plant states + outputs)");
  UAVMPC_DEMAND(s.move_weight.size() == nu && (s.move_weight.array() >= 0).all(),
                "the move weights must be >= 0, one per input");
  const bool zero_move_weight = (s.move_weight.array() == 0).any();
  if (zero_move_weight && s.alpha > 1.0 && s.weighting == ExponentialWeighting::kStable)
    throw InvalidArgument(
        "a zero move weight needs exponential_weighting: plain with exponential_weight > 1 (the stable weighting "
        "solves a Riccati equation that needs every move weight > 0)");

  // Parameterisation T (Np·nu × nz) and the move cost R_z.
  if (d.laguerre) {
    UAVMPC_DEMAND(static_cast<int>(s.laguerre_pole.size()) == nu && static_cast<int>(s.terms.size()) == nu,
                  "Laguerre poles and terms are needed for every input");
    UAVMPC_DEMAND(s.move_blocks.empty(), "move blocks are not used with Laguerre moves");
    std::vector<int> offset(static_cast<std::size_t>(nu), 0);
    int nz = 0;
    for (int i = 0; i < nu; ++i) {
      UAVMPC_DEMAND(s.terms[static_cast<std::size_t>(i)] >= 1, "the number of Laguerre terms must be >= 1");
      offset[static_cast<std::size_t>(i)] = nz;
      nz += s.terms[static_cast<std::size_t>(i)];
    }
    d.nz = nz;
    d.Nc = Np;
    d.T = Matrix::Zero(Np * nu, nz);
    for (int i = 0; i < nu; ++i) {
      const int Ni = s.terms[static_cast<std::size_t>(i)];
      const Matrix L = DiscreteLaguerreBasis(s.laguerre_pole[static_cast<std::size_t>(i)], Ni, Np);
      for (int m = 0; m < Np; ++m) d.T.block(m * nu + i, offset[static_cast<std::size_t>(i)], 1, Ni) = L.row(m);
    }
  } else {
    // Move samples s_b (Wang §1.3 for Nc; blocking as the legacy cmpc/dmc: the blocks start at
    // s_0 = 0, s_{b+1} = s_b + b_b, and those starting at or beyond Np are dropped; the last kept
    // block extends (or is truncated) to Np, i.e. its input is held to the end of the horizon).
    d.move_samples.clear();
    if (s.move_blocks.empty()) {
      UAVMPC_DEMAND(s.control_horizon >= 1 && s.control_horizon <= Np, "the control horizon must lie in [1, Np]");
      for (int j = 0; j < s.control_horizon; ++j) d.move_samples.push_back(j);
    } else {
      d.blocked = true;
      int t = 0;
      for (const int b : s.move_blocks) {
        UAVMPC_DEMAND(b >= 1, "move blocks must be >= 1 sample long");
        if (t < Np) d.move_samples.push_back(t);
        t += b;
        t = std::min(t, Np);  // (no overflow for long lists of long blocks)
      }
    }
    d.Nc = static_cast<int>(d.move_samples.size());
    d.move_blocks.clear();
    for (int b = 0; b < d.Nc; ++b)
      d.move_blocks.push_back((b + 1 < d.Nc ? d.move_samples[static_cast<std::size_t>(b) + 1] : Np) -
                              d.move_samples[static_cast<std::size_t>(b)]);
    // T_j = I (nu×nu) in column block b if j = s_b, else 0 (scalar Nc: T = [I_{Nc·nu}; 0]).
    d.nz = d.Nc * nu;
    d.T = Matrix::Zero(Np * nu, d.nz);
    for (int b = 0; b < d.Nc; ++b)
      d.T.block(d.move_samples[static_cast<std::size_t>(b)] * nu, b * nu, nu, nu).setIdentity();
  }
  const int nz = d.nz;

  // Weights of the scaled problem (Wang ch. 4).
  const Matrix R = s.move_weight.asDiagonal();
  const double a2 = 1.0 / (s.alpha * s.alpha);
  if (s.alpha > 1.0 && s.weighting == ExponentialWeighting::kStable) {
    d.P_inf = estimation::SolveDare(mdl.A, mdl.B, s.Q, R).X;
    d.Q_tilde = a2 * s.Q + (1.0 - a2) * d.P_inf;
    d.R_tilde = a2 * R;
  } else {
    d.Q_tilde = s.Q;
    d.R_tilde = R;
  }
  d.Q_tilde = 0.5 * (d.Q_tilde + d.Q_tilde.transpose()).eval();
  d.Rz.resize(nz);
  if (d.laguerre) {
    int k = 0;
    for (int i = 0; i < nu; ++i)
      for (int t = 0; t < s.terms[static_cast<std::size_t>(i)]; ++t) d.Rz(k++) = d.R_tilde(i, i);
  } else {
    // Σ_b z_bᵀ R̃ z_b = Σ_j α^{−2j} Δu(k+j)ᵀ R̃ Δu(k+j): the moves inside a block are zero.
    for (int j = 0; j < d.Nc; ++j) d.Rz.segment(j * nu, nu) = d.R_tilde.diagonal();
  }

  // Scaled prediction and the condensed cost.
  const Matrix Ah = mdl.A / s.alpha, Bh = mdl.B / s.alpha;
  d.H = Matrix::Zero(nz, nz);
  d.Gx = Matrix::Zero(nz, n);
  d.Gr = Matrix::Zero(nz, Np * ny);
  Matrix Sj = Matrix::Zero(n, nz), Pj = Matrix::Identity(n, n), CAj = mdl.C;
  Matrix Aj = Matrix::Identity(n, n);
  d.S.reserve(static_cast<std::size_t>(Np));
  d.CA.reserve(static_cast<std::size_t>(Np));
  double scale = 1.0;  // α^{−j}
  for (int j = 1; j <= Np; ++j) {
    Sj = (Ah * Sj + Bh * d.T.middleRows((j - 1) * nu, nu)).eval();
    Pj = (Ah * Pj).eval();
    Aj = (mdl.A * Aj).eval();
    scale *= 1.0 / s.alpha;
    const Matrix SQ = Sj.transpose() * d.Q_tilde;  // nz×n
    d.H.noalias() += SQ * Sj;
    d.Gx.noalias() += SQ * Pj;
    d.Gr.middleCols((j - 1) * ny, ny) = scale * SQ.rightCols(ny);
    d.S.push_back(Sj);
    d.CA.push_back(mdl.C * Aj);
  }
  d.H.diagonal() += d.Rz;
  d.H = 0.5 * (d.H + d.H.transpose()).eval();
  d.hessian_condition = SymmetricSingularValues(d.H).condition();  // H is symmetric (positive definite)
  // A zero move weight leaves H = Σ S_jᵀQ̃S_j: accepted while it is numerically positive definite.
  if (zero_move_weight) DemandDefiniteWithZeroMoveWeight(d.hessian_condition, "the Hessian");
  Eigen::LLT<Matrix> llt(d.H);
  if (llt.info() != Eigen::Success)
    throw NumericalError(
        fmt::format("the MPC Hessian is not positive definite (condition number {:.3g})", d.hessian_condition));
  const Matrix T0 = d.T.topRows(nu);
  d.Hinv_T0t = llt.solve(Matrix(T0.transpose()));
  d.K_x = d.Hinv_T0t.transpose() * d.Gx;
  d.K_r = d.Hinv_T0t.transpose() * d.Gr;
  d.K_r0 = Matrix::Zero(nu, ny);
  d.Gr0 = Matrix::Zero(nz, ny);
  for (int j = 0; j < Np; ++j) {
    d.K_r0 += d.K_r.middleCols(j * ny, ny);
    d.Gr0 += d.Gr.middleCols(j * ny, ny);
  }
  return d;
}

}  // namespace uavmpc::control::mpc
