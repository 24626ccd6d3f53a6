#pragma once
/// `uavmpc report SCENARIO.yaml` (issue 14, item 6): one self-contained HTML file to sign a design
/// off — no network access needed (figures are inline SVG, styles inline, no script but the data
/// block), printable to PDF (print styles: one section per page break, no interactive element).
///
/// Sections, in order (each an <section id="…">):
///   summary        scenario name, description, file, controller type, run status, duration, Δt,
///                  QP statistics, controller step time;
///   requirements   each --require (METRIC<=V / METRIC>=V, the syntax and metric names of
///                  `uavmpc tune`: summary KPIs and margins.*) with its value and pass/fail; a
///                  metric that is not defined (NaN) fails, as in tune; the overall verdict;
///   design         the controller's design report (io::DesignReport: gains, horizons, poles,
///                  constraints) as tables;
///   time-domain    the trace figure (batch::TracePlotScript: units, limits, references) and the
///                  indices per output (whole run and per manoeuvre, "not defined" with its reason,
///                  never NaN) and per input (saturation, effort);
///   frequency-domain  the Bode/Nichols/|S|,|T| figure (batch::BodePlotScript) and the margins
///                  table with MIL-F-9490D's 6 dB / 45° check (when the controller has a linear model);
///   flying-qualities  MIL-F-8785C levels, open and closed loop (when the scenario declares them);
///   provenance     tool version, git revision, scenario hash, seed, command line.
/// Every figure is a <figure class="uavmpc-figure" id="fig-…"> holding one <svg>. The data block
/// <script type="application/json" id="uavmpc-report-data"> repeats what the tables show
/// (requirements with value, bound and met; figure ids; the verdict) for programs and tests.
///
/// Figures need gnuplot (ToolMissing otherwise). Throws ScenarioError, NumericalError, IoError,
/// UsageError (a malformed --require).
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace uavmpc::batch {

struct ReportOptions {
  std::string scenario_path;
  std::vector<std::string> overrides;     ///< --set
  std::vector<std::string> requirements;  ///< --require specs
  std::string command_line;
  std::string title;  ///< empty: "<scenario name>: design report"
};

struct ReportResult {
  std::string html;
  nlohmann::json data;  ///< the data block's content
  bool all_met = true;  ///< every requirement met (true without requirements)
  std::vector<std::string> warnings;
};

ReportResult BuildScenarioReport(const ReportOptions& options);

/// Text for HTML: & < > " ' escaped.
std::string HtmlEscape(const std::string& text);

}  // namespace uavmpc::batch
