#include "uavmpc/stepper.hpp"

#include <fmt/format.h>

#include <cmath>
#include <utility>

#include "core/error.hpp"
#include "io/design_report.hpp"
#include "scenario/build.hpp"
#include "scenario/loader.hpp"
#include "sim/control_path.hpp"
#include "sim/simulator.hpp"
#include "uavmpc_version.hpp"

namespace uavmpc {
namespace {

/// Runs f, turning the library's exceptions into uavmpc::Error.
template <typename F>
auto Translate(F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const Error&) {
    throw;
  } catch (const scenario::ScenarioError& e) {
    throw Error(Error::Kind::kScenario, e.what(), e.location(), e.path());
  } catch (const InvalidArgument& e) {
    throw Error(Error::Kind::kInvalidArgument, e.what());
  } catch (const NumericalError& e) {
    throw Error(Error::Kind::kNumerical, e.what());
  }
}

/// The first entry of v that is not finite, named, or nothing.
void DemandFinite(const Eigen::Ref<const Eigen::MatrixXd>& v, const char* what, const std::vector<std::string>& names) {
  for (Index j = 0; j < v.cols(); ++j)
    for (Index i = 0; i < v.rows(); ++i)
      if (!std::isfinite(v(i, j))) {
        const std::string who = static_cast<std::size_t>(i) < names.size() ? names[static_cast<std::size_t>(i)]
                                                                           : fmt::format("entry {}", i + 1);
        throw Error(Error::Kind::kInvalidArgument,
                    fmt::format("Stepper::Step: the {} is not finite: {}{} is {}", what, who,
                                v.cols() > 1 ? fmt::format(" (column {})", j) : std::string(), v(i, j)));
      }
}

void DemandSize(Index got, Index want, const char* what) {
  if (got != want)
    throw Error(Error::Kind::kInvalidArgument,
                fmt::format("Stepper::Step: the {} has {} entries, the scenario's loop needs {}", what, got, want));
}

}  // namespace

Error::Error(Kind kind, const std::string& what, std::string location, std::string key)
    : std::runtime_error(what), kind_(kind), location_(std::move(location)), key_(std::move(key)) {}

const char* ToString(StepStatus status) { return control::ToString(static_cast<control::StepStatus>(status)); }

std::string Version() { return fmt::format("{} ({})", UAVMPC_VERSION, UAVMPC_GIT_REVISION); }

struct Stepper::Impl {
  explicit Impl(scenario::Scenario scenario) : s(std::move(scenario)) {
    if (s.flight_mission.enabled)
      throw Error(Error::Kind::kScenario,
                  s.source +
                      ": mission: the stepping API steps one controller on the caller's measurements; a "
                      "flight-path mission's guidance layer runs inside `uavmpc run` only (docs/api.md)",
                  s.source, "mission");
    for (const auto& x : s.plant.states) states.push_back(x.name);
    Build();
  }

  /// The design-time work (scenario::BuildRun) and a fresh per-sample path.
  void Build() {
    path.reset();
    setup = scenario::BuildRun(s);
    measured.clear();
    for (int i : setup.measured) measured.push_back(setup.names.disturbances[static_cast<std::size_t>(i)]);
    control::Controller& c = *setup.controller;
    path = std::make_unique<sim::ControlPath>(c, setup.settings.estimator.get(), setup.settings.faults,
                                              setup.plant.initial_input);
    preview.resize(c.num_outputs(), c.preview_length() + 1);
    padded.resize(c.num_outputs(), c.preview_length() + 1);
    k = 0;
    report = StepReport{};
    failed = false;
  }

  double time(long i) const { return sim::SampleTime(i, s.simulation.sample_time); }

  scenario::Scenario s;
  scenario::RunSetup setup;
  std::unique_ptr<sim::ControlPath> path;
  std::vector<std::string> states, measured;
  Eigen::MatrixXd preview;  ///< ReferencePreview's storage
  Eigen::MatrixXd padded;   ///< a short preview padded with its last column
  long k = 0;
  StepReport report;
  bool failed = false;  ///< a step failed numerically: Reset first
};

