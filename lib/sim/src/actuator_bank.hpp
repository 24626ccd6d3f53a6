#pragma once
/// The actuators between the held commands and the plant (private to lib/sim; the models are
/// those of sim/mission.hpp). Per control channel c: ū_c = clip(u_c, min_c, max_c); a channel whose
/// actuator has a state (a rate limit or a servo lag) gets one ODE state a_i after the plant's,
/// z = [x; a]. Between switching instants ū is constant and each a_i follows one linear mode:
///
///   kHold:  ȧ = 0            (a = ū)
///   kSlope: ȧ = ±R           (rate-limited, until t* = t0 + (|ū − a0| − Rτ)/R, τ = 0: |ū − a0|/R)
///   kLag:   ȧ = (ū − a)/τ    (servo lag, once |ū − a| ≤ Rτ)
///
/// SetModes picks each mode and returns the first t*; the simulator integrates up to it, then Snap
/// puts the states that reached their switch exactly on it (a = ū ∓ Rτ), and SetModes again.
/// Preallocated: no call allocates.
#include <vector>

#include "core/types.hpp"
#include "sim/mission.hpp"

namespace uavmpc::sim::detail {

class ActuatorBank {
 public:
  /// models: one per control channel (empty: ideal actuators, the plant sees the command).
  ActuatorBank(std::vector<ActuatorModel> models, Index num_control_inputs);

  Index num_states() const { return static_cast<Index>(channel_.size()); }  ///< na
  Index channel(Index i) const { return channel_[static_cast<std::size_t>(i)]; }
  /// ū_c = clip(v, min_c, max_c) (v itself with ideal actuators).
  double Clip(Index c, double v) const;
  /// a(0) = ū(0⁻) for every state (a: na).
  void Initialize(const Vector& u_before, Eigen::Ref<Vector> a) const;
  /// The input the plant sees at an output instant (w, out: nu + nd): each actuated control channel
  /// replaced by its clipped state, or by its clipped command when it has no state.
  void Applied(const Vector& w, const Eigen::Ref<const Vector>& a, Vector& out) const;
  /// In the ODE's right-hand side: w with each channel that has a state replaced by that state, as
  /// integrated, and each position-limited channel without a state clipped (ū_c).
  void Substitute(const double* a, Vector& w) const;
  /// Sets each state's mode on [t0, …) from a(t0) and the held command w; snaps a state within
  /// rounding of a switch onto it. Returns the first instant at which a mode changes (+inf: none).
  double SetModes(double t0, const Vector& w, Eigen::Ref<Vector> a);
  /// After reaching t1: the states whose rate-limited phase ended at t1 are put on its end value.
  void Snap(double t1, const Vector& w, Eigen::Ref<Vector> a) const;
  /// ȧ (na) in the current modes.
  void Rates(const double* a, double* adot) const;
  /// ∂ȧ_i/∂a_i in the current mode: −1/τ_i (kLag) or 0.
  double RateJacobian(Index i) const;

  /// An actuator fault on control channel c from now on (sim/fault.hpp): the input the plant sees
  /// becomes gain·a_c + offset, a_c the clipped command or the actuator state (Applied, Substitute).
  void SetFault(Index c, double gain, double offset);
  double fault_gain(Index c) const { return gain_[static_cast<std::size_t>(c)]; }      ///< g_c (1: healthy)
  double fault_offset(Index c) const { return offset_[static_cast<std::size_t>(c)]; }  ///< o_c (0: healthy)

 private:
  enum class Mode { kHold, kSlope, kLag };
  std::vector<ActuatorModel> models_;  ///< per control channel, or empty
  std::vector<Index> channel_;         ///< control channel of each state
  std::vector<int> index_;             ///< state of each control channel (−1: none)
  std::vector<Index> clipped_;         ///< control channels with position limits and no state
  std::vector<Mode> mode_;
  std::vector<double> slope_, target_, switch_time_;
  std::vector<double> gain_, offset_;  ///< per control channel: the fault map (1, 0 when healthy)
  std::vector<Index> faulted_;         ///< control channels with a fault
  void ApplyFaults(Vector& w) const {
    for (Index c : faulted_) w(c) = gain_[static_cast<std::size_t>(c)] * w(c) + offset_[static_cast<std::size_t>(c)];
  }
};

}  // namespace uavmpc::sim::detail
