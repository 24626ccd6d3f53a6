// Building the lqr / rhlq / pid controllers and the Kalman filter of a scenario.
#include <cmath>
#include <limits>

#include "core/error.hpp"
#include "models/discretize.hpp"
#include "scenario/build.hpp"

namespace uavmpc::scenario {
namespace {

int IndexOf(const std::vector<SignalInfo>& v, const std::string& name) {
  for (std::size_t i = 0; i < v.size(); ++i)
    if (v[i].name == name) return static_cast<int>(i);
  throw InvalidArgument("unknown signal " + name);
}

void Limits(const Scenario& s, const std::map<std::string, double>& lo, const std::map<std::string, double>& hi,
            Vector& u_min, Vector& u_max) {
  const Index m = static_cast<Index>(s.plant.inputs.size());
  u_min.resize(m);
  u_max.resize(m);
  for (Index i = 0; i < m; ++i) {
    const auto& name = s.plant.inputs[static_cast<std::size_t>(i)].name;
    u_min(i) = lo.count(name) ? lo.at(name) : -std::numeric_limits<double>::infinity();
    u_max(i) = hi.count(name) ? hi.at(name) : std::numeric_limits<double>::infinity();
  }
}

}  // namespace

control::LqSettings BuildLqSettings(const Scenario& s) {
  const auto& l = s.controller.lq;
  const auto plant = ToLti(s.plant.model).model;
  std::vector<int> tracked;
  for (const auto& o : l.tracked_outputs) tracked.push_back(IndexOf(s.plant.outputs, o));
  control::LqSettings c;
  c.model = control::lq::MakeTrackingModel(plant, tracked, s.simulation.sample_time, l.integral_action,
                                           l.reference_feedforward);
  const auto& t = c.model;
  const Index n = t.n, na = t.na(), q = plant.num_outputs();
  // Q = blockdiag(Q_x + Cᵀ diag(q_y) C, diag(q_z)),  R = diag(r_u).
  Matrix Qx = l.state_weight.size() ? l.state_weight : Matrix::Zero(n, n);
  Vector qy(q);
  for (Index o = 0; o < q; ++o) qy(o) = l.output_weight.at(s.plant.outputs[static_cast<std::size_t>(o)].name);
  Qx += plant.C().transpose() * qy.asDiagonal() * plant.C();
  c.Q = Matrix::Zero(na, na);
  c.Q.topLeftCorner(n, n) = 0.5 * (Qx + Qx.transpose());
  for (Index i = 0; i < t.nt; ++i)
    c.Q(n + i, n + i) = l.integral_weight.at(l.tracked_outputs[static_cast<std::size_t>(i)]);
  c.R = Matrix::Zero(t.m, t.m);
  for (Index i = 0; i < t.m; ++i) c.R(i, i) = l.input_weight.at(s.plant.inputs[static_cast<std::size_t>(i)].name);
  c.kind = s.controller.type;
  if (s.controller.type == "lqr") {
    c.discrete = l.design == "discrete";
    const auto d = control::lq::DesignLqr(t, c.Q, c.R, c.discrete);
    c.K = d.K;
    c.riccati_residual = d.residual;
  } else {
    c.discrete = false;
    c.finite_horizon = l.mode == "finite_horizon";
    c.S = l.terminal_weight.size() ? l.terminal_weight : Matrix::Zero(na, na);
    c.horizon = l.horizon;
    const auto d = control::lq::DesignRhlq(
        t, c.Q, c.R, c.S, l.horizon,
        c.finite_horizon ? control::lq::RhlqMode::kFiniteHorizon : control::lq::RhlqMode::kReceding);
    c.K = d.F0;
    c.K_t = d.F;
    c.riccati_stats = d.stats;
  }
  c.num_outputs = static_cast<int>(q);
  Limits(s, l.u_min, l.u_max, c.u_min, c.u_max);
  c.initial_input = s.plant.initial_input;
  return c;
}

control::PidSettings BuildPidSettings(const Scenario& s) {
  const auto& p = s.controller.pid;
  control::PidSettings c;
  c.sample_period = s.simulation.sample_time;
  c.num_inputs = static_cast<int>(s.plant.inputs.size());
  c.num_outputs = static_cast<int>(s.plant.outputs.size());
  auto loop = [&](const PidLoopSpec& L) {
    control::PidLoop o;
    o.enabled = L.enabled;
    if (!L.enabled) return o;
    o.output = IndexOf(s.plant.outputs, L.output);
    if (!L.input.empty()) o.input = IndexOf(s.plant.inputs, L.input);
    o.kp = L.kp;
    o.ki = L.ki;
    o.kd = L.kd;
    o.tf = L.tf;
    o.washout = L.washout;
    o.limit = L.limit;
    return o;
  };
  c.outer = loop(p.outer);
  c.inner = loop(p.inner);
  c.yaw_damper = loop(p.yaw_damper);
  Limits(s, p.u_min, p.u_max, c.u_min, c.u_max);
  c.anti_windup = p.anti_windup == "none"               ? control::AntiWindup::kNone
                  : p.anti_windup == "back_calculation" ? control::AntiWindup::kBackCalculation
                                                        : control::AntiWindup::kClamping;
  c.tracking_time = p.tracking_time;
  c.discretisation = p.discretisation == "backward_euler" ? control::PidDiscretisation::kBackwardEuler
                                                          : control::PidDiscretisation::kTustin;
  c.initial_input = s.plant.initial_input;
  return c;
}

std::shared_ptr<estimation::KalmanFilter> BuildEstimator(const Scenario& s) {
  const auto& e = s.estimator;
  if (!e.enabled) return nullptr;
  const auto plant = ToLti(s.plant.model).model;
  const double dt = s.simulation.sample_time;
  const auto d = models::DiscretizeZoh(plant, dt);
  estimation::KalmanSettings k;
  const Index p = static_cast<Index>(e.measured.size());
  k.model = d;
  k.model.C.resize(p, plant.num_states());
  k.model.D.resize(p, plant.num_inputs());
  for (Index i = 0; i < p; ++i) {
    const int o = IndexOf(s.plant.outputs, e.measured[static_cast<std::size_t>(i)]);
    k.measured.push_back(o);
    k.model.C.row(i) = plant.C().row(o);
    k.model.D.row(i) = plant.D().row(o);
  }
  k.process_noise = estimation::DiscretiseProcessNoise(plant.A(), e.process_noise, dt);
  k.measurement_noise = e.measurement_noise;
  k.time_varying = e.mode == "time_varying";
  k.output_disturbance = e.output_disturbance;
  if (k.output_disturbance) {
    k.disturbance_noise = Matrix::Zero(p, p);
    for (Index i = 0; i < p; ++i)
      k.disturbance_noise(i, i) = e.disturbance_noise.at(e.measured[static_cast<std::size_t>(i)]);
  }
  k.initial_estimate = e.initial_estimate;
  k.initial_covariance = e.initial_covariance;
  return std::make_shared<estimation::KalmanFilter>(std::move(k));
}

}  // namespace uavmpc::scenario
