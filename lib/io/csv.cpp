#include "io/csv.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <utility>

#include "core/error.hpp"

namespace uavmpc::io {

namespace {

void AppendHeader(fmt::memory_buffer& out, const std::vector<std::string>& cols) {
  for (std::size_t c = 0; c < cols.size(); ++c) fmt::format_to(std::back_inserter(out), "{}{}", c ? "," : "", cols[c]);
  out.push_back('\n');
}

void AppendRow(fmt::memory_buffer& out, const double* row, std::size_t n) {
  for (std::size_t c = 0; c < n; ++c) {
    const double v = row[c];
    if (c) out.push_back(',');
    if (v == 0.0)
      out.push_back('0');  // also folds −0 to 0
    else
      fmt::format_to(std::back_inserter(out), "{}", v);
  }
  out.push_back('\n');
}

void AppendRow(fmt::memory_buffer& out, const sim::Trace& trace, Index r, std::vector<double>& row) {
  for (Index c = 0; c < trace.num_columns(); ++c) row[static_cast<std::size_t>(c)] = trace.at(r, c);
  AppendRow(out, row.data(), row.size());
}

constexpr std::size_t kPiece = 64 * 1024;

}  // namespace

std::string FormatTraceCsv(const sim::Trace& trace) {
  fmt::memory_buffer out;
  std::vector<double> row(static_cast<std::size_t>(trace.num_columns()));
  AppendHeader(out, trace.columns());
  for (Index r = 0; r < trace.num_rows(); ++r) AppendRow(out, trace, r, row);
  return fmt::to_string(out);
}

void WriteTraceCsv(const sim::Trace& trace, StagedFile& file) {
  fmt::memory_buffer out;
  out.reserve(2 * kPiece);
  std::vector<double> row(static_cast<std::size_t>(trace.num_columns()));
  AppendHeader(out, trace.columns());
  for (Index r = 0; r < trace.num_rows(); ++r) {
    AppendRow(out, trace, r, row);
    if (out.size() >= kPiece) {
      file.Write(out.data(), out.size());
      out.clear();
    }
  }
  file.Write(out.data(), out.size());
}

struct TraceCsvSink::Buffer {
  fmt::memory_buffer text;
};

TraceCsvSink::TraceCsvSink(StagedFile& file) : file_(file), buffer_(std::make_unique<Buffer>()) {
  buffer_->text.reserve(2 * kPiece);
}

TraceCsvSink::~TraceCsvSink() = default;

void TraceCsvSink::Begin(const std::vector<std::string>& columns, Index, const sim::DenseLayout&) {
  width_ = columns.size();
  AppendHeader(buffer_->text, columns);
}

void TraceCsvSink::Sample(Index, const double* row) {
  auto& out = buffer_->text;
  AppendRow(out, row, width_);
  if (out.size() >= kPiece) {
    file_.Write(out.data(), out.size());
    out.clear();
  }
}

void TraceCsvSink::End(Index) {
  auto& out = buffer_->text;
  file_.Write(out.data(), out.size());
  out.clear();
}

void WriteTraceCsv(const sim::Trace& trace, const std::string& path) {
  StagedFile file(path);
  WriteTraceCsv(trace, file);
  file.Commit();
}

sim::Trace ReadTraceCsv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw IoError("cannot read '" + path + "': " + std::strerror(errno));
  std::string line;
  if (!std::getline(in, line)) throw IoError(path + ":1: the file is empty");
  std::vector<std::string> cols;
  {
    std::stringstream ss(line);
    std::string c;
    while (std::getline(ss, c, ',')) {
      while (!c.empty() && (c.back() == '\r' || c.back() == ' ')) c.pop_back();
      cols.push_back(c);
    }
  }
  std::vector<std::vector<double>> rows;
  int lineno = 1;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.empty() || line == "\r") continue;
    std::vector<double> row;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) {
      char* end = nullptr;
      const double v = std::strtod(cell.c_str(), &end);
      while (end && (*end == ' ' || *end == '\r')) ++end;
      if (cell.empty() || end == cell.c_str() || *end != '\0')
        throw IoError(path + ":" + std::to_string(lineno) + ": not a number: '" + cell + "'");
      row.push_back(v);
    }
    if (row.size() != cols.size())
      throw IoError(path + ":" + std::to_string(lineno) + ": expected " + std::to_string(cols.size()) +
                    " values, got " + std::to_string(row.size()));
    rows.push_back(std::move(row));
  }
  sim::Trace t(cols, static_cast<Index>(rows.size()));
  for (std::size_t r = 0; r < rows.size(); ++r)
    for (std::size_t c = 0; c < cols.size(); ++c) t.at(static_cast<Index>(r), static_cast<Index>(c)) = rows[r][c];
  return t;
}

CompareResult CompareTraces(const sim::Trace& actual, const sim::Trace& golden,
                            const std::vector<ColumnTolerance>& tolerances) {
  CompareResult res;
  if (actual.columns() != golden.columns()) {
    res.equal = false;
    std::string a, g;
    for (const auto& c : actual.columns()) a += (a.empty() ? "" : ",") + c;
    for (const auto& c : golden.columns()) g += (g.empty() ? "" : ",") + c;
    res.message = "headers differ:\n  actual: " + a + "\n  golden: " + g;
    return res;
  }
  if (actual.num_rows() != golden.num_rows()) {
    res.equal = false;
    res.message = "row counts differ: actual " + std::to_string(actual.num_rows()) + ", golden " +
                  std::to_string(golden.num_rows());
    return res;
  }
  for (Index r = 0; r < golden.num_rows(); ++r) {
    for (Index c = 0; c < golden.num_columns(); ++c) {
      const auto& name = golden.columns()[static_cast<std::size_t>(c)];
      double atol = 0.0, rtol = 0.0;
      for (const auto& t : tolerances)
        if (name.rfind(t.prefix, 0) == 0) {
          atol = t.atol;
          rtol = t.rtol;
          break;
        }
      const double a = actual.at(r, c), g = golden.at(r, c);
      const bool same = (std::isnan(a) && std::isnan(g)) || a == g || std::abs(a - g) <= atol + rtol * std::abs(g);
      if (!same) {
        res.equal = false;
        res.message = fmt::format(
            "row {} (t = {}), column {}: actual {} vs golden {} (|diff| {:.3g} > atol {} + rtol {}·|golden|)", r + 1,
            golden.at(r, 0), name, a, g, std::abs(a - g), atol, rtol);
        return res;
      }
    }
  }
  return res;
}

}  // namespace uavmpc::io
