#include "sim/simulator.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>

#include "actuator_bank.hpp"
#include "core/constants.hpp"
#include "core/deadline.hpp"
#include "core/error.hpp"
#include "input_schedule.hpp"
#include "plant_ode.hpp"
#include "record_buffer.hpp"
#include "sensor_bank.hpp"
#include "sim/control_path.hpp"
#include "sim/lti_plant.hpp"

namespace uavmpc::sim {
namespace {

using detail::Before;

/// r(t_k) for k = 0 … columns − 1: ny × columns (the run and the controller's preview).
/// The reference over the controller's window, r(t_k) … r(t_{k+P}) (ny × (P + 1)), sliding with
/// k in a buffer of 2(P + 1) columns: each column is evaluated from the signals once, when it
/// enters the window, and keeps what the sample hooks write into it until it leaves; every P + 1
/// samples the window moves back to the buffer's start. Constant memory whatever the run's length.
class ReferenceWindow {
 public:
  ReferenceWindow(const std::vector<signals::Signal>& references, int preview, double dt)
      : refs_(references), width_(preview + 1), dt_(dt), buf_(static_cast<Index>(references.size()), 2 * width_) {}
  /// The window of sample k (k = 0, 1, … in turn): columns t_k … t_{k+P}.
  Eigen::Block<Matrix, Eigen::Dynamic, Eigen::Dynamic, true> At(Index k) {
    if (k - base_ + width_ > buf_.cols()) {  // move the known columns k … filled_ to the start
      const Index keep = filled_ - k + 1;
      for (Index j = 0; j < keep; ++j) buf_.col(j) = buf_.col(k - base_ + j);
      base_ = k;
    }
    for (; filled_ < k + width_ - 1;) {
      ++filled_;
      for (Index o = 0; o < buf_.rows(); ++o)
        buf_(o, filled_ - base_) = refs_[static_cast<std::size_t>(o)].Evaluate(SampleTime(filled_, dt_));
    }
    return buf_.middleCols(k - base_, width_);
  }

