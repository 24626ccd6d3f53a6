// The flight-path mission plant (mission/flight_plant.hpp) integrated by CVODE against the closed
// forms of a constant-bank turn, in still air and in a steady wind, and its analytic Jacobian against
// central differences.
#include <catch2/catch.hpp>
#include <cmath>

#include "allocation_counter.hpp"
#include "core/constants.hpp"
#include "core/error.hpp"
#include "mission/flight_plant.hpp"
#include "ode/cvode_integrator.hpp"
#include "plant_ode.hpp"
#include "sim/lti_plant.hpp"

using namespace uavmpc;
using mission::BankSource;
using mission::FlightParameters;
using mission::FlightPlant;

namespace {
constexpr double kG = mission::kGravity;

// The roll model of eq. 49 (states p, phi; input delta_a): with delta_a = 0 and p(0) = 0 the bank
// stays at phi(0), a constant-bank turn of the kinematics.
models::ContinuousLti RollModel() {
  Matrix A(2, 2), B(2, 1), C(1, 2), D = Matrix::Zero(1, 1);
  A << -19.9149, 0, 1, 0;
  B << -23.8289, 0;
  C << 0, 1;
  return models::ContinuousLti(A, B, C, D);
}

ode::IntegratorSettings Tight() {
  ode::IntegratorSettings s;
  s.relative_tolerance = 1e-12;
  s.absolute_tolerance = 1e-12;
  return s;
}
}  // namespace

TEST_CASE("Mission plant: a constant bank flies a circle of radius V^2/(g tan phi) (CVODE)", "[mission]") {
  const double v = 19.0;
  for (const double bank_deg : {30.0, 45.0, 60.0, -45.0}) {
    const double bank = bank_deg * kDeg;
    const FlightPlant plant(RollModel(), 1, BankSource{BankSource::Kind::kState, 1, 1.0}, FlightParameters{v, 0, 0});
    const double radius = v * v / (kG * std::tan(std::abs(bank)));
    const double period = 2.0 * kPi * v / (kG * std::tan(std::abs(bank)));
    mission_test::HeldInputOde ode(plant, Vector::Zero(1));
    ode::CvodeIntegrator integrator(ode, Tight());
    Vector x0 = Vector::Zero(5);
    x0(1) = bank;
    integrator.Reset(0.0, x0);
    const Eigen::Vector2d centre(0.0, bank > 0 ? radius : -radius);  // right turn from north: centre east
    double worst = 0.0;
    for (int j = 1; j <= 64; ++j) {
      const Vector& x = integrator.AdvanceTo(period * j / 64.0);
      worst = std::max(worst, std::abs((x.segment<2>(2) - centre).norm() - radius));
      CHECK(x(4) == Approx(kG / v * std::tan(bank) * period * j / 64.0).margin(1e-9));
    }
    CHECK(worst < 1e-6);
    const Vector& x = integrator.state();
    CHECK(x.segment<2>(2).norm() < 1e-6);  // back at the start after one period
    CHECK(std::abs(x(4)) == Approx(2.0 * kPi).epsilon(1e-9));
    CAPTURE(bank_deg, radius, period, worst);
  }
}

TEST_CASE("Mission plant: a constant bank in a steady wind drifts by w t (closed form, CVODE)", "[mission]") {
  const double v = 19.0, wn = 3.0, we = -4.0, bank = 30.0 * kDeg, psi0 = 0.7;
  const FlightPlant plant(RollModel(), 1, BankSource{BankSource::Kind::kState, 1, 1.0}, FlightParameters{v, wn, we});
  mission_test::HeldInputOde ode(plant, Vector::Zero(1));
  ode::CvodeIntegrator integrator(ode, Tight());
  Vector x0(5);
  x0 << 0, bank, 100.0, -50.0, psi0;
  integrator.Reset(0.0, x0);
  const double omega = kG / v * std::tan(bank);
  for (const double t : {1.0, 7.5, 21.0, 60.0}) {
    const Vector& x = integrator.AdvanceTo(t);
    const double n = 100.0 + v / omega * (std::sin(psi0 + omega * t) - std::sin(psi0)) + wn * t;
    const double e = -50.0 - v / omega * (std::cos(psi0 + omega * t) - std::cos(psi0)) + we * t;
    CHECK(x(2) == Approx(n).margin(1e-6));
    CHECK(x(3) == Approx(e).margin(1e-6));
    CHECK(x(4) == Approx(psi0 + omega * t).margin(1e-9));
    // Recorded: north, east, heading, course = atan2(e_dot, n_dot).
    Vector rec(4);
    plant.Record(t, x, Vector::Zero(1), rec);
    const double psi = psi0 + omega * t;
    CHECK(rec(0) == x(2));
    CHECK(rec(1) == x(3));
    CHECK(rec(2) == x(4));
    CHECK(rec(3) == Approx(std::atan2(v * std::sin(psi) + we, v * std::cos(psi) + wn)).margin(1e-9));
  }
}

