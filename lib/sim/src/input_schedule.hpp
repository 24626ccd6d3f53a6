#pragma once
/// The input w = [u; d] the plant sees (private to lib/sim), nu control channels and nd disturbance inputs:
///
///   w_c(t) = u_{s_c}(t_j),  j = max{ j ≤ latest : t_j + θ_c ≤ t }   (u(0⁻) while j < 0)
///   w_c(t) = d_c(s_i),  s_i = t_k + iΔt/m on the disturbance hold grid, i = ⌊(t − θ_c)/(Δt/m)⌋
///
/// θ_c: the dead time of channel c; s_c the command it carries (sim::CommandOf: c itself without
/// sources); u(t_j): the command computed at sample j (m commands), held over the sample;
/// d sampled at s_i and held over Δt/m (m = disturbance_substeps). Between switching instants w is
/// constant, so the simulator stops the integrator at each of them (SwitchingInstants).
/// Everything is preallocated at construction: no call allocates. The disturbance table grows with
/// the run (8 bytes per disturbance input and hold instant); the command history does not.
#include <vector>

#include "core/types.hpp"
#include "signals/signal.hpp"

namespace uavmpc::sim::detail {

/// a < b beyond rounding (relative 1e-12): the simulator's comparison of instants.
bool Before(double a, double b);

class InputSchedule {
 public:
  /// nu: control channels; sources: the command of each (empty: channel c is command c); delays: per
  /// input (empty: none); samples: K; u_before: u(0⁻) (one per command); disturbances: nd signals,
  /// evaluated here once on the whole hold grid (nd × K·m).
  InputSchedule(Index nu, std::vector<Index> sources, std::vector<double> delays, double sample_period, int substeps,
                Index samples, const Vector& u_before, const std::vector<signals::Signal>& disturbances);

  Index num_inputs() const { return nu_ + dist_.rows(); }
  /// d_j(t_k), the disturbance sampled at the sample instant (the trace's d_<d>, the measured feed-forward).
  double SampleDisturbance(Index j, Index k) const { return dist_(j, k * substeps_); }
  /// w_c at `time` with the commands known up to sample `latest`.
  double Applied(Index c, double time, Index latest) const;
  /// The input at the measurement of sample k: commands applied just before t_k (u(t_k⁻)),
  /// disturbances d(t_k) (w: nu + nd).
  void AtMeasurement(Index k, double tk, Vector& w) const;
  /// The commands applied just after t_k (u(t_k⁺), the new command included); disturbances untouched.
  void CommandsAfter(Index k, double tk, Vector& w) const;
  /// w on (t_start, t_end) within sample k (all channels, at the midpoint of the piece).
  void Held(Index k, double t_start, double t_end, Vector& w) const;
  /// Stores u(t_k) (one per command) for the dead-time channels.
  void Store(Index k, const Vector& u) { u_history_.col(k % u_history_.cols()) = u; }
  /// The instants in (t_k, t_{k+1}) at which w jumps (delayed command and disturbance switches,
  /// the disturbance hold grid), sorted, then t_{k+1}. events: reserved by reserve_events().
  void SwitchingInstants(double tk, double tnext, std::vector<double>& events) const;
  std::size_t reserve_events() const;

 private:
  double delay(Index c) const { return delays_.empty() ? 0.0 : delays_[static_cast<std::size_t>(c)]; }

  Index nu_;
  std::vector<Index> sources_;  ///< per control channel, or empty
  std::vector<double> delays_;
  bool any_delay_;
  double dt_, dt_d_;  ///< Δt, Δt/m
  int substeps_;      ///< m
  Matrix dist_;       ///< nd × K·m
  /// The columns of u_history_: the commands the dead times may still read, ⌈max θ/Δt⌉ + 3
  /// (at most K).
  static Index HistoryLength(const std::vector<double>& delays, Index nu, double dt, Index samples);
  Matrix u_history_;  ///< m × L, a ring: u(t_j) in column j mod L (constant memory in the run's length)
  Vector u_before_;   ///< u(0⁻) (m)
};

}  // namespace uavmpc::sim::detail
