#include "batch/plot.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "batch/grid.hpp"
#include "batch/table.hpp"
#include "core/constants.hpp"
#include "core/error.hpp"
#include "io/csv.hpp"
#include "io/staged_file.hpp"
#include "io/trace_meta.hpp"
#include "scenario/loader.hpp"

extern char** environ;

namespace uavmpc::batch {
namespace fs = std::filesystem;
namespace {

std::string Terminal(PlotFormat f, int w, int h) {
  if (f == PlotFormat::kSvg)
    return fmt::format("set terminal svg size {},{} noenhanced dynamic background rgb 'white' font 'sans,12'\n", w, h);
  return fmt::format(
      "if (strstrt(GPVAL_TERMINALS, 'pngcairo') > 0) {{\n"
      "  set terminal pngcairo size {0},{1} noenhanced background rgb 'white' font 'sans,10'\n"
      "}} else {{\n"
      "  set terminal png size {0},{1} noenhanced background rgb 'white'\n"
      "}}\n",
      w, h);
}

std::string Label(const TraceInput& t) {
  if (!t.label.empty()) return t.label;
  const fs::path p(t.path);
  if (p.stem() == "trace" && p.has_parent_path() && !p.parent_path().filename().empty())
    return p.parent_path().filename().string();
  return p.stem().string();
}

bool SameColumn(const sim::Trace& a, const sim::Trace& b, const std::string& name) {
  if (!a.has_column(name) || !b.has_column(name) || a.num_rows() != b.num_rows()) return false;
  const Index ca = a.column(name), cb = b.column(name), ta = a.column("t"), tb = b.column("t");
  for (Index r = 0; r < a.num_rows(); ++r)
    if (a.at(r, ca) != b.at(r, cb) || a.at(r, ta) != b.at(r, tb)) return false;
  return true;
}

std::string DidYouMean(const std::string& name, const std::vector<std::string>& candidates) {
  for (const auto& c : candidates)
    if (c.rfind(name, 0) == 0) return fmt::format("; did you mean '{}'?", c);
  std::string best;
  int best_d = 1 << 30;
  for (const auto& c : candidates) {
    // the whole name, or a prefix of the candidate of the same length (a truncated name)
    const int d = std::min(scenario::EditDistance(name, c), scenario::EditDistance(name, c.substr(0, name.size())) + 1);
    if (d < best_d) best_d = d, best = c;
  }
  return !best.empty() && best_d <= std::max<int>(3, static_cast<int>(name.size()) / 3)
             ? fmt::format("; did you mean '{}'?", best)
             : "";
}

}  // namespace

std::string GnuplotQuote(const std::string& s) {
  std::string q = "'";
  for (char c : s) {
    if (c == '\'')
      q += "''";
    else if (c == '\n')
      q += ' ';
    else
      q += c;
  }
  return q + "'";
}

PlotFormat PlotFormatOf(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  if (ext == ".png") return PlotFormat::kPng;
  if (ext == ".svg") return PlotFormat::kSvg;
  throw UsageError(fmt::format("-o {}: the plot format comes from the extension: .png or .svg", path));
}

namespace {
/// The colour and dash cycle of curves: ten colours (matplotlib's tab10), then the same ten dashed,
/// dotted, … — 50 distinguishable curves before a repeat.
constexpr const char* kCycleColours[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd",
                                         "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"};
std::string CurveStyle(std::size_t k) {
  return fmt::format("lc rgb '{}' dt {}", kCycleColours[k % 10], 1 + (k / 10) % 5);
}
constexpr const char* kLimitColour = "#c62828";

/// "name [unit]", or the name alone without a unit.
std::string WithUnit(const std::string& name, const std::string& unit) {
  return unit.empty() ? name : name + " [" + unit + "]";
}

/// The axis range of a panel: its data, the values that must be visible (0, limits), 5 % margins.
std::string YRange(double lo, double hi) {
  if (!(lo <= hi)) return "set autoscale y\n";
  double pad = 0.05 * (hi - lo);
  if (pad == 0.0) pad = std::max(0.05 * std::abs(hi), 1e-3);
  return fmt::format("set yrange [{:.10g}:{:.10g}]\n", lo - pad, hi + pad);
}
}  // namespace

std::string TracePlotScript(const std::vector<TraceInput>& traces, const std::string& output, const PlotOptions& o) {
  if (traces.empty()) throw UsageError("plot: no traces");
  std::vector<sim::Trace> data;
  std::vector<io::TraceMeta> meta;
  std::vector<std::string> outputs, inputs;  // signal names, in order of first appearance
  for (const auto& t : traces) {
    data.push_back(io::ReadTraceCsv(t.path));
    meta.push_back(io::ReadTraceMeta(t.path));
    const auto& cols = data.back().columns();
    if (cols.empty() || cols[0] != "t") throw UsageError(t.path + ": not a trace (the first column must be t)");
    if (data.back().num_rows() == 0) throw UsageError(t.path + ": no data rows to plot");
    // A column gnuplot would skip whole (every value nan or inf) is an error here, not gnuplot's.
    for (std::size_t c = 0; c < cols.size(); ++c) {
      if (c > 0 && cols[c].rfind("y_", 0) != 0 && cols[c].rfind("u_", 0) != 0) continue;
      if (!data.back().data().col(static_cast<Index>(c)).array().isFinite().any())
        throw UsageError(fmt::format("{}: column {} has no finite value to plot", t.path, cols[c]));
    }
    for (const auto& c : cols) {
      auto add = [&](std::vector<std::string>& v, const std::string& s) {
        if (std::find(v.begin(), v.end(), s) == v.end()) v.push_back(s);
      };
      if (c.rfind("y_", 0) == 0) add(outputs, c.substr(2));
      if (c.rfind("u_", 0) == 0) add(inputs, c.substr(2));
    }
  }
  if (outputs.empty() && inputs.empty()) throw UsageError(traces[0].path + ": no y_* or u_* columns to plot");
  // Units, limits and the title from the first trace's sidecar that has them (io/trace_meta.hpp).
  auto unit_of = [&](const std::string& column) {
    for (const auto& m : meta)
      if (const auto u = m.units.find(column); u != m.units.end()) return u->second;
    return std::string();
  };
  auto limits_of = [&](const std::string& name) {
    std::vector<std::pair<const char*, double>> out;
    for (const auto& m : meta) {
      const auto l = m.limits.find(name);
      if (l == m.limits.end()) continue;
      if (std::isfinite(l->second.min)) out.emplace_back("min", l->second.min);
      if (std::isfinite(l->second.max)) out.emplace_back("max", l->second.max);
      break;
    }
    return out;
  };
  const int panels = static_cast<int>(outputs.size() + inputs.size());
  const int w = o.width > 0 ? o.width : 900;
  const int h = o.height > 0 ? o.height : std::max(500, 260 * panels);
  std::string s = "# uavmpc plot: traces in the style of the paper's Fig. 4\n";
  s += Terminal(PlotFormatOf(output), w, h);
  s += "set output " + GnuplotQuote(output) + "\n";
  s += "set datafile separator ','\nset grid\nset key below horizontal samplen 3 height 0.5\nset lmargin 12\n"
       "set rmargin 4\nset autoscale xfix\n";
  std::string title = o.title;
  if (title.empty()) {
    const std::string &name = meta[0].name, &description = meta[0].description;
    title = traces.size() > 1 ? "" : !name.empty() ? name : Label(traces[0]);
    if (traces.size() == 1 && !description.empty()) title += ": " + description;
    if (traces.size() > 1)
      for (std::size_t k = 0; k < traces.size(); ++k) title += (k ? " vs " : "") + Label(traces[k]);
  }
  s += fmt::format("set multiplot layout {},1 title {} font ',12'\n", panels, GnuplotQuote(title));
  const bool many = traces.size() > 1;
  int panel = 0;
  auto xlabel = [&] { return ++panel == panels ? "set xlabel 't [s]'\n" : "unset xlabel\n"; };
  // The range of one column over every trace (finite values only).
  auto extent = [&](const std::string& column, double& lo, double& hi) {
    for (const auto& d : data) {
      if (!d.has_column(column)) continue;
      const auto c = d.data().col(d.column(column));
      for (Index r = 0; r < c.size(); ++r)
        if (std::isfinite(c(r))) lo = std::min(lo, c(r)), hi = std::max(hi, c(r));
    }
  };
  // Horizontal limit lines (dotted red, one legend entry per panel).
  auto limit_lines = [&](const std::string& name, double& lo, double& hi) {
    std::vector<std::string> parts;
    for (const auto& [side, v] : limits_of(name)) {
      lo = std::min(lo, v), hi = std::max(hi, v);
      parts.push_back(fmt::format("{:.10g} with lines lw 1.5 dt 3 lc rgb '{}' {}", v, kLimitColour,
                                  parts.empty() ? "title 'limit'" : "notitle"));
    }
    return parts;
  };
  for (const auto& y : outputs) {
    s += xlabel();
    s += fmt::format("set ylabel {}\n", GnuplotQuote(WithUnit(y, unit_of("y_" + y))));
    std::vector<std::string> parts;
    double lo = kInf, hi = -kInf;
    extent("y_" + y, lo, hi);
    extent("r_" + y, lo, hi);
    for (std::size_t k = 0; k < traces.size(); ++k) {
      const auto& d = data[k];
      const std::string file = GnuplotQuote(traces[k].path);
      if (d.has_column("y_" + y))
        parts.push_back(fmt::format("{} skip 1 using 1:{} with lines lw 2 {} title {}", file, d.column("y_" + y) + 1,
                                    CurveStyle(k), GnuplotQuote(many ? Label(traces[k]) : y)));
      if (d.has_column("r_" + y) && (k == 0 || !SameColumn(data[0], d, "r_" + y)))
        parts.push_back(fmt::format("{} skip 1 using 1:{} with lines lw 1.5 dt 2 lc {} title {}", file,
                                    d.column("r_" + y) + 1,
                                    k == 0 ? "rgb 'black'" : "rgb '" + std::string(kCycleColours[k % 10]) + "'",
                                    GnuplotQuote(k == 0 ? "reference" : "reference (" + Label(traces[k]) + ")")));
    }
    for (auto& l : limit_lines(y, lo, hi)) parts.push_back(std::move(l));
    s += YRange(lo, hi);
    s += "plot " + fmt::format("{}", fmt::join(parts, ", \\\n     ")) + "\n";
  }
  const char* with = o.style == InputStyle::kStairs ? "steps" : "lines";
  for (const auto& u : inputs) {
    s += xlabel();
    s += fmt::format("set ylabel {}\n", GnuplotQuote(WithUnit(u, unit_of("u_" + u))));
    std::vector<std::string> parts;
    double lo = 0.0, hi = 0.0;  // an input axis always shows 0
    extent("u_" + u, lo, hi);
    for (std::size_t k = 0; k < traces.size(); ++k)
      if (data[k].has_column("u_" + u))
        parts.push_back(fmt::format("{} skip 1 using 1:{} with {} lw 2 {} title {}", GnuplotQuote(traces[k].path),
                                    data[k].column("u_" + u) + 1, with, CurveStyle(k),
                                    GnuplotQuote(many ? Label(traces[k]) : u)));
    for (auto& l : limit_lines(u, lo, hi)) parts.push_back(std::move(l));
    s += YRange(lo, hi);
    s += "plot " + fmt::format("{}", fmt::join(parts, ", \\\n     ")) + "\n";
  }
  s += "unset multiplot\nset output\n";
  return s;
}

std::string SweepPlotScript(const std::string& summary_csv, const std::string& x, const std::vector<std::string>& ys,
                            const std::string& output, const PlotOptions& o) {
  if (ys.empty()) throw UsageError("plot: --y KPI is required with a sweep");
  std::ifstream in(summary_csv);
  if (!in) throw IoError(summary_csv + ": cannot read (run `uavmpc collect` on the sweep directory first?)");
  std::string line;
  if (!std::getline(in, line)) throw IoError(summary_csv + ": empty");
  const auto header = ParseCsvRow(line);
  auto find = [&](const std::string& name, const char* option) -> std::size_t {
    for (const std::string& n : {name, name.rfind("outputs.", 0) == 0  ? name.substr(8)
                                       : name.rfind("inputs.", 0) == 0 ? name.substr(7)
                                                                       : name}) {
      const auto it = std::find(header.begin(), header.end(), n);
      if (it != header.end()) return static_cast<std::size_t>(it - header.begin());
    }
    throw UsageError(fmt::format("{} {}: no such column in {}{}", option, name, summary_csv, DidYouMean(name, header)));
  };
  const auto point_col = find("point", "summary");
  const auto status_col = find("status", "summary");
  const std::size_t xc = find(x, "--x");
  std::vector<std::size_t> yc;
  for (const auto& y : ys) yc.push_back(find(y, "--y"));
  std::vector<std::size_t> params;  // grid keys other than x
  for (std::size_t c = point_col + 1; c < status_col; ++c)
    if (c != xc) params.push_back(c);

  struct Point {
    std::string x;
    std::vector<std::string> y;
    std::string group;
  };
  std::vector<Point> points;
  std::vector<std::string> ok_summaries;  // the ok points' summary.json (for the signals' units)
  std::vector<std::set<std::string>> distinct(params.size());
  std::vector<std::vector<std::string>> group_values;
  int line_no = 1;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty()) continue;
    std::vector<std::string> cells;
    try {
      cells = ParseCsvRow(line);
    } catch (const std::invalid_argument& e) {
      throw IoError(fmt::format("{}:{}: {}", summary_csv, line_no, e.what()));
    }
    if (cells.size() < header.size()) throw IoError(fmt::format("{}:{}: too few cells", summary_csv, line_no));
    std::vector<std::string> g;
    for (std::size_t k = 0; k < params.size(); ++k) {
      distinct[k].insert(cells[params[k]]);
      g.push_back(cells[params[k]]);
    }
    group_values.push_back(g);
    Point p{cells[xc], {}, ""};
    for (auto c : yc) p.y.push_back(cells[status_col] == "ok" ? cells[c] : "");
    points.push_back(p);
    if (cells[status_col] == "ok")
      ok_summaries.push_back(
          (fs::path(summary_csv).parent_path() / "points" / cells[point_col] / "summary.json").string());
  }
  // Group label: the other grid keys that vary.
  std::map<std::string, std::vector<std::size_t>> groups;
  std::vector<std::string> group_order;
  for (std::size_t i = 0; i < points.size(); ++i) {
    std::string label;
    for (std::size_t k = 0; k < params.size(); ++k)
      if (distinct[k].size() > 1) label += (label.empty() ? "" : ", ") + header[params[k]] + "=" + group_values[i][k];
    if (!groups.count(label)) group_order.push_back(label);
    groups[label].push_back(i);
  }
  // x numeric, or categorical positions.
  bool numeric = true;
  std::vector<std::string> categories;
  for (const auto& p : points) {
    char* end = nullptr;
    std::strtod(p.x.c_str(), &end);
    if (p.x.empty() || *end != '\0') numeric = false;
    if (std::find(categories.begin(), categories.end(), p.x) == categories.end()) categories.push_back(p.x);
  }
  auto xpos = [&](const std::string& v) {
    return numeric ? v : std::to_string(std::find(categories.begin(), categories.end(), v) - categories.begin());
  };
  // Log axis: positive values spanning a factor >= 20, more evenly spaced in log than linearly.
  bool log_x = false;
  if (numeric && o.log_x != LogAxis::kOff) {
    std::vector<double> xs;
    for (const auto& c : categories) xs.push_back(std::stod(c));
    std::sort(xs.begin(), xs.end());
    xs.erase(std::unique(xs.begin(), xs.end()), xs.end());
    auto spread = [](const std::vector<double>& v) {  // coefficient of variation of the steps
      if (v.size() < 3) return 0.0;
      double mean = 0, var = 0;
      for (std::size_t i = 1; i < v.size(); ++i) mean += v[i] - v[i - 1];
      mean /= static_cast<double>(v.size() - 1);
      for (std::size_t i = 1; i < v.size(); ++i) var += (v[i] - v[i - 1] - mean) * (v[i] - v[i - 1] - mean);
      return std::sqrt(var / static_cast<double>(v.size() - 1)) / mean;
    };
    const bool positive = !xs.empty() && xs.front() > 0;
    if (o.log_x == LogAxis::kOn) {
      if (!positive) throw UsageError(fmt::format("plot --log-x on: {} has values <= 0", header[xc]));
      log_x = true;
    } else if (positive && xs.size() >= 2 && xs.back() / xs.front() >= 20) {
      std::vector<double> logs;
      for (double v : xs) logs.push_back(std::log(v));
      log_x = xs.size() == 2 || spread(logs) < spread(xs);
    }
  } else if (!numeric && o.log_x == LogAxis::kOn) {
    throw UsageError(fmt::format("plot --log-x on: {} is not numeric", header[xc]));
  }
  // A series label: the varying keys by their last component ("prediction_horizon=10").
  auto short_label = [](const std::string& g) {
    std::string out, item;
    std::stringstream ss(g);
    while (std::getline(ss, item, ',')) {
      const auto b = item.find_first_not_of(' ');
      item = b == std::string::npos ? "" : item.substr(b);
      const auto eq = item.find('=');
      const auto dot = item.rfind('.', eq);
      out += (out.empty() ? "" : ", ") + (dot != std::string::npos && dot < eq ? item.substr(dot + 1) : item);
    }
    return out;
  };
  // The signals' units from the first point's summary that is there (KpiUnit).
  std::vector<std::pair<std::string, std::string>> signal_units;
  for (const auto& p : ok_summaries) {
    try {
      signal_units = SignalUnits(io::ReadTextFile(p));
      break;
    } catch (const std::exception&) {  // an unfinished or failed point: try the next
    }
  }
  auto kpi_unit = [&](const std::string& name) { return KpiUnit(name, signal_units); };
  const std::size_t panels = ys.size();
  // The series are the same in every panel: one legend, on the first. Up to 8 series it sits above
  // the panel; more go in a column to the right of every panel's (aligned) plot area.
  const bool side_key = group_order.size() > 8;
  std::string s = "# uavmpc plot: KPI versus a sweep parameter, from " + summary_csv + "\n";
  // gnuplot keeps a key within its panel's height: a panel tall enough for every entry (~15 px).
  const std::size_t panel_height = std::max<std::size_t>(380, side_key ? 15 * group_order.size() + 90 : 0);
  s += Terminal(PlotFormatOf(output),
                o.width > 0 ? o.width
                : side_key  ? 1300
                            : 900,
                o.height > 0 ? o.height : static_cast<int>(std::max<std::size_t>(600, panel_height * panels)));
  s += "set output " + GnuplotQuote(output) + "\n";
  s += "set grid\nset lmargin 12\n";
  s += side_key ? "set key outside right top vertical Left reverse samplen 3 font ',9' maxrows 60\nset rmargin at "
                  "screen 0.7\n"
                : "set key above right horizontal samplen 3\nset rmargin 4\n";
  if (log_x) s += "set logscale x\n";
  if (!numeric) {
    std::vector<std::string> tics;
    for (std::size_t i = 0; i < categories.size(); ++i)
      tics.push_back(fmt::format("{} {}", GnuplotQuote(categories[i]), i));
    s += fmt::format("set xtics ({})\nset xrange [-0.5:{}]\n", fmt::join(tics, ", "), categories.size() - 0.5);
  }
  const std::string title = o.title.empty() ? fs::path(summary_csv).parent_path().string() : o.title;
  s += fmt::format("set multiplot layout {},1 title {} font ',12'\n", panels, GnuplotQuote(title));
  bool any = false;
  int block = 0;
  for (std::size_t yi = 0; yi < ys.size(); ++yi) {
    std::vector<std::string> plots;
    std::size_t series = 0;
    for (const auto& g : group_order) {
      auto idx = groups[g];
      if (numeric)
        std::stable_sort(idx.begin(), idx.end(),
                         [&](std::size_t a, std::size_t b) { return std::stod(points[a].x) < std::stod(points[b].x); });
      std::string data;
      bool has_point = false;
      for (auto i : idx) {
        if (points[i].y[yi].empty() || points[i].y[yi] == "nan") {
          data += "\n";  // a gap in the line
          continue;
        }
        data += xpos(points[i].x) + " " + points[i].y[yi] + "\n";
        has_point = true;
      }
      if (!has_point) continue;  // nothing to draw (gnuplot would warn "Skipping data file")
      any = true;
      s += fmt::format("$d{} << EOD\n{}EOD\n", block, data);
      const std::string label = g.empty() ? header[yc[yi]] : short_label(g);
      plots.push_back(fmt::format("$d{} using 1:2 with linespoints lw 2 pt {} ps 0.8 {} {}", block,
                                  5 + static_cast<int>(series % 4) * 2, CurveStyle(series),
                                  yi == 0 ? "title " + GnuplotQuote(label) : std::string("notitle")));
      ++block;
      ++series;
    }
    s += yi + 1 == ys.size() ? fmt::format("set xlabel {}\n", GnuplotQuote(header[xc])) : "unset xlabel\n";
    s += fmt::format("set ylabel {}\n", GnuplotQuote(WithUnit(header[yc[yi]], kpi_unit(header[yc[yi]]))));
    if (plots.empty()) {  // this KPI is undefined everywhere: an empty panel that says so
      s += "set label 1 'not defined at any ok point' at graph 0.5, graph 0.5 center\nunset key\n";
      s += "plot [0:1] [0:1] NaN notitle\nunset label 1\nset key\n";
      continue;
    }
    s += "plot " + fmt::format("{}", fmt::join(plots, ", \\\n     ")) + "\n";
  }
  if (!any)
    throw UsageError(fmt::format("plot: {} has no ok point with a defined {}", summary_csv, fmt::join(ys, ", ")));
  s += "unset multiplot\nset output\n";
  return s;
}