 private:
  const std::vector<signals::Signal>& refs_;
  Index width_;
  double dt_;
  Matrix buf_;
  Index base_ = 0;     ///< the sample of buffer column 0
  Index filled_ = -1;  ///< the last sample evaluated
};

void Count(const control::StepInfo& info, SimulationStats& stats) {
  switch (info.status) {
    case control::StepStatus::kUnconstrained:
      ++stats.unconstrained;
      break;
    case control::StepStatus::kSolved:
      ++stats.qp_solved;
      break;
    case control::StepStatus::kMaxIterations:
      ++stats.qp_max_iterations;
      break;
    case control::StepStatus::kInfeasible:
      ++stats.qp_infeasible;
      break;
  }
  if (info.fallback) ++stats.fallbacks;
  if (info.slack > 1e-9) ++stats.qp_soft_active;
  stats.qp_iterations_total += info.iterations;
  stats.qp_iterations_max = std::max(stats.qp_iterations_max, info.iterations);
}

/// An actuator fault reaching one control channel. A fault strikes its command's own channel (the
/// command at its smallest dead time θ_0) at t_f, and every further channel c of that command at
/// t_f + θ_c − θ_0: the channels stay the one actuator's output delayed per element (a hold then
/// freezes each on the same value), as a fault at t_f − θ_0 upstream of the dead times would.
struct Strike {
  std::size_t fault;  ///< index into FaultPlan::actuators
  Index channel;
  double time;
};
std::vector<Strike> Strikes(const std::vector<ActuatorFault>& faults, const std::vector<Index>& sources,
                            const std::vector<double>& delays, Index channels) {
  std::vector<Strike> out;
  auto delay = [&](Index c) { return delays.empty() ? 0.0 : delays[static_cast<std::size_t>(c)]; };
  for (std::size_t f = 0; f < faults.size(); ++f) {
    const Index u = faults[f].channel;
    for (Index c = 0; c < channels; ++c)
      if (CommandOf(sources, c) == u) out.push_back({f, c, faults[f].time + delay(c) - delay(u)});
  }
  return out;
}

/// The actuator of every control channel: its command's (none without actuators).
std::vector<ActuatorModel> PerChannel(const std::vector<ActuatorModel>& per_command, const std::vector<Index>& sources,
                                      Index channels) {
  if (per_command.empty() || sources.empty()) return per_command;
  std::vector<ActuatorModel> out;
  for (Index c = 0; c < channels; ++c) out.push_back(per_command[static_cast<std::size_t>(CommandOf(sources, c))]);
  return out;
}

std::vector<std::vector<std::string>> HookColumns(const std::vector<std::shared_ptr<SampleHook>>& hooks) {
  std::vector<std::vector<std::string>> columns;
  for (const auto& hook : hooks) columns.push_back(hook->columns());
  return columns;
}

/// One closed-loop run (simulator.hpp): the loop's state between samples and its phases, called
/// in this order at every sample t_k: Measure, RunHooks, Estimate, Control, Record, Integrate.
/// Everything is sized in the constructor; the phases do not allocate (the run-health guard's
/// message, made once when the run ends diverged, does).
class ClosedLoop {
 public:
  ClosedLoop(const PlantSetup& setup, control::Controller& controller, const std::vector<signals::Signal>& references,
             const std::vector<signals::Signal>& disturbances, const std::vector<int>& measured,
             const SignalNames& names, const SimulationSettings& settings)
      : plant_(*setup.plant),
        controller_(controller),
        settings_(settings),
        names_(names),
        measured_(measured),
        nx_(plant_.num_states()),
        nu_(NumCommands(setup.input_sources, plant_.num_control_inputs())),
        nc_(plant_.num_control_inputs()),
        ny_(plant_.num_outputs()),
        model_states_(setup.num_model_states < 0 ? nx_ : setup.num_model_states),
        dt_(settings.sample_period),
        K_(NumSamples(settings.duration, dt_)),
        preview_(controller.preview_length()),
        R_(references, preview_, dt_),
        sources_(setup.input_sources),
        schedule_(nc_, setup.input_sources, setup.input_delays, dt_, settings.disturbance_substeps, K_,
                  setup.initial_input.size() ? setup.initial_input : Vector::Zero(nu_), disturbances),
        layout_(names, settings.estimated_states, plant_.recorded_names(), HookColumns(settings.hooks)),
        actuators_(PerChannel(setup.actuators, setup.input_sources, nc_), nc_),
        sensors_(settings.sensors, settings.seed, settings.faults.sensors),
        ode_(plant_, actuators_),
        method_(settings.integrator.method),
        propagator_(method_ == ode::Method::kZoh || method_ == ode::Method::kAuto
                        ? plant_.MakeStepPropagator(settings.integrator.max_step_size)
                        : nullptr),
        memory_(result_),
        record_(settings.sink ? *settings.sink : memory_, layout_.columns, K_,
                DenseLayout{settings.dense_subdivisions, ny_, settings.dense_states_and_inputs ? model_states_ : 0,
                            settings.dense_states_and_inputs ? nu_ : 0}),
        z_(nx_ + actuators_.num_states()),
        path_(controller, settings.estimator.get(), settings.faults, setup.initial_input),
        y_(ny_),
        ym_(ny_),
        w_(plant_.num_inputs()),
        weff_(plant_.num_inputs()),
        meas_d_(static_cast<Index>(measured.size())),
        recorded_(static_cast<Index>(plant_.recorded_names().size())),
        y_dense_(ny_),
        held_(plant_.num_inputs()),
        strikes_(Strikes(settings.faults.actuators, setup.input_sources, setup.input_delays, nc_)),
        strike_done_(strikes_.size(), false) {
    if (settings.sink) result_.trace = Trace(layout_.columns, 0);
    for (const auto& hook : settings.hooks)
      hook_out_.push_back(Vector::Zero(static_cast<Index>(hook->columns().size())));
    events_.reserve(schedule_.reserve_events() + strikes_.size());
    ode_.input().setZero();
    for (Index c = 0; c < nc_; ++c)  // u(0⁻) on every channel, for a fault that holds it
      ode_.input()(c) = path_.previous_input()(CommandOf(sources_, c));
    z_.head(nx_) = setup.initial_state.size() ? setup.initial_state : Vector::Zero(nx_);
    actuators_.Initialize(ode_.input(), z_.tail(actuators_.num_states()));
    for (const auto& hook : settings.hooks) hook->Reset();
    if (method_ == ode::Method::kAuto)  // zoh where it is exact, CVODE's BDF otherwise
      method_ =
          propagator_ && propagator_->exact() && actuators_.num_states() == 0 ? ode::Method::kZoh : ode::Method::kBdf;
    result_.stats.integrator_method = method_;
    if (zoh()) {
      UAVMPC_DEMAND(propagator_ != nullptr, "integrator method zoh needs a plant with its own propagator");
      UAVMPC_DEMAND(actuators_.num_states() == 0,
                    "integrator method zoh needs actuators without a state (no rate limit, no servo lag)");
    } else {
      propagator_.reset();  // auto chose CVODE
      ode::IntegratorSettings cvode = settings.integrator;
      cvode.method = method_;
      integrator_.emplace(ode_, cvode);
      integrator_->Reset(0.0, z_);
    }
  }

