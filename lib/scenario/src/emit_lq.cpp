// --print-config of the estimator: block.
#include <fmt/format.h>

#include <cmath>

#include "loader_detail.hpp"

namespace uavmpc::scenario::detail {

void EmitEstimator(YAML::Emitter& e, const Scenario& s) {
  const auto& est = s.estimator;
  if (!est.enabled) return;
  e << YAML::Key << "estimator" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "type" << YAML::Value << est.type;
  e << YAML::Key << "mode" << YAML::Value << est.mode;
  EmitNames(e, "measured", est.measured);
  e << YAML::Key << "process_noise" << YAML::Value;
  EmitSquare(e, est.process_noise);
  e << YAML::Key << "measurement_noise" << YAML::Value;
  EmitSquare(e, est.measurement_noise);
  e << YAML::Key << "output_disturbance" << YAML::Value << est.output_disturbance;
  if (est.output_disturbance) EmitPerName(e, "disturbance_noise", est.disturbance_noise);
  e << YAML::Key << "initial_estimate" << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (Index i = 0; i < est.initial_estimate.size(); ++i) e << Num(est.initial_estimate(i));
  e << YAML::EndSeq;
  if (est.initial_covariance.size()) {
    e << YAML::Key << "initial_covariance" << YAML::Value;
    EmitSquare(e, est.initial_covariance);
  }
  e << YAML::EndMap;
}

}  // namespace uavmpc::scenario::detail
