// Closed-loop simulator: CVODE against the exact ZOH solution (matrix exponential), dead time,
// disturbance inputs, the trace layout.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

#include "control/controller.hpp"
#include "core/error.hpp"
#include "models/discretize.hpp"
#include "models/transfer_function.hpp"
#include "models/transfer_matrix.hpp"
#include "playback_controller.hpp"
#include "sim/simulator.hpp"

using namespace uavmpc;
using Approx = Catch::Detail::Approx;

namespace {
using test_support::Playback;

/// The lateral roll model of eq. 49 plus a lightly damped Dutch-roll-like pair: 4 states, inputs
/// [u; d], 2 outputs.
models::ContinuousLti RollAndDutchRoll() {
  Matrix A(4, 4);
  A << -19.9149, 0, 0, 0,  //
      1, 0, 0, 0,          //
      0, 0, -2.97, 38.17,  //
      0, 0, -38.17, -2.97;
  Matrix B(4, 2);
  B << -23.8289, 0, 0, 0, 1.0, 0.3, 0, 1.0;
  Matrix C(2, 4);
  C << 1, 0, 0.5, 0, 0, 1, 0, 0.2;
  return models::ContinuousLti(A, B, C, Matrix::Zero(2, 2));
}

sim::SimulationSettings Settings(double T, double dt) {
  sim::SimulationSettings s;
  s.duration = T;
  s.sample_period = dt;
  return s;  // default integrator tolerances
}
}  // namespace

TEST_CASE("CVODE agrees with the exact ZOH solution at every sample to 1e-9 relative", "[sim]") {
  const models::ContinuousLti m = RollAndDutchRoll();
  const Matrix C = m.C();
  const double dt = 0.05;
  for (auto method : {ode::Method::kBdf, ode::Method::kAdams}) {
    sim::PlantModel plant{m, 1, -1, {}, Vector(), Vector(), {}, {}};
    Playback ctrl(dt, 1, 2, [](int k, int) { return std::sin(0.7 * k) + (k % 7 == 0 ? 1.0 : 0.0); });
    auto settings = Settings(3.0, dt);
    settings.integrator.method = method;
    const auto result = sim::Simulate(plant, ctrl, {signals::Signal(), signals::Signal()},
                                      {signals::Signal::Step(1.0, 2.0)}, {}, {{"y1", "y2"}, {"u"}, {"d"}}, settings);
    // Exact: x_{k+1} = Φ x_k + Γ [u_k; d_k].
    const auto zoh = models::DiscretizeZoh(m, dt);
    Vector x = Vector::Zero(4);
    const auto& tr = result.trace;
    REQUIRE(tr.num_rows() == 61);
    for (Index k = 0; k < tr.num_rows(); ++k) {
      const Vector y = C * x;
      for (int o = 0; o < 2; ++o) {
        const double got = tr.at(k, tr.column(o == 0 ? "y_y1" : "y_y2"));
        CHECK(std::abs(got - y(o)) <= 1e-9 * x.norm() + 1e-12);
      }
      Vector w(2);
      w << tr.at(k, tr.column("u_u")), tr.at(k, tr.column("d_d"));
      x = zoh.Phi * x + zoh.Gamma * w;
    }
    CHECK(result.stats.integrator.steps > 0);
    CHECK(result.stats.integrator.reinitialisations >= 59);
  }
}