  Index num_samples() const { return K_; }
  /// False once the run-health guard has tripped (RunHealth; the phases then stop).
  bool healthy() const { return !result_.health.diverged; }

  /// y(t_k) = g(t_k, x(t_k), w_eff(t_k)) with the measurement convention (simulator.hpp): control
  /// inputs applied just before t_k, disturbances d(t_k); then the sensors, the measured
  /// disturbances, the dense row at t_k and the plant's recorded signals.
  void Measure(Index k) {
    tk_ = SampleTime(k, dt_);
    schedule_.AtMeasurement(k, tk_, w_);
    actuators_.Applied(w_, a(), weff_);
    plant_.Output(tk_, x(), weff_, y_);
    for (std::size_t i = 0; i < measured_.size(); ++i)
      meas_d_(static_cast<Index>(i)) = schedule_.SampleDisturbance(measured_[i], k);
    sensors_.Measure(tk_, y_, ym_);
    record_.Add(tk_, y_, z_, weff_);
    if (!y_.allFinite()) return Diverge(tk_, "output", names_.outputs, y_);
    if (recorded_.size() > 0) {
      plant_.Record(tk_, x(), weff_, recorded_);
      for (Index i = 0; i < recorded_.size(); ++i) record_.at(layout_.recorded + i) = recorded_(i);
    }
  }

  /// The outer loops (sim/plant.hpp): they see x(t_k) and may rewrite the reference window.
  void RunHooks(Index k) {
    for (std::size_t h = 0; h < settings_.hooks.size(); ++h) {
      Vector& out = hook_out_[h];
      settings_.hooks[h]->OnSample(k, tk_, x(), R_.At(k), out);
      for (Index i = 0; i < out.size(); ++i) record_.at(layout_.hooks[h] + i) = out(i);
    }
  }

  /// x̂(k|k) from the measurement the controller sees, y_m(t_k), and u(t_{k−1}); a full-state
  /// controller receives it (or, without an estimator, the plant model's true states).
  void Estimate() {
    if (!path_.Estimate(ym_, z_.head(model_states_)))
      Diverge(tk_, "estimate of", settings_.state_names, path_.estimate());
  }

  /// The detections due at t_k (sim/fault.hpp; ControlPath::Reconfigure).
  void Reconfigure() { path_.Reconfigure(tk_); }

  /// The actuator fault strikes due at or before t (sim/fault.hpp; Strikes): each sets its fault's affine
  /// map on its channel; a hold keeps the input applied just before t (ode_.input() still holds the
  /// previous piece's input). The strike on the command's own channel sets the controller's map.
  void ActivateFaults(double t) {
    for (std::size_t i = 0; i < strikes_.size(); ++i) {
      const Strike& s = strikes_[i];
      if (strike_done_[i] || Before(t, s.time)) continue;
      const ActuatorFault& fault = settings_.faults.actuators[s.fault];
      const double gain = fault.kind == ActuatorFaultKind::kEffectiveness ? fault.value : 0.0;
      double offset = fault.kind == ActuatorFaultKind::kStuck ? fault.value : 0.0;
      if (fault.kind == ActuatorFaultKind::kHold) {
        actuators_.Applied(ode_.input(), a(), held_);
        offset = held_(s.channel);
      }
      actuators_.SetFault(s.channel, gain, offset);
      if (s.channel == fault.channel) path_.SetInputMap(fault.channel, gain, offset);
      strike_done_[i] = true;
    }
  }

  /// The switching instants of [t_k, t_{k+1}] (input_schedule.hpp) and the fault strikes inside it,
  /// sorted, t_{k+1} last.
  void Events(double tnext) {
    schedule_.SwitchingInstants(tk_, tnext, events_);
    for (const Strike& s : strikes_)
      if (Before(tk_, s.time) && Before(s.time, tnext))
        events_.insert(std::upper_bound(events_.begin(), events_.end() - 1, s.time), s.time);
  }

