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
#include <map>
#include <set>
#include <sstream>

#include "batch/grid.hpp"
#include "batch/table.hpp"
#include "core/error.hpp"
#include "io/csv.hpp"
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

std::string TracePlotScript(const std::vector<TraceInput>& traces, const std::string& output, const PlotOptions& o) {
  if (traces.empty()) throw UsageError("plot: no traces");
  std::vector<sim::Trace> data;
  std::vector<std::string> outputs, inputs;  // signal names, in order of first appearance
  for (const auto& t : traces) {
    data.push_back(io::ReadTraceCsv(t.path));
    const auto& cols = data.back().columns();
    if (cols.empty() || cols[0] != "t") throw UsageError(t.path + ": not a trace (the first column must be t)");
    for (const auto& c : cols) {
      auto add = [&](std::vector<std::string>& v, const std::string& s) {
        if (std::find(v.begin(), v.end(), s) == v.end()) v.push_back(s);
      };
      if (c.rfind("y_", 0) == 0) add(outputs, c.substr(2));
      if (c.rfind("u_", 0) == 0) add(inputs, c.substr(2));
    }
  }
  if (outputs.empty() && inputs.empty()) throw UsageError(traces[0].path + ": no y_* or u_* columns to plot");
  const int panels = static_cast<int>(outputs.size() + inputs.size());
  const int w = o.width > 0 ? o.width : 900;
  const int h = o.height > 0 ? o.height : std::max(500, 250 * panels);
  std::string s = "# uavmpc plot: traces in the style of the paper's Fig. 4\n";
  s += Terminal(PlotFormatOf(output), w, h);
  s += "set output " + GnuplotQuote(output) + "\n";
  s += "set datafile separator ','\nset grid\nset key outside right top\nset lmargin 12\nset rmargin 28\n";
  const std::string title = !o.title.empty() ? o.title : traces.size() == 1 ? Label(traces[0]) : "";
  s += fmt::format("set multiplot layout {},1 title {}\n", panels, GnuplotQuote(title));
  const bool many = traces.size() > 1;
  auto series_title = [&](const std::string& column, std::size_t k) {
    return GnuplotQuote(many ? column + " (" + Label(traces[k]) + ")" : column);
  };
  int panel = 0;
  auto xlabel = [&] { return ++panel == panels ? "set xlabel 't [s]'\n" : "unset xlabel\n"; };
  for (const auto& y : outputs) {
    s += xlabel();
    s += fmt::format("set ylabel {}\n", GnuplotQuote("output " + y));
    std::vector<std::string> parts;
    for (std::size_t k = 0; k < traces.size(); ++k) {
      const auto& d = data[k];
      const std::string file = GnuplotQuote(traces[k].path);
      if (d.has_column("y_" + y))
        parts.push_back(fmt::format("{} skip 1 using 1:{} with lines lw 2 lc {} title {}", file, d.column("y_" + y) + 1,
                                    k + 1, series_title("y_" + y, k)));
      if (d.has_column("r_" + y) && (k == 0 || !SameColumn(data[0], d, "r_" + y)))
        parts.push_back(fmt::format("{} skip 1 using 1:{} with lines lw 1 dt 2 lc {} title {}", file,
                                    d.column("r_" + y) + 1, k == 0 ? "rgb 'black'" : std::to_string(k + 1),
                                    series_title("r_" + y, k)));
    }
    s += "plot " + fmt::format("{}", fmt::join(parts, ", \\\n     ")) + "\n";
  }
  const char* with = o.style == InputStyle::kStairs ? "steps" : "lines";
  for (const auto& u : inputs) {
    s += xlabel();
    s += fmt::format("set ylabel {}\n", GnuplotQuote("input " + u));
    std::vector<std::string> parts;
    for (std::size_t k = 0; k < traces.size(); ++k)
      if (data[k].has_column("u_" + u))
        parts.push_back(fmt::format("{} skip 1 using 1:{} with {} lw 2 lc {} title {}", GnuplotQuote(traces[k].path),
                                    data[k].column("u_" + u) + 1, with, k + 1, series_title("u_" + u, k)));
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
  std::string s = "# uavmpc plot: KPI versus a sweep parameter, from " + summary_csv + "\n";
  s += Terminal(PlotFormatOf(output), o.width > 0 ? o.width : 900, o.height > 0 ? o.height : 600);
  s += "set output " + GnuplotQuote(output) + "\n";
  bool any = false;
  std::vector<std::string> plots;
  int block = 0;
  for (std::size_t yi = 0; yi < ys.size(); ++yi) {
    for (const auto& g : group_order) {
      auto idx = groups[g];
      if (numeric)
        std::stable_sort(idx.begin(), idx.end(),
                         [&](std::size_t a, std::size_t b) { return std::stod(points[a].x) < std::stod(points[b].x); });
      std::string data;
      for (auto i : idx) {
        if (points[i].y[yi].empty()) {
          data += "\n";  // a gap in the line
          continue;
        }
        data += xpos(points[i].x) + " " + points[i].y[yi] + "\n";
        any = true;
      }
      s += fmt::format("$d{} << EOD\n{}EOD\n", block, data);
      std::string title = header[yc[yi]];
      if (!g.empty()) title = ys.size() > 1 ? title + ", " + g : g;
      plots.push_back(fmt::format("$d{} using 1:2 with linespoints lw 2 pt 7 title {}", block, GnuplotQuote(title)));
      ++block;
    }
  }
  if (!any)
    throw UsageError(fmt::format("plot: {} has no ok point with a defined {}", summary_csv, fmt::join(ys, ", ")));
  s += "set grid\nset key outside right top\n";
  s += fmt::format("set title {}\n",
                   GnuplotQuote(o.title.empty() ? fs::path(summary_csv).parent_path().string() : o.title));
  s += fmt::format("set xlabel {}\nset ylabel {}\n", GnuplotQuote(header[xc]),
                   GnuplotQuote(ys.size() == 1 ? header[yc[0]] : "KPI"));
  if (!numeric) {
    std::vector<std::string> tics;
    for (std::size_t i = 0; i < categories.size(); ++i)
      tics.push_back(fmt::format("{} {}", GnuplotQuote(categories[i]), i));
    s += fmt::format("set xtics ({})\nset xrange [-0.5:{}]\n", fmt::join(tics, ", "), categories.size() - 0.5);
  }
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
  {
    std::ofstream probe(tmp, std::ios::binary);
    if (!probe) throw IoError(output + ": cannot write");
  }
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
  if (std::rename(tmp.c_str(), output.c_str()) != 0) throw IoError(output + ": cannot write");
  return messages;
}

}  // namespace uavmpc::batch
