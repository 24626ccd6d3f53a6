// Signal types of issue 5 (see signals/signal.hpp for their closed forms and
// docs/scenario-reference.md for the keys): ramp, exponential, doublet, segments, table.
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
using K = signals::SignalComponent::Kind;

double Time(const Node& n, const char* key) {
  const Node t = n[key];
  const double v = t.defined() ? t.AsFinite() : 0.0;
  if (v < 0) t.FailGot("must be >= 0 s");
  return v;
}

double Positive(const Node& n, const char* what) {
  const double v = n.AsFinite();
  if (!(v > 0)) n.FailGot(std::string("must be > 0") + what);
  return v;
}

void AddInitial(const Node& n, std::vector<signals::SignalComponent>& extra, double& initial) {
  initial = n["initial"].defined() ? n["initial"].AsFinite() : 0.0;
  if (initial != 0.0) {
    signals::SignalComponent base;
    base.kind = K::kConstant;
    base.value = initial;
    extra.push_back(base);
  }
}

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

bool ParseExtraComponent(const Node& n, const std::string& type, signals::SignalComponent& c,
                         std::vector<signals::SignalComponent>& extra) {
  double initial = 0.0;
  if (type == "ramp") {
    // value(t) = initial + slope·min(t − t0, T)⁺; slope given directly or as value change / duration.
    n.CheckKeys({"type", "time", "slope", "value", "duration", "initial"});
    c.kind = K::kRamp;
    c.time = Time(n, "time");
    AddInitial(n, extra, initial);
    const Node dur = n["duration"], slope = n["slope"], value = n["value"];
    if (dur.defined()) c.duration = Positive(dur, " s");
    if (slope.defined() == value.defined()) n.Fail("a ramp needs exactly one of 'slope' or 'value'");
    if (slope.defined()) {
      c.value = slope.AsFinite();
    } else {
      if (!dur.defined()) value.Fail("a ramp given by its final 'value' needs a 'duration'");
      c.value = (value.AsFinite() - initial) / c.duration;
    }
  } else if (type == "exponential") {
    // value(t) = v + (initial − v)·e^{−(t − t0)/τ} from t0 on.
    n.CheckKeys({"type", "time", "value", "tau", "initial"});
    c.kind = K::kExponential;
    c.time = Time(n, "time");
    AddInitial(n, extra, initial);
    c.tau = Positive(n.Required("tau"), " s");
    c.value = n.Required("value").AsFinite() - initial;
  } else if (type == "doublet") {
    n.CheckKeys({"type", "time", "amplitude", "width"});
    c.kind = K::kDoublet;
    c.time = Time(n, "time");
    c.value = n.Required("amplitude").AsFinite();
    c.width = Positive(n.Required("width"), " s");
  } else if (type == "segments") {
    n.CheckKeys({"type", "initial", "segments"});
    c.kind = K::kSegments;
    c.value = n["initial"].defined() ? n["initial"].AsFinite() : 0.0;
    const Node list = n.Required("segments");
    list.RequireSequence();
    if (list.size() == 0) list.Fail("must have at least one segment");
    for (std::size_t i = 0; i < list.size(); ++i) {
      const Node sn = list.at(i);
      if (!sn.is_map()) sn.FailGot("must be a map with 'time', 'type' and 'value'");
      signals::Segment s;
      const Node st = sn.Required("type");
      const std::string kind = st.AsString();
      if (kind == "step") {
        sn.CheckKeys({"type", "time", "value"});
        s.kind = signals::Segment::Kind::kStep;
      } else if (kind == "ramp") {
        sn.CheckKeys({"type", "time", "value", "duration"});
        s.kind = signals::Segment::Kind::kRamp;
        s.duration = Positive(sn.Required("duration"), " s");
      } else if (kind == "exponential") {
        sn.CheckKeys({"type", "time", "value", "tau"});
        s.kind = signals::Segment::Kind::kExponential;
        s.tau = Positive(sn.Required("tau"), " s");
      } else {
        st.FailGot("must be one of step, ramp, exponential");
      }
      const Node t = sn.Required("time");
      s.time = t.AsFinite();
      if (s.time < 0) t.FailGot("must be >= 0 s");
      if (!c.segments.empty() && !(s.time > c.segments.back().time))
        t.FailGot("segment times must be strictly increasing");
      s.value = sn.Required("value").AsFinite();
      c.segments.push_back(s);
    }
  } else if (type == "table") {
    n.CheckKeys({"type", "file", "column"});
    c.kind = K::kTable;
    const Node file = n.Required("file");
    c.source = file.AsString();
    const std::string path = ScenarioRelativePath(file, c.source);
    const Node col = n["column"];
    c.column = col.defined() ? col.AsString() : "";
    ReadSignalTable(file, path, c.column, c.times, c.values);
  } else if (type == "turbulence") {
    // A gust of the scenario's turbulence block times gain, held over the noise period; filled in
    // when the run is built (the values here are a placeholder).
    n.CheckKeys({"type", "gust", "gain"});
    c.kind = K::kHeld;
    const Node gust = n.Required("gust");
    c.column = gust.AsString();
    if (c.column != "u" && c.column != "v" && c.column != "w" && c.column != "p" && c.column != "r")
      gust.FailGot("must be one of u, v, w, p, r");
    c.source = "turbulence";
    c.value = n["gain"].defined() ? n["gain"].AsFinite() : 1.0;
    c.width = 1.0;
    c.values = {0.0};
  } else {
    return false;
  }
  return true;
}

}  // namespace uavmpc::scenario::detail
