#include "models/transfer_matrix.hpp"

#include <algorithm>
#include <cstddef>

#include "core/error.hpp"
#include "core/text.hpp"

extern "C" {
// SLICOT TB01PD (Fortran 77): minimal, controllable or observable realisation of (A, B, C) by orthogonal
// staircase reductions. Trailing arguments: the hidden lengths of the two CHARACTER*1 arguments.
void tb01pd_(const char* job, const char* equil, const int* n, const int* m, const int* p, double* a, const int* lda,
             double* b, const int* ldb, double* c, const int* ldc, int* nr, const double* tol, int* iwork,
             double* dwork, const int* ldwork, int* info, std::size_t, std::size_t);
}

namespace uavmpc::models {

bool IsZero(const TransferFunction& g) {
  return std::all_of(g.numerator.begin(), g.numerator.end(), [](double c) { return c == 0.0; });
}

std::vector<double> ColumnDelays(const TransferMatrix& G) {
  std::vector<double> delays(static_cast<std::size_t>(G.cols), 0.0);
  for (Index j = 0; j < G.cols; ++j) {
    Index first = -1;
    for (Index i = 0; i < G.rows; ++i) {
      const auto& g = G.at(i, j);
      if (IsZero(g)) continue;
      if (first < 0) {
        first = i;
        delays[static_cast<std::size_t>(j)] = g.dead_time;
      } else if (g.dead_time != delays[static_cast<std::size_t>(j)]) {
        auto el = [j](Index r) { return "(" + std::to_string(r + 1) + "," + std::to_string(j + 1) + ")"; };
        throw InvalidArgument("elements " + el(first) + " and " + el(i) + " have dead times " +
                              MessageNumber(delays[static_cast<std::size_t>(j)]) + " s and " +
                              MessageNumber(g.dead_time) +
                              " s: the non-zero elements of one input column must share their dead time, which is "
                              "realised as that input's delay");
      }
    }
  }
  return delays;
}

DelayedRealization MinimalRealization(const TransferMatrix& G, double tolerance) {
  const Index p = G.rows, m = G.cols;
  UAVMPC_DEMAND(p >= 1 && m >= 1, "a transfer-function matrix needs at least one row and one column");
  UAVMPC_DEMAND(static_cast<Index>(G.elements.size()) == p * m,
                "a transfer-function matrix needs rows x cols elements");
  std::vector<double> delays = ColumnDelays(G);

  // The elements' controllable canonical forms appended: element (i, j) is driven by u_j and adds to y_i.
  Index n = 0;
  for (const auto& g : G.elements) {
    Validate(g);
    if (!IsZero(g)) n += static_cast<Index>(g.denominator.size()) - 1;
  }
  const Index ldc = std::max<Index>({Index{1}, m, p}), bcols = std::max(m, p);
  Matrix A = Matrix::Zero(std::max<Index>(n, 1), std::max<Index>(n, 1));
  Matrix B = Matrix::Zero(std::max<Index>(n, 1), bcols);  // TB01PD's B is N × max(M, P)
  Matrix C = Matrix::Zero(ldc, std::max<Index>(n, 1));    // and its C max(1, M, P) × N
  Matrix D = Matrix::Zero(p, m);
  Index at = 0;
  for (Index i = 0; i < p; ++i)
    for (Index j = 0; j < m; ++j) {
      const auto& g = G.at(i, j);
      if (IsZero(g)) continue;
      const ContinuousLti e = ToStateSpace(g);
      const Index k = e.num_states();
      A.block(at, at, k, k) = e.A();
      B.block(at, j, k, 1) = e.B();
      C.block(i, at, 1, k) = e.C();
      D(i, j) = e.D()(0, 0);
      at += k;
    }
  if (n == 0) return {ContinuousLti(Matrix(0, 0), Matrix(0, m), Matrix(p, 0), D), delays};  // a static gain

  const int N = static_cast<int>(n), M = static_cast<int>(m), P = static_cast<int>(p);
  const int lda = static_cast<int>(A.rows()), ldb = static_cast<int>(B.rows()), ldc_i = static_cast<int>(C.rows());
  std::vector<int> iwork(static_cast<std::size_t>(n + bcols));
  const int ldwork = std::max(1, N + std::max({N, 3 * M, 3 * P}));
  std::vector<double> dwork(static_cast<std::size_t>(ldwork));
  int nr = 0, info = 0;
  const char job = 'M', equil = 'S';
  tb01pd_(&job, &equil, &N, &M, &P, A.data(), &lda, B.data(), &ldb, C.data(), &ldc_i, &nr, &tolerance, iwork.data(),
          dwork.data(), &ldwork, &info, 1, 1);
  if (info != 0) throw NumericalError("TB01PD (minimal realisation) failed: illegal argument " + std::to_string(-info));
  const Index r = nr;
  return {ContinuousLti(A.topLeftCorner(r, r), B.topLeftCorner(r, m), C.topLeftCorner(p, r), D), delays};
}

}  // namespace uavmpc::models