  /// u(t_k) from y_m(t_k), the reference window r(t_k … t_{k+P}) and the measured disturbances.
  void Control(Index k) {
    u_ = &path_.Control(R_.At(k), meas_d_);
    Count(path_.last_step(), result_.stats);
    if (!u_->allFinite()) Diverge(tk_, "controller input", names_.inputs, *u_);
  }

  /// Trace row k (trace_layout.hpp); then u(t_k) enters the input schedule.
  void Record(Index k) {
    detail::RecordBuffer& trace = record_;
    const TraceLayout& c = layout_;
    const Vector& u = *u_;
    const auto& info = controller_.last_step();
    trace.at(c.t) = tk_;
    for (Index o = 0; o < ny_; ++o) {
      trace.at(c.r + o) = R_.At(k)(o, 0);
      trace.at(c.y + o) = y_(o);
    }
    for (Index i = 0; i < nu_; ++i) {
      trace.at(c.u + i) = u(i);
      trace.at(c.du + i) = u(i) - path_.previous_input()(i);
    }
    for (Index j = 0; j < plant_.num_disturbance_inputs(); ++j) trace.at(c.d + j) = schedule_.SampleDisturbance(j, k);
    trace.at(c.qp_status) = static_cast<double>(static_cast<int>(info.status));
    trace.at(c.qp_iterations) = info.iterations;
    trace.at(c.qp_active) = info.active;
    if (c.ym >= 0)
      for (Index o = 0; o < ny_; ++o) trace.at(c.ym + o) = ym_(o);
    if (c.yhat >= 0) {
      const Vector* p = controller_.model_prediction();
      for (Index o = 0; o < ny_; ++o) trace.at(c.yhat + o) = p ? (*p)(o) : kNaN;
    }
    if (c.target >= 0) {
      const Vector* p = controller_.setpoint_target();
      for (Index o = 0; o < ny_; ++o) trace.at(c.target + o) = p ? (*p)(o) : kNaN;
    }
    if (c.x >= 0)
      for (Index i = 0; i < model_states_; ++i) {
        trace.at(c.x + i) = z_(i);
        trace.at(c.xhat + i) = path_.estimate()(i);
      }
    schedule_.Store(k, u);
    path_.Accept();
    ActivateFaults(tk_);  // a fault at t_k acts on the input applied from t_k⁺
    if (c.ua >= 0) {      // applied at t_k⁺
      schedule_.CommandsAfter(k, tk_, w_);
      actuators_.Applied(w_, a(), weff_);
      for (Index i = 0; i < nu_; ++i) trace.at(c.ua + i) = weff_(i);
    }
    trace.Commit(k);  // row k stands: it and its dense points go to the record
    result_.stats.step_time_us.Add(path_.step_us());
  }

  void Integrate(Index k) {
    if (zoh())
      Propagate(k);
    else
      IntegrateCvode(k);
    CheckBounded(SampleTime(k + 1, dt_));
  }

  /// SimulationSettings::divergence_bound on the plant states (and the actuators') at t.
  void CheckBounded(double t) {
    for (Index i = 0; i < z_.size(); ++i)
      if (!(std::abs(z_(i)) <= settings_.divergence_bound)) {
        const auto& names = settings_.state_names;
        const std::string what = static_cast<std::size_t>(i) < names.size() ? "plant state " + names[i]
                                 : i < model_states_ ? fmt::format("plant state {} of {}", i + 1, model_states_)
                                 : i < nx_           ? fmt::format(
                                                           "state {} of {} (a disturbance filter's or the "
                                                                     "mission's)",
                                                           i + 1, nx_)
                                           : fmt::format("actuator state {}", i - nx_ + 1);
        return Fail(t, what, z_(i));
      }
  }

  /// The first non-finite entry of v, named by names (else by its index).
  void Diverge(double t, const char* kind, const std::vector<std::string>& names, const Vector& v) {
    for (Index i = 0; i < v.size(); ++i)
      if (!std::isfinite(v(i)))
        return Fail(t,
                    static_cast<std::size_t>(i) < names.size() ? std::string(kind) + " " + names[i]
                                                               : fmt::format("{} {}", kind, i + 1),
                    v(i));
  }

