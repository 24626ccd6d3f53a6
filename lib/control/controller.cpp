#include "control/controller.hpp"

namespace uavmpc::control {

const char* ToString(StepStatus status) {
  switch (status) {
    case StepStatus::kUnconstrained:
      return "unconstrained";
    case StepStatus::kSolved:
      return "solved";
    case StepStatus::kMaxIterations:
      return "max_iterations";
    case StepStatus::kInfeasible:
      return "infeasible";
  }
  return "?";
}

}  // namespace uavmpc::control
