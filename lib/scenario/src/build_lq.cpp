// Building the estimator of a scenario: the discrete Kalman filter or the Kalman–Bucy observer.
#include <cmath>
#include <limits>

#include "core/error.hpp"
#include "loader_detail.hpp"
#include "models/discretize.hpp"
#include "scenario/build.hpp"

namespace uavmpc::scenario {

std::shared_ptr<estimation::StateEstimator> BuildEstimator(const Scenario& s) {
  const auto& e = s.estimator;
  if (!e.enabled) return nullptr;
  const auto plant = ToLti(DesignModel(s)).model;  // controller.model, else the plant's
  const double dt = s.simulation.sample_time;
  const Index p = static_cast<Index>(e.measured.size());
  std::vector<int> measured;
  Matrix C(p, plant.num_states()), D(p, plant.num_inputs());
  for (Index i = 0; i < p; ++i) {
    const int o = detail::SignalIndex(s.plant.outputs, e.measured[static_cast<std::size_t>(i)]);
    measured.push_back(o);
    C.row(i) = plant.C().row(o);
    D.row(i) = plant.D().row(o);
  }
  Matrix Wd;
  if (e.output_disturbance) {
    Wd = Matrix::Zero(p, p);
    for (Index i = 0; i < p; ++i) Wd(i, i) = e.disturbance_noise.at(e.measured[static_cast<std::size_t>(i)]);
  }
  if (e.type == "kalman_bucy") {
    estimation::KalmanBucySettings k;
    k.model = models::ContinuousLti(plant.A(), plant.B(), C, D);
    k.process_noise = e.process_noise;
    k.measurement_noise = e.measurement_noise;
    k.sample_period = dt;
    k.output_disturbance = e.output_disturbance;
    k.disturbance_noise = Wd;
    k.initial_estimate = e.initial_estimate;
    k.measured = measured;
    return std::make_shared<estimation::KalmanBucyObserver>(std::move(k));
  }
  estimation::KalmanSettings k;
  k.model = models::DiscretizeZoh(plant, dt);
  k.model.C = C;
  k.model.D = D;
  k.measured = measured;
  k.process_noise = e.process_noise_per_sample.size()
                        ? e.process_noise_per_sample
                        : estimation::DiscretiseProcessNoise(plant.A(), e.process_noise, dt);
  k.measurement_noise = e.measurement_noise;
  k.time_varying = e.mode == "time_varying";
  k.output_disturbance = e.output_disturbance;
  k.disturbance_noise = Wd;
  k.initial_estimate = e.initial_estimate;
  k.initial_covariance = e.initial_covariance;
  return std::make_shared<estimation::KalmanFilter>(std::move(k));
}

}  // namespace uavmpc::scenario
