#include "sim/simulator.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "core/error.hpp"
#include "sim/lti_plant.hpp"

namespace uavmpc::sim {
namespace {

/// ż = f(t, z) with z = [x; a] (x: the plant's nx states, a: one state per actuator with a state):
///   ẋ = f_plant(t, x, w_eff),   w_eff = w with each actuated control channel replaced by its
///   actuator state a_i (or by its clipped command ū_c when the actuator has no state);
///   ȧ_i = 0 (hold), s_i (rate-limited slope) or (ū_i − a_i)/τ_i (lag), set per integration piece
/// (sim/mission.hpp). Without actuators this is ẋ = f_plant(t, x, w). Jacobian (when the plant
/// gives ∂f/∂x and ∂f/∂w): [∂f/∂x, ∂f/∂w_c(i) …; 0, diag(0 | −1/τ_i)], else CVODE's difference quotients.
class PlantOde final : public ode::OdeSystem {
 public:
  enum class Mode { kHold, kSlope, kLag };
  PlantOde(const Plant& plant, const std::vector<ActuatorModel>& actuators, std::vector<Index> channels)
      : plant_(plant),
        nx_(plant.num_states()),
        channels_(std::move(channels)),
        w_(Vector::Zero(plant.num_inputs())),
        weff_(Vector::Zero(plant.num_inputs())),
        dfdw_(Matrix::Zero(plant.num_states(), plant.num_inputs())),
        mode_(channels_.size(), Mode::kHold),
        slope_(channels_.size(), 0.0),
        target_(channels_.size(), 0.0) {
    for (Index c : channels_) taus_.push_back(actuators[static_cast<std::size_t>(c)].time_constant);
  }
  int dimension() const override { return static_cast<int>(nx_ + static_cast<Index>(channels_.size())); }
  void Derivative(double t, const double* z, double* zdot) override {
    const Eigen::Map<const Vector> xs(z, nx_);
    Eigen::Map<Vector> dx(zdot, nx_);
    Effective(z);
    plant_.Derivative(t, xs, weff_, dx);
    for (std::size_t i = 0; i < channels_.size(); ++i) {
      const double a = z[nx_ + static_cast<Index>(i)];
      zdot[nx_ + static_cast<Index>(i)] = mode_[i] == Mode::kHold    ? 0.0
                                          : mode_[i] == Mode::kSlope ? slope_[i]
                                                                     : (target_[i] - a) / taus_[i];
    }
  }
  bool has_jacobian() const override { return plant_.has_jacobian(); }
  void Jacobian(double t, const double* z, double* J) override {
    const Index n = dimension();
    Eigen::Map<Matrix> jac(J, n, n);  // arrives zeroed
    const Eigen::Map<const Vector> xs(z, nx_);
    Effective(z);
    dfdw_.setZero();
    plant_.Jacobian(t, xs, weff_, jac.topLeftCorner(nx_, nx_), dfdw_);
    for (std::size_t i = 0; i < channels_.size(); ++i) {
      const Index col = nx_ + static_cast<Index>(i);
      jac.block(0, col, nx_, 1) = dfdw_.col(channels_[i]);
      if (mode_[i] == Mode::kLag) jac(col, col) = -1.0 / taus_[i];
    }
  }
  Vector& input() { return w_; }
  void SetMode(std::size_t i, Mode mode, double slope, double target) {
    mode_[i] = mode;
    slope_[i] = slope;
    target_[i] = target;
  }

 private:
  /// weff_ = w_ with the actuated channels that have a state replaced by it.
  void Effective(const double* z) {
    weff_ = w_;
    for (std::size_t i = 0; i < channels_.size(); ++i) weff_(channels_[i]) = z[nx_ + static_cast<Index>(i)];
  }

