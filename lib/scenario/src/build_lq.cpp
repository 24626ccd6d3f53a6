// Building the Kalman filter of a scenario.
#include <cmath>
#include <limits>

#include "core/error.hpp"
#include "loader_detail.hpp"
#include "models/discretize.hpp"
#include "scenario/build.hpp"

namespace uavmpc::scenario {

std::shared_ptr<estimation::KalmanFilter> BuildEstimator(const Scenario& s) {
  const auto& e = s.estimator;
  if (!e.enabled) return nullptr;
  const auto plant = ToLti(DesignModel(s)).model;  // controller.model, else the plant's
  const double dt = s.simulation.sample_time;
  const auto d = models::DiscretizeZoh(plant, dt);
  estimation::KalmanSettings k;
  const Index p = static_cast<Index>(e.measured.size());
  k.model = d;
  k.model.C.resize(p, plant.num_states());
  k.model.D.resize(p, plant.num_inputs());
  for (Index i = 0; i < p; ++i) {
    const int o = detail::SignalIndex(s.plant.outputs, e.measured[static_cast<std::size_t>(i)]);
    k.measured.push_back(o);
    k.model.C.row(i) = plant.C().row(o);
    k.model.D.row(i) = plant.D().row(o);
  }
  k.process_noise = estimation::DiscretiseProcessNoise(plant.A(), e.process_noise, dt);
  k.measurement_noise = e.measurement_noise;
  k.time_varying = e.mode == "time_varying";
  k.output_disturbance = e.output_disturbance;
  if (k.output_disturbance) {
    k.disturbance_noise = Matrix::Zero(p, p);
    for (Index i = 0; i < p; ++i)
      k.disturbance_noise(i, i) = e.disturbance_noise.at(e.measured[static_cast<std::size_t>(i)]);
  }
  k.initial_estimate = e.initial_estimate;
  k.initial_covariance = e.initial_covariance;
  return std::make_shared<estimation::KalmanFilter>(std::move(k));
}

}  // namespace uavmpc::scenario
