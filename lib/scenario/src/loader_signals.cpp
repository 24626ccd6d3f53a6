// The table files of a `type: table` signal (schema_signals.cpp reads the signals' keys) and the
// scenario-relative paths of data files.
#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/text.hpp"
#include "loader_detail.hpp"
#include "scenario/limits.hpp"
#include "scenario/loader.hpp"
#include "yaml_checks.hpp"

namespace uavmpc::scenario::detail {
namespace {
std::string Trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t\r");
  if (a == std::string::npos) return "";
  const auto b = s.find_last_not_of(" \t\r");
  return s.substr(a, b - a + 1);
}

std::vector<std::string> SplitCsv(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) cells.push_back(Trim(cell));
  if (!line.empty() && line.back() == ',') cells.push_back("");
  return cells;
}

bool ToNumber(const std::string& s, double& v) {
  if (s.empty()) return false;
  char* end = nullptr;
  v = std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size() && std::isfinite(v) && std::abs(v) <= limits::kMaxMagnitude;
}
}  // namespace

std::string ScenarioRelativePath(const Node& n, const std::string& path) {
  if (path.empty() || path[0] == '/') return path;
  const std::string& scenario = n.file();
  const auto slash = scenario.find_last_of('/');
  return slash == std::string::npos ? path : scenario.substr(0, slash + 1) + path;
}

void ReadSignalTable(const Node& at, const std::string& path, const std::string& column, std::vector<double>& times,
                     std::vector<double>& values) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) at.Fail("'" + path + "' is a directory, not a CSV file");
  const std::optional<std::string> text = ReadBounded(path, limits::kMaxFileBytes);
  if (!text) at.Fail("cannot open the CSV file '" + path + "'");
  if (text->size() > limits::kMaxFileBytes)
    at.Fail(
        fmt::format("the CSV file '{}' has more than {} bytes, the limit of a table file (docs/reliability.md, "
                    "Limits)",
                    path, limits::kMaxFileBytes));
  at.NoteInput(path);
  std::istringstream in(*text);
  std::string line;
  int line_no = 0;
  std::size_t col = 1;
  bool header_done = false;
  times.clear();
  values.clear();
  while (std::getline(in, line)) {
    ++line_no;
    const std::string t = Trim(line);
    if (t.empty() || t[0] == '#') continue;
    const auto cells = SplitCsv(t);
    double first = 0.0;
    if (!header_done) {
      header_done = true;
      if (!ToNumber(cells[0], first)) {  // a header row
        if (!column.empty()) {
          std::size_t i = 0;
          while (i < cells.size() && cells[i] != column) ++i;
          if (i == cells.size() || i == 0)
            at.Fail(fmt::format("{}:{}: the header has no value column '{}'", path, line_no, column));
          col = i;
        }
        continue;
      }
      if (!column.empty()) at.Fail(fmt::format("{}:{}: 'column' needs a header row naming the columns", path, line_no));
    }
    if (cells.size() <= col)
      at.Fail(fmt::format("{}:{}: expected at least {} columns (got {})", path, line_no, col + 1, cells.size()));
    double tv = 0.0, vv = 0.0;
    if (!ToNumber(cells[0], tv))
      at.Fail(fmt::format("{}:{}: the time '{}' is not a finite number", path, line_no, Abbreviate(cells[0])));
    if (!ToNumber(cells[col], vv))
      at.Fail(fmt::format("{}:{}: the value '{}' is not a finite number", path, line_no, Abbreviate(cells[col])));
    if (!times.empty() && !(tv > times.back()))
      at.Fail(
          fmt::format("{}:{}: times must be strictly increasing (got {} after {})", path, line_no, tv, times.back()));
    if (times.size() >= limits::kMaxTableRows)
      at.Fail(fmt::format("{}:{}: a table file has at most {} rows (docs/reliability.md, Limits)", path, line_no,
                          limits::kMaxTableRows));
    times.push_back(tv);
    values.push_back(vv);
  }
  if (times.empty()) at.Fail("the CSV file '" + path + "' has no data rows");
}

}  // namespace uavmpc::scenario::detail