  void Fail(double t, const std::string& what, double value) {
    auto& h = result_.health;
    h.diverged = true;
    h.time = t;
    h.signal = what;
    h.value = value;
    h.bound = settings_.divergence_bound;
    h.message = fmt::format(
        "the closed loop diverged at t = {} s: {} is {:.6g} ({}); the plant or the loop is unstable, or the "
        "scenario's numbers are too large for it",
        t, what, value,
        std::isfinite(value) ? fmt::format("|value| > simulation.divergence_bound = {:g}", h.bound) : "not finite");
  }

  /// z over [t_k, t_{k+1}] with the plant's own propagator (method zoh): one Advance per piece
  /// between consecutive switching instants of the input, split at the dense-output points. No
  /// actuator states here (checked at construction): a position limit only clips the held input.
  void Propagate(Index k) {
    const double tnext = SampleTime(k + 1, dt_);
    Events(tnext);
    Vector& w = ode_.input();
    double tstart = tk_;
    int sub = 1;
    for (double te : events_) {
      if (!Before(tstart, te)) continue;
      ActivateFaults(tstart);
      schedule_.Held(k, tstart, te, w);
      weff_ = w;
      actuators_.Substitute(nullptr, weff_);
      for (; sub < record_.subdivisions() && !Before(te, record_.Time(tk_, tnext, sub)); ++sub) {
        const double tp = record_.Time(tk_, tnext, sub);
        if (Before(tstart, tp)) {
          propagator_->Advance(tstart, tp - tstart, weff_, z_);
          tstart = tp;
        }
        plant_.Output(tp, z_, weff_, y_dense_);
        record_.Add(tp, y_dense_, z_, weff_);
      }
      if (Before(tstart, te)) propagator_->Advance(tstart, te - tstart, weff_, z_);
      tstart = te;
    }
  }

  /// z over [t_k, t_{k+1}]: one CVODE piece between consecutive switching instants of the input
  /// and of the actuator modes (no re-initialisation inside a piece), the interior dense points
  /// from CVODE's interpolant on the way.
  void IntegrateCvode(Index k) {
    const double tnext = SampleTime(k + 1, dt_);
    Events(tnext);
    Vector& w = ode_.input();
    const Index na = actuators_.num_states();
    double tstart = tk_;
    int sub = 1;  // the next interior dense point is t_k + sub·Δt/n
    for (double te : events_) {
      if (!Before(tstart, te)) continue;
      ActivateFaults(tstart);
      schedule_.Held(k, tstart, te, w);
      while (Before(tstart, te)) {  // pieces on which every actuator's rate is linear
        const double tend = na > 0 ? std::min(te, actuators_.SetModes(tstart, w, a())) : te;
        if (!Before(tstart, tend)) {  // a switch within rounding of tstart: snap, decide again
          actuators_.Snap(tend, w, a());
          tstart = tend;
          continue;
        }
        integrator_->Reset(tstart, z_);
        for (; sub < record_.subdivisions() && !Before(tend, record_.Time(tk_, tnext, sub)); ++sub) {
          const double tp = record_.Time(tk_, tnext, sub);
          const Vector& zp = Before(tstart, tp) ? integrator_->Interpolate(std::min(tp, tend), tend) : z_;
          actuators_.Applied(w, zp.tail(na), weff_);
          plant_.Output(tp, zp.head(nx_), weff_, y_dense_);
          record_.Add(tp, y_dense_, zp, weff_);
        }
        z_ = integrator_->AdvanceTo(tend);
        if (na > 0) actuators_.Snap(tend, w, a());
        tstart = Before(tend, te) ? tend : te;
      }
    }
  }

  /// The run ends with the first `rows` samples healthy (the guard tripped after them).
  void EndAt(Index rows) {
    if (rows == 0) throw NumericalError(result_.health.message + " (at the first sample: there is nothing to record)");
    UAVMPC_DEMAND(record_.rows() == rows, "internal: record rows");
  }

  SimulationResult Finish() {
    record_.End();
    result_.samples = record_.rows();
    if (zoh()) {
      result_.stats.integrator = ode::IntegratorStats{};
      result_.stats.integrator.steps = propagator_->steps();
      result_.stats.integrator.exponentials = propagator_->exponentials();
    } else {
      result_.stats.integrator = integrator_->stats();
    }
    return std::move(result_);
  }