std::string BodePlotScript(const io::LoopFigures& f, const std::string& output, const PlotOptions& o) {
  if (!f.available) throw UsageError("plot --bode: " + f.scenario + ": " + f.reason);
  if (f.loops.empty()) throw UsageError("plot --bode: " + f.scenario + ": the controller closes no loop");
  const double nyquist = kPi / f.sample_time;
  std::string s = "# uavmpc plot --bode: the sampled, unconstrained loop of " + f.scenario + "\n";
  s += Terminal(PlotFormatOf(output), o.width > 0 ? o.width : 1200, o.height > 0 ? o.height : 900);
  s += "set output " + GnuplotQuote(output) + "\n";
  double lo_w = kInf;
  for (std::size_t k = 0; k < f.loops.size(); ++k) {
    const auto& r = f.loops[k].response;
    s += fmt::format("$L{} << EOD\n", k);
    for (std::size_t i = 0; i < r.omega.size(); ++i)
      s += fmt::format("{:.12g} {:.12g} {:.12g} {:.12g} {:.12g}\n", r.omega[i], r.magnitude_db[i], r.phase_deg[i],
                       r.sensitivity_db[i], r.complementary_db[i]);
    s += "EOD\n";
    if (!r.omega.empty()) lo_w = std::min(lo_w, r.omega.front());
  }
  const std::string title =
      !o.title.empty() ? o.title : f.scenario + ": loop transfer L of the unconstrained law, margins at the crossings";
  s += "set grid\nset key above left vertical samplen 3 font ',9'\nset lmargin 11\nset rmargin 4\n";
  s += fmt::format("set multiplot layout 2,2 title {} font ',12'\n", GnuplotQuote(title));
  const std::string xaxis =
      fmt::format("set xrange [{:.10g}:{:.10g}]\nset logscale x\nset xlabel 'frequency [rad/s]'\n", lo_w, nyquist);
  // The legend (on the first panel) carries each loop's margins; the panels mark where they are.
  auto legend = [&](std::size_t k) {
    const auto& m = f.loops[k].margins;
    auto db = [](double v) {
      return std::isinf(v) ? std::string("inf") : fmt::format("{:.3g} dB", analysis::ToDecibel(v));
    };
    return fmt::format("{}: GM {}, PM {}, Ms {}", f.loops[k].name, db(m.gain_margin),
                       std::isinf(m.phase_margin) ? std::string("inf") : fmt::format("{:.3g} deg", m.phase_margin),
                       db(m.sensitivity_peak));
  };
  auto curve = [&](std::size_t k, int column, bool titled) {
    return fmt::format("$L{} using 1:{} with lines lw 2 {} {}", k, column, CurveStyle(k),
                       titled ? "title " + GnuplotQuote(legend(k)) : std::string("notitle"));
  };
  auto value_at = [](const analysis::LoopResponse& r, double w, const std::vector<double>& v) {
    // the grid holds every margin frequency: the nearest point is the one
    std::size_t best = 0;
    for (std::size_t i = 0; i < r.omega.size(); ++i)
      if (std::abs(r.omega[i] - w) < std::abs(r.omega[best] - w)) best = i;
    return v.empty() ? kNaN : v[best];
  };
  // (1) magnitude with the gain margins.
  s += xaxis + "set ylabel '|L| [dB]'\nunset arrow\nunset label\n";
  for (std::size_t k = 0; k < f.loops.size(); ++k) {
    const auto& m = f.loops[k].margins;
    if (!std::isfinite(m.gain_margin) || !std::isfinite(m.gain_margin_frequency)) continue;
    const double at = value_at(f.loops[k].response, m.gain_margin_frequency, f.loops[k].response.magnitude_db);
    s += fmt::format("set arrow from {0:.10g},{1:.10g} to {0:.10g},0 nohead lw 2 lc rgb '{2}'\n",
                     m.gain_margin_frequency, at, kCycleColours[k % 10]);
  }
  std::vector<std::string> parts;
  for (std::size_t k = 0; k < f.loops.size(); ++k) parts.push_back(curve(k, 2, true));
  parts.push_back("0 with lines lw 1 lc rgb 'black' dt 2 notitle");
  s += "plot " + fmt::format("{}", fmt::join(parts, ", \\\n     ")) + "\n";
  // (2) phase with the phase margins.
  s += "unset arrow\nunset label\nset ylabel 'phase of L [deg]'\nset ytics 90\n";
  double ph_lo = kInf, ph_hi = -kInf;
  for (const auto& l : f.loops)
    for (double p : l.response.phase_deg) ph_lo = std::min(ph_lo, p), ph_hi = std::max(ph_hi, p);
  // The critical phases -180 deg + k 360 deg within 90 deg of the curves (phase lines, Nichols points).
  std::vector<double> critical;
  for (double c = -180.0 + 360.0 * std::floor((ph_lo + 180.0) / 360.0); c <= ph_hi + 360.0; c += 360.0)
    if (c >= ph_lo - 90 && c <= ph_hi + 90) critical.push_back(c);
  parts.clear();
  for (std::size_t k = 0; k < f.loops.size(); ++k) {
    const auto& m = f.loops[k].margins;
    parts.push_back(curve(k, 3, false));
    if (!std::isfinite(m.phase_margin) || !std::isfinite(m.phase_margin_frequency)) continue;
    const double at = value_at(f.loops[k].response, m.phase_margin_frequency, f.loops[k].response.phase_deg);
    const double line = -180.0 + 360.0 * std::round((at + 180.0) / 360.0);
    s += fmt::format("set arrow from {0:.10g},{1:.10g} to {0:.10g},{2:.10g} nohead lw 2 lc rgb '{3}'\n",
                     m.phase_margin_frequency, line, at, kCycleColours[k % 10]);
  }
  for (double c : critical) parts.push_back(fmt::format("{} with lines lw 1 lc rgb 'black' dt 2 notitle", c));
  // The drawn -180 deg lines stay inside the axis.
  const double line_lo = critical.empty() ? ph_lo : critical.front(),
               line_hi = critical.empty() ? ph_hi : critical.back();
  s += fmt::format("set yrange [{:.10g}:{:.10g}]\n", std::min(ph_lo, line_lo) - 15.0, std::max(ph_hi, line_hi) + 15.0);
  s += "plot " + fmt::format("{}", fmt::join(parts, ", \\\n     ")) + "\n";
  // (3) Nichols.
  s += fmt::format(
      "unset arrow\nunset label\nunset logscale x\nset xrange [{}:{}]\nset xtics 90\nset xlabel 'phase of L [deg]'\n"
      "set ylabel '|L| [dB]'\nset ytics autofreq\nset autoscale y\n",
      90.0 * std::floor((std::min(ph_lo, -180.0) - 30.0) / 90.0), 90.0 * std::ceil((ph_hi + 30.0) / 90.0));
  parts.clear();
  for (std::size_t k = 0; k < f.loops.size(); ++k)
    parts.push_back(fmt::format("$L{} using 3:2 with lines lw 2 {} notitle", k, CurveStyle(k)));
  s += "$critical << EOD\n";
  for (double c : critical) s += fmt::format("{} 0\n", c);
  s += "EOD\n";
  parts.push_back("$critical using 1:2 with points pt 1 ps 2 lw 2 lc rgb 'black' title 'critical point'");
  s += "plot " + fmt::format("{}", fmt::join(parts, ", \\\n     ")) + "\n";
  // (4) |S| and |T| with their peaks.
  s += "unset label\nset xtics autofreq\n" + xaxis + "set ylabel '|S| (solid), |T| (dashed) [dB]'\n";
  parts.clear();
  s += "$peaks << EOD\n";
  for (std::size_t k = 0; k < f.loops.size(); ++k) {
    const auto& m = f.loops[k].margins;
    for (const auto& [w, peak] : {std::pair{m.sensitivity_peak_frequency, m.sensitivity_peak},
                                  std::pair{m.complementary_peak_frequency, m.complementary_peak}})
      if (std::isfinite(w) && std::isfinite(peak) && w >= lo_w)
        s += fmt::format("{:.10g} {:.10g}\n", w, analysis::ToDecibel(peak));
  }
  s += "EOD\n";
  for (std::size_t k = 0; k < f.loops.size(); ++k) {
    parts.push_back(curve(k, 4, false));
    parts.push_back(fmt::format("$L{} using 1:5 with lines lw 1.5 lc rgb '{}' dt 2 notitle", k, kCycleColours[k % 10]));
  }
  parts.push_back("$peaks using 1:2 with points pt 7 ps 1 lc rgb 'black' title 'peaks'");
  s += "plot " + fmt::format("{}", fmt::join(parts, ", \\\n     ")) + "\n";
  s += "unset multiplot\nset output\n";
  return s;
}