TEST_CASE("Input dead time: the delayed piecewise-constant input is integrated exactly", "[sim]") {
  // y = K/(T s + 1) e^{-θ s} u, θ = 0.25 s (2.5 samples): exact solution by sub-interval exponentials.
  const double K = 2.0, T = 0.3, dt = 0.1, theta = 0.25;
  const auto m = models::ToStateSpace({{K}, {T, 1.0}, 0.0});
  sim::PlantModel plant{m, 1, -1, {theta}, Vector(), Vector(), {}, {}};
  auto u_of = [](int k) { return k < 0 ? 0.0 : std::cos(0.5 * k) + 0.5; };
  Playback ctrl(dt, 1, 1, [&](int k, int) { return u_of(k); });
  const auto result = sim::Simulate(plant, ctrl, {signals::Signal()}, {}, {}, {{"y"}, {"u"}, {}}, Settings(4.0, dt));
  double y = 0;  // y(t) itself is the state up to a constant factor: ẏ = (K u − y)/T
  auto advance = [&](double h, double u) { y = K * u + (y - K * u) * std::exp(-h / T); };
  const auto& tr = result.trace;
  for (Index k = 0; k < tr.num_rows(); ++k) {
    CHECK(tr.at(k, tr.column("y_y")) == Approx(y).margin(1e-10).epsilon(1e-9));
    // Over [kΔt, (k+1)Δt] the plant sees u_{k−3} until kΔt + 0.05, then u_{k−2}.
    advance(0.05, u_of(static_cast<int>(k) - 3));
    advance(0.05, u_of(static_cast<int>(k) - 2));
  }
}

TEST_CASE("Trace layout, sample count and time column", "[sim]") {
  CHECK(sim::NumSamples(6.0, 0.1) == 61);
  CHECK(sim::NumSamples(6.05, 0.1) == 61);
  CHECK(sim::NumSamples(0.3, 0.1) == 4);
  CHECK(sim::SampleTime(3, 0.1) == 0.3);
  const auto cols = sim::TraceColumns({{"p"}, {"delta_a"}, {"D"}});
  CHECK(cols == std::vector<std::string>{"t", "r_p", "y_p", "u_delta_a", "du_delta_a", "d_D", "qp_status",
                                         "qp_iterations", "qp_active"});
}

TEST_CASE("A static plant (no states) is simulated", "[sim]") {
  const models::ContinuousLti m(Matrix(0, 0), Matrix(0, 1), Matrix(1, 0), Matrix::Constant(1, 1, 3.0));
  sim::PlantModel plant{m, 1, -1, {}, Vector(), Vector(), {}, {}};
  Playback ctrl(0.1, 1, 1, [](int k, int) { return 1.0 + k; });
  const auto result = sim::Simulate(plant, ctrl, {signals::Signal()}, {}, {}, {{"y"}, {"u"}, {}}, Settings(1.0, 0.1));
  // y(t_k) = 3 u(t_k⁻) = 3 u_{k−1}.
  CHECK(result.trace.at(0, 2) == 0.0);
  CHECK(result.trace.at(5, 2) == Approx(3.0 * 5));
}

TEST_CASE("Dense output: the plant recorded between samples, exactly, without changing the samples", "[sim][dense]") {
  // y = K/(T s + 1) u with u held at 1, plus a 2.5-sample dead time on a second run: the dense
  // record is the closed-form response at every fine point; rows at t_k equal the trace's.
  const double K = 2.0, T = 0.05, dt = 0.1;
  for (double theta : {0.0, 0.25}) {
    const auto m = models::ToStateSpace({{K}, {T, 1.0}, 0.0});
    sim::PlantModel plant{m, 1, -1, {theta}, Vector(), Vector(), {}, {}};
    Playback ctrl(dt, 1, 1, [](int, int) { return 1.0; });
    auto settings = Settings(1.0, dt);
    settings.dense_subdivisions = 20;
    const auto result = sim::Simulate(plant, ctrl, {signals::Signal()}, {}, {}, {{"y"}, {"u"}, {}}, settings);
    const auto& d = result.dense;
    REQUIRE(d.subdivisions == 20);
    REQUIRE(d.t.size() == 10 * 20 + 1);
    REQUIRE(d.y.cols() == 1);
    for (Index i = 0; i < d.t.size(); ++i) {
      CHECK(d.t(i) == Approx(i * dt / 20).margin(1e-12));
      const double tau = d.t(i) - theta;
      const double exact = tau <= 0 ? 0.0 : K * (1.0 - std::exp(-tau / T));
      CHECK(d.y(i, 0) == Approx(exact).margin(1e-9));
      CHECK(d.x(i, 0) * m.C()(0, 0) == Approx(d.y(i, 0)).margin(1e-15));
      CHECK(d.u(i, 0) == (tau <= 1e-12 ? 0.0 : 1.0));  // the applied (delayed) input; u(t_k⁻) at samples
    }
    for (Index k = 0; k < result.trace.num_rows(); ++k) CHECK(d.y(k * 20, 0) == result.trace.at(k, 2));
  }
}

