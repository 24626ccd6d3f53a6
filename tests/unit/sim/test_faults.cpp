// Faults mid-run (sim/fault.hpp, issue 13 item 4): each actuator fault against the exact piecewise
// solution of the plant (a fault between two samples acts from t_f exactly), with CVODE and with
// the exact propagator, and through a servo lag (the Jacobian's fault gain); the sensor faults on
// what the controller receives; a detected sensor fault hands the estimate over to the filter on
// the remaining sensors and feeds the controller C_o x̂; the MPC's reconfigured variant.
#include <catch2/catch.hpp>
#include <cmath>
#include <functional>

#include "control/controller.hpp"
#include "control/mpc/discrete_mpc_controller.hpp"
#include "estimation/kalman_filter.hpp"
#include "models/discretize.hpp"
#include "playback_controller.hpp"
#include "sim/simulator.hpp"

using namespace uavmpc;

namespace fault_test {
using test_support::Playback;

sim::SimulationSettings Run(double T, double dt) {
  sim::SimulationSettings s;
  s.duration = T;
  s.sample_period = dt;
  return s;  // the default integrator tolerances (1e-11 relative)
}

double Column(const sim::Trace& tr, Index k, const std::string& name) { return tr.at(k, tr.column(name)); }
}  // namespace fault_test
using namespace fault_test;

TEST_CASE("Actuator faults between samples: the exact piecewise solution, with CVODE and zoh", "[sim][faults]") {
  // ẋ = −a x + b u_applied, y = x; u_k = 1 + 0.1 k; the fault strikes at t_f = 0.25, mid-sample.
  const double a = 2.0, b = 3.0, dt = 0.1, tf = 0.25;
  const models::ContinuousLti m(Matrix::Constant(1, 1, -a), Matrix::Constant(1, 1, b), Matrix::Identity(1, 1),
                                Matrix::Zero(1, 1));
  auto u_of = [](int k) { return 1.0 + 0.1 * k; };
  struct Case {
    sim::ActuatorFaultKind kind;
    double value;
    std::function<double(double)> applied_after;  ///< the applied input after t_f, from the command
  };
  const double before = u_of(2);  // the command held over [0.2, 0.3): what a hold keeps
  const std::vector<Case> cases = {
      {sim::ActuatorFaultKind::kStuck, 0.3, [](double) { return 0.3; }},
      {sim::ActuatorFaultKind::kHold, 0.0, [before](double) { return before; }},
      {sim::ActuatorFaultKind::kFloat, 0.0, [](double) { return 0.0; }},
      {sim::ActuatorFaultKind::kEffectiveness, 0.4, [](double u) { return 0.4 * u; }},
  };
  for (const auto& c : cases)
    for (auto method : {ode::Method::kBdf, ode::Method::kZoh}) {
      sim::PlantModel plant{m, 1, -1, {}, Vector(), Vector(), {}, {}};
      Playback ctrl(dt, 1, 1, [&u_of](int k, int) { return u_of(k); });
      auto settings = Run(1.0, dt);
      settings.integrator.method = method;
      settings.faults.actuators.push_back({0, c.kind, tf, c.value});
      sim::SignalNames names{{"y"}, {"u"}, {}};
      names.applied_inputs = true;
      const auto result = sim::Simulate(plant, ctrl, {signals::Signal()}, {}, {}, names, settings);
      double x = 0.0;
      auto advance = [&](double h, double u) { x = b * u / a + (x - b * u / a) * std::exp(-a * h); };
      const auto& tr = result.trace;
      for (Index k = 0; k < tr.num_rows(); ++k) {
        INFO("kind " << static_cast<int>(c.kind) << ", method " << static_cast<int>(method) << ", k = " << k);
        CHECK(std::abs(Column(tr, k, "y_y") - x) <= 1e-8);
        const double u = u_of(static_cast<int>(k)), t = static_cast<double>(k) * dt;
        CHECK(Column(tr, k, "ua_u") == Approx(t < tf ? u : c.applied_after(u)).margin(1e-14));
        if (t < tf && t + dt > tf) {  // the sample interval the fault strikes in
          advance(tf - t, u);
          advance(t + dt - tf, c.applied_after(u));
        } else {
          advance(dt, t < tf ? u : c.applied_after(u));
        }
      }
    }
}

