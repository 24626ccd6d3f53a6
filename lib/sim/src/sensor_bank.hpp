#pragma once
/// The sensors between the plant and the controller (private to lib/sim; sim/mission.hpp): per
/// output o with a model, y_m = q·round((y + b + σ n)/q), n ~ N(0, 1) drawn once per sample from the
/// seeded source (q = 0: no quantisation, σ = 0: no draw); outputs without a model are passed on.
/// Then the sensor faults of sim/fault.hpp, at the samples t_k ≥ t_f.
#include <cmath>
#include <cstdint>
#include <vector>

#include "core/types.hpp"
#include "sim/fault.hpp"
#include "sim/mission.hpp"

namespace uavmpc::sim::detail {

class SensorBank {
 public:
  /// models: one per output, or empty (ideal sensors).
  SensorBank(std::vector<SensorModel> models, std::uint64_t seed, std::vector<SensorFault> faults = {})
      : models_(std::move(models)), noise_(seed), faults_(std::move(faults)), frozen_(faults_.size(), 0.0) {}

  /// ym (ny) from y (ny) at the sample t (the sensor faults struck at or before t applied); the
  /// reading of the previous sample is kept for a freeze. Allocation-free.
  void Measure(double t, const Vector& y, Vector& ym) {
    Read(y, ym);
    for (std::size_t f = 0; f < faults_.size(); ++f) {
      const auto& fault = faults_[f];
      double& v = ym(fault.output);
      if (t < fault.time - 1e-9) {
        frozen_[f] = v;  // the last reading before t_f
        continue;
      }
      if (t < fault.time + 1e-9 && fault.time <= 1e-9) frozen_[f] = v;  // t_f = 0: frozen at the first reading
      switch (fault.kind) {
        case SensorFaultKind::kDropout:
          v = fault.value;
          break;
        case SensorFaultKind::kFreeze:
          v = frozen_[f];
          break;
        case SensorFaultKind::kBias:
          v += fault.value;
          break;
      }
    }
  }

 private:
  void Read(const Vector& y, Vector& ym) {
    ym = y;
    for (std::size_t o = 0; o < models_.size(); ++o) {
      const auto& s = models_[o];
      double v = y(static_cast<Index>(o)) + s.bias;
      if (s.noise_std > 0.0) v += s.noise_std * noise_.Next();
      if (s.quantization > 0.0) v = s.quantization * std::round(v / s.quantization);
      ym(static_cast<Index>(o)) = v;
    }
  }

  std::vector<SensorModel> models_;
  GaussianSource noise_;
  std::vector<SensorFault> faults_;
  std::vector<double> frozen_;  ///< per fault: the reading a freeze holds
};

}  // namespace uavmpc::sim::detail