TEST_CASE("Mission plant: the analytic Jacobian equals central differences", "[mission]") {
  // The Trainer-60 lateral model (eq. 48) with one extra disturbance input on v, the bank taken from
  // an output in degrees that has a feed-through from the disturbance (to exercise d_phi).
  Matrix A(4, 4), B(4, 3), C(2, 4), D = Matrix::Zero(2, 3);
  A << -0.7724, 0, -18.9671, 9.0867, 1.9247, -19.9149, 7.7565, 0, 69.1314, -23.8689, -2.5966, 0, 0, 1, 0, 0;
  B << 0, 2.2582, 0.3, -23.8289, 1.5015, 0, -11.7532, -15.2855, 0, 0, 0, 0;
  C << 0, 0, 0, 180.0 / kPi, 0, 1, 0, 0;
  D(0, 2) = 0.5;
  const FlightPlant plant(models::ContinuousLti(A, B, C, D), 2, BankSource{BankSource::Kind::kOutput, 0, kDeg},
                          FlightParameters{19.0, 2.0, -1.0});
  CHECK(plant.num_states() == 7);
  CHECK(plant.num_control_inputs() == 2);
  CHECK(plant.num_disturbance_inputs() == 1);
  CHECK(plant.num_outputs() == 2);
  Vector x(7), w(3);
  x << 0.4, -0.1, 0.05, 0.9, 10.0, 20.0, 2.5;
  w << 0.02, -0.03, 0.7;
  CHECK(plant.Bank(x, w) == Approx(0.9 + 0.35 * kDeg).epsilon(1e-14));  // y = 0.9 rad in deg + 0.5 * 0.7
  Matrix dfdx = Matrix::Zero(7, 7), dfdw = Matrix::Zero(7, 3);
  plant.Jacobian(0.0, x, w, dfdx, dfdw);
  const double h = 1e-6;
  Vector fp(7), fm(7);
  for (int j = 0; j < 7; ++j) {
    Vector xp = x, xm = x;
    xp(j) += h, xm(j) -= h;
    plant.Derivative(0.0, xp, w, fp);
    plant.Derivative(0.0, xm, w, fm);
    CHECK(((fp - fm) / (2 * h) - dfdx.col(j)).norm() < 1e-6);
  }
  for (int j = 0; j < 3; ++j) {
    Vector wp = w, wm = w;
    wp(j) += h, wm(j) -= h;
    plant.Derivative(0.0, x, wp, fp);
    plant.Derivative(0.0, x, wm, fm);
    CHECK(((fp - fm) / (2 * h) - dfdw.col(j)).norm() < 1e-6);
  }
  Vector y(2);
  plant.Output(0.0, x, w, y);
  CHECK(y(0) == Approx(0.9 * 180.0 / kPi + 0.35).epsilon(1e-14));
}

TEST_CASE("Mission plant: invalid parameters are rejected", "[mission]") {
  CHECK_THROWS_AS(FlightPlant(RollModel(), 1, BankSource{}, FlightParameters{0.0, 0, 0}), InvalidArgument);
  CHECK_THROWS_AS(FlightPlant(RollModel(), 1, BankSource{BankSource::Kind::kState, 2, 1.0}, FlightParameters{}),
                  InvalidArgument);
  CHECK_THROWS_AS(FlightPlant(RollModel(), 1, BankSource{BankSource::Kind::kOutput, 1, 1.0}, FlightParameters{}),
                  InvalidArgument);
}