TEST_CASE("Dense output: one subdivision is the sample record", "[sim][dense]") {
  const auto m = models::ToStateSpace({{1.0}, {0.2, 1.0}, 0.0});
  sim::PlantModel plant{m, 1, -1, {}, Vector(), Vector(), {}, {}};
  Playback ctrl(0.1, 1, 1, [](int k, int) { return std::sin(0.3 * k); });
  const auto result = sim::Simulate(plant, ctrl, {signals::Signal()}, {}, {}, {{"y"}, {"u"}, {}}, Settings(2.0, 0.1));
  REQUIRE(result.dense.t.size() == result.trace.num_rows());
  for (Index k = 0; k < result.trace.num_rows(); ++k) CHECK(result.dense.y(k, 0) == result.trace.at(k, 2));
}

TEST_CASE("Method zoh: the exact propagation agrees with CVODE to 1e-9 with dead times, substeps, dense output",
          "[sim]") {
  // The plant of the first test case; the input delayed by 0.4 Δt, turbulence-like disturbance
  // sub-steps (3 per sample), 4 dense points per sample: every piece length the simulator cuts.
  const models::ContinuousLti m = RollAndDutchRoll();
  const double dt = 0.05;
  auto run = [&](ode::Method method) {
    sim::PlantModel plant{m, 1, -1, {0.4 * dt, 0.0}, Vector(), Vector(), {}, {}};
    Playback ctrl(dt, 1, 2, [](int k, int) { return std::sin(0.7 * k) + (k % 7 == 0 ? 1.0 : 0.0); });
    auto settings = Settings(3.0, dt);
    settings.integrator.method = method;
    settings.integrator.relative_tolerance = 1e-13;
    settings.integrator.absolute_tolerance = 1e-14;
    settings.disturbance_substeps = 3;
    settings.dense_subdivisions = 4;
    signals::SignalComponent ramp;  // d(t) = 0.8 (t − 0.3) for t ≥ 0.3: a new value at every sub-step
    ramp.kind = signals::SignalComponent::Kind::kRamp;
    ramp.time = 0.3;
    ramp.value = 0.8;
    return sim::Simulate(plant, ctrl, {signals::Signal(), signals::Signal()}, {signals::Signal({ramp})}, {},
                         {{"y1", "y2"}, {"u"}, {"d"}}, settings);
  };
  const auto exact = run(ode::Method::kZoh);
  const auto cvode = run(ode::Method::kBdf);
  REQUIRE(exact.trace.num_rows() == cvode.trace.num_rows());
  const Index y1 = exact.trace.column("y_y1"), y2 = exact.trace.column("y_y2");
  double worst = 0.0;
  for (Index k = 0; k < exact.trace.num_rows(); ++k)
    for (Index c : {y1, y2}) worst = std::max(worst, std::abs(exact.trace.at(k, c) - cvode.trace.at(k, c)));
  CHECK(worst < 1e-9);
  REQUIRE(exact.dense.y.rows() == cvode.dense.y.rows());
  CHECK((exact.dense.t - cvode.dense.t).cwiseAbs().maxCoeff() == 0.0);
  CHECK((exact.dense.y - cvode.dense.y).cwiseAbs().maxCoeff() < 1e-9);
  CHECK(exact.dense.y.cwiseAbs().maxCoeff() > 0.1);  // a real response, not two zero traces
  // Piece lengths: 0.4Δt, 0.6Δt cut at the delayed switch, at Δt/3 and at the dense points Δt/4.
  CHECK(exact.stats.integrator.exponentials <= 32);
  CHECK(exact.stats.integrator.steps > 4 * 60);
  CHECK(exact.stats.integrator.rhs_evaluations == 0);
  CAPTURE(worst, exact.stats.integrator.exponentials);
}

