#pragma once
/// Transfer-function matrix (the legacy toolbox's multi-input step format, MATLAB's tf(num, den) with
/// cell arrays and 'IODelay'):
///   G(s) = [G_ij(s) e^{−θ_ij s}],  i = 1 … p (outputs), j = 1 … m (inputs),
/// each G_ij a proper SISO transfer function (models/transfer_function.hpp) with dead time θ_ij.
/// Its realisation is minimal (docs/models.md, "Transfer-function matrices"): the elements' controllable
/// canonical forms appended (n = Σ deg den_ij states), reduced by SLICOT TB01PD (staircase removal of the
/// uncontrollable, then the unobservable part, after balancing) to the McMillan degree n_r of G without
/// its dead times. The dead times become per-input delays: the elements of one input column that are not
/// zero must share θ (the column's delay); a zero element's θ is ignored.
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

/// ẋ = A x + B u(t − θ), y = C x + D u(t − θ) with θ per input.
struct DelayedRealization {
  ContinuousLti model;               ///< A n_r×n_r, B n_r×m, C p×n_r, D p×m
  std::vector<double> input_delays;  ///< per input θ_j [s] (m entries)
};

/// True when the element is identically zero (every numerator coefficient 0).
bool IsZero(const TransferFunction& g);

/// The per-input delays θ_j. Throws InvalidArgument naming the elements (1-based, "(i,j)") when two non-zero
/// elements of one column have different dead times.
std::vector<double> ColumnDelays(const TransferMatrix& G);

/// The default rank tolerance of MinimalRealization: √ε ≈ 1.5e−8, MATLAB's minreal default. Coefficients given
/// to 10 significant digits (a TF matrix computed from a state space and printed) leave the removed modes at
/// ~1e−10 relative, which SLICOT's own default n²·ε would keep as 2n spurious near-cancelling states.
inline constexpr double kMinimalRealizationTolerance = 1.4901161193847656e-08;

/// The minimal realisation described above. `tolerance`: TB01PD's rank tolerance, a lower bound on the
/// reciprocal condition number of the staircase blocks taken as full rank (≤ 0: SLICOT's n²·ε). Throws InvalidArgument
/// for a malformed matrix (shape, an element failing Validate, column delays) and NumericalError if TB01PD fails.
DelayedRealization MinimalRealization(const TransferMatrix& G, double tolerance = kMinimalRealizationTolerance);

}  // namespace uavmpc::models
