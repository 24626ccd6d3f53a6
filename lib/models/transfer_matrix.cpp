#include "models/transfer_matrix.hpp"

#include <algorithm>
#include <cstddef>

#include "core/error.hpp"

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

InputChannels ColumnChannels(const TransferMatrix& G) {
  InputChannels c;
  std::vector<std::vector<double>> per(static_cast<std::size_t>(G.cols));
  for (Index j = 0; j < G.cols; ++j) {
    auto& d = per[static_cast<std::size_t>(j)];
    for (Index i = 0; i < G.rows; ++i)
      if (!IsZero(G.at(i, j))) d.push_back(G.at(i, j).dead_time);
    std::sort(d.begin(), d.end());
    d.erase(std::unique(d.begin(), d.end()), d.end());
    if (d.empty()) d.push_back(0.0);  // an all-zero column still has its input
    c.sources.push_back(j);
    c.delays.push_back(d.front());
  }
  for (Index j = 0; j < G.cols; ++j) {
    const auto& d = per[static_cast<std::size_t>(j)];
    for (std::size_t k = 1; k < d.size(); ++k) {
      c.sources.push_back(j);
      c.delays.push_back(d[k]);
    }
  }
  return c;
}

Index NumCommands(const std::vector<Index>& sources, Index channels) {
  return sources.empty() ? channels : *std::max_element(sources.begin(), sources.end()) + 1;
}

ContinuousLti FoldChannels(const ContinuousLti& channels, const std::vector<Index>& sources, Index inputs) {
  UAVMPC_DEMAND(static_cast<Index>(sources.size()) == channels.num_inputs(), "one source per channel is needed");
  Matrix B = Matrix::Zero(channels.num_states(), inputs), D = Matrix::Zero(channels.num_outputs(), inputs);
  for (Index k = 0; k < channels.num_inputs(); ++k) {
    const Index j = sources[static_cast<std::size_t>(k)];
    UAVMPC_DEMAND(j >= 0 && j < inputs, "a channel's source is out of range");
    B.col(j) += channels.B().col(k);
    D.col(j) += channels.D().col(k);
  }
  return ContinuousLti(channels.A(), B, channels.C(), D);
}

DelayedRealization MinimalRealization(const TransferMatrix& G, double tolerance) {
  const Index p = G.rows, m = G.cols;
  UAVMPC_DEMAND(p >= 1 && m >= 1, "a transfer-function matrix needs at least one row and one column");
  UAVMPC_DEMAND(static_cast<Index>(G.elements.size()) == p * m,
                "a transfer-function matrix needs rows x cols elements");
  for (const auto& g : G.elements) Validate(g);
  InputChannels channels = ColumnChannels(G);
  const Index mc = static_cast<Index>(channels.sources.size());
  // The channel of element (i, j): the one of input j with its dead time (none for a zero element).
  auto channel_of = [&](Index i, Index j) -> Index {
    if (IsZero(G.at(i, j))) return -1;
    for (Index k = 0; k < mc; ++k)
      if (channels.sources[static_cast<std::size_t>(k)] == j &&
          channels.delays[static_cast<std::size_t>(k)] == G.at(i, j).dead_time)
        return k;
    return -1;  // unreachable: ColumnChannels lists every (j, θ_ij)
  };

  // The elements' controllable canonical forms appended: element (i, j) is driven by its channel and adds
  // to y_i.
  Index n = 0;
  for (const auto& g : G.elements)
    if (!IsZero(g)) n += static_cast<Index>(g.denominator.size()) - 1;
  const Index ldc = std::max<Index>({Index{1}, mc, p}), bcols = std::max(mc, p);
  Matrix A = Matrix::Zero(std::max<Index>(n, 1), std::max<Index>(n, 1));
  Matrix B = Matrix::Zero(std::max<Index>(n, 1), bcols);  // TB01PD's B is N × max(M, P)
  Matrix C = Matrix::Zero(ldc, std::max<Index>(n, 1));    // and its C max(1, M, P) × N
  Matrix D = Matrix::Zero(p, mc);
  Index at = 0;
  for (Index i = 0; i < p; ++i)
    for (Index j = 0; j < m; ++j) {
      const auto& g = G.at(i, j);
      const Index c = channel_of(i, j);
      if (c < 0) continue;
      const ContinuousLti e = ToStateSpace(g);
      const Index k = e.num_states();
      A.block(at, at, k, k) = e.A();
      B.block(at, c, k, 1) = e.B();
      C.block(i, at, 1, k) = e.C();
      D(i, c) = e.D()(0, 0);
      at += k;
    }
  if (n == 0)  // a static gain
    return {ContinuousLti(Matrix(0, 0), Matrix(0, mc), Matrix(p, 0), D), std::move(channels.delays),
            std::move(channels.sources)};

  const int N = static_cast<int>(n), M = static_cast<int>(mc), P = static_cast<int>(p);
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
  return {ContinuousLti(A.topLeftCorner(r, r), B.topLeftCorner(r, mc), C.topLeftCorner(p, r), D),
          std::move(channels.delays), std::move(channels.sources)};
}

}  // namespace uavmpc::models