TEST_CASE("A loss of effectiveness behind a servo lag: CVODE with the Jacobian's fault gain, exactly",
          "[sim][faults]") {
  // ẋ = −a x + b·g·s, ṡ = (u − s)/τ (the servo), g = 1 before t_f and k after: a linear system on
  // each piece, solved by the matrix exponential of [x; s].
  const double a = 1.5, b = 2.0, tau = 0.05, kf = 0.5, dt = 0.1, tf = 0.35;
  const models::ContinuousLti m(Matrix::Constant(1, 1, -a), Matrix::Constant(1, 1, b), Matrix::Identity(1, 1),
                                Matrix::Zero(1, 1));
  sim::PlantModel plant{m, 1, -1, {}, Vector(), Vector(), {}, {}};
  sim::ActuatorModel servo;
  servo.time_constant = tau;
  plant.actuators = {servo};
  auto u_of = [](int k) { return std::cos(0.4 * k); };
  Playback ctrl(dt, 1, 1, [&u_of](int k, int) { return u_of(k); });
  auto settings = Run(1.5, dt);
  settings.faults.actuators.push_back({0, sim::ActuatorFaultKind::kEffectiveness, tf, kf});
  const auto result = sim::Simulate(plant, ctrl, {signals::Signal()}, {}, {}, {{"y"}, {"u"}, {}}, settings);
  REQUIRE(result.stats.integrator_method == ode::Method::kBdf);
  auto piece = [&](double g) {
    Matrix A(2, 2);
    A << -a, b * g, 0, -1 / tau;
    Matrix B(2, 1);
    B << 0, 1 / tau;
    return models::ContinuousLti(A, B, Matrix::Identity(2, 2), Matrix::Zero(2, 1));
  };
  Vector z = Vector::Zero(2);
  auto advance = [&](double h, double g, double u) {
    const auto d = models::DiscretizeZoh(piece(g), h);
    z = d.Phi * z + d.Gamma * Vector::Constant(1, u);
  };
  const auto& tr = result.trace;
  for (Index k = 0; k < tr.num_rows(); ++k) {
    CHECK(std::abs(Column(tr, k, "y_y") - z(0)) <= 1e-8);
    const double t = static_cast<double>(k) * dt, u = u_of(static_cast<int>(k));
    if (t < tf && t + dt > tf) {
      advance(tf - t, 1.0, u);
      advance(t + dt - tf, kf, u);
    } else {
      advance(dt, t < tf ? 1.0 : kf, u);
    }
  }
}

TEST_CASE("Sensor faults: dropout, freeze and bias on what the controller receives", "[sim][faults]") {
  // Three outputs of one state x (ẋ = −x + u): y_o = (o + 1) x. The faults strike at 0.25 s: from
  // the sample t = 0.3 on, output 0 reads 0.7, output 1 its reading at t = 0.2, output 2 + 0.05.
  const models::ContinuousLti m(Matrix::Constant(1, 1, -1.0), Matrix::Constant(1, 1, 1.0),
                                (Matrix(3, 1) << 1, 2, 3).finished(), Matrix::Zero(3, 1));
  sim::PlantModel plant{m, 1, -1, {}, Vector(), Vector(), {}, {}};
  Playback ctrl(0.1, 1, 3, [](int, int) { return 1.0; });
  auto settings = Run(1.0, 0.1);
  settings.faults.sensors = {{0, sim::SensorFaultKind::kDropout, 0.25, 0.7},
                             {1, sim::SensorFaultKind::kFreeze, 0.25, 0.0},
                             {2, sim::SensorFaultKind::kBias, 0.25, 0.05}};
  sim::SignalNames names{{"a", "b", "c"}, {"u"}, {}};
  names.measured_outputs = true;
  const auto result =
      sim::Simulate(plant, ctrl, {signals::Signal(), signals::Signal(), signals::Signal()}, {}, {}, names, settings);
  const auto& tr = result.trace;
  const double frozen = Column(tr, 2, "y_b");
  for (Index k = 0; k < tr.num_rows(); ++k) {
    const bool on = k >= 3;
    const Vector& seen = ctrl.measured[static_cast<std::size_t>(k)];
    CHECK(seen(0) == (on ? 0.7 : Column(tr, k, "y_a")));
    CHECK(seen(1) == (on ? frozen : Column(tr, k, "y_b")));
    CHECK(seen(2) == Approx(Column(tr, k, "y_c") + (on ? 0.05 : 0.0)).margin(1e-15));
    CHECK(Column(tr, k, "ym_a") == seen(0));  // the trace records the reading
  }
}