 private:
  bool zoh() const { return method_ == ode::Method::kZoh; }  ///< the plant's propagator, not CVODE
  Eigen::Ref<const Vector> x() const { return z_.head(nx_); }
  Eigen::Ref<Vector> a() { return z_.tail(actuators_.num_states()); }

  const Plant& plant_;
  control::Controller& controller_;
  const SimulationSettings& settings_;
  const SignalNames& names_;
  const std::vector<int>& measured_;
  const Index nx_, nu_, nc_, ny_, model_states_;  ///< nu_: commands, nc_: the plant's control channels
  const double dt_;
  const Index K_;
  const int preview_;
  ReferenceWindow R_;                 ///< r(t_k) … r(t_{k+P}) (hooks may rewrite it)
  const std::vector<Index> sources_;  ///< PlantSetup::input_sources
  detail::InputSchedule schedule_;
  const TraceLayout layout_;
  detail::ActuatorBank actuators_;
  detail::SensorBank sensors_;
  detail::PlantOde ode_;
  ode::Method method_;                              ///< as resolved: bdf, adams or zoh
  std::unique_ptr<StepPropagator> propagator_;      ///< with zoh()
  std::optional<ode::CvodeIntegrator> integrator_;  ///< without zoh()
  SimulationResult result_;
  detail::MemorySink memory_;    ///< the record's sink without SimulationSettings::sink
  detail::RecordBuffer record_;  ///< the trace row being filled, the pending dense points
  Vector z_;                     ///< [x; a]
  ControlPath path_;             ///< the controller's side: detections, estimator, controller (sim/control_path.hpp)
  Vector y_, ym_, w_, weff_, meas_d_, recorded_, y_dense_;
  Vector held_;                    ///< scratch: the applied input when a hold fault strikes
  std::vector<Strike> strikes_;    ///< every actuator fault on each channel of its command
  std::vector<bool> strike_done_;  ///< per strike
  const Vector* u_ = nullptr;      ///< u(t_k), owned by the controller
  std::vector<Vector> hook_out_;
  std::vector<double> events_;
  double tk_ = 0.0;
};

}  // namespace

void StepTimes::Add(double us) {
  ++count_;
  sum_ += us;
  max_ = std::max(max_, us);
  const double b = us > kLow ? std::floor(std::log(us / kLow) / std::log(kRatio)) : 0.0;
  ++bins_[static_cast<std::size_t>(std::min(b, static_cast<double>(kBins - 1)))];
}

double StepTimes::Quantile(double p) const {
  UAVMPC_DEMAND(p > 0.0 && p <= 1.0, "a quantile needs 0 < p <= 1");
  if (count_ == 0) return 0.0;
  const auto rank = static_cast<std::size_t>(std::ceil(p * static_cast<double>(count_)));
  std::size_t seen = 0;
  for (int b = 0; b < kBins; ++b) {
    seen += bins_[static_cast<std::size_t>(b)];
    if (seen >= rank) return std::min(max_, kLow * std::pow(kRatio, b + 1));
  }
  return max_;
}

double SampleTime(Index k, double dt) {
  // k·Δt, rounded to 1e-12 s so that the trace reads 0.3 rather than 0.30000000000000004.
  return std::round(static_cast<double>(k) * dt * 1e12) / 1e12;
}

Index NumSamples(double duration, double sample_period) {
  UAVMPC_DEMAND(sample_period > 0.0 && duration >= 0.0, "duration must be >= 0 and the sample period > 0");
  return static_cast<Index>(std::floor(duration / sample_period + 1e-9)) + 1;
}

std::size_t RecordBytes(Index num_states, Index num_inputs, Index num_outputs, std::size_t recorded_columns,
                        const SignalNames& names, const SimulationSettings& settings) {
  const double K = static_cast<double>(NumSamples(settings.duration, settings.sample_period));
  const std::vector<std::string> recorded(recorded_columns, "r");
  const double columns = static_cast<double>(
      TraceLayout(names, settings.estimated_states, recorded, HookColumns(settings.hooks)).columns.size());
  const double points = (K - 1.0) * std::max(settings.dense_subdivisions, 1) + 1.0;
  const double dense_columns = 1.0 + static_cast<double>(num_outputs) +
                               (settings.dense_states_and_inputs ? static_cast<double>(num_states + num_inputs) : 0.0);
  // The disturbance inputs are sampled once over the run's hold grid (InputSchedule); the trace
  // and the dense record are held only without a sink.
  const double disturbance =
      static_cast<double>(names.disturbances.size()) * K * std::max(settings.disturbance_substeps, 1);
  const double record = settings.sink ? 0.0 : K * columns + points * dense_columns;
  const double bytes = 8.0 * (record + disturbance);
  return bytes >= 1e18 ? static_cast<std::size_t>(1e18) : static_cast<std::size_t>(bytes);
}

std::vector<std::string> TraceColumns(const SignalNames& names, const std::vector<std::string>& estimated_states) {
  return TraceLayout(names, estimated_states).columns;
}

SimulationResult Simulate(const PlantModel& plant, control::Controller& controller,
                          const std::vector<signals::Signal>& references,
                          const std::vector<signals::Signal>& disturbances, const std::vector<int>& measured,
                          const SignalNames& names, const SimulationSettings& settings) {
  const Index nu = plant.num_control_inputs;
  UAVMPC_DEMAND(nu >= 1 && nu <= plant.model.num_inputs(), "the plant needs at least one control input");
  PlantSetup setup;
  setup.plant = std::make_shared<LtiPlant>(plant.model, nu);
  setup.num_model_states = plant.num_model_states;
  setup.input_delays = plant.input_delays;
  setup.initial_state = plant.initial_state;
  setup.initial_input = plant.initial_input;
  setup.actuators = plant.actuators;
  setup.input_sources = plant.input_sources;
  return Simulate(setup, controller, references, disturbances, measured, names, settings);
}

SimulationResult Simulate(const PlantSetup& setup, control::Controller& controller,
                          const std::vector<signals::Signal>& references,
                          const std::vector<signals::Signal>& disturbances, const std::vector<int>& measured,
                          const SignalNames& names, const SimulationSettings& settings) {
  UAVMPC_DEMAND(setup.plant != nullptr, "a plant is needed");
  const Plant& plant = *setup.plant;
  const Index nc = plant.num_control_inputs();  // channels; nu commands
  const Index nd = plant.num_disturbance_inputs();
  const Index nw = nc + nd;
  const auto& sources = setup.input_sources;
  UAVMPC_DEMAND(sources.empty() || static_cast<Index>(sources.size()) == nc,
                "input_sources must have one entry per control channel");
  const Index nu = NumCommands(sources, nc);
  for (Index c = 0; c < static_cast<Index>(sources.size()); ++c)
    UAVMPC_DEMAND(c < nu ? sources[static_cast<std::size_t>(c)] == c
                         : sources[static_cast<std::size_t>(c)] >= 0 && sources[static_cast<std::size_t>(c)] < nu,
                  "input_sources: channels 0 ... m-1 must carry commands 0 ... m-1, the others one of them");
  const Index ny = plant.num_outputs();
  const Index nx = plant.num_states();
  UAVMPC_DEMAND(nu >= 1 && nd >= 0, "the plant needs at least one control input");
  UAVMPC_DEMAND(controller.num_inputs() == nu && controller.num_outputs() == ny,
                "the controller's inputs and outputs must match the plant's");
  UAVMPC_DEMAND(static_cast<Index>(references.size()) == ny, "one reference signal per output is needed");
  UAVMPC_DEMAND(static_cast<Index>(disturbances.size()) == nd, "one signal per disturbance input is needed");
  UAVMPC_DEMAND(static_cast<Index>(names.outputs.size()) == ny && static_cast<Index>(names.inputs.size()) == nu &&
                    static_cast<Index>(names.disturbances.size()) == nd,
                "one name per signal is needed");
  UAVMPC_DEMAND(std::abs(settings.sample_period - controller.sample_period()) <= 1e-12 * settings.sample_period,
                "the simulation and controller sample periods differ");
  UAVMPC_DEMAND(setup.input_delays.empty() || static_cast<Index>(setup.input_delays.size()) == nw,
                "input_delays must have one entry per plant input");
  UAVMPC_DEMAND(setup.actuators.empty() || static_cast<Index>(setup.actuators.size()) == nu,
                "actuators must have one entry per control input");
  UAVMPC_DEMAND(settings.sensors.empty() || static_cast<Index>(settings.sensors.size()) == ny,
                "sensors must have one entry per output");
  UAVMPC_DEMAND(settings.disturbance_substeps >= 1, "disturbance_substeps must be >= 1");
  for (int i : measured) UAVMPC_DEMAND(i >= 0 && i < nd, "measured disturbance index out of range");
  for (const auto& a : setup.actuators)
    UAVMPC_DEMAND(a.min <= a.max && a.rate_max > 0 && a.time_constant >= 0, "invalid actuator model");
  NumSamples(settings.duration, settings.sample_period);
  for (const auto& hook : settings.hooks) UAVMPC_DEMAND(hook != nullptr, "a sample hook is null");
  const FaultPlan& plan = settings.faults;
  for (const auto& f : plan.actuators) {
    UAVMPC_DEMAND(f.channel >= 0 && f.channel < nu, "an actuator fault's channel is out of range");
    UAVMPC_DEMAND(std::isfinite(f.time) && f.time >= 0 && std::isfinite(f.value), "an actuator fault needs t_f >= 0");
    UAVMPC_DEMAND(f.kind != ActuatorFaultKind::kEffectiveness || (f.value >= 0 && f.value <= 1),
                  "an effectiveness must lie in [0, 1]");
  }
  for (const auto& f : plan.sensors) {
    UAVMPC_DEMAND(f.output >= 0 && f.output < ny, "a sensor fault's output is out of range");
    UAVMPC_DEMAND(std::isfinite(f.time) && f.time >= 0 && std::isfinite(f.value), "a sensor fault needs t_f >= 0");
  }
  for (std::size_t i = 0; i < plan.detections.size(); ++i) {
    const auto& d = plan.detections[i];
    UAVMPC_DEMAND(i == 0 || plan.detections[i - 1].time <= d.time, "fault detections must be sorted by time");
    UAVMPC_DEMAND(!d.estimator || (settings.estimator && d.estimator->num_states() == settings.estimator->num_states()),
                  "a reconfigured estimator needs the run's estimator, with the same states");
    for (Index c : d.known_inputs) UAVMPC_DEMAND(c >= 0 && c < nu, "a known input is out of range");
    for (Index o : d.reconstructed_outputs) {
      UAVMPC_DEMAND(o >= 0 && o < ny && settings.estimator, "a reconstructed output needs an estimator");
      UAVMPC_DEMAND(plan.output_C.rows() == ny && plan.output_C.cols() == settings.estimator->num_states() &&
                        plan.output_D.rows() == ny && plan.output_D.cols() == nu,
                    "reconstructed outputs need the design model's C (ny x n) and D (ny x nu)");
    }
  }
  ode::Validate(settings.integrator);
  UAVMPC_DEMAND(setup.initial_state.size() == 0 || setup.initial_state.size() == nx,
                "initial_state must have one entry per plant state");
  UAVMPC_DEMAND(setup.initial_input.size() == 0 || setup.initial_input.size() == nu,
                "initial_input must have one entry per control input");
  const Index model_states = setup.num_model_states < 0 ? nx : setup.num_model_states;
  UAVMPC_DEMAND(model_states <= nx, "num_model_states exceeds the plant's states");
  const Index n_est = static_cast<Index>(settings.estimated_states.size());
  UAVMPC_DEMAND(
      (settings.estimator == nullptr && n_est == 0) ||
          (settings.estimator != nullptr && n_est == model_states && settings.estimator->num_states() == model_states),
      "an estimator needs one state name per plant model state");
  UAVMPC_DEMAND(settings.dense_subdivisions >= 1, "dense_subdivisions must be >= 1");

  // measure → estimate → control → record → integrate, at every sample t_k.
  ClosedLoop loop(setup, controller, references, disturbances, measured, names, settings);
  for (Index k = 0; k < loop.num_samples(); ++k) {
    CheckDeadline();  // --timeout
    loop.Measure(k);
    if (loop.healthy()) loop.RunHooks(k);
    if (loop.healthy()) loop.Reconfigure();
    if (loop.healthy()) loop.Estimate();
    if (loop.healthy()) loop.Control(k);
    if (!loop.healthy()) {  // a NaN or inf in this step: samples 0 … k−1 stand
      loop.EndAt(k);
      break;
    }
    loop.Record(k);
    if (k + 1 < loop.num_samples()) {
      loop.Integrate(k);
      if (!loop.healthy()) {  // the state at t_{k+1} is out of bounds: samples 0 … k stand
        loop.EndAt(k + 1);
        break;
      }
    }
  }
  return loop.Finish();
}

}  // namespace uavmpc::sim