TEST_CASE("Method zoh refuses an actuator with a state", "[sim]") {
  const auto m = models::ToStateSpace({{2.0}, {0.3, 1.0}, 0.0});
  sim::ActuatorModel rate_limited;
  rate_limited.rate_max = 1.0;
  sim::PlantModel plant{m, 1, -1, {}, Vector(), Vector(), {rate_limited}, {}};
  Playback ctrl(0.1, 1, 1, [](int, int) { return 1.0; });
  auto settings = Settings(1.0, 0.1);
  settings.integrator.method = ode::Method::kZoh;
  CHECK_THROWS_AS(sim::Simulate(plant, ctrl, {signals::Signal()}, {}, {}, {{"y"}, {"u"}, {}}, settings),
                  InvalidArgument);
}

TEST_CASE("Method auto: zoh for an LTI plant, bdf once an actuator has a state", "[sim]") {
  const auto m = models::ToStateSpace({{2.0}, {0.3, 1.0}, 0.0});
  auto run = [&](std::vector<sim::ActuatorModel> actuators) {
    sim::PlantModel plant{m, 1, -1, {}, Vector(), Vector(), std::move(actuators), {}};
    Playback ctrl(0.1, 1, 1, [](int k, int) { return k < 3 ? 1.0 : -0.5; });
    auto settings = Settings(1.0, 0.1);
    settings.integrator.method = ode::Method::kAuto;
    return sim::Simulate(plant, ctrl, {signals::Signal()}, {}, {}, {{"y"}, {"u"}, {}}, settings);
  };
  const auto ideal = run({});
  CHECK(ideal.stats.integrator_method == ode::Method::kZoh);
  CHECK(ideal.stats.integrator.exponentials == 1);
  CHECK(ideal.stats.integrator.rhs_evaluations == 0);
  sim::ActuatorModel clipped;  // a position limit alone has no state: still zoh
  clipped.max = 0.8;
  const auto limited = run({clipped});
  CHECK(limited.stats.integrator_method == ode::Method::kZoh);
  // Linear from rest: over the first 3 samples the clipped input 0.8 gives 0.8 of the response to 1.
  CHECK(limited.trace.at(3, limited.trace.column("y_y")) ==
        Approx(0.8 * ideal.trace.at(3, ideal.trace.column("y_y"))).epsilon(1e-14));
  CHECK(ideal.trace.at(3, ideal.trace.column("y_y")) > 0.5);
  sim::ActuatorModel lagged;
  lagged.time_constant = 0.05;
  const auto servo = run({lagged});
  CHECK(servo.stats.integrator_method == ode::Method::kBdf);
  CHECK(servo.stats.integrator.rhs_evaluations > 0);
}

TEST_CASE("Run health: an unstable plant ends diverged at the first sample beyond the bound", "[sim][health]") {
  // ẋ = x + u, u = 0, x(0) = 1: x(t_k) = e^{t_k}. With the bound 1e3 the first sample beyond it is
  // k* = ceil(ln(1e3)/Δt); the integration to t_k* trips the guard, samples 0 … k*−1 stand.
  const double dt = 0.1, bound = 1e3;
  const models::ContinuousLti m(Matrix::Ones(1, 1), Matrix::Ones(1, 1), Matrix::Ones(1, 1), Matrix::Zero(1, 1));
  for (auto method : {ode::Method::kZoh, ode::Method::kBdf}) {
    sim::PlantModel plant{m, 1, -1, {}, Vector::Ones(1), Vector(), {}, {}};
    Playback ctrl(dt, 1, 1, [](int, int) { return 0.0; });
    auto settings = Settings(20.0, dt);
    settings.integrator.method = method;
    settings.divergence_bound = bound;
    settings.dense_subdivisions = 4;
    settings.state_names = {"roll"};
    const auto r = sim::Simulate(plant, ctrl, {signals::Signal()}, {}, {}, {{"y"}, {"u"}, {}}, settings);
    const Index k_star = static_cast<Index>(std::ceil(std::log(bound) / dt));
    REQUIRE(r.health.diverged);
    CHECK(r.health.time == Approx(k_star * dt));
    CHECK(r.health.signal == "plant state roll");
    CHECK(r.health.value == Approx(std::exp(k_star * dt)).epsilon(1e-6));
    CHECK(r.health.bound == bound);
    CHECK(r.health.message.find("diverged at t = 7 s: plant state roll is 1096.63") != std::string::npos);
    REQUIRE(r.trace.num_rows() == k_star);
    CHECK(r.trace.at(k_star - 1, r.trace.column("y_y")) == Approx(std::exp((k_star - 1) * dt)).epsilon(1e-6));
    CHECK(r.stats.step_time_us.count() == static_cast<std::size_t>(k_star));
    // The dense record ends at the last sample that stands.
    REQUIRE(r.dense.t.size() == (k_star - 1) * 4 + 1);
    CHECK(r.dense.t(r.dense.t.size() - 1) == Approx((k_star - 1) * dt));
  }
  // A healthy run of the same plant, under the default bound, is not touched.
  sim::PlantModel plant{m, 1, -1, {}, Vector::Ones(1), Vector(), {}, {}};
  Playback ctrl(dt, 1, 1, [](int, int) { return 0.0; });
  const auto r = sim::Simulate(plant, ctrl, {signals::Signal()}, {}, {}, {{"y"}, {"u"}, {}}, Settings(5.0, dt));
  CHECK_FALSE(r.health.diverged);
  CHECK(r.trace.num_rows() == 51);
}

