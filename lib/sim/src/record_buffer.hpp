#pragma once
/// The simulator's side of the record (private to lib/sim): the row being filled, the dense points
/// of the current sample waiting for it, and the sink they go to when the row is final
/// (sim/record_sink.hpp). MemorySink is the sink without one: SimulationResult::trace and ::dense,
/// sized once. Nothing here allocates after construction.
#include <algorithm>

#include "sim/simulator.hpp"

namespace uavmpc::sim::detail {

/// Fills SimulationResult::trace and ::dense (K rows, (K − 1)·n + 1 points, sized at Begin).
class MemorySink final : public RecordSink {
 public:
  explicit MemorySink(SimulationResult& result) : result_(result) {}
  void Begin(const std::vector<std::string>& columns, Index samples, const DenseLayout& d) override {
    result_.trace = Trace(columns, samples);
    DenseRecord& r = result_.dense;
    r.subdivisions = d.subdivisions;
    const Index points = (samples - 1) * d.subdivisions + 1;
    r.t.resize(points);
    r.y.resize(points, d.ny);
    r.x.resize(points, d.nx);
    r.u.resize(points, d.nu);
  }
  void Dense(double t, const double* y, const double* x, const double* u) override {
    DenseRecord& r = result_.dense;
    r.t(point_) = t;
    for (Index i = 0; i < r.y.cols(); ++i) r.y(point_, i) = y[i];
    for (Index i = 0; i < r.x.cols(); ++i) r.x(point_, i) = x[i];
    for (Index i = 0; i < r.u.cols(); ++i) r.u(point_, i) = u[i];
    ++point_;
  }
  void Sample(Index k, const double* row) override {
    for (Index c = 0; c < result_.trace.num_columns(); ++c) result_.trace.at(k, c) = row[c];
  }
  void End(Index rows) override {
    DenseRecord& r = result_.dense;
    result_.trace.Truncate(rows);
    const Index points = rows > 0 ? (rows - 1) * r.subdivisions + 1 : 0;
    UAVMPC_DEMAND(point_ == points, "internal: dense record size");
    r.t.conservativeResize(points);
    r.y.conservativeResize(points, Eigen::NoChange);
    r.x.conservativeResize(points, Eigen::NoChange);
    r.u.conservativeResize(points, Eigen::NoChange);
  }

 private:
  SimulationResult& result_;
  Index point_ = 0;
};

/// The trace row under construction and the dense points of the current sample: handed to the
/// sink together by Commit (the row is then final), dropped by Discard (the run ended before it).
class RecordBuffer {
 public:
  RecordBuffer(RecordSink& sink, const std::vector<std::string>& columns, Index samples, const DenseLayout& layout)
      : sink_(sink),
        layout_(layout),
        row_(static_cast<Index>(columns.size())),
        pending_(1 + layout.ny + layout.nx + layout.nu, std::max(layout.subdivisions, 1)) {
    row_.setZero();
    sink_.Begin(columns, samples, layout);
  }
  int subdivisions() const { return layout_.subdivisions; }
  /// The interior point j of [t_k, t_{k+1}]: t_k + (t_{k+1} − t_k)·j/n.
  double Time(double tk, double tnext, int j) const {
    return tk + (tnext - tk) * static_cast<double>(j) / layout_.subdivisions;
  }
  double& at(Index col) { return row_(col); }
  /// A dense point at t: the outputs y, the plant states z (model states first), the input w applied.
  void Add(double t, const Vector& y, const Vector& z, const Vector& w) {
    auto p = pending_.col(points_);
    p(0) = t;
    p.segment(1, layout_.ny) = y;
    p.segment(1 + layout_.ny, layout_.nx) = z.head(layout_.nx);
    p.segment(1 + layout_.ny + layout_.nx, layout_.nu) = w.head(layout_.nu);
    ++points_;
  }
  /// Row k is final: its dense points, then the row, go to the sink.
  void Commit(Index k) {
    for (Index j = 0; j < points_; ++j) {
      const double* p = pending_.col(j).data();
      sink_.Dense(p[0], p + 1, p + 1 + layout_.ny, p + 1 + layout_.ny + layout_.nx);
    }
    points_ = 0;
    sink_.Sample(k, row_.data());
    ++rows_;
  }
  /// The run ends: the pending points (of a sample that does not stand) are dropped.
  void End() {
    points_ = 0;
    sink_.End(rows_);
  }
  Index rows() const { return rows_; }

 private:
  RecordSink& sink_;
  DenseLayout layout_;
  Vector row_;
  Matrix pending_;  ///< one column per pending dense point: [t; y; x; u]
  Index points_ = 0, rows_ = 0;
};

}  // namespace uavmpc::sim::detail
