#pragma once
/// `controller.type: dmc`: the step-response (DMC) controller of the legacy cmpc toolbox
/// (lib/control/dmc). Keys, units and defaults: docs/scenario-reference.md.
#include <map>
#include <string>
#include <vector>

#include "scenario/controllers/controller_row.hpp"

namespace uavmpc::scenario {

struct DmcSpec {
  static constexpr const char* kType = "dmc";
  int model_horizon = 0;
  int prediction_horizon = 10;
  std::vector<int> control_horizon{2};                 ///< one entry: M; several: block lengths
  std::map<std::string, HorizonValues> output_weight;  ///< per output name
  std::map<std::string, HorizonValues> move_weight;    ///< per input name
  SignalLimitsMap constraints;                         ///< per input or output name (all present after loading)
  SoftLimitsSpec soft;
  std::map<std::string, double> noise_filter_time_constant;  ///< per output [s]
  std::map<std::string, double> disturbance_time_constant;   ///< per output [s]
  std::vector<std::string> integrating_outputs;
  bool preview = true;
  bool trace_prediction = false;  ///< estimator.trace_prediction: yhat_<y> columns in the trace
  TargetSpec target;              ///< target: the steady-state target layer
  QpSpec qp;
};

void Serialize(schema::Archive& a, DmcSpec& spec, const ControllerContext& c);
BuiltController BuildController(const DmcSpec& spec, const Scenario& s);
const SignalLimitsMap* EnforcedLimits(const DmcSpec& spec);
control::QpFallback FallbackPolicy(const DmcSpec& spec);
std::vector<std::string> DesignSummary(const DmcSpec& spec, const control::Controller& controller);

}  // namespace uavmpc::scenario
