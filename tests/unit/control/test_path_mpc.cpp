// Tests of uavmpc::control::PathMpcController (docs/path-mpc.md): closed loops of the Trainer-60
// lateral model (eq. 48) with the exact coordinated-turn kinematics, integrated by CVODE
// (tests/unit/control/path_flight.hpp): capture of a straight line from a 60 m offset, a fly-by
// turn, a static keep-out disc on the path, head-on and crossing intruders; the limits at every
// sample; the designs made per curvature; no heap allocation inside Step.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "allocation_counter.hpp"
#include "control/path/path_mpc_controller.hpp"
#include "core/constants.hpp"
#include "core/error.hpp"
#include "path_flight.hpp"

namespace {

using uavmpc::kDeg;
using uavmpc::Matrix;
using uavmpc::Vector;
using uavmpc::control::PathMpcController;
using uavmpc::control::PathMpcSettings;
namespace guidance = uavmpc::guidance;
namespace tp = uavmpc::test_path;

constexpr double kV = 19.0;

/// The eastbound line (0, 0) → (0, 3000) (north, east): right of the path is south (−north).
guidance::Path EastLine() {
  std::vector<guidance::Waypoint> w(2);
  w[0].position = {0.0, 0.0};
  w[1].position = {0.0, 3000.0};
  return guidance::Path::Route(w, false);
}

/// [v, p, r, φ, n, e, ψ]: wings level, heading east, at (north, east).
Vector Start(double north, double east) {
  Vector x = Vector::Zero(7);
  x(4) = north;
  x(5) = east;
  x(6) = guidance::kPi / 2;
  return x;
}

/// Bank, roll rate, surfaces and surface rates within the limits at every sample.
void CheckLimits(const tp::FlightLog& log, const PathMpcSettings& s) {
  double bank = 0, p = 0, surface = 0, rate = 0;
  for (std::size_t i = 0; i < log.t.size(); ++i) {
    bank = std::max(bank, std::abs(log.bank[i]));
    p = std::max(p, std::abs(log.roll_rate[i]));
    surface = std::max(surface, log.inputs[i].cwiseAbs().maxCoeff());
    if (i > 0) rate = std::max(rate, (log.inputs[i] - log.inputs[i - 1]).cwiseAbs().maxCoeff() / s.sample_period);
  }
  INFO("peak bank " << bank / kDeg << " deg, roll rate " << p << " rad/s, surface " << surface << " rad, rate " << rate
                    << " rad/s");
  CHECK(bank <= s.max_bank + 1e-6);
  CHECK(p <= s.max_roll_rate + 1e-6);
  CHECK(surface <= 0.436 + 1e-9);
  CHECK(rate <= 3.5 + 1e-6);
  CHECK(log.fallbacks == 0);
}

}  // namespace

TEST_CASE("path mpc: captures a straight line from a 60 m offset within 7 s, overshoot below 2 m",
          "[control][path_mpc]") {
  const auto lat = tp::Trainer60Lateral();
  const PathMpcSettings s = tp::Eq48Settings();
  PathMpcController mpc(lat, EastLine(), s);
  REQUIRE(mpc.num_designs() == 1);
  REQUIRE(mpc.num_variables() == 9 * 2 + 2);
  const auto log = tp::Fly(mpc, lat, kV, Start(60.0, 0.0), 20.0);  // 60 m left of the path
  REQUIRE(log.cross_track.front() == Approx(-60.0));
  double capture = 0.0, overshoot = 0.0;
  for (std::size_t i = 0; i < log.t.size(); ++i) {
    if (std::abs(log.cross_track[i]) >= 2.0) capture = log.t[i] + s.sample_period;
    if (log.cross_track[i] > 0) overshoot = std::max(overshoot, log.cross_track[i]);
  }
  INFO("capture (|e_y| < 2 m from then on) " << capture << " s, overshoot " << overshoot << " m, Step "
                                             << 1e6 * log.step_seconds / log.t.size() << " us");
  CHECK(capture < 7.0);
  CHECK(overshoot <= 2.0);
  CHECK(std::abs(log.cross_track.back()) < 0.05);
  CheckLimits(log, s);
}

