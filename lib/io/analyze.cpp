// The `uavmpc analyze` report (io/analyze.hpp); moved verbatim from apps/uavmpc/cmd_analyze.cpp.
#include "io/analyze.hpp"

#include "core/constants.hpp"
#include "io/src/report_json.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "analysis/estimated_loop.hpp"
#include "analysis/flying_qualities.hpp"
#include "analysis/linear_loop.hpp"
#include "analysis/time_domain.hpp"
#include "io/summary.hpp"
#include "scenario/build.hpp"
#include "uavmpc_version.hpp"

namespace uavmpc::io {

using nlohmann::json;

json MatrixRows(const Matrix& m) {
  json rows = json::array();
  for (Index r = 0; r < m.rows(); ++r) {
    json row = json::array();
    for (Index c = 0; c < m.cols(); ++c) row.push_back(m(r, c));
    rows.push_back(row);
  }
  return rows;
}

json ReportNumber(double v) {
  if (std::isinf(v)) return v > 0 ? json("inf") : json("-inf");
  return std::isfinite(v) ? json(v) : json(nullptr);
}

double ReportValue(const json& j) {
  if (j.is_number()) return j.get<double>();
  if (j.is_boolean()) return j.get<bool>() ? 1.0 : 0.0;
  if (j.is_string()) {
    const auto s = j.get<std::string>();
    if (s == "inf") return HUGE_VAL;
    if (s == "-inf") return -HUGE_VAL;
  }
  return std::nan("");
}

namespace {

json Num(double v) { return FiniteOrNull(v); }
json ModeJson(const analysis::Mode& m) {
  json j;
  j["z_real"] = m.z.real();
  j["z_imag"] = m.z.imag();
  j["magnitude"] = m.magnitude;
  j["at_origin"] = m.at_origin;
  j["stable"] = m.stable;
  j["s_real"] = ReportNumber(m.s.real());
  j["s_imag"] = Num(m.at_origin ? 0.0 : m.s.imag());
  j["damping"] = Num(m.damping);
  j["natural_frequency"] = ReportNumber(m.natural_frequency);
  j["time_constant"] = ReportNumber(m.time_constant);
  j[m.stable ? "time_to_half" : "time_to_double"] = ReportNumber(m.time_to_half_or_double);
  return j;
}

}  // namespace

json AnalyzeScenarioJson(const scenario::Scenario& s, const std::string& command_line, bool loop_matrices,
                         std::vector<std::string>* warnings) {
  json report;
  report["scenario"] = {{"name", s.name}, {"file", s.source}};
  report["provenance"] = {{"tool", "uavmpc"},
                          {"version", UAVMPC_VERSION},
                          {"git_revision", UAVMPC_GIT_REVISION},
                          {"command_line", command_line}};
  auto setup = scenario::BuildRun(s);
  *warnings = setup.warnings;
  // A flight-path mission flies its kinematic plant (as io::RunScenario), else the linear one.
  const auto result = setup.flight.plant
                          ? sim::Simulate(setup.flight, *setup.controller, setup.references, setup.disturbances,
                                          setup.measured, setup.names, setup.settings)
                          : sim::Simulate(setup.plant, *setup.controller, setup.references, setup.disturbances,
                                          setup.measured, setup.names, setup.settings);
  report["time_domain"] = TimeDomainSummary(s, result);

  // The plant from u to y: the model's states and the control inputs only.
  const auto path = analysis::ControlPathOf(setup.plant);
  const models::ContinuousLti& plant = path.plant;
  const std::vector<double>& delays = path.input_delays;
  const Index nu = setup.plant.num_commands();
  const double dt = s.simulation.sample_time;

  json open_loop = json::array();
  {
    const auto eig = analysis::SortedEigenvalues(plant.A());
    for (Index i = 0; i < eig.size(); ++i) open_loop.push_back(ModeJson(analysis::ModeOfContinuousPole(eig(i))));
  }
  report["open_loop_plant_modes"] = open_loop;

  json linear;
  auto lin = setup.controller->Linearize();
  // A full-state controller on the Kalman estimate: the loop includes the (steady-state) filter.
  if (lin && lin->feeds_back_state && setup.settings.estimator)
    lin = analysis::ComposeWithEstimator(*lin, *setup.settings.estimator, static_cast<Index>(s.plant.outputs.size()));
  std::optional<analysis::SampledPlant> sampled;
  if (!lin) {
    linear["available"] = false;
    linear["reason"] = "controller type '" + std::string(scenario::ControllerType(s.controller)) +
                       "' provides no equivalent linear model";
  } else {
    sampled = analysis::SamplePlant(plant, delays, dt, path.input_sources);
    const Matrix Acl = analysis::ClosedLoopMatrix(*sampled, *lin);
    linear["available"] = true;
    linear["sample_time"] = dt;
    linear["plant_discretisation"] =
        "ZOH at the sample time; whole-sample input dead times as z^-d states, fractional parts by the modified ZOH "
        "(Franklin, Powell & Workman, Digital Control of Dynamic Systems, 3rd ed., 4.3.4)";
    json dl = json::array();
    // One entry per control channel: an input that fans out (several dead times in its column of a
    // transfer matrix) has one per dead time.
    for (std::size_t c = 0; c < sampled->whole_sample_delays.size(); ++c)
      dl.push_back(
          {{"input",
            s.plant.inputs[static_cast<std::size_t>(sim::CommandOf(path.input_sources, static_cast<Index>(c)))].name},
           {"dead_time_s", c < path.input_delays.size() ? path.input_delays[c] : 0.0},
           {"whole_samples", sampled->whole_sample_delays[c]},
           {"fractional_s", sampled->fractional_delays[c]}});
    linear["input_delays"] = dl;
    linear["states"] = {{"plant", sampled->Phi.rows()}, {"controller", lin->A.rows()}, {"closed_loop", Acl.rows()}};
    linear["note"] = "the loop with every constraint inactive (the controller's unconstrained law), r constant";
    json loops = json::array();
    for (Index i = 0; i < nu; ++i) {
      const auto L = analysis::BreakLoopAtInput(*sampled, *lin, i);
      const auto m = analysis::ComputeMargins(L, Acl);
      json lj;
      lj["input"] = s.plant.inputs[static_cast<std::size_t>(i)].name;
      lj["closed_loop_stable"] = m.closed_loop_stable;
      lj["gain_margin"] = ReportNumber(m.gain_margin);
      lj["gain_margin_db"] = ReportNumber(analysis::ToDecibel(m.gain_margin));
      lj["gain_margin_frequency"] = Num(m.gain_margin_frequency);
      lj["phase_margin_deg"] = ReportNumber(m.phase_margin);
      lj["phase_margin_frequency"] = Num(m.phase_margin_frequency);
      lj["delay_margin_s"] = ReportNumber(m.delay_margin);
      lj["delay_margin_samples"] = ReportNumber(m.delay_margin_samples);
      lj["sensitivity_peak"] = Num(m.sensitivity_peak);
      lj["sensitivity_peak_db"] = Num(analysis::ToDecibel(m.sensitivity_peak));
      lj["sensitivity_peak_frequency"] = Num(m.sensitivity_peak_frequency);
      lj["complementary_sensitivity_peak"] = Num(m.complementary_peak);
      lj["complementary_sensitivity_peak_frequency"] = Num(m.complementary_peak_frequency);
      lj["disk_margin"] = {{"alpha", Num(m.disk_alpha)},
                           {"gain_low", Num(m.disk_gain_low)},
                           {"gain_high", ReportNumber(m.disk_gain_high)},
                           {"gain_low_db", ReportNumber(analysis::ToDecibel(m.disk_gain_low))},
                           {"gain_high_db", ReportNumber(analysis::ToDecibel(m.disk_gain_high))},
                           {"phase_deg", Num(m.disk_phase)},
                           {"frequency", Num(m.disk_frequency)},
                           {"skew", 0}};
      json gc = json::array(), pc = json::array();
      for (const auto& c : m.gain_crossings) gc.push_back({{"frequency", c.frequency}, {"phase_margin_deg", c.margin}});
      for (const auto& c : m.phase_crossings)
        pc.push_back(
            {{"frequency", c.frequency}, {"gain_margin", c.margin}, {"gain_margin_db", analysis::ToDecibel(c.margin)}});
      lj["gain_crossings"] = gc;
      lj["phase_crossings"] = pc;
      if (loop_matrices)  // L_i(z) = C (zI − A)⁻¹ B + D, for an independent check (MATLAB, Octave)
        lj["loop_state_space"] = {{"A", MatrixRows(L.A)},           {"B", MatrixRows(L.B)},
                                  {"C", MatrixRows(L.C)},           {"D", L.D},
                                  {"sample_time", L.sample_period}, {"closed_loop_A", MatrixRows(Acl)}};
      const double gm_db = analysis::ToDecibel(m.gain_margin);
      lj["mil_f_9490d"] = {{"required_gain_margin_db", 6.0},
                           {"required_phase_margin_deg", 45.0},
                           {"met", m.closed_loop_stable && analysis::MeetsMilF9490D(gm_db, m.phase_margin)}};
      loops.push_back(lj);
    }
    linear["loops"] = loops;
    json poles = json::array();
    int at_origin = 0;
    const auto eig = analysis::SortedEigenvalues(Acl);
    double rho = 0.0;
    for (Index k = 0; k < eig.size(); ++k) {
      const auto mode = analysis::ModeOfDiscretePole(eig(k), dt);
      rho = std::max(rho, mode.magnitude);
      if (mode.at_origin) ++at_origin;
      poles.push_back(ModeJson(mode));
    }
    linear["closed_loop_poles"] = poles;
    linear["closed_loop_poles_at_origin"] = at_origin;
    linear["spectral_radius"] = rho;
    linear["closed_loop_stable"] = rho < 1.0;
  }
  report["linear"] = linear;

  if (s.analysis.flying_qualities) {
    const analysis::FlightPhase phase = s.analysis.category == "A"   ? analysis::FlightPhase::kA
                                        : s.analysis.category == "C" ? analysis::FlightPhase::kC
                                                                     : analysis::FlightPhase::kB;
    analysis::LateralStates roles;
    auto index_of = [&](const std::string& role) {
      const auto& name = s.analysis.lateral_states.at(role);
      for (std::size_t i = 0; i < s.plant.states.size(); ++i)
        if (s.plant.states[i].name == name) return static_cast<Index>(i);
      return Index{-1};
    };
    roles.v = index_of("v");
    roles.p = index_of("p");
    roles.r = index_of("r");
    roles.phi = index_of("phi");
    // Time to bank from the simulated run: φ from the dense record, in degrees.
    const auto& phi_unit = s.plant.states[static_cast<std::size_t>(roles.phi)].unit;
    Vector phi = result.dense.x.col(roles.phi);
    if (phi_unit == "rad") phi *= 180.0 / kPi;
    const double angle = analysis::TimeToBankAngle(phase);
    // Graded only if the run commands a bank change of at least that angle (MIL-F-8785C: the time
    // to achieve it after a step of roll control); otherwise "not graded", with the reason.
    const double bank_span = phi.size() ? (phi.array() - phi(0)).abs().maxCoeff() : 0.0;
    const bool bank_reached = bank_span >= angle;
    const double ttb =
        bank_reached ? analysis::TimeToChange(result.dense.t, phi, angle) : std::numeric_limits<double>::quiet_NaN();
    const std::optional<double> ttb_opt = bank_reached ? std::optional<double>(ttb) : std::nullopt;
    const int ttb_level = bank_reached ? analysis::GradeTimeToBank(phase, ttb) : 0;
    auto fq_json = [&](const analysis::FlyingQualities& f, bool with_bank) {
      const auto& md = f.modes;
      json j;
      j["dutch_roll"] = {{"found", md.dutch_roll_found},
                         {"damping", Num(md.dutch_roll_zeta)},
                         {"natural_frequency", Num(md.dutch_roll_wn)},
                         {"zeta_wn", Num(md.dutch_roll_zeta_wn)},
                         {"level", f.dutch_roll},
                         {"grade", analysis::LevelName(f.dutch_roll)}};
      j["roll_mode"] = {{"found", md.roll_found},
                        {"time_constant", Num(md.roll_time_constant)},
                        {"level", f.roll_mode},
                        {"grade", analysis::LevelName(f.roll_mode)}};
      j["spiral"] = {{"found", md.spiral_found},
                     {"root", Num(md.spiral_s.real())},
                     {"time_to_double", ReportNumber(md.spiral_time_to_double)},
                     {"level", f.spiral},
                     {"grade", analysis::LevelName(f.spiral)}};
      if (with_bank)
        j["time_to_bank"] = {{"angle_deg", angle},
                             {"time", Num(f.time_to_bank_s)},
                             {"level", f.time_to_bank},
                             {"grade", analysis::LevelName(f.time_to_bank)},
                             {"from", "the scenario's simulated run, bank-angle state on the dense record"}};
      return j;
    };
    json fq;
    fq["standard"] = "MIL-F-8785C, Class I";
    fq["category"] = s.analysis.category;
    fq["caveat"] =
        "the dimensional limits (wn floors, roll time constant, spiral time to double, time to bank) come from "
        "full-size aircraft and do not Froude-scale to small UAVs";
    fq["open_loop"] = fq_json(analysis::GradeFlyingQualities(
                                  phase, analysis::IdentifyLateralModes(plant.A(), true, 0.0, roles), std::nullopt),
                              false);
    if (lin && sampled) {
      const Matrix Acl = analysis::ClosedLoopMatrix(*sampled, *lin);
      fq["closed_loop"] = fq_json(
          analysis::GradeFlyingQualities(phase, analysis::IdentifyLateralModes(Acl, false, dt, roles), ttb_opt), true);
    } else {
      fq["closed_loop"] = nullptr;
    }
    fq["time_to_bank"] = {{"angle_deg", angle},
                          {"time", Num(ttb)},
                          {"level", ttb_level},
                          {"grade", bank_reached ? analysis::LevelName(ttb_level)
                                                 : fmt::format("not graded: the run's largest bank change is {:.3g}°, "
                                                               "below {:.0f}°",
                                                               bank_span, angle)},
                          {"largest_bank_change_deg", bank_span}};
    report["flying_qualities"] = fq;
  }
  return report;
}

LoopFigures ComputeLoopFigures(const scenario::Scenario& s, int points_per_decade, double lowest_fraction) {
  LoopFigures f;
  f.scenario = s.name;
  f.description = s.description;
  f.sample_time = s.simulation.sample_time;
  auto setup = scenario::BuildRun(s);
  auto lin = setup.controller->Linearize();
  if (lin && lin->feeds_back_state && setup.settings.estimator)  // as in AnalyzeScenarioJson
    lin = analysis::ComposeWithEstimator(*lin, *setup.settings.estimator, static_cast<Index>(s.plant.outputs.size()));
  if (!lin) {
    f.reason = "controller type '" + std::string(scenario::ControllerType(s.controller)) +
               "' provides no equivalent linear model";
    return f;
  }
  f.available = true;
  const auto path = analysis::ControlPathOf(setup.plant);
  const auto sampled = analysis::SamplePlant(path.plant, path.input_delays, f.sample_time, path.input_sources);
  const Matrix Acl = analysis::ClosedLoopMatrix(sampled, *lin);
  auto add = [&](const char* at, const std::string& signal, analysis::SisoDiscrete L) {
    LoopFigure x;
    x.at = at;
    x.signal = signal;
    x.name = std::string(at) + " " + signal;
    x.margins = analysis::ComputeMargins(L, Acl);
    const auto& m = x.margins;
    std::vector<double> extra{m.gain_margin_frequency, m.phase_margin_frequency, m.sensitivity_peak_frequency,
                              m.complementary_peak_frequency};
    for (const auto& c : m.gain_crossings) extra.push_back(c.frequency);
    for (const auto& c : m.phase_crossings) extra.push_back(c.frequency);
    x.response = analysis::ComputeLoopResponse(
        L, analysis::LoopFrequencyGrid(f.sample_time, points_per_decade, lowest_fraction, extra));
    x.loop = std::move(L);
    f.loops.push_back(std::move(x));
  };
  for (Index i = 0; i < setup.plant.num_commands(); ++i)
    add("input", s.plant.inputs[static_cast<std::size_t>(i)].name, analysis::BreakLoopAtInput(sampled, *lin, i));
  // For a SISO plant the loop at the output is the loop at the input (L_o = L_i): drawn once.
  const bool siso = setup.plant.num_commands() == 1 && s.plant.outputs.size() == 1;
  if (!lin->feeds_back_state && !siso)
    for (Index j = 0; j < static_cast<Index>(s.plant.outputs.size()); ++j)
      if (!lin->Dy.col(j).isZero(0.0) || !lin->By.col(j).isZero(0.0))  // an output the controller reads
        add("output", s.plant.outputs[static_cast<std::size_t>(j)].name, analysis::BreakLoopAtOutput(sampled, *lin, j));
  return f;
}

std::string AnalyzeScenario(const scenario::Scenario& s, const std::string& command_line, bool loop_matrices,
                            std::vector<std::string>* warnings) {
  return AnalyzeScenarioJson(s, command_line, loop_matrices, warnings).dump();
}

}  // namespace uavmpc::io
