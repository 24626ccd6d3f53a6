#include "input_schedule.hpp"

#include <algorithm>
#include <cmath>

#include "sim/simulator.hpp"

namespace uavmpc::sim::detail {

bool Before(double a, double b) { return a < b - 1e-12 * std::max(1.0, std::abs(b)); }

Index InputSchedule::HistoryLength(const std::vector<double>& delays, Index nu, double dt, Index samples) {
  // A command is read back at most ⌈θ/Δt⌉ + 1 samples after it was stored (Applied); two more
  // columns keep the ring clear of the rounding in that bound.
  double theta = 0.0;
  for (Index c = 0; c < nu && c < static_cast<Index>(delays.size()); ++c)
    theta = std::max(theta, delays[static_cast<std::size_t>(c)]);
  const double need = std::ceil(theta / dt) + 3.0;
  return need >= static_cast<double>(samples) ? std::max<Index>(samples, 1) : static_cast<Index>(need);
}

InputSchedule::InputSchedule(Index nu, std::vector<Index> sources, std::vector<double> delays, double sample_period,
                             int substeps, Index samples, const Vector& u_before,
                             const std::vector<signals::Signal>& disturbances)
    : nu_(nu),
      sources_(std::move(sources)),
      delays_(std::move(delays)),
      any_delay_(std::any_of(delays_.begin(), delays_.end(), [](double d) { return d > 0.0; })),
      dt_(sample_period),
      dt_d_(sample_period / substeps),
      substeps_(substeps),
      dist_(static_cast<Index>(disturbances.size()), samples * substeps),
      u_history_(u_before.size(), HistoryLength(delays_, nu, sample_period, samples)),
      u_before_(u_before) {
  const Index nd = dist_.rows();
  for (Index k = 0; k < samples; ++k)
    for (int j = 0; j < substeps_; ++j) {
      const double tj = substeps_ == 1 ? SampleTime(k, dt_) : SampleTime(k, dt_) + j * dt_d_;
      for (Index c = 0; c < nd; ++c)
        dist_(c, k * substeps_ + j) = disturbances[static_cast<std::size_t>(c)].Evaluate(tj);
    }
}

double InputSchedule::Applied(Index c, double time, Index latest) const {
  const double theta = delay(c);
  if (c < nu_) {  // the latest command j ≤ latest with t_j + θ ≤ time
    Index j = static_cast<Index>(std::floor((time - theta) / dt_ + 1e-9));
    j = std::min(j, latest);
    const Index u = CommandOf(sources_, c);
    return j < 0 ? u_before_(u) : u_history_(u, j % u_history_.cols());
  }
  Index j = static_cast<Index>(std::floor((time - theta) / dt_d_ + 1e-9));
  j = std::min(j, (latest + 1) * substeps_ - 1);
  return dist_(c - nu_, std::max<Index>(j, 0));
}

void InputSchedule::AtMeasurement(Index k, double tk, Vector& w) const {
  for (Index c = 0; c < nu_; ++c) w(c) = Applied(c, tk - 1e-12 * dt_, k - 1);
  for (Index c = nu_; c < num_inputs(); ++c) w(c) = dist_(c - nu_, k * substeps_);
}

void InputSchedule::CommandsAfter(Index k, double tk, Vector& w) const {
  for (Index c = 0; c < nu_; ++c) w(c) = Applied(c, tk, k);
}

void InputSchedule::Held(Index k, double t_start, double t_end, Vector& w) const {
  const double tmid = 0.5 * (t_start + t_end);
  for (Index c = 0; c < num_inputs(); ++c) w(c) = Applied(c, tmid, k);
}

void InputSchedule::SwitchingInstants(double tk, double tnext, std::vector<double>& events) const {
  events.clear();
  if (any_delay_) {
    for (Index c = 0; c < num_inputs(); ++c) {
      const double theta = delay(c);
      if (theta <= 0.0) continue;
      const double period = c < nu_ ? dt_ : dt_d_;
      const Index jmin = static_cast<Index>(std::floor((tk - theta) / period)) - 1;
      const Index jmax = static_cast<Index>(std::floor((tnext - theta) / period)) + 1;
      for (Index j = std::max<Index>(0, jmin); j <= jmax; ++j) {
        const double te = (c < nu_ ? SampleTime(j, dt_) : j * period) + theta;
        if (Before(tk, te) && Before(te, tnext)) events.push_back(te);
      }
    }
  }
  if (substeps_ > 1 && dist_.rows() > 0)
    for (int j = 1; j < substeps_; ++j) events.push_back(tk + j * dt_d_);
  std::sort(events.begin(), events.end());
  events.push_back(tnext);
}

std::size_t InputSchedule::reserve_events() const {
  return static_cast<std::size_t>(num_inputs()) * 4 + static_cast<std::size_t>(substeps_) + 2;
}

}  // namespace uavmpc::sim::detail
