#include "io/src/record_source.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>

#include "core/error.hpp"

namespace uavmpc::io::detail {

Index RecordSource::Find(const std::string& name) const {
  const auto& c = columns();
  for (std::size_t i = 0; i < c.size(); ++i)
    if (c[i] == name) return static_cast<Index>(i);
  return -1;
}

MemoryRecord::MemoryRecord(const sim::SimulationResult& result) : r_(result) {
  const auto& tr = r_.trace;
  const Index n = tr.num_columns(), K = tr.num_rows();
  if (K > 0) {
    first_.resize(static_cast<std::size_t>(n));
    last_.resize(static_cast<std::size_t>(n));
    for (Index c = 0; c < n; ++c) {
      first_[static_cast<std::size_t>(c)] = tr.at(0, c);
      last_[static_cast<std::size_t>(c)] = tr.at(K - 1, c);
    }
  }
}

void MemoryRecord::ForEachSample(const std::function<void(const double*)>& f) const {
  const auto& tr = r_.trace;
  std::vector<double> row(static_cast<std::size_t>(tr.num_columns()));
  for (Index k = 0; k < tr.num_rows(); ++k) {
    for (Index c = 0; c < tr.num_columns(); ++c) row[static_cast<std::size_t>(c)] = tr.at(k, c);
    f(row.data());
  }
}

void MemoryRecord::ForEachDense(const std::function<void(double, const double*)>& f) const {
  const auto& d = r_.dense;
  std::vector<double> y(static_cast<std::size_t>(d.y.cols()));
  for (Index p = 0; p < d.t.size(); ++p) {
    for (Index i = 0; i < d.y.cols(); ++i) y[static_cast<std::size_t>(i)] = d.y(p, i);
    f(d.t(p), y.data());
  }
}

namespace {
/// An anonymous temporary file: created in $TMPDIR (else /tmp) and unlinked at once.
std::FILE* AnonymousFile() {
  const char* dir = std::getenv("TMPDIR");
  std::string path = std::string(dir && *dir ? dir : "/tmp") + "/uavmpc-record-XXXXXX";
  std::vector<char> name(path.begin(), path.end());
  name.push_back('\0');
  const int fd = ::mkstemp(name.data());
  if (fd < 0)
    throw IoError("cannot create a temporary file for the run's record in " + path.substr(0, path.rfind('/')) + ": " +
                  std::strerror(errno) + " (set TMPDIR to a writable directory)");
  ::unlink(name.data());
  std::FILE* f = ::fdopen(fd, "w+b");
  if (!f) {
    ::close(fd);
    throw IoError(std::string("cannot open a temporary file for the run's record: ") + std::strerror(errno));
  }
  return f;
}
}  // namespace

SpillStream::~SpillStream() {
  if (file_) std::fclose(file_);
}

void SpillStream::Write(const double* p, std::size_t m) {
  if (std::fwrite(p, sizeof(double), m, file_) != m)
    throw IoError(std::string("cannot write the run's record to its temporary file: ") + std::strerror(errno));
}

void SpillStream::Put(const double* v, std::size_t n) {
  memory_.insert(memory_.end(), v, v + n);  // within the reserved capacity: no allocation
  if (memory_.size() < cap_) return;
  // At the cap: the values so far go to the file; the memory stays as its write buffer.
  if (!file_) file_ = AnonymousFile();
  Write(memory_.data(), memory_.size());
  memory_.clear();
}

void SpillStream::Flush() {
  if (!file_) return;
  Write(memory_.data(), memory_.size());
  memory_.clear();
  if (std::fflush(file_) != 0)
    throw IoError(std::string("cannot write the run's record to its temporary file: ") + std::strerror(errno));
}

void SpillStream::ForEach(std::size_t width, Index count, const std::function<void(const double*)>& g) const {
  if (!file_) {
    for (Index i = 0; i < count; ++i) g(memory_.data() + static_cast<std::size_t>(i) * width);
    return;
  }
  constexpr std::size_t kBlock = 1024;
  std::vector<double> block(kBlock * width);
  std::rewind(file_);
  for (Index done = 0; done < count;) {
    const std::size_t want = std::min<std::size_t>(kBlock, static_cast<std::size_t>(count - done));
    if (std::fread(block.data(), sizeof(double) * width, want, file_) != want)
      throw IoError(std::string("cannot read the run's record back from its temporary file: ") +
                    (std::ferror(file_) ? std::strerror(errno) : "it is shorter than written"));
    for (std::size_t i = 0; i < want; ++i) g(block.data() + i * width);
    done += static_cast<Index>(want);
  }
  std::fseek(file_, 0, SEEK_END);  // later writes append
}

void RecordSpill::Begin(const std::vector<std::string>& columns, Index, const sim::DenseLayout& dense) {
  columns_ = columns;
  ny_ = dense.ny;
  subdivisions_ = dense.subdivisions;
  point_.resize(static_cast<std::size_t>(1 + ny_));
}

void RecordSpill::Dense(double t, const double* y, const double*, const double*) {
  point_[0] = t;
  std::copy(y, y + ny_, point_.begin() + 1);
  dense_stream_.Put(point_.data(), point_.size());
  ++points_;
}

void RecordSpill::Sample(Index, const double* row) {
  rows_stream_.Put(row, columns_.size());
  if (rows_ == 0) first_.assign(row, row + columns_.size());
  last_.assign(row, row + columns_.size());
  ++rows_;
}

void RecordSpill::End(Index) {
  rows_stream_.Flush();
  dense_stream_.Flush();
}

void RecordSpill::ForEachSample(const std::function<void(const double*)>& f) const {
  rows_stream_.ForEach(columns_.size(), rows_, f);
}

void RecordSpill::ForEachDense(const std::function<void(double, const double*)>& f) const {
  dense_stream_.ForEach(static_cast<std::size_t>(1 + ny_), points_, [&](const double* p) { f(p[0], p + 1); });
}

}  // namespace uavmpc::io::detail
