#pragma once
/// The top-level state estimator (`estimator:`). Included by scenario.hpp; see
/// docs/scenario-reference.md for every key, its unit and default.
#include <map>
#include <string>
#include <vector>

#include "core/types.hpp"

namespace uavmpc::scenario {

/// Top-level `estimator:` (type kalman) for the ZOH-discretised plant model.
struct EstimatorSpec {
  bool enabled = false;
  std::string type = "kalman";        ///< kalman (discrete filter) | kalman_bucy (continuous observer)
  std::string mode = "steady_state";  ///< steady_state | time_varying (kalman)
  std::vector<std::string> measured;  ///< plant outputs the filter uses (default: all)
  Matrix process_noise;               ///< W (n×n), continuous intensity [state unit²/s] (empty: per sample)
  Matrix process_noise_per_sample;    ///< Q_d (n×n), covariance per sample (kalman; the dlqe convention)
  Matrix measurement_noise;           ///< V (p×p): kalman the variance of each sample [output unit²],
                                      ///< kalman_bucy the intensity [output unit²·s]
  bool output_disturbance = false;
  /// per measured output: the random walk's variance per sample (kalman) or intensity [unit²/s] (kalman_bucy)
  std::map<std::string, double> disturbance_noise;
  Vector initial_estimate;    ///< x̂(0|−1) (n; default 0)
  Matrix initial_covariance;  ///< P(0|−1) (empty: the steady-state prior covariance)
};

}  // namespace uavmpc::scenario
