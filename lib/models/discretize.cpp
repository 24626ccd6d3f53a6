#include "models/discretize.hpp"

#include <cmath>
#include <string>
#include <utility>

#include "core/error.hpp"
#include "core/linalg.hpp"

namespace uavmpc::models {

DiscreteLti DiscretizeZoh(const ContinuousLti& model, double time_step) {
  UAVMPC_DEMAND(std::isfinite(time_step) && time_step > 0.0, "time_step must be > 0");
  const Index n = model.num_states(), m = model.num_inputs();
  DiscreteLti d;
  d.time_step = time_step;
  d.C = model.C();
  d.D = model.D();
  if (n == 0) {
    d.Phi = Matrix::Zero(0, 0);
    d.Gamma = Matrix::Zero(0, m);
    return d;
  }
  Matrix M = Matrix::Zero(n + m, n + m);
  M.topLeftCorner(n, n) = model.A() * time_step;
  M.topRightCorner(n, m) = model.B() * time_step;
  const Matrix E = linalg::Expm(M);
  d.Phi = E.topLeftCorner(n, n);
  d.Gamma = E.topRightCorner(n, m);
  return d;
}

ZohCache::ZohCache(ContinuousLti model, std::size_t capacity)
    : model_(std::move(model)), capacity_(capacity), scratch_(model_.num_states()) {
  UAVMPC_DEMAND(capacity_ >= 2, "capacity must be >= 2");
  entries_.reserve(capacity_);
}

const DiscreteLti& ZohCache::At(double h) {
  UAVMPC_DEMAND(std::isfinite(h) && h > 0.0, "the interval length must be > 0");
  for (std::size_t i = 0; i < entries_.size(); ++i)
    if (std::abs(entries_[i].time_step - h) <= kSameLength) return entries_[last_ = i];
  ++computed_;
  if (entries_.size() < capacity_) {  // reserved: earlier references stay valid
    entries_.push_back(DiscretizeZoh(model_, h));
    return entries_[last_ = entries_.size() - 1];
  }
  if (next_ == last_) next_ = (next_ + 1) % capacity_;
  last_ = next_;
  next_ = (next_ + 1) % capacity_;
  entries_[last_] = DiscretizeZoh(model_, h);
  return entries_[last_];
}

void ZohCache::Advance(double h, const Eigen::Ref<const Vector>& w, Eigen::Ref<Vector> x) {
  const DiscreteLti& d = At(h);
  scratch_.noalias() = d.Phi * x;  // x(t + h) = Φ(h) x(t) + Γ(h) w
  scratch_.noalias() += d.Gamma * w;
  x = scratch_;
}

std::vector<Matrix> StepResponseCoefficients(const ContinuousLti& model, double time_step, int count,
                                             const std::vector<double>& input_delays) {
  UAVMPC_DEMAND(count >= 1, "count must be >= 1");
  const Index m = model.num_inputs(), p = model.num_outputs(), n = model.num_states();
  UAVMPC_DEMAND(input_delays.empty() || static_cast<Index>(input_delays.size()) == m,
                "input_delays must be empty or have one entry per input");
  const DiscreteLti zoh = DiscretizeZoh(model, time_step);
  std::vector<Matrix> S(static_cast<std::size_t>(count), Matrix::Zero(p, m));
  for (Index j = 0; j < m; ++j) {
    const double theta = input_delays.empty() ? 0.0 : input_delays[static_cast<std::size_t>(j)];
    UAVMPC_DEMAND(std::isfinite(theta) && theta >= 0.0, "input delays must be >= 0");
    // θ = d·Δt + f with 0 ≤ f < Δt (with a tolerance so that θ = 3Δt is not 2Δt + Δt).
    double whole = std::floor(theta / time_step + 1e-9);
    if (whole >= count) continue;  // delayed beyond the horizon: S stays 0 (and d fits an int)
    double frac = theta - whole * time_step;
    if (frac < 1e-12 * time_step) frac = 0.0;
    const int d = static_cast<int>(whole);
    // First sample index with kΔt − θ > 0 and the state from rest at that time.
    Vector x = Vector::Zero(n);
    int k0;
    if (frac == 0.0) {
      k0 = d + 1;
      x = zoh.Gamma.col(j);
    } else {
      k0 = d + 1;
      const DiscreteLti partial = DiscretizeZoh(model, time_step - frac);
      x = partial.Gamma.col(j);
    }
    for (int k = k0; k <= count; ++k) {
      S[static_cast<std::size_t>(k - 1)].col(j) = model.C() * x + model.D().col(j);
      x = zoh.Phi * x + zoh.Gamma.col(j);
    }
  }
  return S;
}

}  // namespace uavmpc::models