namespace fault_test {
/// Eq. 48 (states v, p, r, phi) with the outputs phi, r, p; its ZOH model at dt.
models::ContinuousLti Lateral() {
  Matrix A(4, 4), B(4, 2), C(3, 4);
  A << -0.7724, 0, -18.9671, 9.0867, 1.9247, -19.9149, 7.7565, 0, 69.1314, -23.8689, -2.5966, 0, 0, 1, 0, 0;
  B << 0, 2.2582, -23.8289, 1.5015, -11.7532, -15.2855, 0, 0;
  C << 0, 0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0;
  return models::ContinuousLti(A, B, C, Matrix::Zero(3, 2));
}

estimation::KalmanSettings LateralFilter(const std::vector<int>& measured, double dt) {
  const auto plant = Lateral();
  const auto d = models::DiscretizeZoh(plant, dt);
  estimation::KalmanSettings k;
  k.model = d;
  const Index p = static_cast<Index>(measured.size());
  k.model.C.resize(p, 4);
  k.model.D = Matrix::Zero(p, 2);
  for (Index i = 0; i < p; ++i) k.model.C.row(i) = plant.C().row(measured[static_cast<std::size_t>(i)]);
  k.measured = measured;
  k.process_noise = estimation::DiscretiseProcessNoise(plant.A(), Vector(Vector::Constant(4, 0.01)).asDiagonal(), dt);
  k.measurement_noise = 1e-4 * Matrix::Identity(p, p);
  k.time_varying = true;
  return k;
}
}  // namespace fault_test

TEST_CASE("Kalman filter hand-over: the filter on fewer sensors continues from the estimate and covariance",
          "[sim][faults][kalman]") {
  const double dt = 0.01;
  estimation::KalmanFilter all(LateralFilter({0, 1, 2}, dt)), two(LateralFilter({1, 2}, dt));
  Vector y(3), u(2);
  for (int k = 0; k < 20; ++k) {
    y << 0.1 * k * dt, 0.02, 0.3 * std::sin(k * dt);
    u << 0.01, -0.02;
    all.Update(y, u);
  }
  two.TakeOver(all);
  CHECK((two.estimate() - all.estimate()).norm() == 0.0);
  CHECK((two.posterior_covariance() - all.posterior_covariance()).norm() == 0.0);
  // The next update is the two-sensor filter's step from that posterior: an independent recursion.
  const auto s = LateralFilter({1, 2}, dt);
  const Vector xprior = s.model.Phi * all.estimate() + s.model.Gamma * u;
  const Matrix Pprior = s.model.Phi * all.posterior_covariance() * s.model.Phi.transpose() + s.process_noise;
  const Matrix S = s.model.C * Pprior * s.model.C.transpose() + s.measurement_noise;
  const Matrix M = Pprior * s.model.C.transpose() * S.inverse();
  y << 0.5, 0.03, 0.2;
  const Vector expected = xprior + M * (Vector(y.tail(2)) - s.model.C * xprior);
  CHECK((two.Update(y, u) - expected).norm() <= 1e-12 * expected.norm());
}

TEST_CASE("A detected sensor fault: the filter on the other sensors, the controller receives C_o x_hat",
          "[sim][faults][kalman]") {
  const double dt = 0.01, tf = 0.5, delay = 0.05;
  const auto plant_model = Lateral();
  sim::PlantModel plant{plant_model, 2, -1, {}, Vector(), Vector(), {}, {}};
  plant.initial_state = (Vector(4) << 0.5, 0.1, 0.05, 0.2).finished();
  Playback ctrl(dt, 2, 3, [](int k, int) { return 0.02 * std::sin(0.05 * k); });
  auto settings = Run(1.0, dt);
  settings.estimator = std::make_shared<estimation::KalmanFilter>(LateralFilter({0, 1, 2}, dt));
  settings.estimated_states = {"v", "p", "r", "phi"};
  settings.faults.sensors = {{0, sim::SensorFaultKind::kDropout, tf, 0.0}};
  sim::FaultDetection d;
  d.time = tf + delay;
  d.estimator = std::make_shared<estimation::KalmanFilter>(LateralFilter({1, 2}, dt));
  d.reconstructed_outputs = {0};
  settings.faults.detections = {d};
  settings.faults.output_C = plant_model.C();
  settings.faults.output_D = plant_model.D();
  sim::SignalNames names{{"phi", "r", "p"}, {"delta_a", "delta_r"}, {}};
  const auto result =
      sim::Simulate(plant, ctrl, {signals::Signal(), signals::Signal(), signals::Signal()}, {}, {}, names, settings);
  const auto& tr = result.trace;
  // An independent replay: the three-sensor filter until the detection (fed the dead reading 0 from
  // t_f on), then the two-sensor filter from its posterior.
  estimation::KalmanFilter all(LateralFilter({0, 1, 2}, dt)), two(LateralFilter({1, 2}, dt));
  bool switched = false;
  Vector u_prev = Vector::Zero(2);
  for (Index k = 0; k < tr.num_rows(); ++k) {
    const double t = Column(tr, k, "t");
    Vector y(3);
    y << (t >= tf - 1e-12 ? 0.0 : Column(tr, k, "y_phi")), Column(tr, k, "y_r"), Column(tr, k, "y_p");
    if (!switched && t >= tf + delay - 1e-12) {
      two.TakeOver(all);
      switched = true;
    }
    const Vector xhat = switched ? two.Update(y, u_prev) : all.Update(y, u_prev);
    for (int i = 0; i < 4; ++i)
      CHECK(Column(tr, k, "xhat_" + settings.estimated_states[static_cast<std::size_t>(i)]) ==
            Approx(xhat(i)).margin(1e-12));
    const Vector& seen = ctrl.measured[static_cast<std::size_t>(k)];
    CHECK(seen(0) == Approx(switched ? plant_model.C().row(0).dot(xhat) : y(0)).margin(1e-12));
    CHECK(seen(1) == y(1));
    u_prev << Column(tr, k, "u_delta_a"), Column(tr, k, "u_delta_r");
  }
  REQUIRE(switched);
  // The filter on p and r keeps the bank angle; the one still fed the dead reading loses it.
  auto settings_undetected = settings;
  settings_undetected.faults.detections.clear();
  Playback again(dt, 2, 3, [](int k, int) { return 0.02 * std::sin(0.05 * k); });
  const auto blind = sim::Simulate(plant, again, {signals::Signal(), signals::Signal(), signals::Signal()}, {}, {},
                                   names, settings_undetected);
  const Index last = tr.num_rows() - 1;
  const double error = std::abs(Column(tr, last, "xhat_phi") - Column(tr, last, "x_phi"));
  const double blind_error = std::abs(Column(blind.trace, last, "xhat_phi") - Column(blind.trace, last, "x_phi"));
  CHECK(error < 0.2 * blind_error);
}

