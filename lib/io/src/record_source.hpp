#pragma once
/// The record the run summary reads (private to lib/io): the trace rows and the dense points in
/// time order, either held in memory (a SimulationResult) or spilled to an anonymous temporary file
/// while the run streams (RecordSpill, a sim::RecordSink). The summary reads the record twice at
/// most, a block at a time, so that a ten-minute mission's record is never in memory at once.
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include "sim/record_sink.hpp"
#include "sim/simulator.hpp"

namespace uavmpc::io::detail {

class RecordSource {
 public:
  virtual ~RecordSource() = default;
  virtual const std::vector<std::string>& columns() const = 0;
  virtual Index samples() const = 0;
  virtual int subdivisions() const = 0;  ///< n of the dense grid
  virtual Index dense_points() const = 0;
  /// f(row) for every trace row, in order (columns().size() values each).
  virtual void ForEachSample(const std::function<void(const double* row)>& f) const = 0;
  /// f(t, y) for every dense point, in order (y: the plant outputs).
  virtual void ForEachDense(const std::function<void(double t, const double* y)>& f) const = 0;
  /// Row 0 and the last row (samples() ≥ 1).
  virtual const std::vector<double>& first_row() const = 0;
  virtual const std::vector<double>& last_row() const = 0;
  /// The column's index, or −1.
  Index Find(const std::string& name) const;
};

/// A SimulationResult's trace and dense record in memory.
class MemoryRecord final : public RecordSource {
 public:
  explicit MemoryRecord(const sim::SimulationResult& result);
  const std::vector<std::string>& columns() const override { return r_.trace.columns(); }
  Index samples() const override { return r_.trace.num_rows(); }
  int subdivisions() const override { return r_.dense.subdivisions; }
  Index dense_points() const override { return r_.dense.t.size(); }
  void ForEachSample(const std::function<void(const double*)>& f) const override;
  void ForEachDense(const std::function<void(double, const double*)>& f) const override;
  const std::vector<double>& first_row() const override { return first_; }
  const std::vector<double>& last_row() const override { return last_; }

 private:
  const sim::SimulationResult& r_;
  std::vector<double> first_, last_;
};

/// A sequence of fixed-width records of doubles: kept in memory up to a cap (1 MB), beyond it moved
/// (and then written in pieces of that size) to an anonymous temporary file (in $TMPDIR, else /tmp; unlinked at once,
/// so it vanishes when closed, even if the process dies) and appended there. Throws IoError when no temporary file can
/// be made, written or read back.
class SpillStream {
 public:
  explicit SpillStream(std::size_t memory_cap_values = std::size_t{1} << 17) : cap_(memory_cap_values) {
    memory_.reserve(cap_ + kMaxRecord);
  }
  ~SpillStream();
  SpillStream(const SpillStream&) = delete;
  SpillStream& operator=(const SpillStream&) = delete;
  /// Allocation-free for records of up to kMaxRecord values.
  void Put(const double* v, std::size_t n);
  /// Writes what the memory holds to the file, if there is one (before reading back).
  void Flush();
  static constexpr std::size_t kMaxRecord = 4096;
  /// g(record) for each of the `count` records of `width` values, in order.
  void ForEach(std::size_t width, Index count, const std::function<void(const double*)>& g) const;
  bool on_disk() const { return file_ != nullptr; }

 private:
  void Write(const double* p, std::size_t m);
  std::size_t cap_;
  std::vector<double> memory_;  ///< the records (no file yet), or the file's write buffer
  std::FILE* file_ = nullptr;
};

/// Receives the record as a sink and keeps the trace rows and the dense t and y in two
/// SpillStreams, then reads them back as a RecordSource: memory bounded by the streams' caps
/// whatever the run's length.
class RecordSpill final : public sim::RecordSink, public RecordSource {
 public:
  // sim::RecordSink
  void Begin(const std::vector<std::string>& columns, Index samples, const sim::DenseLayout& dense) override;
  void Dense(double t, const double* y, const double* x, const double* u) override;
  void Sample(Index k, const double* row) override;
  void End(Index rows) override;
  // RecordSource
  const std::vector<std::string>& columns() const override { return columns_; }
  Index samples() const override { return rows_; }
  int subdivisions() const override { return subdivisions_; }
  Index dense_points() const override { return points_; }
  void ForEachSample(const std::function<void(const double*)>& f) const override;
  void ForEachDense(const std::function<void(double, const double*)>& f) const override;
  const std::vector<double>& first_row() const override { return first_; }
  const std::vector<double>& last_row() const override { return last_; }
  bool on_disk() const { return rows_stream_.on_disk() || dense_stream_.on_disk(); }

 private:
  std::vector<std::string> columns_;
  SpillStream rows_stream_, dense_stream_;
  Index ny_ = 0, rows_ = 0, points_ = 0;
  int subdivisions_ = 1;
  std::vector<double> first_, last_, point_;
};

/// Sends every call to each sink in turn (the trace CSV writer and the spill of one run).
class RecordTee final : public sim::RecordSink {
 public:
  explicit RecordTee(std::vector<sim::RecordSink*> sinks) : sinks_(std::move(sinks)) {}
  void Begin(const std::vector<std::string>& c, Index samples, const sim::DenseLayout& d) override {
    for (auto* s : sinks_) s->Begin(c, samples, d);
  }
  void Dense(double t, const double* y, const double* x, const double* u) override {
    for (auto* s : sinks_) s->Dense(t, y, x, u);
  }
  void Sample(Index k, const double* row) override {
    for (auto* s : sinks_) s->Sample(k, row);
  }
  void End(Index rows) override {
    for (auto* s : sinks_) s->End(rows);
  }

 private:
  std::vector<sim::RecordSink*> sinks_;
};

}  // namespace uavmpc::io::detail