namespace {

// --- top view ---------------------------------------------------------------------------------

constexpr const char* kPathColour = "#303030";
constexpr const char* kKeepOutFill = "#f6c4c4";
constexpr const char* kKeepOutLine = "#b71c1c";
constexpr const char* kIntruderColour = "#8e24aa";
constexpr const char* kPredictionColour = "#0d1b3e";
// Distinct trace colours, none of them red (the keep-out regions) or purple (the intruders).
constexpr const char* kTraceColours[] = {"#1565c0", "#ef6c00", "#2e7d32", "#00838f", "#6d4c41", "#9e9d24"};

struct Flight {
  std::vector<double> t, north, east;
  sim::Trace data;
  std::string label, colour;
};

/// Linear interpolation of (t, v) at time x, held outside [t_0, t_end].
double Interpolate(const std::vector<double>& t, const std::vector<double>& v, double x) {
  if (t.empty()) return 0.0;
  if (x <= t.front()) return v.front();
  if (x >= t.back()) return v.back();
  const auto it = std::upper_bound(t.begin(), t.end(), x);
  const std::size_t i = static_cast<std::size_t>(it - t.begin());
  const double dt = t[i] - t[i - 1];
  return dt > 0.0 ? v[i - 1] + (v[i] - v[i - 1]) * (x - t[i - 1]) / dt : v[i];
}

/// A data block of (east, north) rows (x = east, y = north), comma-separated like the traces.
std::string Block(const std::string& name, const std::vector<double>& north, const std::vector<double>& east) {
  std::string s = "$" + name + " << EOD\n";
  for (std::size_t i = 0; i < north.size(); ++i) s += fmt::format("{},{}\n", east[i], north[i]);
  return s + "EOD\n";
}
std::string Block(const std::string& name, const io::Polyline& p) { return Block(name, p.north, p.east); }

io::Polyline Circle(double north, double east, double radius) {
  io::Polyline c = io::SampleArc({north, east}, radius, 0.0, 2.0 * guidance::kPi);
  c.north.back() = c.north.front(), c.east.back() = c.east.front();
  return c;
}

/// 1, 2 or 5 × 10^k: the smallest such step that gives at most `marks` intervals over `span`.
double NiceStep(double span, int marks) {
  if (!(span > 0.0)) return 1.0;
  const double raw = span / marks;
  const double decade = std::pow(10.0, std::floor(std::log10(raw)));
  for (const double m : {1.0, 2.0, 5.0, 10.0})
    if (m * decade >= raw * (1.0 - 1e-9)) return m * decade;
  return 10.0 * decade;
}

std::string Seconds(double t) { return fmt::format("{:g}", std::round(t * 1000.0) / 1000.0 + 0.0); }  // no "-0"

using Drawn = std::vector<std::pair<const std::vector<double>*, const std::vector<double>*>>;  // (north, east)

/// The points of the drawn lines (sampled every 2 pixels at `scale` m per pixel) inside a box.
std::size_t CountInside(const Drawn& drawn, double n0, double n1, double e0, double e1, double scale) {
  auto inside = [&](double n, double e) { return n >= n0 && n <= n1 && e >= e0 && e <= e1; };
  std::size_t count = 0;
  for (const auto& [north, east] : drawn) {
    for (std::size_t i = 0; i < north->size(); ++i) {
      if (i == 0) {
        count += inside((*north)[0], (*east)[0]);
        continue;
      }
      const double dn = (*north)[i] - (*north)[i - 1], de = (*east)[i] - (*east)[i - 1];
      const int steps = std::max(1, static_cast<int>(std::min(1e4, std::hypot(dn, de) / (2.0 * scale))));
      for (int k = 1; k <= steps; ++k)
        count += inside((*north)[i - 1] + dn * k / steps, (*east)[i - 1] + de * k / steps);
    }
  }
  return count;
}

struct ClosestApproach {
  std::size_t flight = 0, intruder = 0;
  double t = 0.0, separation = 0.0;
  double north = 0.0, east = 0.0;                    // the aircraft
  double intruder_north = 0.0, intruder_east = 0.0;  // the intruder
};

}  // namespace