TEST_CASE("Run health: a NaN from the controller ends the run at that step, never reaching the plant",
          "[sim][health]") {
  const double dt = 0.1;
  const auto m = models::ToStateSpace({{1.0}, {1.0, 1.0}, 0.0});
  sim::PlantModel plant{m, 1, -1, {}, Vector(), Vector(), {}, {}};
  for (double bad : {std::nan(""), std::numeric_limits<double>::infinity()}) {
    Playback ctrl(dt, 1, 1, [bad](int k, int) { return k == 6 ? bad : 1.0; });
    const auto r = sim::Simulate(plant, ctrl, {signals::Signal()}, {}, {}, {{"y"}, {"delta_a"}, {}}, Settings(2.0, dt));
    REQUIRE(r.health.diverged);
    CHECK(r.health.signal == "controller input delta_a");
    CHECK(r.health.time == Approx(0.6));
    CHECK(r.health.message.find("not finite") != std::string::npos);
    REQUIRE(r.trace.num_rows() == 6);  // samples 0 … 5
    CHECK(r.trace.data().allFinite());
  }
  // At the very first sample there is nothing to record: a NumericalError, as before.
  Playback first(dt, 1, 1, [](int, int) { return std::nan(""); });
  CHECK_THROWS_AS(sim::Simulate(plant, first, {signals::Signal()}, {}, {}, {{"y"}, {"delta_a"}, {}}, Settings(2.0, dt)),
                  NumericalError);
}

namespace {
/// The Wood–Berry column (Wood & Berry 1973, minutes): G_ij = K_ij e^{−θ_ij s}/(τ_ij s + 1).
struct FirstOrderElement {
  double K, tau, theta;
};
const FirstOrderElement kWoodBerry[2][2] = {{{12.8, 16.7, 1.0}, {-18.9, 21.0, 3.0}},
                                            {{6.6, 10.9, 7.0}, {-19.4, 14.4, 3.0}}};
}  // namespace

