#include "batch/report.hpp"

#include <unistd.h>

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "analysis/flying_qualities.hpp"
#include "batch/compare.hpp"
#include "batch/grid.hpp"
#include "batch/plot.hpp"
#include "batch/src/margin_metrics.hpp"
#include "batch/table.hpp"
#include "batch/tune.hpp"
#include "core/error.hpp"
#include "io/analyze.hpp"
#include "io/csv.hpp"
#include "io/design_report.hpp"
#include "io/runner.hpp"
#include "io/src/index_text.hpp"
#include "io/src/report_json.hpp"
#include "io/staged_file.hpp"
#include "io/trace_meta.hpp"
#include "scenario/build.hpp"
#include "scenario/controller_spec.hpp"
#include "scenario/loader.hpp"

namespace uavmpc::batch {
namespace fs = std::filesystem;
using nlohmann::json;

std::string HtmlEscape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&#39;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

namespace {

/// A private temporary directory, removed with everything in it.
class TempDir {
 public:
  TempDir() {
    static int counter = 0;
    path_ = fs::temp_directory_path() / fmt::format("uavmpc-report-{}-{}", ::getpid(), ++counter);
    std::error_code ec;
    fs::create_directories(path_, ec);
    if (ec) throw IoError(path_.string() + ": cannot create a temporary directory: " + ec.message());
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  std::string operator/(const std::string& name) const { return (path_ / name).string(); }

 private:
  fs::path path_;
};

/// A gnuplot SVG made inline: the XML declaration dropped, and every id (gnuplot names them
/// gpPt0, gnuplot_canvas, … in every file) and every reference to one prefixed with `prefix`, so
/// that two figures in one page keep distinct ids and each reference finds its own.
std::string InlineSvg(const std::string& svg, const std::string& prefix) {
  const auto start = svg.find("<svg");
  if (start == std::string::npos) throw PlotFailed("gnuplot wrote no <svg> element");
  std::string out = svg.substr(start);
  std::vector<std::string> ids;
  for (const char* open : {"id='", "id=\""}) {
    const char close = open[3];
    for (std::size_t p = out.find(open); p != std::string::npos; p = out.find(open, p + 4)) {
      const auto e = out.find(close, p + 4);
      if (e == std::string::npos) break;
      ids.push_back(out.substr(p + 4, e - p - 4));
    }
  }
  auto replace_all = [&out](const std::string& from, const std::string& to) {
    for (std::size_t p = out.find(from); p != std::string::npos; p = out.find(from, p + to.size()))
      out.replace(p, from.size(), to);
  };
  for (const auto& id : ids) {
    for (const std::string q : {"'", "\""}) replace_all("id=" + q + id + q, "id=" + q + prefix + id + q);
    for (const std::string q : {"'", "\"", ")"}) replace_all("#" + id + q, "#" + prefix + id + q);
  }
  return out;
}

std::string Number(double v) {
  if (v == 0.0) return "0";  // also −0
  if (std::isnan(v)) return "not defined";
  if (std::isinf(v)) return v > 0 ? "&infin;" : "&minus;&infin;";
  return fmt::format("{:.6g}", v);
}

/// A JSON value as HTML: objects as key/value tables, numeric vectors inline, numeric matrices as
/// tables, arrays of flat objects as one table, null as "not defined".
std::string JsonHtml(const json& j) {
  auto numeric_vector = [](const json& a) {
    if (!a.is_array()) return false;
    for (const auto& x : a)
      if (!x.is_number()) return false;
    return true;
  };
  if (j.is_null()) return "<span class=\"undefined\">not defined</span>";
  if (j.is_boolean()) return j.get<bool>() ? "yes" : "no";
  if (j.is_number()) return Number(j.get<double>());
  if (j.is_string()) return HtmlEscape(j.get<std::string>());
  if (numeric_vector(j)) {
    std::string s = "[";
    for (std::size_t i = 0; i < j.size(); ++i) s += (i ? ", " : "") + Number(j[i].get<double>());
    return s + "]";
  }
  if (j.is_array()) {
    bool matrix = !j.empty(), flat_objects = !j.empty();
    for (const auto& row : j) {
      matrix = matrix && numeric_vector(row);
      flat_objects = flat_objects && row.is_object();
      if (row.is_object())
        for (auto it = row.begin(); it != row.end(); ++it) flat_objects = flat_objects && !it->is_object();
    }
    if (matrix) {
      std::string s = "<table class=\"matrix\">";
      for (const auto& row : j) {
        s += "<tr>";
        for (const auto& x : row) s += "<td>" + Number(x.get<double>()) + "</td>";
        s += "</tr>";
      }
      return s + "</table>";
    }
    if (flat_objects) {
      std::vector<std::string> keys;
      for (const auto& row : j)
        for (auto it = row.begin(); it != row.end(); ++it)
          if (std::find(keys.begin(), keys.end(), it.key()) == keys.end()) keys.push_back(it.key());
      std::string s = "<table><tr>";
      for (const auto& k : keys) s += "<th>" + HtmlEscape(k) + "</th>";
      s += "</tr>";
      for (const auto& row : j) {
        s += "<tr>";
        for (const auto& k : keys) s += "<td>" + (row.contains(k) ? JsonHtml(row[k]) : std::string()) + "</td>";
        s += "</tr>";
      }
      return s + "</table>";
    }
    std::string s = "<ol>";
    for (const auto& x : j) s += "<li>" + JsonHtml(x) + "</li>";
    return s + "</ol>";
  }
  std::string s = "<table class=\"kv\">";
  for (auto it = j.begin(); it != j.end(); ++it)
    s += "<tr><th>" + HtmlEscape(it.key()) + "</th><td>" + JsonHtml(*it) + "</td></tr>";
  return s + "</table>";
}

constexpr const char* kStyle = R"(
body { font-family: sans-serif; font-size: 14px; color: #111; max-width: 1150px; margin: 2em auto; padding: 0 1em; }
h1 { font-size: 1.6em; margin-bottom: 0.2em; } h2 { border-bottom: 2px solid #1f77b4; padding-bottom: 0.2em; margin-top: 1.8em; }
h3 { margin-bottom: 0.3em; } p.description { color: #444; margin-top: 0; }
table { border-collapse: collapse; margin: 0.4em 0 1em 0; } th, td { border: 1px solid #ccc; padding: 0.2em 0.5em; text-align: left; vertical-align: top; }
th { background: #f2f5f9; } table.matrix td { text-align: right; font-family: monospace; border-color: #e4e4e4; }
table.kv > tbody > tr > th, table.kv > tr > th { width: 16em; }
td.num { text-align: right; font-variant-numeric: tabular-nums; }
.pass { color: #1b5e20; font-weight: bold; } .fail { color: #b71c1c; font-weight: bold; }
.verdict { font-size: 1.2em; padding: 0.4em 0.8em; display: inline-block; border: 2px solid; }
.undefined { color: #777; font-style: italic; }
figure.uavmpc-figure { margin: 0.5em 0 1.5em 0; } figure.uavmpc-figure svg { width: 100%; height: auto; }
figcaption { color: #444; font-size: 0.9em; }
@media print { body { margin: 0; max-width: none; } section { page-break-before: always; } section#summary { page-break-before: avoid; }
  figure { page-break-inside: avoid; } }
)";

/// The indices of one output: the whole run and each manoeuvre, side by side.
std::string OutputIndicesTable(const json& out, const std::string& unit) {
  static const std::pair<const char*, const char*> kRows[] = {
      {"rise_time", "s"}, {"settling_time", "s"}, {"overshoot_percent", ""},   {"undershoot_percent", ""},
      {"peak", "*"},      {"peak_time", "s"},     {"steady_state_error", "*"}, {"iae", ""},
      {"ise", ""},
  };
  const json maneuvers = out.value("maneuvers", json::array());
  std::string s = "<table><tr><th>index</th><th>whole run</th>";
  for (std::size_t k = 0; k < maneuvers.size(); ++k) {
    const auto& m = maneuvers[k];
    s += fmt::format("<th>#{} {} {} &rarr; {} at {} s</th>", k + 1, HtmlEscape(m.value("kind", "")),
                     Number(m.value("from", kNaN)), Number(m.value("to", kNaN)), Number(m.value("start_time", kNaN)));
  }
  s += "</tr>";
  for (const auto& [key, u] : kRows) {
    const std::string shown_unit = std::string(u) == "*" ? unit : u;
    s += "<tr><th>" + std::string(key) + "</th><td class=\"num\">" + HtmlEscape(io::IndexText(out, key, shown_unit)) +
         "</td>";
    for (const auto& m : maneuvers) s += "<td class=\"num\">" + HtmlEscape(io::IndexText(m, key, shown_unit)) + "</td>";
    s += "</tr>";
  }
  return s + "</table>";
}

std::string Figure(const std::string& id, const std::string& svg, const std::string& caption) {
  return fmt::format("<figure class=\"uavmpc-figure\" id=\"{}\">{}<figcaption>{}</figcaption></figure>\n", id, svg,
                     HtmlEscape(caption));
}

/// The page around a body: head with the styles, the title and description, the data block.
std::string Page(const std::string& title, const std::string& description, const std::string& body, const json& data) {
  std::string h = "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>" + HtmlEscape(title) +
                  "</title>\n<style>" + kStyle + "</style></head><body>\n<h1>" + HtmlEscape(title) + "</h1>\n";
  if (!description.empty()) h += "<p class=\"description\">" + HtmlEscape(description) + "</p>\n";
  h += body;
  // The data block: JSON in a script element (never executed); "</" escaped so it cannot end it.
  std::string text = data.dump();
  for (std::size_t p = text.find("</"); p != std::string::npos; p = text.find("</", p + 2)) text.replace(p, 2, "<\\/");
  return h + "<script type=\"application/json\" id=\"uavmpc-report-data\">" + text + "</script>\n</body></html>\n";
}

/// One requirement on one set of metrics: the data block's entry (value null when not defined).
json Evaluate(const Requirement& q, const Kpis& metrics, const std::string& where) {
  const auto it = std::find_if(metrics.begin(), metrics.end(), [&](const auto& m) { return m.first == q.metric; });
  if (it == metrics.end())
    throw UsageError(
        fmt::format("--require {}: no metric '{}' in {} (see `uavmpc tune --help` for the names: the "
                    "summary KPIs and margins.*)",
                    q.spec, q.metric, where));
  const double v = it->second;
  const bool met = q.Met(v);
  return {{"spec", q.spec},   {"metric", q.metric},           {"comparison", q.at_most ? "<=" : ">="},
          {"bound", q.bound}, {"value", io::ReportNumber(v)}, {"met", met}};
}

std::string ResultCell(const json& q) {
  const double v = io::ReportValue(q["value"]);
  const bool met = q["met"].get<bool>();
  return fmt::format("<td class=\"num\">{}</td><td class=\"{}\">{}</td>", Number(v), met ? "pass" : "fail",
                     met ? "pass" : (std::isnan(v) ? "FAIL (not defined)" : "FAIL"));
}

std::string VerdictHtml(bool all_met) {
  return fmt::format("<p class=\"verdict {0}\" id=\"verdict\">{1}</p>", all_met ? "pass" : "fail",
                     all_met ? "all requirements met" : "requirements NOT met");
}

}  // namespace

ReportResult BuildScenarioReport(const ReportOptions& o) {
  ReportResult r;
  json data;  // the page's data block
  std::vector<Requirement> requirements;
  for (const auto& spec : o.requirements) requirements.push_back(ParseRequirement(spec));
  const scenario::Scenario s = scenario::LoadScenarioFile(o.scenario_path, o.overrides);
  TempDir tmp;

  // The run, held in memory (its trace is written for the figure), and the analysis.
  io::RunParts parts;
  const io::RunOutput run = io::RunScenario(s, o.command_line, parts);
  for (const auto& w : run.warnings) r.warnings.push_back(w);
  const json summary = json::parse(run.summary_json);
  const std::string trace_path = tmp / "trace.csv";
  io::WriteTraceCsv(run.result.trace, trace_path);
  {
    std::ofstream meta(io::TraceMetaPath(trace_path));
    meta << io::TraceMetaText(s, run.result.trace.columns());
  }
  std::vector<std::string> analysis_warnings;
  const json analysis = io::AnalyzeScenarioJson(s, o.command_line, false, &analysis_warnings);
  const auto setup = scenario::BuildRun(s);
  const json design = json::parse(io::DesignReport(s, setup));
  const io::LoopFigures loops = io::ComputeLoopFigures(s);

  // Requirements: the metrics of `uavmpc tune`.
  Kpis metrics = FlattenSummary(run.summary_json);
  for (auto& m : MarginMetrics(analysis["linear"])) metrics.push_back(std::move(m));
  json req = json::array();
  for (const auto& q : requirements) {
    req.push_back(Evaluate(q, metrics, "this scenario's run"));
    r.all_met = r.all_met && req.back()["met"].get<bool>();
  }

  // Figures (gnuplot SVG, inlined).
  std::vector<std::string> figure_ids;
  PlotOptions po;
  auto render = [&](const std::string& name, const std::function<std::string(const std::string&)>& script) {
    const std::string out = tmp / name;
    for (const auto& w : RenderPlot(out, script)) r.warnings.push_back("gnuplot: " + w);
    return InlineSvg(io::ReadTextFile(out), name.substr(0, name.find('.')) + "-");
  };
  const std::string trace_svg = render("trace.svg", [&](const std::string& out) {
    return TracePlotScript({{trace_path, s.name}}, out, po);
  });
  figure_ids.push_back("fig-time-domain");
  std::string bode_svg;
  if (loops.available && !loops.loops.empty()) {
    bode_svg = render("bode.svg", [&](const std::string& out) { return BodePlotScript(loops, out, po); });
    figure_ids.push_back("fig-frequency-domain");
  }

  // The page.
  const std::string title = o.title.empty() ? s.name + ": design report" : o.title;
  std::string h;

  const auto& qp = summary["qp"];
  const auto& step = summary["controller_step_time_us"];
  h += "<section id=\"summary\"><h2>Scenario</h2><table class=\"kv\">";
  auto row = [&](const std::string& k, const std::string& v) { h += "<tr><th>" + k + "</th><td>" + v + "</td></tr>"; };
  row("scenario", HtmlEscape(s.name));
  row("file", HtmlEscape(s.source));
  row("controller", HtmlEscape(std::string(scenario::ControllerType(s.controller))));
  row("run status", HtmlEscape(summary.value("run_status", "")));
  row("duration, sample time", fmt::format("{} s, {} s ({} samples)", Number(s.simulation.duration),
                                           Number(s.simulation.sample_time), summary.value("samples", 0)));
  row("QP", fmt::format("{} solved, {} infeasible, {} at the iteration limit, {} fallbacks", qp.value("solved", 0),
                        qp.value("infeasible", 0), qp.value("max_iterations", 0), qp.value("fallbacks", 0)));
  row("controller step",
      fmt::format("mean {} &micro;s, max {} &micro;s (sample period {} &micro;s)", Number(step.value("mean", kNaN)),
                  Number(step.value("max", kNaN)), Number(step.value("sample_period_us", kNaN))));
  h += "</table></section>\n";

  h += "<section id=\"requirements\"><h2>Requirements</h2>";
  if (req.empty()) {
    h += "<p>No requirement was given (<code>--require METRIC&lt;=V</code>, as for <code>uavmpc tune</code>).</p>";
  } else {
    h += VerdictHtml(r.all_met);
    h += "<table id=\"requirements-table\"><tr><th>requirement</th><th>value</th><th>result</th></tr>";
    for (const auto& q : req)
      h += fmt::format("<tr data-metric=\"{}\"><td><code>{}</code></td>{}</tr>", HtmlEscape(q["metric"]),
                       HtmlEscape(q["spec"]), ResultCell(q));
    h += "</table>";
  }
  h += "</section>\n";

  h += "<section id=\"design\"><h2>Design</h2>" + JsonHtml(design) + "</section>\n";

  h += "<section id=\"time-domain\"><h2>Time domain</h2>";
  h += Figure("fig-time-domain", trace_svg,
              "Closed-loop run: outputs with their references, inputs as held (stairs), limits dotted red.");
  for (const auto& out : s.plant.outputs) {
    const json& o_json = summary["outputs"][out.name];
    h += "<h3>Output " + HtmlEscape(out.name) + " [" + HtmlEscape(out.unit) + "]</h3>";
    h += OutputIndicesTable(o_json, out.unit);
  }
  h += "<h3>Inputs</h3><table><tr><th>input</th><th>range</th><th>time in saturation</th><th>control effort</th>"
       "<th>total variation</th><th>largest move</th></tr>";
  for (const auto& in : s.plant.inputs) {
    const json& u = summary["inputs"][in.name];
    const json sat = u.value("saturation", json::object());
    h += fmt::format(
        "<tr><th>{} [{}]</th><td class=\"num\">{} &hellip; {}</td><td class=\"num\">{}</td><td class=\"num\">{}</td>"
        "<td class=\"num\">{}</td><td class=\"num\">{}</td></tr>",
        HtmlEscape(in.name), HtmlEscape(in.unit), Number(u.value("min", kNaN)), Number(u.value("max", kNaN)),
        u["time_in_saturation"].is_null() ? std::string("no limit")
                                          : fmt::format("{} s ({} %)", Number(u["time_in_saturation"].get<double>()),
                                                        Number(100 * sat.value("fraction", kNaN))),
        Number(u.value("control_effort", kNaN)), Number(u.value("total_variation", kNaN)),
        Number(u.value("largest_move", kNaN)));
  }
  h += "</table></section>\n";

  h += "<section id=\"frequency-domain\"><h2>Frequency domain</h2>";
  if (!loops.available) {
    h += "<p>" + HtmlEscape(loops.reason) + ": no frequency-domain analysis.</p>";
  } else {
    h += Figure("fig-frequency-domain", bode_svg,
                "The sampled loop with every constraint inactive: Bode magnitude and phase with the margins marked, "
                "Nichols chart, sensitivity |S| and complementary sensitivity |T|.");
    h += "<table id=\"margins-table\"><tr><th>loop</th><th>GM [dB]</th><th>at [rad/s]</th><th>PM [deg]</th>"
         "<th>at [rad/s]</th><th>delay margin [s]</th><th>M<sub>s</sub> [dB]</th><th>disk GM [dB] / PM [deg]</th>"
         "<th>MIL-F-9490D (6 dB, 45&deg;)</th></tr>";
    for (const auto& l : loops.loops) {
      const auto& m = l.margins;
      const bool mil =
          m.closed_loop_stable && analysis::MeetsMilF9490D(analysis::ToDecibel(m.gain_margin), m.phase_margin);
      h += fmt::format(
          "<tr><th>{}</th><td class=\"num\">{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td><td "
          "class=\"num\">{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td><td class=\"num\">{} / {}</td><td "
          "class=\"{}\">{}</td></tr>",
          HtmlEscape(l.name), Number(analysis::ToDecibel(m.gain_margin)), Number(m.gain_margin_frequency),
          Number(m.phase_margin), Number(m.phase_margin_frequency), Number(m.delay_margin),
          Number(analysis::ToDecibel(m.sensitivity_peak)), Number(analysis::ToDecibel(m.disk_gain_high)),
          Number(m.disk_phase), mil ? "pass" : "fail", mil ? "met" : "NOT met");
    }
    h += "</table>";
  }
  h += "</section>\n";

  if (analysis.contains("flying_qualities"))
    h += "<section id=\"flying-qualities\"><h2>Flying qualities</h2>" + JsonHtml(analysis["flying_qualities"]) +
         "</section>\n";

  const auto& prov = summary["provenance"];
  h += "<section id=\"provenance\"><h2>Provenance</h2><table class=\"kv\">";
  row("tool", HtmlEscape(prov.value("tool", "uavmpc") + " " + prov.value("version", "")));
  row("git revision", HtmlEscape(prov.value("git_revision", "")));
  row("scenario hash (FNV-1a 64 of the effective scenario)", HtmlEscape(summary["scenario"].value("hash_fnv1a64", "")));
  row("seed", fmt::format("{}", summary.value("seed", 0)));
  row("command line", "<code>" + HtmlEscape(prov.value("command_line", "")) + "</code>");
  h += "</table></section>\n";

  data = {{"format", "uavmpc report"},
          {"version", 1},
          {"scenario", s.name},
          {"scenario_hash", summary["scenario"].value("hash_fnv1a64", "")},
          {"requirements", req},
          {"all_met", r.all_met},
          {"figures", figure_ids},
          {"sections", json::array({"summary", "requirements", "design", "time-domain", "frequency-domain"})}};
  if (analysis.contains("flying_qualities")) data["sections"].push_back("flying-qualities");
  data["sections"].push_back("provenance");
  r.html = Page(title, s.description, h, data);
  r.data_json = data.dump();
  r.scenario_hash = data.value("scenario_hash", "");
  return r;
}

namespace {

/// A compare directory (compare.json): the controllers side by side.
ReportResult CompareReport(const ReportOptions& o, const std::string& dir,
                           const std::vector<Requirement>& requirements) {
  ReportResult r;
  json data;  // the page's data block
  const json cmp = json::parse(io::ReadTextFile((fs::path(dir) / "compare.json").string()));
  const json& controllers = cmp.at("controllers");
  bool needs_margins = false;
  for (const auto& q : requirements) needs_margins = needs_margins || IsMarginMetric(q.metric);
  // Each controller's metrics (its KPIs from compare.json; the margins from its scenario.yaml).
  std::vector<Kpis> metrics;
  std::vector<io::LoopFigures> loops;
  for (const auto& c : controllers) {
    Kpis k;
    for (auto it = c["kpis"].begin(); it != c["kpis"].end(); ++it)
      k.emplace_back(it.key(), it->is_number() ? it->get<double>() : kNaN);
    const std::string yaml = (fs::path(dir) / c["label"].get<std::string>() / "scenario.yaml").string();
    io::LoopFigures f;
    if (c["status"] == "ok" && fs::exists(yaml)) {
      const auto sc = scenario::LoadScenarioFile(yaml);
      if (needs_margins) {
        std::vector<std::string> warnings;
        for (auto& m : MarginMetrics(io::AnalyzeScenarioJson(sc, "", false, &warnings)["linear"]))
          k.push_back(std::move(m));
      }
      f = io::ComputeLoopFigures(sc, 100);
    }
    metrics.push_back(std::move(k));
    loops.push_back(std::move(f));
  }
  json req = json::array();
  for (std::size_t i = 0; i < controllers.size(); ++i)
    for (const auto& q : requirements) {
      if (controllers[i]["status"] != "ok") {
        req.push_back({{"spec", q.spec},
                       {"metric", q.metric},
                       {"controller", controllers[i]["label"]},
                       {"value", nullptr},
                       {"met", false}});
      } else {
        json e = Evaluate(q, metrics[i], "the run of " + controllers[i]["label"].get<std::string>());
        e["controller"] = controllers[i]["label"];
        req.push_back(e);
      }
      r.all_met = r.all_met && req.back()["met"].get<bool>();
    }
  std::string h =
      "<section id=\"summary\"><h2>Controllers</h2><table><tr><th>controller</th><th>scenario</th><th>status</th></tr>";
  for (const auto& c : controllers)
    h += fmt::format("<tr><th>{}</th><td>{}</td><td>{}</td></tr>", HtmlEscape(c["label"]), HtmlEscape(c["file"]),
                     HtmlEscape(c["status"].get<std::string>() +
                                (c["error"].get<std::string>().empty() ? "" : ": " + c["error"].get<std::string>())));
  h += "</table></section>\n<section id=\"requirements\"><h2>Requirements</h2>";
  if (requirements.empty()) {
    h += "<p>No requirement was given (<code>--require METRIC&lt;=V</code>, as for <code>uavmpc tune</code>).</p>";
  } else {
    h += VerdictHtml(r.all_met);
    h += "<table "
         "id=\"requirements-table\"><tr><th>controller</th><th>requirement</th><th>value</th><th>result</th></tr>";
    for (const auto& q : req)
      h += fmt::format("<tr data-metric=\"{}\"><th>{}</th><td><code>{}</code></td>{}</tr>", HtmlEscape(q["metric"]),
                       HtmlEscape(q["controller"]), HtmlEscape(q["spec"]), ResultCell(q));
    h += "</table>";
  }
  h += "</section>\n";
  // The overlay of the traces.
  TempDir tmp;
  std::vector<TraceInput> traces;
  for (const auto& c : controllers) {
    const auto t = fs::path(dir) / c["label"].get<std::string>() / "trace.csv";
    if (fs::exists(t)) traces.push_back({t.string(), c["label"]});
  }
  std::vector<std::string> figures;
  h += "<section id=\"time-domain\"><h2>Time domain</h2>";
  if (!traces.empty()) {
    const std::string out = tmp / "overlay.svg";
    PlotOptions po;
    for (const auto& w : RenderPlot(out, [&](const std::string& t) { return TracePlotScript(traces, t, po); }))
      r.warnings.push_back("gnuplot: " + w);
    h += Figure("fig-time-domain", InlineSvg(io::ReadTextFile(out), "overlay-"), "The controllers' runs overlaid.");
    figures.push_back("fig-time-domain");
  }
  // The headline KPIs side by side, with their units (the signals' from a controller's summary).
  std::vector<std::pair<std::string, std::string>> units;
  for (const auto& c : controllers) {
    const auto f = fs::path(dir) / c["label"].get<std::string>() / "summary.json";
    if (c["status"] == "ok" && fs::exists(f)) {
      units = SignalUnits(io::ReadTextFile(f.string()));
      break;
    }
  }
  h += "<table id=\"kpi-table\"><tr><th>KPI</th><th>unit</th>";
  for (const auto& c : controllers) h += "<th>" + HtmlEscape(c["label"]) + "</th>";
  h += "</tr>";
  for (const auto& name : cmp.at("kpis")) {
    const std::string n = name.get<std::string>();
    if (!IsHeadlineKpi(n)) continue;
    bool any = false;
    std::string row = "<tr><th>" + HtmlEscape(n) + "</th><td>" + HtmlEscape(KpiUnit(n, units)) + "</td>";
    for (const auto& c : controllers) {
      const bool has = c["kpis"].contains(n) && c["kpis"][n].is_number();
      const double v = io::ShownValue(n, has ? c["kpis"][n].get<double>() : kNaN);
      any = any || !std::isnan(v);
      row += "<td class=\"num\">" + (has ? Number(v) : std::string("&ndash;")) + "</td>";
    }
    if (any) h += row + "</tr>";
  }
  h += "</table></section>\n<section id=\"frequency-domain\"><h2>Frequency domain</h2>";
  h += "<table id=\"margins-table\"><tr><th>controller</th><th>loop</th><th>GM [dB]</th><th>PM "
       "[deg]</th><th>M<sub>s</sub> [dB]</th><th>MIL-F-9490D</th></tr>";
  for (std::size_t i = 0; i < controllers.size(); ++i) {
    if (!loops[i].available) {
      h += fmt::format("<tr><th>{}</th><td colspan=\"5\">{}</td></tr>", HtmlEscape(controllers[i]["label"]),
                       HtmlEscape(loops[i].reason.empty() ? "no run" : loops[i].reason));
      continue;
    }
    for (const auto& l : loops[i].loops) {
      const auto& m = l.margins;
      const bool mil =
          m.closed_loop_stable && analysis::MeetsMilF9490D(analysis::ToDecibel(m.gain_margin), m.phase_margin);
      h += fmt::format(
          "<tr><th>{}</th><td>{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td><td "
          "class=\"{}\">{}</td></tr>",
          HtmlEscape(controllers[i]["label"]), HtmlEscape(l.name), Number(analysis::ToDecibel(m.gain_margin)),
          Number(m.phase_margin), Number(analysis::ToDecibel(m.sensitivity_peak)), mil ? "pass" : "fail",
          mil ? "met" : "NOT met");
    }
  }
  h += "</table></section>\n<section id=\"provenance\"><h2>Provenance</h2><table class=\"kv\"><tr><th>compare "
       "directory</th><td>" +
       HtmlEscape(dir) + "</td></tr><tr><th>report command line</th><td><code>" + HtmlEscape(o.command_line) +
       "</code></td></tr></table></section>\n";
  data = {{"format", "uavmpc report"},
          {"version", 1},
          {"kind", "compare"},
          {"requirements", req},
          {"all_met", r.all_met},
          {"figures", figures},
          {"sections", json::array({"summary", "requirements", "time-domain", "frequency-domain", "provenance"})}};
  std::string title = o.title;
  if (title.empty()) {
    title = "compare: ";
    for (std::size_t i = 0; i < controllers.size(); ++i)
      title += (i ? " vs " : "") + controllers[i]["label"].get<std::string>();
  }
  r.html = Page(title, "", h, data);
  r.data_json = data.dump();
  return r;
}

/// A sweep directory (sweep.json, summary.csv): every point against the requirements.
ReportResult SweepReport(const ReportOptions& o, const std::string& dir, const std::vector<Requirement>& requirements) {
  ReportResult r;
  json data;  // the page's data block
  const json sweep = json::parse(io::ReadTextFile((fs::path(dir) / "sweep.json").string()));
  const std::string csv = (fs::path(dir) / "summary.csv").string();
  std::ifstream in(csv);
  if (!in) throw IoError(csv + ": cannot read (run `uavmpc collect` on the sweep directory first?)");
  std::string line;
  std::getline(in, line);
  const auto header = ParseCsvRow(line);
  auto col = [&](const std::string& n) {
    return static_cast<std::size_t>(std::find(header.begin(), header.end(), n) - header.begin());
  };
  const std::size_t point_col = col("point"), status_col = col("status");
  if (point_col >= header.size() || status_col >= header.size()) throw IoError(csv + ": not a sweep summary");
  for (const auto& q : requirements) {
    if (IsMarginMetric(q.metric))
      throw UsageError("--require " + q.spec +
                       ": the margins are not in a sweep's summary.csv; report on a point's "
                       "scenario.yaml (or use `uavmpc tune`)");
    if (col(q.metric) >= header.size())
      throw UsageError(fmt::format("--require {}: no column '{}' in {}", q.spec, q.metric, csv));
  }
  json points = json::array();
  std::size_t ok = 0, passing = 0;
  std::string rows;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    const auto cells = ParseCsvRow(line);
    if (cells.size() < header.size()) continue;
    const bool run_ok = cells[status_col] == "ok";
    ok += run_ok;
    bool met = run_ok;
    std::string row = "<tr><th>" + HtmlEscape(cells[point_col]) + "</th>";
    for (std::size_t c = point_col + 1; c < status_col; ++c) row += "<td>" + HtmlEscape(cells[c]) + "</td>";
    row += "<td>" + HtmlEscape(cells[status_col]) + "</td>";
    json entry = {{"point", cells[point_col]}, {"status", cells[status_col]}, {"requirements", json::array()}};
    for (const auto& q : requirements) {
      const std::string& text = cells[col(q.metric)];
      double v = kNaN;
      if (run_ok && !text.empty() && text != "nan") v = std::stod(text);
      const bool m = q.Met(v);
      met = met && m;
      json e = {{"spec", q.spec}, {"metric", q.metric}, {"value", io::ReportNumber(v)}, {"met", m}};
      row += ResultCell(e);
      entry["requirements"].push_back(e);
    }
    entry["met"] = met;
    passing += met;
    points.push_back(entry);
    rows += fmt::format("<tr data-met=\"{}\"", met ? "1" : "0") + row.substr(3) + "</tr>";
  }
  r.all_met = !points.empty() && passing == points.size();
  std::string h = fmt::format(
      "<section id=\"summary\"><h2>Sweep</h2><table class=\"kv\"><tr><th>directory</th><td>{}</td></tr>"
      "<tr><th>scenario</th><td>{}</td></tr><tr><th>points</th><td>{} ({} ok)</td></tr>"
      "<tr><th>command line</th><td><code>{}</code></td></tr></table></section>\n",
      HtmlEscape(dir), HtmlEscape(sweep.value("scenario", "")), points.size(), ok,
      HtmlEscape(sweep.value("command_line", "")));
  h += "<section id=\"requirements\"><h2>Requirements</h2>";
  if (!requirements.empty()) {
    h += VerdictHtml(r.all_met) + fmt::format("<p>{} of {} points meet every requirement.</p>", passing, points.size());
  } else {
    h += "<p>No requirement was given: every point is listed with its status.</p>";
  }
  h += "<table id=\"points-table\"><tr><th>point</th>";
  for (std::size_t c = point_col + 1; c < status_col; ++c) h += "<th>" + HtmlEscape(header[c]) + "</th>";
  h += "<th>status</th>";
  for (const auto& q : requirements) h += "<th colspan=\"2\"><code>" + HtmlEscape(q.spec) + "</code></th>";
  h += "</tr>" + rows + "</table></section>\n";
  std::vector<std::string> figures;
  std::vector<std::string> ys;
  for (const auto& q : requirements)
    if (std::find(ys.begin(), ys.end(), q.metric) == ys.end()) ys.push_back(q.metric);
  h += "<section id=\"figures\"><h2>Figures</h2>";
  if (!ys.empty() && ok > 0 && status_col > point_col + 1) {
    TempDir tmp;
    const std::string out = tmp / "sweep.svg";
    PlotOptions po;
    for (const auto& w :
         RenderPlot(out, [&](const std::string& t) { return SweepPlotScript(csv, header[point_col + 1], ys, t, po); }))
      r.warnings.push_back("gnuplot: " + w);
    h += Figure("fig-sweep", InlineSvg(io::ReadTextFile(out), "sweep-"),
                "The required KPIs against the first grid key.");
    figures.push_back("fig-sweep");
  } else {
    h += "<p>Give <code>--require</code> to plot the required KPIs against the first grid key.</p>";
  }
  h += "</section>\n";
  data = {{"format", "uavmpc report"}, {"version", 1},
          {"kind", "sweep"},           {"points", points},
          {"all_met", r.all_met},      {"passing", passing},
          {"figures", figures},        {"sections", json::array({"summary", "requirements", "figures"})}};
  r.html = Page(o.title.empty() ? "sweep: " + fs::path(dir).filename().string() : o.title, "", h, data);
  r.data_json = data.dump();
  return r;
}

}  // namespace

ReportResult BuildDirectoryReport(const ReportOptions& o, const std::string& dir) {
  std::vector<Requirement> requirements;
  for (const auto& spec : o.requirements) requirements.push_back(ParseRequirement(spec));
  const fs::path d(dir);
  if (fs::exists(d / "compare.json")) return CompareReport(o, dir, requirements);
  if (fs::exists(d / "sweep.json")) return SweepReport(o, dir, requirements);
  if (fs::exists(d / "scenario.yaml")) {  // a run directory of compare or sweep: its scenario, rerun
    ReportOptions ro = o;
    ro.scenario_path = (d / "scenario.yaml").string();
    ReportResult r = BuildScenarioReport(ro);
    if (fs::exists(d / "summary.json")) {
      const json saved = json::parse(io::ReadTextFile((d / "summary.json").string()));
      const std::string hash = saved["scenario"].value("hash_fnv1a64", "");
      if (hash != r.scenario_hash)
        r.warnings.push_back(dir + ": the rerun's scenario hash " + r.scenario_hash +
                             " differs from the directory's summary.json (" + hash + ")");
    }
    return r;
  }
  throw UsageError(dir +
                   ": not a compare directory (compare.json), a sweep (sweep.json) or a run directory (scenario.yaml)");
}

}  // namespace uavmpc::batch
