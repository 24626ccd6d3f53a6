#pragma once
/// Fills a DenseRecord (sim/simulator.hpp) row by row on the fine grid t_k + jΔt/n (private to
/// lib/sim). The record is sized once at construction: Add never allocates.
#include "sim/simulator.hpp"

namespace uavmpc::sim::detail {

class DenseRecorder {
 public:
  /// P = (K − 1)·n + 1 points; x keeps the first model_states plant states, u the nu control inputs
  /// (both 0 for t and y only).
  DenseRecorder(DenseRecord& record, int subdivisions, Index samples, Index model_states, Index nu, Index ny)
      : record_(record), model_states_(model_states), nu_(nu) {
    record_.subdivisions = subdivisions;
    const Index points = (samples - 1) * subdivisions + 1;
    record_.t.resize(points);
    record_.y.resize(points, ny);
    record_.x.resize(points, model_states);
    record_.u.resize(points, nu);
  }
  int subdivisions() const { return record_.subdivisions; }
  /// The interior point j of [t_k, t_{k+1}]: t_k + (t_{k+1} − t_k)·j/n.
  double Time(double tk, double tnext, int j) const {
    return tk + (tnext - tk) * static_cast<double>(j) / record_.subdivisions;
  }
  /// The next row: t, the outputs y, the plant states z (model states first), the input w applied.
  void Add(double t, const Vector& y, const Vector& z, const Vector& w) {
    record_.t(point_) = t;
    record_.y.row(point_) = y.transpose();
    if (model_states_ > 0) record_.x.row(point_) = z.head(model_states_).transpose();
    if (nu_ > 0) record_.u.row(point_) = w.head(nu_).transpose();
    ++point_;
  }
  bool complete() const { return point_ == record_.t.size(); }
  /// Keeps the points of the first `samples` samples, (samples − 1)·n + 1 (a run that ended early).
  void Truncate(Index samples) {
    const Index points = samples > 0 ? (samples - 1) * record_.subdivisions + 1 : 0;
    record_.t.conservativeResize(points);
    record_.y.conservativeResize(points, Eigen::NoChange);
    record_.x.conservativeResize(points, Eigen::NoChange);
    record_.u.conservativeResize(points, Eigen::NoChange);
    point_ = points;
  }

 private:
  DenseRecord& record_;
  Index model_states_, nu_;
  Index point_ = 0;
};

}  // namespace uavmpc::sim::detail
