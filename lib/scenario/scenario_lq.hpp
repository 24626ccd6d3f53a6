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
  std::string type = "kalman";
  std::string mode = "steady_state";  ///< steady_state | time_varying
  std::vector<std::string> measured;  ///< plant outputs the filter uses (default: all)
  Matrix process_noise;               ///< W (n×n), continuous intensity [state unit²/s]
  Matrix measurement_noise;           ///< V (p×p), variance of each sample [output unit²]
  bool output_disturbance = false;
  std::map<std::string, double> disturbance_noise;  ///< per measured output, variance per sample of the random walk
  Vector initial_estimate;                          ///< x̂(0|−1) (n; default 0)
  Matrix initial_covariance;                        ///< P(0|−1) (empty: the steady-state prior covariance)
};

}  // namespace uavmpc::scenario
