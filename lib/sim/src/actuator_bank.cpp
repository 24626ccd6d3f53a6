#include "actuator_bank.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "input_schedule.hpp"

namespace uavmpc::sim::detail {

ActuatorBank::ActuatorBank(std::vector<ActuatorModel> models, Index num_control_inputs)
    : models_(std::move(models)),
      index_(static_cast<std::size_t>(num_control_inputs), -1),
      gain_(static_cast<std::size_t>(num_control_inputs), 1.0),
      offset_(static_cast<std::size_t>(num_control_inputs), 0.0) {
  faulted_.reserve(static_cast<std::size_t>(num_control_inputs));
  for (Index c = 0; c < static_cast<Index>(models_.size()); ++c) {
    if (!models_[static_cast<std::size_t>(c)].has_state()) continue;
    index_[static_cast<std::size_t>(c)] = static_cast<int>(channel_.size());
    channel_.push_back(c);
  }
  for (Index c = 0; c < static_cast<Index>(models_.size()); ++c) {
    const auto& m = models_[static_cast<std::size_t>(c)];
    if (!m.has_state() && (std::isfinite(m.min) || std::isfinite(m.max))) clipped_.push_back(c);
  }
  mode_.assign(channel_.size(), Mode::kHold);
  slope_.assign(channel_.size(), 0.0);
  target_.assign(channel_.size(), 0.0);
  switch_time_.assign(channel_.size(), std::numeric_limits<double>::infinity());
}

double ActuatorBank::Clip(Index c, double v) const {
  if (models_.empty()) return v;
  const auto& a = models_[static_cast<std::size_t>(c)];
  return std::min(std::max(v, a.min), a.max);
}

void ActuatorBank::Initialize(const Vector& u_before, Eigen::Ref<Vector> a) const {
  for (Index i = 0; i < num_states(); ++i) a(i) = Clip(channel(i), u_before(channel(i)));
}

void ActuatorBank::Applied(const Vector& w, const Eigen::Ref<const Vector>& a, Vector& out) const {
  out = w;
  if (!models_.empty())
    for (Index c = 0; c < static_cast<Index>(index_.size()); ++c) {
      const int i = index_[static_cast<std::size_t>(c)];
      out(c) = Clip(c, i >= 0 ? a(i) : w(c));  // (a state stays within the limits up to rounding)
    }
  ApplyFaults(out);
}

void ActuatorBank::Substitute(const double* a, Vector& w) const {
  for (Index i = 0; i < num_states(); ++i) w(channel(i)) = a[i];
  for (Index c : clipped_) w(c) = Clip(c, w(c));
  ApplyFaults(w);
}

void ActuatorBank::SetFault(Index c, double gain, double offset) {
  const auto k = static_cast<std::size_t>(c);
  if (std::find(faulted_.begin(), faulted_.end(), c) == faulted_.end()) faulted_.push_back(c);
  gain_[k] = gain;
  offset_[k] = offset;
}

double ActuatorBank::SetModes(double t0, const Vector& w, Eigen::Ref<Vector> a) {
  double first = std::numeric_limits<double>::infinity();
  const double eps = 4e-12 * std::max(1.0, std::abs(t0));
  for (Index i = 0; i < num_states(); ++i) {
    const auto k = static_cast<std::size_t>(i);
    const Index c = channel(i);
    const auto& act = models_[static_cast<std::size_t>(c)];
    const double target = Clip(c, w(c));
    const double gap = target - a(i), sign = gap >= 0 ? 1.0 : -1.0;
    const double tau = act.time_constant, rate = act.rate_max;
    double ts = std::numeric_limits<double>::infinity();
    target_[k] = target;
    slope_[k] = 0.0;
    if (tau > 0.0) {
      const double excess = std::abs(gap) - rate * tau;  // > 0: the rate limit binds first
      if (std::isfinite(rate) && excess / rate > eps) {
        mode_[k] = Mode::kSlope;
        slope_[k] = sign * rate;
        ts = t0 + excess / rate;
      } else {
        if (std::isfinite(rate) && excess > 0) a(i) = target - sign * rate * tau;
        mode_[k] = Mode::kLag;
      }
    } else if (std::abs(gap) / rate > eps) {
      mode_[k] = Mode::kSlope;
      slope_[k] = sign * rate;
      ts = t0 + std::abs(gap) / rate;
    } else {
      a(i) = target;
      mode_[k] = Mode::kHold;
    }
    switch_time_[k] = ts;
    first = std::min(first, ts);
  }
  return first;
}

void ActuatorBank::Snap(double t1, const Vector& w, Eigen::Ref<Vector> a) const {
  for (Index i = 0; i < num_states(); ++i) {
    const double ts = switch_time_[static_cast<std::size_t>(i)];
    if (!std::isfinite(ts) || Before(t1, ts)) continue;
    const Index c = channel(i);
    const auto& act = models_[static_cast<std::size_t>(c)];
    const double target = Clip(c, w(c));
    const double sign = target - a(i) >= 0 ? 1.0 : -1.0;
    a(i) = act.time_constant > 0.0 ? target - sign * act.rate_max * act.time_constant : target;
  }
}

void ActuatorBank::Rates(const double* a, double* adot) const {
  for (std::size_t i = 0; i < channel_.size(); ++i)
    adot[i] = mode_[i] == Mode::kHold ? 0.0
              : mode_[i] == Mode::kSlope
                  ? slope_[i]
                  : (target_[i] - a[i]) / models_[static_cast<std::size_t>(channel_[i])].time_constant;
}

double ActuatorBank::RateJacobian(Index i) const {
  const auto k = static_cast<std::size_t>(i);
  return mode_[k] == Mode::kLag ? -1.0 / models_[static_cast<std::size_t>(channel_[k])].time_constant : 0.0;
}

}  // namespace uavmpc::sim::detail