TEST_CASE("Mission plant, method zoh: a constant-bank half circle, the error O(s^4)", "[mission]") {
  // Constant bank: φ stays exact and ω = (g/V) tan φ is constant, so ψ is exact and only n, e carry
  // the RK4 (here Simpson) error. Half a period (a full one would hide it: Simpson's rule is
  // spectrally accurate on a whole period): from (0, 0) heading north to (0, 2R) heading south,
  // drifted by w·T/2 in the wind (2, −1) m/s.
  const double v = 19.0, bank = 40.0 * kDeg;
  const FlightPlant plant(RollModel(), 1, BankSource{BankSource::Kind::kState, 1, 1.0}, FlightParameters{v, 2.0, -1.0});
  const double omega = kG / v * std::tan(bank), half_period = kPi / omega, radius = v / omega;
  const int samples = 50;
  const double h = half_period / samples;
  double previous = 0.0;
  for (const double step : {h / 2, h / 4, h / 8}) {
    auto propagator = plant.MakeStepPropagator(step);
    Vector x = Vector::Zero(5);
    x(1) = bank;
    for (int k = 0; k < samples; ++k) propagator->Advance(k * h, h, Vector::Zero(1), x);
    const double error = std::hypot(x(2) - 2.0 * half_period, x(3) - (2.0 * radius - 1.0 * half_period));
    CHECK(x(4) == Approx(kPi).epsilon(1e-12));
    CHECK(x(1) == Approx(bank).epsilon(1e-12));
    CHECK(error < 1e-6 * radius);
    if (previous > 0.0) CHECK(previous / error == Approx(16.0).epsilon(0.05));  // fourth order
    previous = error;
    CAPTURE(step, error);
  }
}

TEST_CASE("Mission plant, method zoh: agrees with CVODE on a rolling manoeuvre to 1e-9", "[mission]") {
  // p, φ respond to an aileron doublet (the lateral part exact), ψ, n, e by RK4 sub-steps of 5 ms.
  const double v = 19.0, dt = 0.02;
  const FlightPlant plant(RollModel(), 1, BankSource{BankSource::Kind::kState, 1, 1.0}, FlightParameters{v, 1.0, 0.5});
  auto propagator = plant.MakeStepPropagator(0.0);  // default sub-step
  mission_test::HeldInputOde ode(plant, Vector::Zero(1));
  ode::IntegratorSettings tight = Tight();
  tight.relative_tolerance = 1e-13;
  tight.absolute_tolerance = 1e-13;
  ode::CvodeIntegrator integrator(ode, tight);
  Vector x = Vector::Zero(5), z = x;
  double worst = 0.0, max_bank = 0.0;
  for (int k = 0; k < 500; ++k) {  // 10 s
    const double t = k * dt;
    ode.input()(0) = (t < 1.0 ? -0.3 : t < 2.0 ? 0.3 : 0.0) + 0.02 * std::sin(3.0 * t);
    integrator.Reset(t, z);
    z = integrator.AdvanceTo(t + dt);
    propagator->Advance(t, dt, ode.input(), x);
    worst = std::max(worst, (x - z).cwiseAbs().maxCoeff());
    max_bank = std::max(max_bank, std::abs(x(1)));
  }
  CHECK(max_bank > 0.3);  // the manoeuvre banks
  CHECK(worst < 1e-9);
  CHECK(propagator->steps() == 4 * 500);
  CHECK(propagator->exponentials() == 2);  // Φ(s), Φ(s/2) for s = 5 ms
  CAPTURE(worst);
}

TEST_CASE("Method zoh: Advance allocates nothing once its interval lengths are known", "[mission][zoh]") {
  // Both propagators: the LTI plant's (exact) and the mission plant's (exact lateral part + RK4).
  const FlightPlant flight(RollModel(), 1, BankSource{BankSource::Kind::kState, 1, 1.0}, FlightParameters{19.0, 1, 0});
  const sim::LtiPlant lti(RollModel(), 1);
  for (const sim::Plant* plant : {static_cast<const sim::Plant*>(&flight), static_cast<const sim::Plant*>(&lti)}) {
    auto propagator = plant->MakeStepPropagator(0.0);
    Vector x = Vector::Zero(plant->num_states()), w = Vector::Constant(1, 0.1);
    propagator->Advance(0.0, 0.02, w, x);  // warm-up: the exponentials of 0.02 s (and 0.01 s)
    propagator->Advance(0.02, 0.002, w, x);
    uavmpc::testing::AllocationCounter counter;
    for (int k = 0; k < 100; ++k) propagator->Advance(0.022 + 0.02 * k, k % 2 ? 0.02 : 0.002, w, x);
    CHECK(counter.Stop() == 0);
    CHECK(x.allFinite());
    CHECK(propagator->exponentials() == (plant == &flight ? 4 : 2));  // s and s/2 for the mission plant
  }
}
