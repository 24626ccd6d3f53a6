#pragma once
/// The MPC path follower (control::PathMpcController, docs/path-mpc.md) inside a flight-path mission
/// run (issue 11, item 3a): the simulator hands a full-state controller only the plant model's
/// states (sim::Simulate's ObservePlantState), while the path follower feeds back the lateral
/// states and the position and heading of the mission plant. The two objects made here close
/// that gap without a special case in the simulator:
///
///   PlantStateTap (a sim::SampleHook, run at every t_k before the controller) copies
///     x_path = [x(0 … nm−1); x(north); x(north+1); x(north+2)]            (nm + 3)
///   out of the mission plant's state x = [x_model (nm); filter states; n; e; ψ] (mission::FlightPlant)
///   and records the path errors of the same guidance::PathTracker rules as the L1 hook:
///     cross_track [m], heading_error [rad], along_track [m]
///   (the columns the L1 baseline records, so that `compare` and the mission metrics read both alike);
///   PathMpcLoopController (a control::Controller) gives the path follower that state, then steps it.
///
/// Both are allocation-free per sample. The tap sees the true state (ideal navigation, as the L1
/// hook does); no estimator is involved.
#include <memory>
#include <vector>

#include "control/path/path_mpc_controller.hpp"
#include "guidance/path.hpp"
#include "sim/plant.hpp"

namespace uavmpc::mission {

/// The state the path follower reads, shared by the tap (writer) and the controller (reader).
struct PathStateBuffer {
  Vector state;  ///< [x_model; n; e; ψ] at the current sample
  bool fresh = false;
};

class PlantStateTap : public sim::SampleHook {
 public:
  /// model_states: nm; north_index: index of n in the mission plant's state.
  PlantStateTap(std::shared_ptr<PathStateBuffer> buffer, Index model_states, Index north_index, guidance::Path path,
                guidance::TrackerOptions tracker = {});
  std::vector<std::string> columns() const override { return {"cross_track", "heading_error", "along_track"}; }
  void Reset() override;
  void OnSample(Index k, double t, const Eigen::Ref<const Vector>& x, Eigen::Ref<Matrix> reference,
                Eigen::Ref<Vector> out) override;

 private:
  std::shared_ptr<PathStateBuffer> buffer_;
  Index model_states_, north_index_;
  guidance::PathTracker tracker_;
};

/// The path follower's predicted positions (north, east) at its keep-out samples, kept at one
/// sample for the top view (io::GeometryPrediction).
struct PredictedPath {
  double t = 0.0;  ///< the sample time t_k at which it was computed [s]
  std::vector<double> north, east;
};

class PathMpcLoopController final : public control::Controller {
 public:
  /// record_times: times [s] (increasing) at whose nearest samples the predicted path is kept
  /// (predictions()); only with keep-out regions (the prediction is made at the keep-out samples).
  PathMpcLoopController(std::unique_ptr<control::PathMpcController> inner, std::shared_ptr<PathStateBuffer> buffer,
                        std::vector<double> record_times = {});
  double sample_period() const override { return inner_->sample_period(); }
  Index num_inputs() const override { return inner_->num_inputs(); }
  Index num_outputs() const override { return inner_->num_outputs(); }
  int preview_length() const override { return 0; }
  /// Throws std::logic_error if the tap has not run since the last Step (a wiring error).
  const Vector& Step(const Eigen::Ref<const Vector>& measurement, const Eigen::Ref<const Matrix>& reference_preview,
                     const Eigen::Ref<const Vector>& measured_disturbance) override;
  const control::StepInfo& last_step() const override { return inner_->last_step(); }
  const control::PathMpcController& path_mpc() const { return *inner_; }
  /// The predicted paths kept so far (one per record time reached; preallocated, so Step does not
  /// allocate).
  std::vector<PredictedPath> predictions() const;

 private:
  std::unique_ptr<control::PathMpcController> inner_;
  std::shared_ptr<PathStateBuffer> buffer_;
  std::vector<long> record_samples_;        // k of each record time, increasing
  std::vector<PredictedPath> predictions_;  // preallocated, one per record sample
  std::size_t recorded_ = 0;
  long k_ = 0;
};

}  // namespace uavmpc::mission