TEST_CASE("path mpc: a roll-only model (p and phi, aileron only) captures the line as well", "[control][path_mpc]") {
  // The roll channel of eq. 48 alone, x_l = [p, φ], u = δa: ṗ = −19.9149 p − 23.8289 δa, φ̇ = p; no
  // sideslip state (two outputs e_y, e_ψ).
  Matrix A(2, 2), B(2, 1);
  A << -19.9149, 0.0, 1.0, 0.0;
  B << -23.8289, 0.0;
  const uavmpc::models::ContinuousLti roll(A, B, Matrix::Zero(1, 2), Matrix::Zero(1, 1));
  PathMpcSettings s = tp::Eq48Settings();
  s.bank_state = 1;
  s.roll_rate_state = 0;
  s.sideslip_state = -1;
  s.u_min = Vector::Constant(1, -0.436);
  s.u_max = Vector::Constant(1, 0.436);
  s.rate_max = Vector::Constant(1, 3.5);
  PathMpcController mpc(roll, EastLine(), s);
  REQUIRE(mpc.num_variables() == 9 + 2);
  REQUIRE(mpc.design(0).model.ny == 2);
  Vector x0 = Vector::Zero(5);
  x0(2) = 60.0;
  x0(4) = guidance::kPi / 2;
  const auto log = tp::Fly(mpc, roll, kV, x0, 20.0, {}, {}, 1, 0);
  double capture = 0.0, overshoot = 0.0;
  for (std::size_t i = 0; i < log.t.size(); ++i) {
    if (std::abs(log.cross_track[i]) >= 2.0) capture = log.t[i] + s.sample_period;
    if (log.cross_track[i] > 0) overshoot = std::max(overshoot, log.cross_track[i]);
  }
  INFO("capture " << capture << " s, overshoot " << overshoot << " m");
  CHECK(capture < 7.0);
  CHECK(overshoot <= 2.0);
  double bank = 0.0;
  for (const double phi : log.bank) bank = std::max(bank, std::abs(phi));
  CHECK(bank <= s.max_bank + 1e-6);
  CHECK(log.fallbacks == 0);
}

TEST_CASE("path mpc: a fly-by turn is flown within the bank limit", "[control][path_mpc]") {
  const auto lat = tp::Trainer60Lateral();
  PathMpcSettings s = tp::Eq48Settings();
  // East 400 m, then a 90° left turn north on an arc of R_min at 35° bank (51.6 m).
  std::vector<guidance::Waypoint> w(3);
  w[0].position = {0.0, 0.0};
  w[1].position = {0.0, 400.0};
  w[2].position = {600.0, 400.0};
  const guidance::TurnLimits limits{kV, 35.0 * kDeg};
  PathMpcController mpc(lat, guidance::Path::Route(w, false, limits), s);
  REQUIRE(mpc.num_designs() == 2);  // straight and the arc
  REQUIRE(mpc.design_curvature(1) == Approx(1.0 / guidance::MinimumTurnRadius(kV, 35.0 * kDeg)));
  const auto log = tp::Fly(mpc, lat, kV, Start(0.0, 0.0), 45.0);
  double worst = 0.0, min_bank = 0.0;
  for (std::size_t i = 0; i < log.t.size(); ++i) {
    worst = std::max(worst, std::abs(log.cross_track[i]));
    min_bank = std::min(min_bank, log.bank[i]);
  }
  INFO("largest |e_y| " << worst << " m, bank " << min_bank / kDeg << " deg");
  CHECK(worst < 3.0);
  CHECK(min_bank < -30.0 * kDeg);  // a left turn at about the arc's 35°
  CHECK(log.north.back() > 450.0);
  CHECK(std::abs(log.east.back() - 400.0) < 1.0);
  CheckLimits(log, s);
}