TEST_CASE("Per-element dead times: the fanned-out plant against each element integrated on its own", "[sim]") {
  // The realisation over the input channels (reflux at 1 and 7 min, steam at 3 min), simulated with
  // Δt = 0.4 min so that every dead time has a fractional part (2.5, 7.5, 17.5 samples), a position limit
  // on reflux and a 50 % loss of reflux effectiveness at t_f = 2.1 min, where reflux enters the plant at
  // its smallest dead time θ_0 = 1 min (on its way to xb, 6 min later). The reference integrates every
  // element's first-order ODE by its exact exponential on a 0.05 min grid on which every switch falls,
  // with the input it sees, one valve's output delayed: v_j(t − θ_ij + θ_0j), v_j(t) = g_j(t)·clip(u_j(t −
  // θ_0j)), g_reflux = 1 before t_f, 0.5 after.
  models::TransferMatrix G{2, 2, {}};
  for (const auto& row : kWoodBerry)
    for (const auto& e : row) G.elements.push_back({{e.K}, {e.tau, 1.0}, e.theta});
  const auto r = models::MinimalRealization(G);
  REQUIRE(r.input_sources == std::vector<Index>{0, 1, 0});
  const double dt = 0.4, T = 12.0, tf = 2.1, limit = 0.6;
  auto u_of = [](int k, int j) {
    if (k < 0) return 0.0;
    return j == 0 ? 0.8 * std::cos(0.3 * k) + (k >= 5 ? 0.4 : 0.0) : 0.5 * std::sin(0.2 * k) - (k >= 9 ? 0.3 : 0.0);
  };
  for (const bool hold : {false, true})
    for (auto method : {ode::Method::kBdf, ode::Method::kZoh}) {
      INFO("method " << static_cast<int>(method) << (hold ? ", reflux held" : ", reflux at 50 %"));
      sim::PlantModel plant{r.model, 3, -1, r.input_delays, Vector(), Vector(), {}, r.input_sources};
      plant.actuators.assign(2, sim::ActuatorModel{});
      plant.actuators[0].min = -limit;
      plant.actuators[0].max = limit;
      CHECK(plant.num_commands() == 2);
      Playback ctrl(dt, 2, 2, u_of);
      auto settings = Settings(T, dt);
      settings.integrator.method = method;
      if (hold)  // frozen where the valve is at t_f: reflux's channel-0 value, clip(u(2)) (t_f − 1 = 2.75 Δt)
        settings.faults.actuators.push_back({0, sim::ActuatorFaultKind::kHold, tf, 0.0});
      else
        settings.faults.actuators.push_back({0, sim::ActuatorFaultKind::kEffectiveness, tf, 0.5});
      sim::SignalNames names{{"xd", "xb"}, {"reflux", "steam"}, {}};
      names.applied_inputs = true;
      const auto result = sim::Simulate(plant, ctrl, {signals::Signal(), signals::Signal()}, {}, {}, names, settings);
      const auto& tr = result.trace;
      REQUIRE(tr.num_rows() == 31);

      const double h = 0.05;
      double y[2][2] = {{0, 0}, {0, 0}};
      auto applied = [&](int j, double t, double theta) {
        const int k = static_cast<int>(std::floor((t - theta) / dt + 1e-9));
        const double u = u_of(k, j);
        const double theta0 = j == 0 ? 1.0 : 3.0;
        const bool faulted = j == 0 && t - theta + theta0 > tf;
        if (faulted && hold) return std::clamp(u_of(2, 0), -limit, limit);
        return (faulted ? 0.5 : 1.0) * (j == 0 ? std::clamp(u, -limit, limit) : u);
      };
      double worst = 0, worst_ua = 0;
      for (Index k = 0; k < tr.num_rows(); ++k) {
        const double tk = k * dt;
        for (int i = 0; i < 2; ++i)
          worst = std::max(worst, std::abs(tr.at(k, tr.column(i == 0 ? "y_xd" : "y_xb")) - (y[i][0] + y[i][1])));
        // ua_reflux: reflux as it enters its first channel (1 min), just after t_k.
        worst_ua = std::max(worst_ua, std::abs(tr.at(k, tr.column("ua_reflux")) - applied(0, tk + 1e-9, 1.0)));
        for (int step = 0; step < 8; ++step) {
          const double tmid = tk + (step + 0.5) * h;
          for (int i = 0; i < 2; ++i)
            for (int j = 0; j < 2; ++j) {
              const auto& e = kWoodBerry[i][j];
              const double a = e.K * applied(j, tmid, e.theta);
              y[i][j] = a + (y[i][j] - a) * std::exp(-h / e.tau);
            }
        }
      }
      CHECK(worst < 1e-9);  // measured: 2e-10 (bdf), below 1e-10 (zoh)
      CHECK(worst_ua == 0.0);
    }
}
