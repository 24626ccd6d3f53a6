#pragma once
/// The row of a controller type in the registry (scenario/controller_spec.hpp). A type `Foo` is a
/// plain struct `FooSpec` with `static constexpr const char* kType` (its `controller.type` name)
/// and its keys; its file lib/scenario/src/controllers/foo.cpp defines these overloads:
///
///   void Serialize(schema::Archive&, FooSpec&, const ControllerContext&);  // its keys: the schema
///   BuiltController BuildController(const FooSpec&, const Scenario&);      // design-time work
///   const SignalLimitsMap* EnforcedLimits(const FooSpec&);                 // summary: limits checked
///   control::QpFallback FallbackPolicy(const FooSpec&);                    // summary: fallback policy
///   std::vector<std::string> DesignSummary(const FooSpec&, const control::Controller&);  // validate
///
/// Every dispatch on the controller is a std::visit over the variant, so a type without one of
/// them does not compile; nothing falls through to a default type.
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "control/controller.hpp"
#include "scenario/common_spec.hpp"

namespace uavmpc::sim {
class SampleHook;
}

namespace uavmpc::scenario {

struct Scenario;
namespace schema {
class Archive;  // lib/scenario's schema (internal)
}
/// What a controller's keys depend on: the plant, disturbances and simulation parsed before it
/// (internal to lib/scenario: src/controllers/context.hpp).
struct ControllerContext;

using SignalLimitsMap = std::map<std::string, SignalLimits>;

/// What BuildController returns: the controller, the design review's warnings (located, one
/// sentence each) and the sample hooks the controller needs in the loop (path_mpc: the tap that
/// hands it the mission plant's state), appended to the run's hooks after the mission's own.
struct BuiltController {
  std::unique_ptr<control::Controller> controller;
  std::vector<std::string> warnings;
  std::vector<std::shared_ptr<sim::SampleHook>> hooks;
  bool trace_model_prediction = false;  ///< the trace gets yhat_<y> (sim::SignalNames::model_predictions)
  bool trace_target = false;            ///< the trace gets target_<y> (sim::SignalNames::targets)
};

}  // namespace uavmpc::scenario
