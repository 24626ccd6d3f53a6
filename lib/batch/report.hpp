#pragma once
/// `uavmpc report SCENARIO.yaml|DIR` (issue 14, item 6): one self-contained HTML file to sign a design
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
  std::string data_json;      ///< the data block's content (compact JSON)
  std::string scenario_hash;  ///< a scenario report: the scenario's FNV-1a 64 hash (as in its summary.json)
  bool all_met = true;        ///< every requirement met (true without requirements)
  std::vector<std::string> warnings;
};

ReportResult BuildScenarioReport(const ReportOptions& options);

/// The report of a directory: a compare directory (compare.json: the controllers' requirements
/// side by side, the overlay, the headline KPIs, every loop's margins), a sweep (sweep.json and
/// summary.csv: every point against the requirements, the required KPIs plotted against the first
/// grid key; margins.* are refused: they are not in summary.csv), or a run directory of either
/// (scenario.yaml: its scenario report, rerun, with a warning if the scenario hash differs from its
/// summary.json). options.scenario_path is ignored. Throws UsageError for any other directory.
ReportResult BuildDirectoryReport(const ReportOptions& options, const std::string& dir);

/// Text for HTML: & < > " ' escaped.
std::string HtmlEscape(const std::string& text);

}  // namespace uavmpc::batch
