#include "mission/path_mpc_loop.hpp"

#include <stdexcept>

#include "core/error.hpp"
#include "guidance/kinematics.hpp"

namespace uavmpc::mission {

PlantStateTap::PlantStateTap(std::shared_ptr<PathStateBuffer> buffer, Index model_states, Index north_index,
                             guidance::Path path, guidance::TrackerOptions tracker)
    : buffer_(std::move(buffer)),
      model_states_(model_states),
      north_index_(north_index),
      tracker_(std::move(path), tracker) {
  if (!buffer_) throw InvalidArgument("PlantStateTap: no state buffer");
  if (model_states_ < 0 || north_index_ < model_states_)
    throw InvalidArgument("PlantStateTap: the model states must come before north in the plant state");
  buffer_->state = Vector::Zero(model_states_ + 3);
}

void PlantStateTap::Reset() {
  tracker_.Reset(0);
  buffer_->fresh = false;
}

void PlantStateTap::OnSample(Index, double, const Eigen::Ref<const Vector>& x, Eigen::Ref<Matrix>,
                             Eigen::Ref<Vector> out) {
  UAVMPC_DEMAND(x.size() >= north_index_ + 3, "PlantStateTap: the plant state is shorter than north, east, psi");
  Vector& s = buffer_->state;
  s.head(model_states_) = x.head(model_states_);
  s.tail(3) = x.segment(north_index_, 3);
  buffer_->fresh = true;
  const double psi = x(north_index_ + 2);
  const guidance::TrackPoint track = tracker_.Update(guidance::Vec2(x(north_index_), x(north_index_ + 1)));
  out(0) = track.cross_track;
  out(1) = guidance::WrapPi(psi - track.course);
  out(2) = track.s;
}

PathMpcLoopController::PathMpcLoopController(std::unique_ptr<control::PathMpcController> inner,
                                             std::shared_ptr<PathStateBuffer> buffer)
    : inner_(std::move(inner)), buffer_(std::move(buffer)) {
  if (!inner_ || !buffer_) throw InvalidArgument("PathMpcLoopController: no controller or no state buffer");
}

const Vector& PathMpcLoopController::Step(const Eigen::Ref<const Vector>& measurement,
                                          const Eigen::Ref<const Matrix>& reference_preview,
                                          const Eigen::Ref<const Vector>& measured_disturbance) {
  if (!buffer_->fresh)
    throw std::logic_error("the path MPC stepped without the plant state of this sample (PlantStateTap not run)");
  buffer_->fresh = false;
  inner_->ObservePlantState(buffer_->state);
  return inner_->Step(measurement, reference_preview, measured_disturbance);
}

}  // namespace uavmpc::mission
