#pragma once
/// Zero-order-hold discretisation and step-response coefficients.
#include <cstddef>
#include <vector>

#include "models/continuous_lti.hpp"

namespace uavmpc::models {

/// x_{k+1} = Φ x_k + Γ u_k,  y_k = C x_k + D u_k. Φ: n×n, Γ: n×m, C: p×n, D: p×m.
struct DiscreteLti {
  Matrix Phi, Gamma, C, D;
  double time_step = 0.0;
};

/// Exact ZOH by the block matrix exponential (Van Loan 1978):
///   exp([A B; 0 0]·Δt) = [Φ Γ; 0 I],  Φ = e^{AΔt},  Γ = ∫_0^Δt e^{Aτ} dτ B.
DiscreteLti DiscretizeZoh(const ContinuousLti& model, double time_step);

/// Φ(h), Γ(h) of DiscretizeZoh for the few distinct interval lengths h of a simulation (the sample
/// period, its dense-output and disturbance sub-intervals, the pieces cut by dead times): each is
/// computed on first use and kept, so a lookup of a known length does not allocate. A length within
/// kSameLength = 1e-11 s of a cached one reuses it: the simulator's instants are rounded to 1e-12 s
/// and an interval t_b − t_a near t = 600 s is off by ulps of t (1e-13 s each), which must not
/// make a new exponential per sample; the state error is then at most 1e-11 s·|ẋ| per interval.
/// Past `capacity` lengths the oldest entry is replaced, but never the one the previous At call
/// returned: a caller may hold two references (e.g. Φ(s) and Φ(s/2)) across consecutive calls.
/// n = model states, m = model inputs: Φ n×n, Γ n×m.
class ZohCache {
 public:
  static constexpr double kSameLength = 1e-11;  ///< [s]
  /// capacity ≥ 2 (InvalidArgument otherwise).
  explicit ZohCache(ContinuousLti model, std::size_t capacity = 32);
  /// The discretisation for h > 0 (InvalidArgument otherwise).
  const DiscreteLti& At(double h);
  /// x ← Φ(h) x + Γ(h) w, x (n), w (m): the exact solution of ẋ = A x + B w with w held over h.
  void Advance(double h, const Eigen::Ref<const Vector>& w, Eigen::Ref<Vector> x);
  std::size_t size() const { return entries_.size(); }
  long computed() const { return computed_; }  ///< matrix exponentials evaluated so far

 private:
  ContinuousLti model_;
  std::size_t capacity_, next_ = 0, last_ = 0;  ///< next_: the next to replace; last_: the last returned
  std::vector<DiscreteLti> entries_;
  Vector scratch_;
  long computed_ = 0;
};

/// Unit-step-response coefficients of a continuous model with per-input dead times θ_j ≥ 0,
/// sampled at t = kΔt, k = 1..N (S_0 dropped, as in the legacy MPC Toolbox):
///   S_k[:, j] = s_j(kΔt − θ_j),  s(t) = C ∫_0^t e^{Aτ} dτ B + D for t ≥ 0, 0 for t < 0.
/// Returned as N matrices of size p×m. Exact (no quadrature): a fractional delay is handled by
/// one ZOH step of length Δt − (θ mod Δt), then whole steps.
std::vector<Matrix> StepResponseCoefficients(const ContinuousLti& model, double time_step, int count,
                                             const std::vector<double>& input_delays = {});

}  // namespace uavmpc::models