TEST_CASE("path mpc: a loiter circle is held to 1 m after capture in calm air", "[control][path_mpc]") {
  const auto lat = tp::Trainer60Lateral();
  const PathMpcSettings s = tp::Eq48Settings();
  // R = 80 m clockwise about (0, 300): steady bank atan(V²/(gR)) = 24.7°. Start 30 m outside the
  // north point, heading east (along the circle there).
  const guidance::Vec2 centre(0.0, 300.0);
  const double R = 80.0;
  PathMpcController mpc(lat, guidance::Path::Orbit(centre, R, guidance::TurnDirection::kClockwise), s);
  REQUIRE(mpc.num_designs() == 2);
  const auto log = tp::Fly(mpc, lat, kV, Start(R + 30.0, 300.0), 90.0);
  double capture = 0.0, worst = 0.0;
  for (std::size_t i = 0; i < log.t.size(); ++i) {
    const double error = std::abs(std::hypot(log.north[i] - centre(0), log.east[i] - centre(1)) - R);
    if (error > 1.0) capture = log.t[i] + s.sample_period;
    if (log.t[i] >= 30.0) worst = std::max(worst, error);
  }
  INFO("capture to 1 m " << capture << " s, worst radius error from 30 s on " << worst << " m");
  CHECK(capture < 10.0);
  CHECK(worst <= 1.0);
  CheckLimits(log, s);
}

TEST_CASE("path mpc: a static disc on the path is passed on the right, outside its radius", "[control][path_mpc]") {
  const auto lat = tp::Trainer60Lateral();
  PathMpcSettings s = tp::Eq48Settings();
  const auto disc = guidance::KeepOutRegion::Disc({0.0, 300.0}, 40.0, 5.0);  // centre on the path
  s.regions = {disc};
  PathMpcController mpc(lat, EastLine(), s);
  REQUIRE(mpc.pass_side(0) == guidance::PassSide::kRight);  // a centre on the path: right
  REQUIRE(mpc.num_variables() == 18 + 2 + 2);
  const auto log = tp::Fly(mpc, lat, kV, Start(0.0, 0.0), 40.0, s.regions);
  double closest = 1e9, ey_at_closest = 0.0;
  for (std::size_t i = 0; i < log.t.size(); ++i) {
    const double d = std::hypot(log.north[i] - 0.0, log.east[i] - 300.0);
    if (d < closest) {
      closest = d;
      ey_at_closest = log.cross_track[i];
    }
  }
  INFO("minimum distance from the centre " << closest << " m (radius 40, margin 5), e_y there " << ey_at_closest
                                           << " m, Step " << 1e6 * log.step_seconds / log.t.size() << " us");
  CHECK(closest >= 40.0);
  CHECK(ey_at_closest > 0.0);                     // passed right (south of an eastbound path)
  CHECK(std::abs(log.cross_track.back()) < 2.0);  // back on the path
  CheckLimits(log, s);
}

TEST_CASE("path mpc: a disc beside the path is passed on the side away from its centre", "[control][path_mpc]") {
  const auto lat = tp::Trainer60Lateral();
  PathMpcSettings s = tp::Eq48Settings();
  s.regions = {guidance::KeepOutRegion::Disc({-20.0, 300.0}, 40.0, 5.0)};  // centre 20 m right of the path
  PathMpcController mpc(lat, EastLine(), s);
  REQUIRE(mpc.pass_side(0) == guidance::PassSide::kLeft);
  const auto log = tp::Fly(mpc, lat, kV, Start(0.0, 0.0), 40.0, s.regions);
  const auto closest = std::min_element(log.region_distance.begin(), log.region_distance.end());
  const std::size_t i = static_cast<std::size_t>(closest - log.region_distance.begin());
  INFO("minimum distance minus radius " << *closest << " m, e_y there " << log.cross_track[i] << " m");
  CHECK(*closest >= 0.0);
  CHECK(log.cross_track[i] < 0.0);  // left of the path
  CheckLimits(log, s);
}