TEST_CASE("MPC reconfiguration: the variant is the MPC designed without the lost input, and holds it",
          "[sim][faults][mpc]") {
  const double dt = 0.01;
  Matrix C(2, 4);
  C << 0, 0, 0, 1, 0, 0, 1, 0;
  const auto full = Lateral();
  const models::ContinuousLti plant(full.A(), full.B(), C, Matrix::Zero(2, 2));
  control::DiscreteMpcSettings s;
  s.sample_period = dt;
  s.design.prediction_horizon = 40;
  s.design.control_horizon = 4;
  s.design.Q = Matrix::Zero(6, 6);
  s.design.Q(4, 4) = 1.0;
  s.design.Q(5, 5) = 0.1;
  s.design.move_weight = Vector::Ones(2);
  s.u_min = Vector::Constant(2, -0.4);
  s.u_max = Vector::Constant(2, 0.4);
  Matrix B0 = plant.B();
  B0.col(0).setZero();
  control::DiscreteMpcController reconfigured(plant, s);
  control::DiscreteMpcController direct(models::ContinuousLti(plant.A(), B0, C, Matrix::Zero(2, 2)), s);
  const Vector gains = (Vector(2) << 0.0, 1.0).finished();
  const int variant = reconfigured.PrepareReconfiguration(gains);
  REQUIRE(variant == 0);
  Matrix r = Matrix::Zero(2, 41);
  r.row(0).setConstant(0.3);
  Vector x = Vector::Zero(4), y(2);
  for (int k = 0; k < 60; ++k) {
    if (k == 0) reconfigured.Reconfigure(variant);  // from the start: both are the same controller
    x(3) = 0.002 * k;
    x(1) = 0.01 * std::cos(0.1 * k);
    y = C * x;
    reconfigured.ObservePlantState(x);
    direct.ObservePlantState(x);
    const Vector u1 = reconfigured.Step(y, r, Vector());
    const Vector u2 = direct.Step(y, r, Vector());
    CHECK((u1 - u2).norm() <= 1e-12);
    CHECK(u1(0) == 0.0);  // the lost aileron is never moved
  }
  // Mid-run: the command of the failed input stays where the switch found it; the healthy one moves.
  control::DiscreteMpcController mid(plant, s);
  REQUIRE(mid.PrepareReconfiguration(gains) == 0);
  double held = 0.0, first_rudder = 0.0;
  for (int k = 0; k < 60; ++k) {
    if (k == 30) mid.Reconfigure(0);
    x(3) = 0.002 * k;
    y = C * x;
    mid.ObservePlantState(x);
    const Vector u = mid.Step(y, r, Vector());
    if (k == 29) held = u(0);
    if (k == 30) first_rudder = u(1);
    if (k >= 30) CHECK(u(0) == held);
  }
  CHECK(held != 0.0);
  CHECK(first_rudder != 0.0);
}
