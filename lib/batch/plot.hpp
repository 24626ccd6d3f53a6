#pragma once
/// Plots with gnuplot (`uavmpc plot`): the library writes a gnuplot script and runs `gnuplot`
/// (found on PATH) on it; gnuplot writes OUTPUT.tmp-<pid>, which is renamed to OUTPUT when gnuplot
/// succeeded and the file is not empty.
///
/// Formats from the output's extension: `.png` (terminal pngcairo if this gnuplot has it,
/// otherwise png; chosen inside the script from GPVAL_TERMINALS) and `.svg` (terminal svg). Text is
/// `noenhanced`, so signal names like `y_p` appear literally (and as series titles in the SVG).
///
/// Trace plot (paper Fig. 4): one panel per output (y solid, reference r dashed) and one per input
/// (u), time on the x axis of every panel. Style `stairs` (Fig. 4.a, default): inputs as stairs
/// (gnuplot `steps`: u(k) held over [t_k, t_{k+1}), the zero-order hold); style `lines` (Fig. 4.b,
/// the conventional plot): inputs as straight lines between samples. Several traces overlay in the
/// same panels, one colour per trace, titled by their label; a trace's reference is drawn only if
/// it differs from the first trace's.
///
/// Sweep plot: KPI (y, one or more) versus a column of summary.csv (x, usually a grid key), one
/// panel per KPI (its unit on the axis where the KPI's name gives it: *_time s, *_percent %), one
/// series per combination of the other grid keys that take more than one value (labelled by the
/// keys' last components), in a colour and dash cycle that stays distinct for 50 series; failed
/// points and undefined KPIs are left out, and a series with no point at all is not drawn. A
/// non-numeric x (e.g. list values) is plotted at positions 0, 1, … labelled with the values. The
/// x axis is logarithmic when the values are positive, span a factor ≥ 20 and are more evenly spaced
/// in log than in linear (a log-spaced move-weight grid); PlotOptions::log_x overrides.
///
/// Trace plots read the sidecar TRACE.meta.json (io/trace_meta.hpp) when it is there: axis labels
/// with units ("p [deg/s]"), the scenario's name and description as the title, and the limits as
/// dotted red lines; input axes always include 0 and the limits. The legend sits below each panel, under its time axis.
///
/// Top view of a mission (issue 11; docs/batch.md, "Top view"): north up, east to the right, equal
/// scales (the ranges are widened so that a metre spans as many pixels north as east); the path
/// (thin dark line, waypoints numbered), keep-out regions (filled light red, the margin ring dashed,
/// the name beside it), intruder tracks with time marks and their keep-out disc at the aircraft's
/// closest approach, the MPC's predicted paths (thin dashed), the flown track of each trace with its
/// start, and the legend inside the corner that hides the fewest drawn points. The geometry comes
/// from the sidecar (io::MissionGeometry) of the first trace.
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "io/analyze.hpp"
#include "io/geometry.hpp"

namespace uavmpc::batch {

/// gnuplot is not installed (the app reports it with its own exit code).
class ToolMissing : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// gnuplot ran and failed (a bug in the generated script, or a broken gnuplot).
class PlotFailed : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class PlotFormat { kPng, kSvg };
/// From the extension; throws UsageError for anything but .png and .svg.
PlotFormat PlotFormatOf(const std::string& path);

enum class InputStyle { kStairs, kLines };

/// Sweep plots: a logarithmic x axis when the x values are log-spaced (auto), always, or never.
enum class LogAxis { kAuto, kOn, kOff };

struct PlotOptions {
  std::string title;
  InputStyle style = InputStyle::kStairs;
  LogAxis log_x = LogAxis::kAuto;
  int width = 0, height = 0;  ///< pixels; 0: 900 × (250 per panel, at least 500)
};

struct TraceInput {
  std::string path;
  std::string label;  ///< empty: the file name without .csv, or the directory name for trace.csv
};

/// The script for traces (read to find their columns: t first, then r_*, y_*, u_*). Throws
/// IoError for an unreadable trace, UsageError for a trace without a `t` column or signals.
std::string TracePlotScript(const std::vector<TraceInput>& traces, const std::string& output, const PlotOptions& o);

/// The script for a sweep's summary.csv. Throws UsageError naming an unknown column (with a
/// did-you-mean) or a sweep without ok points.
std::string SweepPlotScript(const std::string& summary_csv, const std::string& x, const std::vector<std::string>& ys,
                            const std::string& output, const PlotOptions& o);

struct TopViewOptions {
  std::string title;          ///< empty: the first trace's label (all labels joined by " vs " for several)
  int width = 0, height = 0;  ///< pixels; 0: 900 wide, the height from the mission's aspect (450 … 1200)
  double time_marks = 0.0;    ///< [s] between the time marks on intruder tracks; 0: 1, 2 or 5 × 10^k s, ≤ 8 marks
};

/// The script for the top view of traces (each with t, north and east columns) over the mission
/// geometry. Throws UsageError for a trace without those columns, IoError for an unreadable trace.
std::string TopViewScript(const std::vector<TraceInput>& traces, const io::MissionGeometry& geometry,
                          const std::string& output, const TopViewOptions& o);

/// The frequency-domain figure of a scenario's sampled, unconstrained loop (`uavmpc plot --bode`;
/// io::ComputeLoopFigures): four panels, one colour per broken loop (at each plant input and, for an
/// output-feedback controller, each plant output it reads):
///   Bode magnitude 20 log10|L| [dB] with the 0 dB line and each gain margin drawn as a segment
///   from the curve to 0 dB at the phase crossing, labelled "GM 10.7 dB";
///   Bode phase ∠L [deg] (unwrapped) with the −180° lines and each phase margin as a segment from
///   −180° to the curve at the gain crossing, "PM 69.9°";
///   Nichols (phase, magnitude) with the critical points (−180° + k·360°, 0 dB);
///   |S| (solid) and |T| (dashed) [dB] with their peaks M_s, M_t marked.
/// Frequencies in rad/s on log axes up to the Nyquist frequency π/Δt. Throws UsageError when the
/// controller has no linear model (the reason given).
std::string BodePlotScript(const io::LoopFigures& figures, const std::string& output, const PlotOptions& o);

/// Runs gnuplot on script_for(tmp), where tmp is the temporary output it must write; renames tmp
/// to output. Returns gnuplot's warnings (stderr lines). Throws ToolMissing, PlotFailed, IoError.
std::vector<std::string> RenderPlot(const std::string& output,
                                    const std::function<std::string(const std::string& tmp_output)>& script_for);

/// A string literal for gnuplot (single quotes, a quote doubled).
std::string GnuplotQuote(const std::string& s);

/// The full path of `name` on PATH, or "" if it is not there.
std::string FindOnPath(const std::string& name);

}  // namespace uavmpc::batch