std::string TopViewScript(const std::vector<TraceInput>& traces, const io::MissionGeometry& g,
                          const std::string& output, const TopViewOptions& o) {
  if (traces.empty()) throw UsageError("plot: no traces");
  std::vector<Flight> flights;
  for (std::size_t k = 0; k < traces.size(); ++k) {
    Flight f;
    f.data = io::ReadTraceCsv(traces[k].path);
    for (const char* c : {"t", "north", "east"}) {
      if (!f.data.has_column(c)) {
        throw UsageError(fmt::format(
            "{}: not a mission trace: the top view needs the columns t, north and east (no {})", traces[k].path, c));
      }
    }
    if (f.data.num_rows() == 0) throw UsageError(traces[k].path + ": the trace has no rows");
    const Vector t = f.data.Column("t"), n = f.data.Column("north"), e = f.data.Column("east");
    f.t.assign(t.data(), t.data() + t.size());
    f.north.assign(n.data(), n.data() + n.size());
    f.east.assign(e.data(), e.data() + e.size());
    f.label = Label(traces[k]);
    f.colour = kTraceColours[k % (sizeof kTraceColours / sizeof kTraceColours[0])];
    flights.push_back(std::move(f));
  }

  // The aircraft's closest approach to each intruder: the least separation_<name> of the trace (the
  // simulator's signed distance to the zone, margin included), or, without that column, the distance
  // to the intruder's track less its radius and margin.
  std::vector<ClosestApproach> approaches;
  for (std::size_t k = 0; k < flights.size(); ++k) {
    const Flight& f = flights[k];
    for (std::size_t j = 0; j < g.intruders.size(); ++j) {
      const auto& in = g.intruders[j];
      const std::string column = "separation_" + in.name;
      std::vector<double> sep(f.t.size());
      for (std::size_t i = 0; i < f.t.size(); ++i) {
        if (f.data.has_column(column)) {
          sep[i] = f.data.at(static_cast<Index>(i), f.data.column(column));
        } else {
          sep[i] = std::hypot(f.north[i] - Interpolate(in.t, in.track.north, f.t[i]),
                              f.east[i] - Interpolate(in.t, in.track.east, f.t[i])) -
                   in.radius - in.margin;
        }
      }
      const std::size_t i = static_cast<std::size_t>(std::min_element(sep.begin(), sep.end()) - sep.begin());
      approaches.push_back({k, j, f.t[i], sep[i], f.north[i], f.east[i], Interpolate(in.t, in.track.north, f.t[i]),
                            Interpolate(in.t, in.track.east, f.t[i])});
    }
  }

  // Everything drawn, for the ranges and the legend's corner.
  Drawn drawn;
  std::vector<io::Polyline> extra;  // zones at the closest approach, regions' own outlines
  extra.reserve(approaches.size() * 2 + g.obstacles.size());
  drawn.push_back({&g.path.polyline.north, &g.path.polyline.east});
  for (const auto& ob : g.obstacles) drawn.push_back({&ob.outline.north, &ob.outline.east});
  for (const auto& p : g.predictions) drawn.push_back({&p.positions.north, &p.positions.east});
  for (const auto& f : flights) drawn.push_back({&f.north, &f.east});
  for (const auto& a : approaches) {
    const auto& in = g.intruders[a.intruder];
    extra.push_back(Circle(a.intruder_north, a.intruder_east, std::max(in.radius + in.margin, 1e-3)));
    drawn.push_back({&extra.back().north, &extra.back().east});
  }
  // The view: the mission itself (path, regions, flights, predictions, the intruders' zones at the
  // closest approach); an intruder's track may run far beyond it and is clipped at the frame.
  const std::size_t in_view = drawn.size();
  for (const auto& in : g.intruders) drawn.push_back({&in.track.north, &in.track.east});
  double n0 = 1e300, n1 = -1e300, e0 = 1e300, e1 = -1e300;
  for (std::size_t d = 0; d < in_view; ++d) {
    const auto& [north, east] = drawn[d];
    for (std::size_t i = 0; i < north->size(); ++i) {
      n0 = std::min(n0, (*north)[i]), n1 = std::max(n1, (*north)[i]);
      e0 = std::min(e0, (*east)[i]), e1 = std::max(e1, (*east)[i]);
    }
  }
  for (const auto& wp : g.path.waypoints) {
    n0 = std::min(n0, wp.position.north), n1 = std::max(n1, wp.position.north);
    e0 = std::min(e0, wp.position.east), e1 = std::max(e1, wp.position.east);
  }
  const double pad = std::max(1.0, 0.05 * std::max(n1 - n0, e1 - e0));
  n0 -= pad, n1 += pad, e0 -= pad, e1 += pad;

  // The legend's entries (for its size) in plot order.
  std::vector<std::string> entries;
  bool any_margin = false;
  for (const auto& ob : g.obstacles) any_margin = any_margin || ob.margin > 0.0;
  if (!g.obstacles.empty()) entries.push_back("keep-out region");
  if (any_margin) entries.push_back("margin");
  for (const auto& in : g.intruders) entries.push_back("intruder " + in.name);
  for (const auto& f : flights) entries.push_back(f.label);
  entries.push_back("path");
  if (!g.path.waypoints.empty()) entries.push_back("waypoints");
  if (!g.predictions.empty()) entries.push_back("MPC prediction");
  std::vector<std::string> approach_titles;
  for (const auto& a : approaches) {
    approach_titles.push_back(fmt::format("{}closest to {} at t = {} s (separation {:.1f} m)",
                                          flights.size() > 1 ? flights[a.flight].label + ": " : "",
                                          g.intruders[a.intruder].name, Seconds(a.t), a.separation));
    entries.push_back(approach_titles.back());
  }
  entries.push_back("start");
  // Its size in pixels, measured on the pngcairo (sans 10) and svg (sans 12) renderings.
  const bool svg = PlotFormatOf(output) == PlotFormat::kSvg;
  std::size_t widest = 0;
  for (const auto& e : entries) widest = std::max(widest, e.size());
  const double key_w = static_cast<double>(widest) * (svg ? 7.6 : 7.2) + 80.0;
  const double key_h = static_cast<double>(entries.size()) * (svg ? 19.0 : 17.0) + 12.0;

  // Equal scales: fixed margins (pixels) and one scale [m per pixel] on both axes, the larger of the
  // two the data need; the ranges are widened about the data's centre. A band of `band` pixels at
  // the top or bottom of the plot area is kept free of data for the legend.
  const int left = 78, right = 24, top = 44, bottom = 56;
  const int w = o.width > 0 ? o.width : 900;
  const int pw = w - left - right;
  int h = o.height > 0
              ? o.height
              : std::clamp(static_cast<int>(std::lround(pw * (n1 - n0) / (e1 - e0))) + top + bottom, 450, 1200);
  struct Frame {
    double e0, e1, n0, n1, scale;
    int ph;
  };
  const double dn0 = n0, dn1 = n1, de0 = e0, de1 = e1;  // the data
  auto layout = [&](int height, double band, bool band_top) {
    Frame f;
    f.ph = height - top - bottom;
    band = std::min(band, 0.5 * f.ph);
    f.scale = std::max((de1 - de0) / pw, (dn1 - dn0) / (f.ph - band));
    const double ce = 0.5 * (de0 + de1), cn = 0.5 * (dn0 + dn1), half = 0.5 * f.scale * (f.ph - band);
    f.e0 = ce - 0.5 * f.scale * pw, f.e1 = ce + 0.5 * f.scale * pw;
    f.n0 = band_top ? cn - half : cn + half - f.scale * f.ph;
    f.n1 = f.n0 + f.scale * f.ph;
    return f;
  };
  Frame frame = layout(h, 0.0, true);
  // The corner whose legend box covers the fewest drawn points (lines sampled every 2 pixels).
  auto covered = [&](const Frame& f, std::size_t corner) {
    const bool at_top = corner < 2, at_left = corner % 2 == 0;
    const double kh = key_h * f.scale, kw = key_w * f.scale;
    return CountInside(drawn, at_top ? f.n1 - kh : f.n0, at_top ? f.n1 : f.n0 + kh, at_left ? f.e0 : f.e1 - kw,
                       at_left ? f.e0 + kw : f.e1, f.scale);
  };
  const char* corners[] = {"top left", "top right", "bottom left", "bottom right"};
  std::size_t best_corner = 0, best_count = std::numeric_limits<std::size_t>::max();
  for (std::size_t c = 0; c < 4; ++c) {
    const std::size_t count = covered(frame, c);
    if (count < best_count) best_count = count, best_corner = c;
  }
  if (best_count > 0) {
    // A band free of the mission for the legend, at the top or the bottom (a taller figure, or with
    // --size a smaller scale); the intruders' tracks may still cross it: the least covered wins.
    const double band = key_h + 8.0;
    const int banded = o.height == 0 ? std::min(h + static_cast<int>(band), 1400) : h;
    std::size_t best_band = std::numeric_limits<std::size_t>::max();
    Frame chosen = frame;
    for (std::size_t c = 0; c < 4; ++c) {
      const Frame f = layout(banded, band, c < 2);
      const std::size_t count = covered(f, c);
      if (count < best_band) best_band = count, best_corner = c, chosen = f;
    }
    frame = chosen, h = banded;
  }
  e0 = frame.e0, e1 = frame.e1, n0 = frame.n0, n1 = frame.n1;
  const double scale = frame.scale;
  const int ph = frame.ph;

  // gnuplot's svg terminal draws points about twice as large as pngcairo at the same size
  auto ps = [svg](double size) { return svg ? 0.65 * size : size; };
  // and its dash patterns differently: the same look from different patterns
  const std::string dash = svg ? "(7,4)" : "2", dot = svg ? "(2,3)" : "3";
  std::string title = o.title;
  if (title.empty()) {
    for (const auto& f : flights) title += (title.empty() ? "" : " vs ") + f.label;
  }
  std::string s = "# uavmpc plot --top-view: north up, east to the right, equal scales\n";
  s += Terminal(svg ? PlotFormat::kSvg : PlotFormat::kPng, w, h);
  s += "set output " + GnuplotQuote(output) + "\n";
  s += "set datafile separator ','\n";
  s += fmt::format("# equal scales: {} m per pixel on both axes ({} x {} pixels of plot area)\n", scale, pw, ph);
  s += fmt::format(
      "set lmargin at screen {}\nset rmargin at screen {}\nset tmargin at screen {}\nset bmargin at screen {}\n",
      static_cast<double>(left) / w, 1.0 - static_cast<double>(right) / w, 1.0 - static_cast<double>(top) / h,
      static_cast<double>(bottom) / h);
  s += fmt::format("set xrange [{}:{}]\nset yrange [{}:{}]\n", e0, e1, n0, n1);
  s += fmt::format("set title {}\nset xlabel 'east [m]'\nset ylabel 'north [m]'\n", GnuplotQuote(title));
  s += "set grid back lt 1 lc rgb '#e4e4e4' lw 1\nset border back\n";
  s += fmt::format("set key inside {} reverse Left opaque box lc rgb '#b0b0b0' samplen 2.5 spacing 1.1\n",
                   corners[best_corner]);

  // Data and labels.
  std::vector<std::string> plots;
  for (std::size_t k = 0; k < g.obstacles.size(); ++k) {
    const auto& ob = g.obstacles[k];
    io::Polyline base;
    if (ob.kind == io::GeometryObstacle::Kind::kDisc) {
      if (ob.radius > 0.0) base = Circle(ob.centre.north, ob.centre.east, ob.radius);
    } else {
      base = ob.vertices;
      base.Add(ob.vertices.north.front(), ob.vertices.east.front());
    }
    const bool has_area = base.size() > 0;
    if (has_area) s += Block(fmt::format("region{}", k), base);
    s += Block(fmt::format("outline{}", k), ob.outline);
    // a disc of radius 0 (a point with a margin) has no area of its own: its inflated region is filled
    plots.push_back(fmt::format("${}{} using 1:2 with filledcurves closed fc rgb '{}' fs solid 1.0 noborder {}",
                                has_area ? "region" : "outline", k, kKeepOutFill,
                                k == 0 ? "title 'keep-out region'" : "notitle"));
    if (has_area)
      plots.push_back(fmt::format("$region{} using 1:2 with lines lc rgb '{}' lw 1.5 notitle", k, kKeepOutLine));
    // The name beside the region: above, right of, below or left of it, where it covers the fewest
    // drawn points (ties in that order).
    double bn0 = 1e300, bn1 = -1e300, be0 = 1e300, be1 = -1e300;
    for (std::size_t i = 0; i < ob.outline.size(); ++i) {
      bn0 = std::min(bn0, ob.outline.north[i]), bn1 = std::max(bn1, ob.outline.north[i]);
      be0 = std::min(be0, ob.outline.east[i]), be1 = std::max(be1, ob.outline.east[i]);
    }
    const double tw = (static_cast<double>(ob.name.size()) * (svg ? 7.6 : 7.2) + 4.0) * scale;
    const double th = (svg ? 16.0 : 14.0) * scale, gap = 4.0 * scale;
    const double cn = 0.5 * (bn0 + bn1), ce = 0.5 * (be0 + be1);
    struct Place {
      double n, e;            // the label's anchor
      const char* align;      // gnuplot's justification at the anchor
      double n0, n1, e0, e1;  // the text's box
    };
    const Place places[] = {
        {bn1 + gap + 0.5 * th, ce, "center", bn1 + gap, bn1 + gap + th, ce - 0.5 * tw, ce + 0.5 * tw},
        {cn, be1 + gap, "left", cn - 0.5 * th, cn + 0.5 * th, be1 + gap, be1 + gap + tw},
        {bn0 - gap - 0.5 * th, ce, "center", bn0 - gap - th, bn0 - gap, ce - 0.5 * tw, ce + 0.5 * tw},
        {cn, be0 - gap, "right", cn - 0.5 * th, cn + 0.5 * th, be0 - gap - tw, be0 - gap}};
    std::size_t best = 0, best_count = std::numeric_limits<std::size_t>::max();
    for (std::size_t c = 0; c < 4; ++c) {
      const Place& q = places[c];
      if (q.n0 < n0 || q.n1 > n1 || q.e0 < e0 || q.e1 > e1) continue;  // not inside the frame
      const std::size_t count = CountInside(drawn, q.n0, q.n1, q.e0, q.e1, scale);
      if (count < best_count) best_count = count, best = c;
    }
    s += fmt::format("set label {} at {},{} {} textcolor rgb '{}' front\n", GnuplotQuote(ob.name), places[best].e,
                     places[best].n, places[best].align, kKeepOutLine);
  }
  bool margin_titled = false;
  for (std::size_t k = 0; k < g.obstacles.size(); ++k) {
    if (g.obstacles[k].margin <= 0.0) continue;
    plots.push_back(fmt::format("$outline{} using 1:2 with lines lc rgb '{}' lw 1 dt {dash} {}", k, kKeepOutLine,
                                margin_titled ? "notitle" : "title 'margin'", fmt::arg("dash", dash)));
    margin_titled = true;
  }
  // Intruder tracks beneath the flights, then the flown tracks, the path over them (thin) and the
  // predictions over everything but the markers.
  for (std::size_t j = 0; j < g.intruders.size(); ++j) {
    const auto& in = g.intruders[j];
    s += Block(fmt::format("intruder{}", j), in.track);
    plots.push_back(fmt::format("$intruder{} using 1:2 with lines lc rgb '{}' lw 1.5 title {}", j, kIntruderColour,
                                GnuplotQuote("intruder " + in.name)));
    // time marks over the part of the track inside the frame (labels are not clipped)
    auto in_frame = [&](double n, double e) { return n >= n0 && n <= n1 && e >= e0 && e <= e1; };
    double t_first = 1e300, t_last = -1e300;
    for (std::size_t i = 0; i < in.t.size(); ++i) {
      if (in_frame(in.track.north[i], in.track.east[i])) t_first = std::min(t_first, in.t[i]), t_last = in.t[i];
    }
    if (t_first > t_last) continue;
    const double step = o.time_marks > 0.0 ? o.time_marks : NiceStep(t_last - t_first, 8);
    io::Polyline marks;
    for (long m = static_cast<long>(std::ceil(t_first / step - 1e-9)); m * step <= t_last + 1e-9 * step; ++m) {
      const double t = static_cast<double>(m) * step;
      const double n = Interpolate(in.t, in.track.north, t), e = Interpolate(in.t, in.track.east, t);
      if (!in_frame(n, e)) continue;
      marks.Add(n, e);
      // right of the mark, or left of it where the text would cross the frame's right edge
      const std::string text = "t = " + Seconds(t) + " s";
      const bool room = e + (static_cast<double>(text.size()) * 6.0 + 12.0) * scale < e1;
      s += fmt::format("set label {} at {},{} {} offset character {},-0.1 font ',8' textcolor rgb '{}' front\n",
                       GnuplotQuote(text), e, n, room ? "left" : "right", room ? 0.6 : -0.6, kIntruderColour);
      if (marks.size() >= 100) break;  // a tiny --time-marks: never thousands of labels
    }
    if (marks.size() > 0) {
      s += Block(fmt::format("marks{}", j), marks);
      plots.push_back(
          fmt::format("$marks{} using 1:2 with points pt 7 ps {} lc rgb '{}' notitle", j, ps(0.7), kIntruderColour));
    }
  }
  for (std::size_t k = 0; k < flights.size(); ++k) {
    const auto& f = flights[k];
    plots.push_back(fmt::format("{} skip 1 using {}:{} with lines lc rgb '{}' lw 2.5 title {}",
                                GnuplotQuote(traces[k].path), f.data.column("east") + 1, f.data.column("north") + 1,
                                f.colour, GnuplotQuote(f.label)));
  }
  s += Block("path", g.path.polyline);
  plots.push_back(fmt::format("$path using 1:2 with lines lc rgb '{}' lw 0.8 title 'path'", kPathColour));
  if (!g.path.waypoints.empty()) {
    io::Polyline wps;
    for (std::size_t i = 0; i < g.path.waypoints.size(); ++i) {
      const auto& wp = g.path.waypoints[i];
      wps.Add(wp.position.north, wp.position.east);
      s += fmt::format("set label '{}' at {},{} left offset character 0.7,0.7 textcolor rgb '{}' front\n", i,
                       wp.position.east, wp.position.north, kPathColour);
    }
    s += Block("waypoints", wps);
    plots.push_back(fmt::format("$waypoints using 1:2 with points pt 6 ps {} lw 1.2 lc rgb '{}' title 'waypoints'",
                                ps(1.4), kPathColour));
  }
  for (std::size_t p = 0; p < g.predictions.size(); ++p) {
    // from the aircraft's position at the instant of the prediction (the first trace's)
    const auto& pr = g.predictions[p];
    io::Polyline line;
    line.Add(Interpolate(flights[0].t, flights[0].north, pr.t), Interpolate(flights[0].t, flights[0].east, pr.t));
    for (std::size_t i = 0; i < pr.positions.size(); ++i) line.Add(pr.positions.north[i], pr.positions.east[i]);
    s += Block(fmt::format("prediction{}", p), line);
    plots.push_back(fmt::format("$prediction{} using 1:2 with lines lc rgb '{}' lw 1.2 dt {dash} {}", p,
                                kPredictionColour, p == 0 ? "title 'MPC prediction'" : "notitle",
                                fmt::arg("dash", dash)));
    plots.push_back(fmt::format("$prediction{} every ::0::0 using 1:2 with points pt 7 ps {} lc rgb '{}' notitle", p,
                                ps(0.6), kPredictionColour));
  }
  for (std::size_t a = 0; a < approaches.size(); ++a) {
    const auto& ap = approaches[a];
    const auto& in = g.intruders[ap.intruder];
    const std::string colour = flights[ap.flight].colour;
    if (in.radius > 0.0) {
      s += Block(fmt::format("zone{}", a), Circle(ap.intruder_north, ap.intruder_east, in.radius));
      plots.push_back(fmt::format("$zone{} using 1:2 with lines lc rgb '{}' lw 1.2 notitle", a, kIntruderColour));
    }
    if (in.margin > 0.0) {
      s += Block(fmt::format("zone_margin{}", a), Circle(ap.intruder_north, ap.intruder_east, in.radius + in.margin));
      plots.push_back(fmt::format("$zone_margin{} using 1:2 with lines lc rgb '{}' lw 1 dt {dash} notitle", a,
                                  kIntruderColour, fmt::arg("dash", dash)));
    }
    s += Block(fmt::format("link{}", a), {ap.north, ap.intruder_north}, {ap.east, ap.intruder_east});
    s += Block(fmt::format("intruder_at{}", a), {ap.intruder_north}, {ap.intruder_east});
    s += Block(fmt::format("aircraft_at{}", a), {ap.north}, {ap.east});
    plots.push_back(
        fmt::format("$link{} using 1:2 with lines lc rgb '{}' lw 1 dt {dot} notitle", a, colour, fmt::arg("dot", dot)));
    plots.push_back(fmt::format("$intruder_at{} using 1:2 with points pt 7 ps {} lc rgb '{}' notitle", a, ps(1.1),
                                kIntruderColour));
    plots.push_back(fmt::format("$aircraft_at{} using 1:2 with points pt 9 ps {} lc rgb '{}' title {}", a, ps(1.6),
                                colour, GnuplotQuote(approach_titles[a])));
  }
  io::Polyline starts;
  for (const auto& f : flights) starts.Add(f.north.front(), f.east.front());
  s += Block("start", starts);
  plots.push_back(fmt::format("$start using 1:2 with points pt 5 ps {} lc rgb 'black' title 'start'", ps(1.3)));
  s += "plot " + fmt::format("{}", fmt::join(plots, ", \\\n     ")) + "\nset output\n";
  return s;
}

