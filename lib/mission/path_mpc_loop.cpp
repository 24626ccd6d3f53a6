#include "mission/path_mpc_loop.hpp"

#include <cmath>
#include <cstddef>
#include <stdexcept>

#include "core/error.hpp"
#include "mission/hooks.hpp"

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
  WritePathErrors(track, psi, out);
}

PathMpcLoopController::PathMpcLoopController(std::unique_ptr<control::PathMpcController> inner,
                                             std::shared_ptr<PathStateBuffer> buffer, std::vector<double> record_times)
    : inner_(std::move(inner)), buffer_(std::move(buffer)) {
  if (!inner_ || !buffer_) throw InvalidArgument("PathMpcLoopController: no controller or no state buffer");
  const std::size_t points = inner_->keep_out_samples().size();
  if (points == 0) return;  // no keep-out rows: nothing predicted
  const double dt = inner_->sample_period();
  for (const double t : record_times) {
    if (!(t >= 0.0) || !std::isfinite(t)) throw InvalidArgument("PathMpcLoopController: record times must be >= 0");
    const long k = std::lround(t / dt);
    if (!record_samples_.empty() && k <= record_samples_.back()) continue;  // the same sample twice
    record_samples_.push_back(k);
    PredictedPath p;
    p.t = static_cast<double>(k) * dt;
    p.north.resize(points);
    p.east.resize(points);
    predictions_.push_back(std::move(p));
  }
}

std::vector<PredictedPath> PathMpcLoopController::predictions() const {
  return {predictions_.begin(), predictions_.begin() + static_cast<std::ptrdiff_t>(recorded_)};
}

const Vector& PathMpcLoopController::Step(const Eigen::Ref<const Vector>& measurement,
                                          const Eigen::Ref<const Matrix>& reference_preview,
                                          const Eigen::Ref<const Vector>& measured_disturbance) {
  if (!buffer_->fresh)
    throw std::logic_error("the path MPC stepped without the plant state of this sample (PlantStateTap not run)");
  buffer_->fresh = false;
  inner_->ObservePlantState(buffer_->state);
  const Vector& u = inner_->Step(measurement, reference_preview, measured_disturbance);
  if (recorded_ < record_samples_.size() && k_ == record_samples_[recorded_]) {
    const Eigen::Matrix2Xd& p = inner_->predicted_positions();
    PredictedPath& out = predictions_[recorded_++];
    for (Index j = 0; j < p.cols(); ++j) {
      out.north[static_cast<std::size_t>(j)] = p(0, j);
      out.east[static_cast<std::size_t>(j)] = p(1, j);
    }
  }
  ++k_;
  return u;
}

}  // namespace uavmpc::mission
