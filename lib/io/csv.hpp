#pragma once
/// Trace CSV: one header line, then one row per sample, values in the shortest form that reads
/// back to the same double. Files are written whole or not at all (io/staged_file.hpp).
#include <cstddef>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "io/staged_file.hpp"
#include "sim/record_sink.hpp"
#include "sim/trace.hpp"

namespace uavmpc::io {

std::string FormatTraceCsv(const sim::Trace& trace);
/// The text of FormatTraceCsv streamed into out in pieces of about 64 kB (no copy of the whole
/// text in memory: a 30 000-row trace is 10 MB of CSV).
void WriteTraceCsv(const sim::Trace& trace, StagedFile& out);
/// The same text written as the run goes (sim::RecordSink): the header at Begin, each row as it
/// becomes final, in pieces of about 64 kB; the trace is never held. Not committed here.
class TraceCsvSink final : public sim::RecordSink {
 public:
  explicit TraceCsvSink(StagedFile& file);
  ~TraceCsvSink() override;
  void Begin(const std::vector<std::string>& columns, Index samples, const sim::DenseLayout& dense) override;
  void Dense(double, const double*, const double*, const double*) override {}
  void Sample(Index k, const double* row) override;
  void End(Index rows) override;

 private:
  struct Buffer;  ///< the text not yet written (a fmt buffer)
  StagedFile& file_;
  std::unique_ptr<Buffer> buffer_;
  std::size_t width_ = 0;
};
/// WriteTraceCsv into a StagedFile on path, committed.
void WriteTraceCsv(const sim::Trace& trace, const std::string& path);

/// Reads a numeric CSV with one header line (as written above, or exported elsewhere).
/// Throws IoError naming the file and line.
sim::Trace ReadTraceCsv(const std::string& path);

/// Golden comparison: |a − g| ≤ atol + rtol·|g| per value, the header exactly.
struct ColumnTolerance {
  std::string prefix;  ///< applies to columns whose name starts with this ("" matches all)
  double atol = 0.0, rtol = 0.0;
};
struct CompareResult {
  bool equal = true;
  std::string message;  ///< the first difference: row, time, column and both values
};
/// The first tolerance whose prefix matches a column is used.
CompareResult CompareTraces(const sim::Trace& actual, const sim::Trace& golden,
                            const std::vector<ColumnTolerance>& tolerances);

}  // namespace uavmpc::io
