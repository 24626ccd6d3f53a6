#include "sim/control_path.hpp"

#include <chrono>

#include "core/error.hpp"
#include "input_schedule.hpp"  // detail::Before

namespace uavmpc::sim {

ControlPath::ControlPath(control::Controller& controller, estimation::StateEstimator* estimator,
                         const FaultPlan& faults, const Vector& initial_input)
    : controller_(controller),
      initial_estimator_(estimator),
      estimator_(estimator),
      faults_(faults),
      initial_input_(initial_input.size() ? initial_input : Vector::Zero(controller.num_inputs())),
      u_prev_(initial_input_),
      ymc_(controller.num_outputs()),
      u_est_(controller.num_inputs()),
      gain_(Vector::Ones(controller.num_inputs())),
      offset_(Vector::Zero(controller.num_inputs())),
      known_input_(static_cast<std::size_t>(controller.num_inputs()), false),
      reconstructed_(static_cast<std::size_t>(controller.num_outputs()), false) {
  UAVMPC_DEMAND(initial_input_.size() == controller.num_inputs(),
                "initial_input must have one entry per control input");
  Reset();
}

void ControlPath::Reset() {
  estimator_ = initial_estimator_;
  if (estimator_) estimator_->Reset();
  for (const auto& d : faults_.detections)
    if (d.estimator) d.estimator->Reset();
  next_detection_ = 0;
  u_prev_ = initial_input_;
  gain_.setOnes();
  offset_.setZero();
  known_input_.assign(known_input_.size(), false);
  reconstructed_.assign(reconstructed_.size(), false);
  u_ = nullptr;
}

void ControlPath::SetInputMap(Index c, double gain, double offset) {
  gain_(c) = gain;
  offset_(c) = offset;
}

void ControlPath::Reconfigure(double t) {
  const auto& detections = faults_.detections;
  for (; next_detection_ < detections.size() && !detail::Before(t, detections[next_detection_].time);
       ++next_detection_) {
    const FaultDetection& d = detections[next_detection_];
    if (d.controller_variant >= 0) controller_.Reconfigure(d.controller_variant);
    if (d.estimator) {
      UAVMPC_DEMAND(estimator_ != nullptr, "a detection replaces an estimator the run does not have");
      d.estimator->TakeOver(*estimator_);
      estimator_ = d.estimator.get();
    }
    for (Index c : d.known_inputs) known_input_[static_cast<std::size_t>(c)] = true;
    for (Index o : d.reconstructed_outputs) reconstructed_[static_cast<std::size_t>(o)] = true;
  }
}

bool ControlPath::Estimate(const Eigen::Ref<const Vector>& measurement, const Eigen::Ref<const Vector>& model_state) {
  const bool wants_state = controller_.wants_plant_state();
  ymc_ = measurement;
  if (estimator_) {
    // After a detected actuator fault the filter is fed what the surface does (g_c·u_c + o_c).
    u_est_ = u_prev_;
    for (Index c = 0; c < u_est_.size(); ++c)
      if (known_input_[static_cast<std::size_t>(c)]) u_est_(c) = gain_(c) * u_prev_(c) + offset_(c);
    const Vector& xhat = estimator_->Update(measurement, u_est_);
    if (!xhat.allFinite()) return false;
    if (wants_state) controller_.ObservePlantState(xhat);
    for (Index o = 0; o < ymc_.size(); ++o)  // a lost sensor: the controller sees the estimate's output
      if (reconstructed_[static_cast<std::size_t>(o)])
        ymc_(o) = faults_.output_C.row(o).dot(xhat) + faults_.output_D.row(o).dot(u_est_);
  } else if (wants_state) {
    controller_.ObservePlantState(model_state);
  }
  return true;
}

const Vector& ControlPath::Control(const Eigen::Ref<const Matrix>& reference_preview,
                                   const Eigen::Ref<const Vector>& measured_disturbance) {
  const auto start = std::chrono::steady_clock::now();
  u_ = &controller_.Step(ymc_, reference_preview, measured_disturbance);
  const auto stop = std::chrono::steady_clock::now();
  step_us_ = std::chrono::duration<double, std::micro>(stop - start).count();
  return *u_;
}

}  // namespace uavmpc::sim
