#pragma once
/// Transfer-function matrix (the legacy toolbox's multi-input step format, MATLAB's tf(num, den) with
/// cell arrays and 'IODelay'):
///   G(s) = [G_ij(s) e^{−θ_ij s}],  i = 1 … p (outputs), j = 1 … m (inputs),
/// each G_ij a proper SISO transfer function (models/transfer_function.hpp) with dead time θ_ij.
/// Its realisation is minimal (docs/models.md, "Transfer-function matrices"): the elements' controllable
/// canonical forms appended (n = Σ deg den_ij states), reduced by SLICOT TB01PD (staircase removal of the
/// uncontrollable, then the unobservable part, after balancing) to the McMillan degree n_r of G without
/// its dead times. The dead times become input delays on channels: each input u_j fans out into one channel per
/// distinct θ among the non-zero elements of its column (a zero element's θ is ignored), and element (i, j)
/// is driven by the channel of (j, θ_ij). A column whose elements share θ is one channel, as a single-delay
/// input; the Wood–Berry column [[1, 3], [7, 3]] min gives three channels (u_1 at 1 and 7, u_2 at 3).
#include <string>
#include <vector>

#include "models/continuous_lti.hpp"
#include "models/transfer_function.hpp"

namespace uavmpc::models {

struct TransferMatrix {
  Index rows = 0, cols = 0;                ///< p outputs, m inputs
  std::vector<TransferFunction> elements;  ///< row-major, p·m entries
  const TransferFunction& at(Index i, Index j) const { return elements[static_cast<std::size_t>(i * cols + j)]; }
};

/// The input channels of a transfer matrix: w_k(t) = u_{s_k}(t − θ_k), k = 0 … m_c − 1. Channels 0 … m − 1
/// carry inputs 0 … m − 1 at each column's smallest dead time; the others (only where a column has several
/// dead times) follow by input, then by dead time. Without such a column m_c = m and s_k = k.
struct InputChannels {
  std::vector<Index> sources;  ///< s_k ∈ [0, m) (m_c entries)
  std::vector<double> delays;  ///< θ_k ≥ 0 [s] (m_c entries)
};

/// The input that channel c carries: sources[c], or c itself without sources (one channel per input).
inline Index CommandOf(const std::vector<Index>& sources, Index c) {
  return sources.empty() ? c : sources[static_cast<std::size_t>(c)];
}
/// The number of inputs m the channels carry: the largest source + 1, or `channels` without sources.
Index NumCommands(const std::vector<Index>& sources, Index channels);

/// ẋ = A x + B w(t), y = C x + D w(t), w the input channels above (m_c of them).
struct DelayedRealization {
  ContinuousLti model;               ///< A n_r×n_r, B n_r×m_c, C p×n_r, D p×m_c
  std::vector<double> input_delays;  ///< θ_k per channel [s] (m_c entries)
  std::vector<Index> input_sources;  ///< s_k per channel (m_c entries; the identity when m_c = m)
};

/// True when the element is identically zero (every numerator coefficient 0).
bool IsZero(const TransferFunction& g);

/// The channels of G (InputChannels): its distinct dead times per column, compared exactly as written.
InputChannels ColumnChannels(const TransferMatrix& G);

/// The model from the inputs u (m) instead of the channels, every dead time dropped: B F and D F with
/// F (m_c × m) the fan-out, F(k, s_k) = 1. channels: A n×n, B n×m_c, C p×n, D p×m_c; sources: m_c entries < m.
ContinuousLti FoldChannels(const ContinuousLti& channels, const std::vector<Index>& sources, Index inputs);

/// The default rank tolerance of MinimalRealization: √ε ≈ 1.5e−8, MATLAB's minreal default. Coefficients given
/// to 10 significant digits (a TF matrix computed from a state space and printed) leave the removed modes at
/// ~1e−10 relative, which SLICOT's own default n²·ε would keep as 2n spurious near-cancelling states.
inline constexpr double kMinimalRealizationTolerance = 1.4901161193847656e-08;

/// The minimal realisation described above. `tolerance`: TB01PD's rank tolerance, a lower bound on the
/// reciprocal condition number of the staircase blocks taken as full rank (≤ 0: SLICOT's n²·ε). Throws InvalidArgument
/// for a malformed matrix (shape, an element failing Validate) and NumericalError if TB01PD fails.
DelayedRealization MinimalRealization(const TransferMatrix& G, double tolerance = kMinimalRealizationTolerance);

}  // namespace uavmpc::models
