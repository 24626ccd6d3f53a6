// The L1 guidance hook and the separation recorder (mission/hooks.hpp) closing the loop around the
// mission plant integrated by CVODE, with a first-order bank lag as the inner loop (the setting of
// the guidance layer's own L1 tests, docs/guidance.md §5, so the figures can be compared).
#include <catch2/catch.hpp>
#include <cmath>

#include "core/constants.hpp"
#include "mission/flight_plant.hpp"
#include "mission/hooks.hpp"
#include "plant_ode.hpp"

using namespace uavmpc;
using guidance::Vec2;

namespace {

// phi_dot = (phi_cmd - phi)/tau: one state (phi), one input (the command), one output (phi).
mission::FlightPlant LagPlant(double tau, double airspeed) {
  Matrix A(1, 1), B(1, 1), C(1, 1), D = Matrix::Zero(1, 1);
  A << -1.0 / tau;
  B << 1.0 / tau;
  C << 1.0;
  return mission::FlightPlant(models::ContinuousLti(A, B, C, D), 1,
                              mission::BankSource{mission::BankSource::Kind::kState, 0, 1.0},
                              mission::FlightParameters{airspeed, 0.0, 0.0});
}

std::vector<guidance::Waypoint> Line(double length) {
  guidance::Waypoint a, b;
  b.position = Vec2(length, 0.0);
  return {a, b};
}

struct Flight {
  std::vector<double> t, cross_track, heading_error, bank, radius_error;
};

// Samples every dt: the hook writes the reference window (1 x 5), the "controller" applies its
// first column as the bank command, held over the sample.
Flight Fly(const mission::FlightPlant& plant, sim::SampleHook& hook, const Vector& x0, double duration, double dt,
           const Vec2& centre = Vec2::Zero()) {
  mission_test::HeldInputOde ode(plant, Vector::Zero(1));
  ode::IntegratorSettings settings;
  settings.relative_tolerance = 1e-10;
  settings.absolute_tolerance = 1e-10;
  ode::CvodeIntegrator integrator(ode, settings);
  Vector x = x0;
  Matrix reference = Matrix::Zero(1, 5);
  Vector out(static_cast<Index>(hook.columns().size()));
  hook.Reset();
  Flight f;
  const int steps = static_cast<int>(std::lround(duration / dt));
  for (int k = 0; k <= steps; ++k) {
    const double t = k * dt;
    hook.OnSample(k, t, x, reference, out);
    for (Index j = 1; j < reference.cols(); ++j) REQUIRE(reference(0, j) == reference(0, 0));
    f.t.push_back(t);
    f.cross_track.push_back(out(0));
    f.heading_error.push_back(out(1));
    f.bank.push_back(x(0));
    f.radius_error.push_back((x.segment<2>(1) - centre).norm());
    if (k == steps) break;
    ode.input()(0) = reference(0, 0);
    integrator.Reset(t, x);
    x = integrator.AdvanceTo((k + 1) * dt);
  }
  return f;
}
}  // namespace

TEST_CASE("L1 hook: 60 m straight-line offset capture (first-order bank lag 0.5 s)", "[mission]") {
  const double v = 19.0;
  const auto plant = LagPlant(0.5, v);
  mission::L1HookSettings s;
  s.north_index = plant.north_index();
  s.airspeed = v;
  mission::L1GuidanceHook hook(guidance::Path::Route(Line(5000.0), false), s);
  CHECK(hook.columns() == std::vector<std::string>{"cross_track", "heading_error", "along_track", "bank_command"});
  Vector x0(4);
  x0 << 0.0, 0.0, -60.0, 0.0;  // 60 m left of the line heading north along it
  const Flight f = Fly(plant, hook, x0, 60.0, 0.02);
  CHECK(f.cross_track.front() == Approx(-60.0));
  // Capture: |e_y| <= 1 m from then on.
  double capture = -1.0, overshoot = 0.0, peak_bank = 0.0;
  for (std::size_t k = 0; k < f.t.size(); ++k) {
    if (std::abs(f.cross_track[k]) > 1.0)
      capture = -1.0;
    else if (capture < 0)
      capture = f.t[k];
    overshoot = std::max(overshoot, f.cross_track[k]);
    peak_bank = std::max(peak_bank, std::abs(f.bank[k]));
  }
  CAPTURE(capture, overshoot, peak_bank * 180.0 / kPi);
  // docs/guidance.md §5 (RK4, the same loop): capture 14.3 s, overshoot 1.7 m, peak bank 29.5 deg.
  CHECK(capture == Approx(14.3).margin(0.2));
  CHECK(overshoot == Approx(1.7).margin(0.2));
  CHECK(peak_bank * 180.0 / kPi == Approx(29.5).margin(0.5));
  CHECK(std::abs(f.cross_track.back()) < 0.05);
  CHECK(std::abs(f.heading_error.back()) < 1e-3);
}

TEST_CASE("L1 hook: loiter radius error after capture stays below 1 m in calm air", "[mission]") {
  const double v = 19.0;
  const auto plant = LagPlant(0.5, v);
  mission::L1HookSettings s;
  s.north_index = plant.north_index();
  s.airspeed = v;
  const Vec2 centre(300.0, 0.0);
  mission::L1GuidanceHook hook(guidance::Path::Orbit(centre, 120.0, guidance::TurnDirection::kClockwise), s);
  const Flight f = Fly(plant, hook, Vector::Zero(4), 120.0, 0.02, centre);
  double worst = 0.0;
  for (std::size_t k = 0; k < f.t.size(); ++k)
    if (f.t[k] >= 60.0) worst = std::max(worst, std::abs(f.radius_error[k] - 120.0));
  CAPTURE(worst);
  CHECK(worst < 1.0);
}

TEST_CASE("Separation hook: signed distance to obstacles and intruders, margin included", "[mission]") {
  std::vector<mission::NamedRegion> obstacles{{"mast", guidance::KeepOutRegion::Disc({100.0, 40.0}, 10.0, 5.0)}};
  std::vector<mission::NamedIntruder> intruders{
      {"cessna", guidance::Intruder::ConstantVelocity({500.0, 0.0}, {-20.0, 0.0}, 0.0, 50.0), 10.0}};
  mission::SeparationHook hook(obstacles, intruders, 1);
  CHECK(hook.columns() == std::vector<std::string>{"separation_mast", "separation_cessna"});
  Vector x(4), out(2);
  x << 0.3, 100.0, 0.0, 0.0;  // north 100, east 0
  Matrix reference = Matrix::Zero(1, 3);
  hook.OnSample(0, 10.0, x, reference, out);
  CHECK(out(0) == Approx(40.0 - 15.0));
  CHECK(out(1) == Approx(200.0 - 60.0));  // intruder at north 300 at t = 10
  CHECK(reference.isZero());
}
