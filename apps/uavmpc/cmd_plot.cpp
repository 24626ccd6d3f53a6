// uavmpc plot TRACE.csv... -o fig.png|fig.svg [--style stairs|lines] [--label L]... [--title T]
// uavmpc plot SWEEPDIR --x KEY --y KPI [--y KPI]... -o fig.svg
// uavmpc plot COMPAREDIR -o fig.svg                 (the overlay of the compared controllers)
// uavmpc plot --top-view TRACE.csv... -o top.png [--geometry FILE] [--label L]... [--time-marks S]
// Generates a gnuplot script (lib/batch/plot.hpp) and runs gnuplot, or writes the script (--script).
#include <fmt/format.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>

#include "app.hpp"
#include "batch/grid.hpp"
#include "batch/plot.hpp"
#include "batch/table.hpp"
#include "core/error.hpp"
#include "exit_codes.hpp"
#include "io/analyze.hpp"
#include "io/csv.hpp"
#include "io/geometry.hpp"
#include "io/staged_file.hpp"
#include "scenario/loader.hpp"

namespace uavmpc::app {
namespace fs = std::filesystem;
namespace {

struct PlotCliOptions {
  std::vector<std::string> inputs, labels, ys;
  std::string output, style = "stairs", x, title, size, script, geometry, log_x = "auto";
  double time_marks = 0.0;
  bool quiet = false, top_view = false, style_given = false, bode = false;
  std::vector<std::string> overrides;
};

/// The traces of a compare directory (its controllers in the order of compare.csv).
std::vector<batch::TraceInput> CompareTraces(const std::string& dir) {
  std::vector<batch::TraceInput> traces;
  std::ifstream in(fs::path(dir) / "compare.csv");
  std::string header;
  std::getline(in, header);
  const auto labels = batch::ParseCsvRow(header);
  for (std::size_t k = 1; k < labels.size(); ++k) {
    const auto t = fs::path(dir) / labels[k] / "trace.csv";
    if (fs::exists(t)) traces.push_back({t.string(), labels[k]});
  }
  return traces;
}

int Plot(const PlotCliOptions& o) {
  batch::PlotFormatOf(o.output);  // check the extension before anything else
  io::CheckOutputs(o.inputs, {o.script.empty() ? o.output : std::string(), o.script});
  batch::PlotOptions po;
  po.title = o.title;
  po.style = o.style == "lines" ? batch::InputStyle::kLines : batch::InputStyle::kStairs;
  po.log_x = o.log_x == "on" ? batch::LogAxis::kOn : o.log_x == "off" ? batch::LogAxis::kOff : batch::LogAxis::kAuto;
  if (!o.size.empty()) {
    int w = 0, h = 0;
    char sep = 0;
    std::istringstream ss(o.size);
    if (!(ss >> w >> sep >> h) || (sep != 'x' && sep != ',') || w < 100 || h < 100 || w > 20000 || h > 20000)
      throw batch::UsageError("--size " + o.size + ": WIDTHxHEIGHT in pixels, e.g. 1200x800");
    po.width = w, po.height = h;
  }
  std::function<std::string(const std::string&)> script;
  const bool dir = o.inputs.size() == 1 && fs::is_directory(o.inputs[0]);
  if (!o.top_view && (!o.geometry.empty() || o.time_marks != 0.0))
    throw batch::UsageError("plot: --geometry and --time-marks apply to --top-view");
  if (!o.bode && !o.overrides.empty()) throw batch::UsageError("plot: --set applies to --bode SCENARIO.yaml");
  if (o.bode) {
    if (o.top_view || !o.x.empty() || !o.ys.empty() || o.style_given || !o.labels.empty())
      throw batch::UsageError("plot --bode: --top-view, --x, --y, --style and --label do not apply");
    if (o.inputs.size() != 1) throw batch::UsageError("plot --bode: one scenario YAML file");
    auto figures =
        std::make_shared<io::LoopFigures>(io::ComputeLoopFigures(scenario::LoadScenarioFile(o.inputs[0], o.overrides)));
    script = [figures, &po](const std::string& out) { return batch::BodePlotScript(*figures, out, po); };
  } else if (o.top_view) {
    if (!o.x.empty() || !o.ys.empty() || o.style_given)
      throw batch::UsageError("plot --top-view: --x, --y and --style do not apply to the top view");
    if (o.time_marks < 0.0) throw batch::UsageError("--time-marks: the interval must be positive (0: automatic)");
    std::vector<batch::TraceInput> traces;
    if (dir && fs::exists(fs::path(o.inputs[0]) / "compare.json")) {
      traces = CompareTraces(o.inputs[0]);
    } else {
      for (std::size_t k = 0; k < o.inputs.size(); ++k) {
        if (fs::is_directory(o.inputs[k]))
          throw batch::UsageError(o.inputs[k] + ": the top view plots trace CSV files (or a compare directory)");
        traces.push_back({o.inputs[k], k < o.labels.size() ? o.labels[k] : ""});
      }
    }
    if (traces.empty()) throw batch::UsageError(o.inputs[0] + ": the comparison has no traces");
    if (o.labels.size() > traces.size()) throw batch::UsageError("plot: more --label than traces");
    // The geometry of the first trace, read before anything is written.
    const std::string sidecar = o.geometry.empty() ? io::GeometrySidecarPath(traces[0].path) : o.geometry;
    if (!fs::exists(sidecar)) {
      throw IoError(
          o.geometry.empty()
              ? fmt::format("{}: no mission geometry beside {} (the top view draws the path, obstacles and "
                            "intruders from this sidecar, written by a mission run); give it with --geometry FILE",
                            sidecar, traces[0].path)
              : fmt::format("--geometry {}: no such file", sidecar));
    }
    auto geometry = std::make_shared<io::MissionGeometry>(io::ReadGeometryJson(sidecar));
    batch::TopViewOptions to;
    to.title = o.title, to.width = po.width, to.height = po.height, to.time_marks = o.time_marks;
    script = [traces, geometry, to](const std::string& out) {
      return batch::TopViewScript(traces, *geometry, out, to);
    };
  } else if (dir && fs::exists(fs::path(o.inputs[0]) / "sweep.json")) {
    const std::string csv = (fs::path(o.inputs[0]) / "summary.csv").string();
    std::string x = o.x;
    if (x.empty()) {  // the first grid key
      std::ifstream in(csv);
      std::string header;
      std::getline(in, header);
      const auto cells = batch::ParseCsvRow(header);
      if (cells.size() > 2 && cells[2] != "status") x = cells[2];
    }
    if (o.ys.empty())
      throw batch::UsageError("plot " + o.inputs[0] +
                              ": a sweep plot needs --y KPI (a column of summary.csv, e.g. p.settling_time)");
    script = [&o, &po, csv, x](const std::string& out) { return batch::SweepPlotScript(csv, x, o.ys, out, po); };
  } else {
    if (!o.x.empty() || !o.ys.empty()) throw batch::UsageError("plot: --x and --y apply to a sweep directory");
    std::vector<batch::TraceInput> traces;
    if (dir && fs::exists(fs::path(o.inputs[0]) / "compare.json")) {
      traces = CompareTraces(o.inputs[0]);
    } else {
      for (std::size_t k = 0; k < o.inputs.size(); ++k) {
        if (fs::is_directory(o.inputs[k]))
          throw batch::UsageError(o.inputs[k] +
                                  ": a directory that is neither a sweep (sweep.json) nor a comparison (compare.json)");
        traces.push_back({o.inputs[k], k < o.labels.size() ? o.labels[k] : ""});
      }
    }
    if (o.labels.size() > traces.size()) throw batch::UsageError("plot: more --label than traces");
    script = [&po, traces](const std::string& out) { return batch::TracePlotScript(traces, out, po); };
  }
  if (!o.script.empty()) {
    Emit(o.script, script(o.output));
    return kOk;
  }
  for (const auto& w : batch::RenderPlot(o.output, script))
    if (!o.quiet) fmt::print(stderr, "gnuplot: {}\n", w);
  return kOk;
}

}  // namespace

void RegisterPlot(CLI::App& app, Context& ctx) {
  auto opt = std::make_shared<PlotCliOptions>();
  auto* cmd = app.add_subcommand(
      "plot", "Plot traces (paper Fig. 4 style, overlays), a KPI of a sweep, or a mission's top view with gnuplot");
  cmd->add_option("inputs", opt->inputs, "Trace CSV file(s), a sweep directory, or a compare directory")->required();
  cmd->add_option("-o,--output", opt->output, "The figure: .png or .svg")->required();
  auto* style = cmd->add_option("--style", opt->style,
                                "Inputs as stairs (zero-order hold, Fig. 4.a) or lines (conventional, Fig. 4.b)")
                    ->check(CLI::IsMember({"stairs", "lines"}));
  cmd->add_flag("--top-view", opt->top_view,
                "Top view of a mission (north up, equal scales): path, obstacles, intruders and the flown track(s); "
                "the geometry from TRACE.geometry.json beside the first trace");
  cmd->add_flag("--bode", opt->bode,
                "Frequency-domain figure of a scenario's sampled loop: Bode magnitude and phase with the margins, "
                "Nichols, |S| and |T| (the input is a scenario YAML)");
  cmd->add_option("--set", opt->overrides, "--bode: override a scenario key, key.path=value; repeatable")->take_all();
  cmd->add_option("--geometry", opt->geometry,
                  "Top view: the mission geometry sidecar (default: beside the first trace)");
  cmd->add_option("--time-marks", opt->time_marks,
                  "Top view: seconds between time marks on intruder tracks (0: automatic)");
  cmd->add_option("--label", opt->labels, "Legend label of each trace, in order; repeatable");
  cmd->add_option("--x", opt->x, "Sweep plot: the x column (a grid key; default the first)");
  cmd->add_option("--y", opt->ys, "Sweep plot: the KPI column(s), e.g. p.settling_time; repeatable");
  cmd->add_option("--log-x", opt->log_x, "Sweep plot: logarithmic x axis: auto (log-spaced positive values), on or off")
      ->check(CLI::IsMember({"auto", "on", "off"}));
  cmd->add_option("--title", opt->title, "Figure title (default: the scenario's name and description)");
  cmd->add_option("--size", opt->size, "WIDTHxHEIGHT in pixels");
  cmd->add_option("--script", opt->script,
                  "Write the gnuplot script to this file ('-' for stdout) instead of running gnuplot");
  cmd->add_flag("-q,--quiet", opt->quiet, "Do not relay gnuplot's warnings");
  cmd->callback([opt, style, &ctx] {
    opt->style_given = style->count() > 0;
    ctx.action = [opt] { return Plot(*opt); };
  });
}

}  // namespace uavmpc::app