  const Plant& plant_;
  Index nx_;
  std::vector<Index> channels_;  ///< plant input column of each actuator state
  std::vector<double> taus_;
  Vector w_, weff_;
  Matrix dfdw_;  ///< nx × (nu + nd)
  std::vector<Mode> mode_;
  std::vector<double> slope_, target_;
};

bool Before(double a, double b) { return a < b - 1e-12 * std::max(1.0, std::abs(b)); }

}  // namespace

double SampleTime(Index k, double dt) {
  // k·Δt, rounded to 1e-12 s so that the trace reads 0.3 rather than 0.30000000000000004.
  return std::round(static_cast<double>(k) * dt * 1e12) / 1e12;
}

Index NumSamples(double duration, double sample_period) {
  UAVMPC_DEMAND(sample_period > 0.0 && duration >= 0.0, "duration must be >= 0 and the sample period > 0");
  return static_cast<Index>(std::floor(duration / sample_period + 1e-9)) + 1;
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
  return Simulate(setup, controller, references, disturbances, measured, names, settings);
}

SimulationResult Simulate(const PlantSetup& setup, control::Controller& controller,
                          const std::vector<signals::Signal>& references,
                          const std::vector<signals::Signal>& disturbances, const std::vector<int>& measured,
                          const SignalNames& names, const SimulationSettings& settings) {
  UAVMPC_DEMAND(setup.plant != nullptr, "a plant is needed");
  const Plant& model = *setup.plant;
  const PlantSetup& plant = setup;
  const Index nu = model.num_control_inputs();
  const Index nd = model.num_disturbance_inputs();
  const Index nw = nu + nd;
  const Index ny = model.num_outputs();
  const Index nx = model.num_states();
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
  UAVMPC_DEMAND(plant.input_delays.empty() || static_cast<Index>(plant.input_delays.size()) == nw,
                "input_delays must have one entry per plant input");
  UAVMPC_DEMAND(plant.actuators.empty() || static_cast<Index>(plant.actuators.size()) == nu,
                "actuators must have one entry per control input");
  UAVMPC_DEMAND(settings.sensors.empty() || static_cast<Index>(settings.sensors.size()) == ny,
                "sensors must have one entry per output");
  UAVMPC_DEMAND(settings.disturbance_substeps >= 1, "disturbance_substeps must be >= 1");
  for (int i : measured) UAVMPC_DEMAND(i >= 0 && i < nd, "measured disturbance index out of range");
  for (const auto& a : plant.actuators)
    UAVMPC_DEMAND(a.min <= a.max && a.rate_max > 0 && a.time_constant >= 0, "invalid actuator model");

  const double dt = settings.sample_period;
  const Index K = NumSamples(settings.duration, dt);
  const int preview = controller.preview_length();
  const int msub = settings.disturbance_substeps;
  const double dt_d = dt / msub;  // disturbance hold period

  // Reference trajectory over the run plus the preview, computed once: ny × (K + preview).
  Matrix R(ny, K + preview);
  for (Index k = 0; k < R.cols(); ++k)
    for (Index o = 0; o < ny; ++o) R(o, k) = references[static_cast<std::size_t>(o)].Evaluate(SampleTime(k, dt));
  // Disturbances on their hold grid t_k + jΔt/m: nd × (K·m).
  Matrix Dist(nd, K * msub);
  for (Index k = 0; k < K; ++k)
    for (int j = 0; j < msub; ++j) {
      const double tj = msub == 1 ? SampleTime(k, dt) : SampleTime(k, dt) + j * dt_d;
      for (Index c = 0; c < nd; ++c) Dist(c, k * msub + j) = disturbances[static_cast<std::size_t>(c)].Evaluate(tj);
    }

  SimulationResult result;
  // Trace: the simulator's columns, then the plant's recorded signals, then each hook's columns.
  std::vector<std::vector<std::string>> hook_columns;
  std::vector<Vector> hook_out;
  for (const auto& hook : settings.hooks) {
    UAVMPC_DEMAND(hook != nullptr, "a sample hook is null");
    hook_columns.push_back(hook->columns());
    hook_out.push_back(Vector::Zero(static_cast<Index>(hook_columns.back().size())));
  }
  const TraceLayout layout(names, settings.estimated_states, model.recorded_names(), hook_columns);
  const Index col_rec = layout.recorded;
  const Index n_rec = static_cast<Index>(model.recorded_names().size());
  const std::vector<Index>& col_hook = layout.hooks;
  result.trace = Trace(layout.columns, K);
  Trace& trace = result.trace;
  auto& stats = result.stats;
  stats.step_time_us.resize(static_cast<std::size_t>(K));

  // Actuators: the channels with a state, their models, and the position clip of every channel.
  std::vector<Index> act_channel;
  std::vector<int> act_index(static_cast<std::size_t>(nu), -1);  // control channel → actuator state
  for (Index c = 0; c < static_cast<Index>(plant.actuators.size()); ++c) {
    if (!plant.actuators[static_cast<std::size_t>(c)].has_state()) continue;
    act_index[static_cast<std::size_t>(c)] = static_cast<int>(act_channel.size());
    act_channel.push_back(c);
  }
  const Index na = static_cast<Index>(act_channel.size());
  auto clip = [&](Index c, double v) {
    if (plant.actuators.empty()) return v;
    const auto& a = plant.actuators[static_cast<std::size_t>(c)];
    return std::min(std::max(v, a.min), a.max);
  };

  PlantOde ode_system(model, plant.actuators, act_channel);
  ode::CvodeIntegrator integrator(ode_system, settings.integrator);
  Vector x = plant.initial_state.size() ? plant.initial_state : Vector::Zero(nx);
  UAVMPC_DEMAND(x.size() == nx, "initial_state must have one entry per plant state");
  Vector u_prev = plant.initial_input.size() ? plant.initial_input : Vector::Zero(nu);
  UAVMPC_DEMAND(u_prev.size() == nu, "initial_input must have one entry per control input");
  Vector z(nx + na);  // [x; a]
  z.head(nx) = x;
  for (Index i = 0; i < na; ++i)
    z(nx + i) = clip(act_channel[static_cast<std::size_t>(i)], u_prev(act_channel[static_cast<std::size_t>(i)]));

  // Command history u(t_k) for delayed channels; u_prev0 before t = 0.
  Matrix u_history(nu, K);
  const Vector u_prev0 = u_prev;
  const bool any_delay =
      std::any_of(plant.input_delays.begin(), plant.input_delays.end(), [](double d) { return d > 0.0; });
  auto delay_of = [&](Index c) {
    return plant.input_delays.empty() ? 0.0 : plant.input_delays[static_cast<std::size_t>(c)];
  };
  // The input w_c at `time` (commands after dead times; disturbances on their hold grid).
  auto applied = [&](Index c, double time, Index latest) {
    const double theta = delay_of(c);
    if (c < nu) {  // the latest command j ≤ latest with t_j + θ ≤ time
      Index j = static_cast<Index>(std::floor((time - theta) / dt + 1e-9));
      j = std::min(j, latest);
      return j < 0 ? u_prev0(c) : u_history(c, j);
    }
    Index j = static_cast<Index>(std::floor((time - theta) / dt_d + 1e-9));
    j = std::min(j, (latest + 1) * msub - 1);
    return Dist(c - nu, std::max<Index>(j, 0));
  };
  std::vector<double> events;
  events.reserve(static_cast<std::size_t>(nw) * 4 + static_cast<std::size_t>(msub) + 2);

  Vector y(ny), ym(ny), w_now(nw), weff(nw), meas_d(static_cast<Index>(measured.size())), rec(n_rec);
  const Index col_r = 1, col_y = 1 + ny, col_u = 1 + 2 * ny, col_du = col_u + nu, col_d = col_du + nu,
              col_status = col_d + nd, col_ym = col_status + 3, col_ua = col_ym + (names.measured_outputs ? ny : 0);
  const bool wants_state = controller.wants_plant_state();
  const Index model_states = plant.num_model_states < 0 ? nx : plant.num_model_states;
  UAVMPC_DEMAND(model_states <= nx, "num_model_states exceeds the plant's states");
  GaussianSource noise(settings.seed);
  estimation::KalmanFilter* estimator = settings.estimator.get();
  const Index n_est = static_cast<Index>(settings.estimated_states.size());
  UAVMPC_DEMAND((estimator == nullptr && n_est == 0) ||
                    (estimator != nullptr && n_est == model_states && estimator->num_states() == model_states),
                "an estimator needs one state name per plant model state");
  if (estimator) estimator->Reset();
  for (const auto& hook : settings.hooks) hook->Reset();
  const Index col_x = col_ua + (names.applied_inputs ? nu : 0), col_xhat = col_x + n_est;
  // Dense output on the fine grid (see DenseRecord).
  UAVMPC_DEMAND(settings.dense_subdivisions >= 1, "dense_subdivisions must be >= 1");
  const int nsub = settings.dense_subdivisions;
  auto& dense = result.dense;
  dense.subdivisions = nsub;
  const Index points = (K - 1) * nsub + 1;
  dense.t.resize(points);
  dense.y.resize(points, ny);
  dense.x.resize(points, model_states);
  dense.u.resize(points, nu);
  Index point = 0;
  Vector y_dense(ny);
  auto record = [&](double time, const Vector& out, const Vector& state, const Vector& input) {
    dense.t(point) = time;
    dense.y.row(point) = out.transpose();
    dense.x.row(point) = state.head(model_states).transpose();
    dense.u.row(point) = input.head(nu).transpose();
    ++point;
  };
  // The input the plant model sees: actuator states and clipped commands in the control channels.
  auto effective = [&](const Vector& w, const Vector& zz, Vector& out) {
    out = w;
    if (plant.actuators.empty()) return;
    for (Index c = 0; c < nu; ++c) {
      const int i = act_index[static_cast<std::size_t>(c)];
      out(c) = clip(c, i >= 0 ? zz(nx + i) : w(c));  // (a state stays within the limits up to rounding)
    }
  };
  // Sets each actuator's mode on [t0, …) from its state and held command; returns the first
  // instant at which a mode changes (+inf if none). States within rounding of a switch are snapped.
  std::vector<double> switch_time(static_cast<std::size_t>(na));
  auto set_modes = [&](double t0, const Vector& w) {
    double first = std::numeric_limits<double>::infinity();
    const double eps = 4e-12 * std::max(1.0, std::abs(t0));
    for (Index i = 0; i < na; ++i) {
      const Index c = act_channel[static_cast<std::size_t>(i)];
      const auto& act = plant.actuators[static_cast<std::size_t>(c)];
      const double target = clip(c, w(c));
      double& a = z(nx + i);
      const double gap = target - a, sign = gap >= 0 ? 1.0 : -1.0;
      const double tau = act.time_constant, rate = act.rate_max;
      double ts = std::numeric_limits<double>::infinity();
      if (tau > 0.0) {
        const double excess = std::abs(gap) - rate * tau;  // > 0: the rate limit binds first
        if (std::isfinite(rate) && excess / rate > eps) {
          ode_system.SetMode(static_cast<std::size_t>(i), PlantOde::Mode::kSlope, sign * rate, target);
          ts = t0 + excess / rate;
        } else {
          if (std::isfinite(rate) && excess > 0) a = target - sign * rate * tau;
          ode_system.SetMode(static_cast<std::size_t>(i), PlantOde::Mode::kLag, 0.0, target);
        }
      } else if (std::abs(gap) / rate > eps) {
        ode_system.SetMode(static_cast<std::size_t>(i), PlantOde::Mode::kSlope, sign * rate, target);
        ts = t0 + std::abs(gap) / rate;
      } else {
        a = target;
        ode_system.SetMode(static_cast<std::size_t>(i), PlantOde::Mode::kHold, 0.0, target);
      }
      switch_time[static_cast<std::size_t>(i)] = ts;
      first = std::min(first, ts);
    }
    return first;
  };
  // After reaching t1: snap the actuators whose rate-limited phase ended there.
  auto snap = [&](double t1, const Vector& w) {
    for (Index i = 0; i < na; ++i) {
      const double ts = switch_time[static_cast<std::size_t>(i)];
      if (!std::isfinite(ts) || Before(t1, ts)) continue;
      const Index c = act_channel[static_cast<std::size_t>(i)];
      const auto& act = plant.actuators[static_cast<std::size_t>(c)];
      const double target = clip(c, w(c));
      const double sign = target - z(nx + i) >= 0 ? 1.0 : -1.0;
      z(nx + i) = act.time_constant > 0.0 ? target - sign * act.rate_max * act.time_constant : target;
    }
  };

  integrator.Reset(0.0, z);
  for (Index k = 0; k < K; ++k) {
    const double tk = SampleTime(k, dt);
    // Measurement: y = C x + D_u u_applied(t_k⁻) + D_d d(t_k).
    Vector& w = ode_system.input();
    for (Index c = 0; c < nu; ++c) w_now(c) = applied(c, tk - 1e-12 * dt, k - 1);
    for (Index c = nu; c < nw; ++c) w_now(c) = Dist(c - nu, k * msub);
    effective(w_now, z, weff);
    model.Output(tk, z.head(nx), weff, y);
    for (std::size_t i = 0; i < measured.size(); ++i) meas_d(static_cast<Index>(i)) = Dist(measured[i], k * msub);
    ym = y;
    for (Index o = 0; o < static_cast<Index>(settings.sensors.size()); ++o) {
      const auto& sn = settings.sensors[static_cast<std::size_t>(o)];
      double v = y(o) + sn.bias;
      if (sn.noise_std > 0.0) v += sn.noise_std * noise.Next();
      if (sn.quantization > 0.0) v = sn.quantization * std::round(v / sn.quantization);
      ym(o) = v;
    }

    record(tk, y, z, weff);
    if (n_rec > 0) {
      model.Record(tk, z.head(nx), weff, rec);
      for (Index i = 0; i < n_rec; ++i) trace.at(k, col_rec + i) = rec(i);
    }
    for (std::size_t h = 0; h < settings.hooks.size(); ++h) {  // the outer loop: may rewrite the reference window
      Vector& out = hook_out[h];
      settings.hooks[h]->OnSample(k, tk, z.head(nx), R.middleCols(k, preview + 1), out);
      for (Index i = 0; i < out.size(); ++i) trace.at(k, col_hook[h] + i) = out(i);
    }
    if (estimator) {  // x̂(k|k) from the measurement the controller sees, ym(t_k), and u(t_{k−1})
      const Vector& xhat = estimator->Update(ym, u_prev);
      if (wants_state) controller.ObservePlantState(xhat);
    } else if (wants_state) {
      controller.ObservePlantState(z.head(model_states));
    }
    const auto start = std::chrono::steady_clock::now();
    const Vector& u = controller.Step(ym, R.middleCols(k, preview + 1), meas_d);
    const auto stop = std::chrono::steady_clock::now();
    stats.step_time_us[static_cast<std::size_t>(k)] = std::chrono::duration<double, std::micro>(stop - start).count();
    const auto& info = controller.last_step();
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

    trace.at(k, 0) = tk;
    for (Index o = 0; o < ny; ++o) {
      trace.at(k, col_r + o) = R(o, k);
      trace.at(k, col_y + o) = y(o);
    }
    for (Index i = 0; i < nu; ++i) {
      trace.at(k, col_u + i) = u(i);
      trace.at(k, col_du + i) = u(i) - u_prev(i);
    }
    for (Index j = 0; j < nd; ++j) trace.at(k, col_d + j) = Dist(j, k * msub);
    trace.at(k, col_status) = static_cast<double>(static_cast<int>(info.status));
    trace.at(k, col_status + 1) = info.iterations;
    trace.at(k, col_status + 2) = info.active;
    if (names.measured_outputs)
      for (Index o = 0; o < ny; ++o) trace.at(k, col_ym + o) = ym(o);
    for (Index i = 0; i < n_est; ++i) {
      trace.at(k, col_x + i) = z(i);
      trace.at(k, col_xhat + i) = estimator->estimate()(i);
    }

    u_history.col(k) = u;
    u_prev = u;
    if (names.applied_inputs) {  // applied at t_k⁺
      for (Index c = 0; c < nu; ++c) w_now(c) = applied(c, tk, k);
      effective(w_now, z, weff);
      for (Index c = 0; c < nu; ++c) trace.at(k, col_ua + c) = weff(c);
    }
    if (k + 1 == K) break;

    // Integrate over [t_k, t_{k+1}], stopping at every (delayed) switching instant.
    const double tnext = SampleTime(k + 1, dt);
    events.clear();
    if (any_delay) {
      for (Index c = 0; c < nw; ++c) {
        const double theta = delay_of(c);
        if (theta <= 0.0) continue;
        const double period = c < nu ? dt : dt_d;
        const Index jmin = static_cast<Index>(std::floor((tk - theta) / period)) - 1;
        const Index jmax = static_cast<Index>(std::floor((tnext - theta) / period)) + 1;
        for (Index j = std::max<Index>(0, jmin); j <= jmax; ++j) {
          const double te = (c < nu ? SampleTime(j, dt) : j * period) + theta;
          if (Before(tk, te) && Before(te, tnext)) events.push_back(te);
        }
      }
    }
    if (msub > 1 && nd > 0)
      for (int j = 1; j < msub; ++j) events.push_back(tk + j * dt_d);
    std::sort(events.begin(), events.end());
    events.push_back(tnext);
    double tstart = tk;
    int sub = 1;  // the next interior dense point is t_k + sub·Δt/n
    auto dense_time = [&](int j) { return tk + (tnext - tk) * static_cast<double>(j) / nsub; };
    for (double te : events) {
      if (!Before(tstart, te)) continue;
      const double tmid = 0.5 * (tstart + te);
      for (Index c = 0; c < nw; ++c) w(c) = applied(c, tmid, k);
      // Pieces on which every actuator's right-hand side is linear (sim/mission.hpp).
      while (Before(tstart, te)) {
        const double tend = na > 0 ? std::min(te, set_modes(tstart, w)) : te;
        if (!Before(tstart, tend)) {  // a switch within rounding of tstart: snap, decide again
          snap(tend, w);
          tstart = tend;
          continue;
        }
        integrator.Reset(tstart, z);
        // Interior dense points in (tstart, tend]: CVODE's interpolant, its steps continuing to tend
        // (no stop, no re-initialisation there).
        for (; sub < nsub && !Before(tend, dense_time(sub)); ++sub) {
          const double tp = dense_time(sub);
          const Vector& zp = Before(tstart, tp) ? integrator.Interpolate(std::min(tp, tend), tend) : z;
          effective(w, zp, weff);
          model.Output(tp, zp.head(nx), weff, y_dense);
          record(tp, y_dense, zp, weff);
        }
        z = integrator.AdvanceTo(tend);
        if (na > 0) snap(tend, w);
        tstart = Before(tend, te) ? tend : te;
      }
    }
  }
  UAVMPC_DEMAND(point == points, "internal: dense record size");
  stats.integrator = integrator.stats();
  return result;
}

}  // namespace uavmpc::sim