std::string FindOnPath(const std::string& name) {
  const char* path = std::getenv("PATH");
  if (!path) return "";
  std::stringstream ss(path);
  for (std::string dir; std::getline(ss, dir, ':');) {
    if (dir.empty()) dir = ".";
    const std::string candidate = dir + "/" + name;
    struct stat st {};
    if (::stat(candidate.c_str(), &st) == 0 && S_ISREG(st.st_mode) && ::access(candidate.c_str(), X_OK) == 0)
      return candidate;
  }
  return "";
}

std::vector<std::string> RenderPlot(const std::string& output,
                                    const std::function<std::string(const std::string& tmp_output)>& script_for) {
  const std::string gnuplot = FindOnPath("gnuplot");
  if (gnuplot.empty())
    throw ToolMissing(
        "gnuplot is not installed (not found on PATH); install it (Debian: apt-get install gnuplot-nox), "
        "or write the script with --script FILE and run it elsewhere");
  // The temporary file keeps the extension (the script's terminal depends on it).
  const fs::path out_path(output);
  const std::string tmp = (out_path.parent_path() / fmt::format(".{}.tmp-{}{}", out_path.stem().string(), ::getpid(),
                                                                out_path.extension().string()))
                              .string();
  const std::string script_path = tmp + ".gp", err_path = tmp + ".err";
  io::StagedFile published(output);  // checks the path now (a directory, no permission); see Commit below
  struct Cleanup {
    std::vector<std::string> files;
    ~Cleanup() {
      for (const auto& f : files) std::remove(f.c_str());
    }
  } cleanup{{tmp, script_path, err_path}};
  io::WriteFileAtomic(script_path, script_for(tmp));

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  std::vector<char*> argv{const_cast<char*>(gnuplot.c_str()), const_cast<char*>(script_path.c_str()), nullptr};
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, gnuplot.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) throw ToolMissing(fmt::format("cannot run {}: {}", gnuplot, std::strerror(rc)));
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  std::vector<std::string> messages;
  {
    std::ifstream err(err_path);
    for (std::string l; std::getline(err, l);)
      if (!l.empty()) messages.push_back(l);
  }
  std::error_code ec;
  const bool ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
  if (!ok || fs::file_size(tmp, ec) == 0 || ec) {
    std::string text;
    for (const auto& m : messages) text += "\n  " + m;
    throw PlotFailed(
        fmt::format("gnuplot failed on the generated script ({}){}",
                    WIFEXITED(status) ? fmt::format("exit code {}", WEXITSTATUS(status)) : "killed by a signal",
                    text.empty() ? "; no output written" : text));
  }
  {  // through a StagedFile: atomic for a regular file, in place for a FIFO or device
    std::ifstream image(tmp, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(image)), std::istreambuf_iterator<char>());
    if (!image.good() && !image.eof()) throw IoError(output + ": cannot read back gnuplot's output");
    published.Write(bytes);
  }
  published.Commit();
  return messages;
}

}  // namespace uavmpc::batch