TEST_CASE("path mpc: head-on and crossing intruders stay outside their keep-out radius", "[control][path_mpc]") {
  const auto lat = tp::Trainer60Lateral();
  struct Case {
    const char* name;
    guidance::Intruder intruder;
    guidance::PassSide side;
  };
  // Head-on along the path; crossing from the right (south) northwards, timed to meet at east 300 m.
  const std::vector<Case> cases{
      {"head-on", guidance::Intruder::ConstantVelocity({0.0, 600.0}, {0.0, -kV}, 0.0, 40.0),
       guidance::PassSide::kRight},
      {"crossing", guidance::Intruder::ConstantVelocity({-300.0, 300.0}, {kV, 0.0}, 0.0, 40.0),
       guidance::PassSide::kRight}};
  for (const auto& c : cases) {
    SECTION(c.name) {
      PathMpcSettings s = tp::Eq48Settings();
      s.intruders = {c.intruder};
      s.intruder_margin = 5.0;
      PathMpcController mpc(lat, EastLine(), s);
      const auto log = tp::Fly(mpc, lat, kV, Start(0.0, 0.0), 40.0, {}, s.intruders);
      const auto closest = std::min_element(log.intruder_distance.begin(), log.intruder_distance.end());
      const std::size_t i = static_cast<std::size_t>(closest - log.intruder_distance.begin());
      INFO(c.name << ": minimum separation " << *closest << " m at t = " << log.t[i] << " s (radius 40, margin 5), e_y "
                  << log.cross_track[i] << " m, Step " << 1e6 * log.step_seconds / log.t.size() << " us");
      CHECK(*closest >= 40.0);
      CHECK(mpc.pass_side(0) == c.side);
      CHECK((c.side == guidance::PassSide::kRight ? log.cross_track[i] > 0.0 : log.cross_track[i] < 0.0));
      CHECK(std::abs(log.cross_track.back()) < 2.0);
      CheckLimits(log, s);
    }
  }
}

TEST_CASE("path mpc: Step does not allocate, with keep-out rows active", "[control][path_mpc][alloc]") {
  const auto lat = tp::Trainer60Lateral();
  PathMpcSettings s = tp::Eq48Settings();
  s.regions = {guidance::KeepOutRegion::Disc({0.0, 150.0}, 40.0, 5.0),
               guidance::KeepOutRegion::Polygon({{30.0, 400.0}, {30.0, 450.0}, {-10.0, 450.0}, {-10.0, 400.0}}, 2.0)};
  s.intruders = {guidance::Intruder::ConstantVelocity({0.0, 600.0}, {0.0, -kV}, 0.0, 30.0)};
  PathMpcController mpc(lat, EastLine(), s);
  tp::LateralFlight plant(lat, kV);
  uavmpc::ode::CvodeIntegrator cvode(plant, {});
  Vector x = Start(0.0, 0.0);
  const Vector y = Vector::Zero(1), d(0);
  const Matrix r = Matrix::Zero(1, 1);
  long allocations = 0;
  for (int k = 0; k < 600; ++k) {
    mpc.ObservePlantState(x);
    Vector u;
    if (k < 5) {
      u = mpc.Step(y, r, d);
    } else {
      uavmpc::testing::AllocationCounter counter;
      const Vector& ur = mpc.Step(y, r, d);
      allocations += counter.Stop();
      u = ur;
    }
    plant.set_input(u);
    cvode.Reset(k * s.sample_period, x);
    x = cvode.AdvanceTo((k + 1) * s.sample_period);
  }
  CHECK(allocations == 0);
  CHECK(x(4) < -10.0);  // deviated right (south) round the disc on the path
}

TEST_CASE("path mpc: bad settings are rejected", "[control][path_mpc]") {
  const auto lat = tp::Trainer60Lateral();
  PathMpcSettings s = tp::Eq48Settings();
  s.bank_state = 4;
  CHECK_THROWS_AS(PathMpcController(lat, EastLine(), s), uavmpc::InvalidArgument);
  s = tp::Eq48Settings();
  s.design.laguerre_pole = {0.5, 0.5};
  CHECK_THROWS_AS(PathMpcController(lat, EastLine(), s), uavmpc::InvalidArgument);
  s = tp::Eq48Settings();
  s.roll_rate_state = -1;  // a roll-rate limit without the state
  CHECK_THROWS_AS(PathMpcController(lat, EastLine(), s), uavmpc::InvalidArgument);
  PathMpcController mpc(lat, EastLine(), tp::Eq48Settings());
  CHECK_THROWS_AS(mpc.ObservePlantState(Vector::Zero(4)), uavmpc::InvalidArgument);
}
