#pragma once
/// The sensors between the plant and the controller (private to lib/sim; sim/mission.hpp): per
/// output o with a model, y_m = q·round((y + b + σ n)/q), n ~ N(0, 1) drawn once per sample from the
/// seeded source (q = 0: no quantisation, σ = 0: no draw); outputs without a model are passed on.
#include <cmath>
#include <cstdint>
#include <vector>

#include "core/types.hpp"
#include "sim/mission.hpp"

namespace uavmpc::sim::detail {

class SensorBank {
 public:
  /// models: one per output, or empty (ideal sensors).
  SensorBank(std::vector<SensorModel> models, std::uint64_t seed) : models_(std::move(models)), noise_(seed) {}

  /// ym (ny) from y (ny).
  void Measure(const Vector& y, Vector& ym) {
    ym = y;
    for (std::size_t o = 0; o < models_.size(); ++o) {
      const auto& s = models_[o];
      double v = y(static_cast<Index>(o)) + s.bias;
      if (s.noise_std > 0.0) v += s.noise_std * noise_.Next();
      if (s.quantization > 0.0) v = s.quantization * std::round(v / s.quantization);
      ym(static_cast<Index>(o)) = v;
    }
  }

 private:
  std::vector<SensorModel> models_;
  GaussianSource noise_;
};

}  // namespace uavmpc::sim::detail