Stepper::Stepper(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Stepper::~Stepper() = default;
Stepper::Stepper(Stepper&&) noexcept = default;
Stepper& Stepper::operator=(Stepper&&) noexcept = default;

Stepper Stepper::FromFile(const std::string& path, const std::vector<std::string>& overrides) {
  return Translate([&] { return Stepper(std::make_unique<Impl>(scenario::LoadScenarioFile(path, overrides))); });
}

Stepper Stepper::FromYaml(const std::string& yaml, const std::string& source_name,
                          const std::vector<std::string>& overrides) {
  return Translate(
      [&] { return Stepper(std::make_unique<Impl>(scenario::LoadScenarioText(yaml, source_name, overrides))); });
}

const std::string& Stepper::name() const { return impl_->s.name; }
double Stepper::sample_period() const { return impl_->s.simulation.sample_time; }
double Stepper::duration() const { return impl_->s.simulation.duration; }
long Stepper::num_samples() const {
  return static_cast<long>(sim::NumSamples(impl_->s.simulation.duration, impl_->s.simulation.sample_time));
}
int Stepper::num_inputs() const { return static_cast<int>(impl_->setup.controller->num_inputs()); }
int Stepper::num_outputs() const { return static_cast<int>(impl_->setup.controller->num_outputs()); }
int Stepper::num_states() const { return static_cast<int>(impl_->states.size()); }
int Stepper::num_measured_disturbances() const { return static_cast<int>(impl_->measured.size()); }
int Stepper::preview_length() const { return impl_->setup.controller->preview_length(); }
const std::vector<std::string>& Stepper::input_names() const { return impl_->setup.names.inputs; }
const std::vector<std::string>& Stepper::output_names() const { return impl_->setup.names.outputs; }
const std::vector<std::string>& Stepper::state_names() const { return impl_->states; }
const std::vector<std::string>& Stepper::measured_disturbance_names() const { return impl_->measured; }
bool Stepper::has_estimator() const { return impl_->setup.settings.estimator != nullptr; }
bool Stepper::needs_plant_state() const { return impl_->setup.controller->wants_plant_state() && !has_estimator(); }

const Eigen::VectorXd& Stepper::Step(const Eigen::Ref<const Eigen::VectorXd>& measurement,
                                     const Eigen::Ref<const Eigen::MatrixXd>& reference_preview,
                                     const Eigen::Ref<const Eigen::VectorXd>& measured_disturbance,
                                     const Eigen::Ref<const Eigen::VectorXd>& plant_state) {
  Impl& m = *impl_;
  if (m.failed)
    throw Error(Error::Kind::kInvalidArgument,
                "Stepper::Step: the last step failed numerically; call Reset() before stepping again");
  const auto& names = m.setup.names;
  DemandSize(measurement.size(), num_outputs(), "measurement y(t_k)");
  DemandFinite(measurement, "measurement y(t_k)", names.outputs);
  if (reference_preview.rows() != num_outputs() || reference_preview.cols() < 1)
    throw Error(Error::Kind::kInvalidArgument,
                fmt::format("Stepper::Step: the reference preview is {} x {}; it needs {} rows (one per output) and "
                            "1 to {} columns (r(t_k) ... r(t_k + P dt), P = {}; a shorter preview is held at its last "
                            "column)",
                            reference_preview.rows(), reference_preview.cols(), num_outputs(), preview_length() + 1,
                            preview_length()));
  DemandFinite(reference_preview, "reference preview", names.outputs);
  DemandSize(measured_disturbance.size(), num_measured_disturbances(), "measured disturbance d_m(t_k)");
  DemandFinite(measured_disturbance, "measured disturbance d_m(t_k)", m.measured);
  if (needs_plant_state()) {
    DemandSize(plant_state.size(), num_states(), "plant state x(t_k) (a full-state controller without an estimator)");
    DemandFinite(plant_state, "plant state x(t_k)", m.states);
  } else if (plant_state.size() != 0) {
    DemandSize(plant_state.size(), num_states(), "plant state x(t_k)");
  }
  const Index width = preview_length() + 1;
  const bool whole = reference_preview.cols() >= width;
  if (!whole) {  // the MPC Toolbox's convention: a short preview is held at its last value
    m.padded.leftCols(reference_preview.cols()) = reference_preview;
    for (Index j = reference_preview.cols(); j < width; ++j) m.padded.col(j) = reference_preview.rightCols(1);
  }
  return Translate([&]() -> const Eigen::VectorXd& {
    sim::ControlPath& path = *m.path;
    const double t = m.time(m.k);
    path.Reconfigure(t);
    if (!path.Estimate(measurement, plant_state)) {
      m.failed = true;
      throw Error(Error::Kind::kNumerical, fmt::format("Stepper::Step: the estimate is not finite at t = {} s", t));
    }
    const Eigen::VectorXd& u = whole ? path.Control(reference_preview.leftCols(width), measured_disturbance)
                                     : path.Control(m.padded, measured_disturbance);
    if (!u.allFinite()) {
      m.failed = true;
      throw Error(Error::Kind::kNumerical,
                  fmt::format("Stepper::Step: the controller's input is not finite at t = {} s", t));
    }
    path.Accept();
    const control::StepInfo& info = path.last_step();
    m.report = StepReport{m.k,
                          t,
                          static_cast<StepStatus>(static_cast<int>(info.status)),
                          info.iterations,
                          info.active,
                          info.slack,
                          info.fallback,
                          path.step_us()};
    ++m.k;
    return u;
  });
}

const StepReport& Stepper::last_step() const { return impl_->report; }
long Stepper::next_index() const { return impl_->k; }

const Eigen::MatrixXd& Stepper::ReferencePreview() {
  Impl& m = *impl_;
  for (Index j = 0; j < m.preview.cols(); ++j)
    for (Index o = 0; o < m.preview.rows(); ++o)
      m.preview(o, j) = m.setup.references[static_cast<std::size_t>(o)].Evaluate(m.time(m.k + j));
  return m.preview;
}

Eigen::VectorXd Stepper::DisturbanceInputs(double t) const {
  const auto& d = impl_->setup.disturbances;
  Eigen::VectorXd v(static_cast<Index>(d.size()));
  for (std::size_t j = 0; j < d.size(); ++j) v(static_cast<Index>(j)) = d[j].Evaluate(t);
  return v;
}

Eigen::VectorXd Stepper::MeasuredDisturbances(double t) const {
  const auto& setup = impl_->setup;
  Eigen::VectorXd v(static_cast<Index>(setup.measured.size()));
  for (std::size_t i = 0; i < setup.measured.size(); ++i)
    v(static_cast<Index>(i)) = setup.disturbances[static_cast<std::size_t>(setup.measured[i])].Evaluate(t);
  return v;
}

Eigen::VectorXd Stepper::estimate() const {
  const auto* e = impl_->path->estimator();
  if (!e || impl_->k == 0) return {};
  return e->estimate();
}

void Stepper::SetAppliedInputMap(int channel, double gain, double offset) {
  if (channel < 0 || channel >= num_inputs() || !std::isfinite(gain) || !std::isfinite(offset))
    throw Error(Error::Kind::kInvalidArgument,
                fmt::format("Stepper::SetAppliedInputMap: channel {} (of {}), gain {}, offset {}: the channel must "
                            "be a control input and the map finite",
                            channel, num_inputs(), gain, offset));
  impl_->path->SetInputMap(channel, gain, offset);
}

void Stepper::Reset() {
  Translate([&] { impl_->Build(); });
}

std::string Stepper::DesignReportJson() const {
  return Translate([&] { return io::DesignReport(impl_->s, impl_->setup); });
}
const std::vector<std::string>& Stepper::warnings() const { return impl_->setup.warnings; }
std::string Stepper::EffectiveScenarioYaml() const {
  return Translate([&] { return scenario::ToYaml(impl_->s); });
}

LinearPlant Stepper::Plant() const {
  const sim::PlantModel& p = impl_->setup.plant;
  LinearPlant out;
  out.A = p.model.A();
  out.B = p.model.B();
  out.C = p.model.C();
  out.D = p.model.D();
  out.num_control_inputs = static_cast<int>(p.num_control_inputs);
  out.num_model_states = static_cast<int>(p.num_model_states < 0 ? p.model.num_states() : p.num_model_states);
  out.initial_state = p.initial_state.size() ? p.initial_state : Eigen::VectorXd::Zero(p.model.num_states());
  out.initial_input = p.initial_input.size() ? p.initial_input : Eigen::VectorXd::Zero(p.num_commands());
  out.input_delays = p.input_delays;
  for (Index c : p.input_sources) out.input_sources.push_back(static_cast<int>(c));
  return out;
}

}  // namespace uavmpc
