#include "estimation/riccati.hpp"

#include <cstddef>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/linalg.hpp"

extern "C" {
// SLICOT SB02MD (Fortran 77): solution of the continuous- or discrete-time algebraic Riccati
// equation by the Schur vectors method. Trailing arguments: hidden lengths of the CHARACTER*1 args.
void sb02md_(const char* dico, const char* hinv, const char* uplo, const char* scal, const char* sort, const int* n,
             double* a, const int* lda, double* g, const int* ldg, double* q, const int* ldq, double* rcond, double* wr,
             double* wi, double* s, const int* lds, double* u, const int* ldu, int* iwork, double* dwork,
             const int* ldwork, int* bwork, int* info, std::size_t, std::size_t, std::size_t, std::size_t, std::size_t);
}

namespace uavmpc::estimation {
namespace {

void CheckShapes(const Matrix& A, const Matrix& B, const Matrix& Q, const Matrix& R) {
  const Index n = A.rows(), m = B.cols();
  UAVMPC_DEMAND(n >= 1 && A.cols() == n, "A must be square and non-empty");
  UAVMPC_DEMAND(B.rows() == n && m >= 1, "B must have as many rows as A and at least one column");
  UAVMPC_DEMAND(Q.rows() == n && Q.cols() == n, "Q must be n×n");
  UAVMPC_DEMAND(R.rows() == m && R.cols() == m, "R must be m×m");
  UAVMPC_DEMAND((Q - Q.transpose()).norm() <= 1e-12 * (1 + Q.norm()), "Q must be symmetric");
  UAVMPC_DEMAND((R - R.transpose()).norm() <= 1e-12 * (1 + R.norm()), "R must be symmetric");
  Eigen::LLT<Matrix> llt(R);
  UAVMPC_DEMAND(llt.info() == Eigen::Success, "R must be positive definite");
}

Matrix Solve(char dico, const Matrix& A, const Matrix& G, const Matrix& Q, double& rcond) {
  // Continuous: the Hamiltonian, stable eigenvalues first. Discrete: SB02MD orders the eigenvalues
  // of the *inverse* symplectic matrix (HINV = 'I') so that its "stable" (inside the unit circle)
  // part gives the stabilising solution; HINV = 'D' with SORT = 'S' returns the anti-stabilising one.
  const int n = static_cast<int>(A.rows());
  Matrix a = A, g = G, q = Q;
  std::vector<double> wr(2 * n), wi(2 * n), s(4 * n * n), u(4 * n * n), dwork(std::max(2, 6 * n) + 16 * n * n);
  std::vector<int> iwork(2 * n), bwork(2 * n);
  const int lds = 2 * n, ldwork = static_cast<int>(dwork.size());
  int info = 0;
  const char hinv = 'I', uplo = 'U', scal = 'G', sort = 'S';
  sb02md_(&dico, &hinv, &uplo, &scal, &sort, &n, a.data(), &n, g.data(), &n, q.data(), &n, &rcond, wr.data(), wi.data(),
          s.data(), &lds, u.data(), &lds, iwork.data(), dwork.data(), &ldwork, bwork.data(), &info, 1, 1, 1, 1, 1);
  if (info != 0) {
    static const char* reasons[] = {"",
                                    "the matrix A is singular (discrete case)",
                                    "the Hamiltonian or symplectic matrix could not be reduced to Schur form",
                                    "the Schur form could not be ordered",
                                    ("the Hamiltonian or symplectic matrix has fewer than n stable eigenvalues "
                                     "(the pair is not stabilisable/detectable, or eigenvalues lie on the boundary)"),
                                    "the solution's linear system is singular"};
    const std::string why = (info > 0 && info <= 5) ? reasons[info] : "illegal argument " + std::to_string(-info);
    throw NumericalError(std::string("SB02MD (") + (dico == 'C' ? "CARE" : "DARE") + ") failed: " + why);
  }
  Matrix X = 0.5 * (q + q.transpose());  // SLICOT fills the full matrix; symmetrise round-off
  return X;
}

}  // namespace

RiccatiResult SolveCare(const Matrix& A, const Matrix& B, const Matrix& Q, const Matrix& R) {
  CheckShapes(A, B, Q, R);
  const Matrix Rinv_Bt = R.llt().solve(B.transpose());
  const Matrix G = B * Rinv_Bt;
  RiccatiResult res;
  res.X = Solve('C', A, G, Q, res.rcond);
  res.K = Rinv_Bt * res.X;
  const Eigen::VectorXcd ev = linalg::Eigenvalues(A - B * res.K);
  if (!(ev.real().maxCoeff() < 0))
    throw NumericalError("CARE: the solution found does not stabilise A − B K (max Re λ = " +
                         std::to_string(ev.real().maxCoeff()) + ")");
  const Matrix residual = A.transpose() * res.X + res.X * A - res.X * G * res.X + Q;
  res.residual = residual.norm() / std::max(1.0, Q.norm() + res.X.norm() * A.norm());
  if (!(res.residual < 1e-8)) throw NumericalError("CARE residual " + std::to_string(res.residual) + " exceeds 1e-8");
  return res;
}

RiccatiResult SolveDare(const Matrix& A, const Matrix& B, const Matrix& Q, const Matrix& R) {
  CheckShapes(A, B, Q, R);
  const Matrix G = B * R.llt().solve(B.transpose());
  RiccatiResult res;
  res.X = Solve('D', A, G, Q, res.rcond);
  const Matrix S = R + B.transpose() * res.X * B;
  res.K = S.llt().solve(B.transpose() * res.X * A);
  const Eigen::VectorXcd ev = linalg::Eigenvalues(A - B * res.K);
  if (!(ev.cwiseAbs().maxCoeff() < 1))
    throw NumericalError("DARE: the solution found does not stabilise A − B K (max |λ| = " +
                         std::to_string(ev.cwiseAbs().maxCoeff()) + ")");
  const Matrix residual = A.transpose() * res.X * A - res.X - A.transpose() * res.X * B * res.K + Q;
  res.residual = residual.norm() / std::max(1.0, Q.norm() + res.X.norm() * A.squaredNorm());
  if (!(res.residual < 1e-8)) throw NumericalError("DARE residual " + std::to_string(res.residual) + " exceeds 1e-8");
  return res;
}

RiccatiResult KalmanBucyGain(const Matrix& A, const Matrix& C, const Matrix& W, const Matrix& V) {
  RiccatiResult dual = SolveCare(A.transpose(), C.transpose(), W, V);
  RiccatiResult res;
  res.X = dual.X;
  res.K = dual.K.transpose();  // L = P Cᵀ V⁻¹ (n×p)
  res.residual = dual.residual;
  res.rcond = dual.rcond;
  return res;
}

}  // namespace uavmpc::estimation
