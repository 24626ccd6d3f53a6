// Coordinated-turn kinematics and the path-relative error dynamics (guidance/kinematics.hpp) against
// closed forms and independent computations (a fixed-step RK4 written in the test, geometry).
#include <catch2/catch.hpp>
#include <cmath>

#include "core/constants.hpp"
#include "core/error.hpp"
#include "flight.hpp"
#include "guidance/kinematics.hpp"

using namespace uavmpc;
using namespace uavmpc::guidance;
using guidance_test::Rk4Step;

namespace {
constexpr double kG = kStandardGravity;
}  // namespace

TEST_CASE("A constant bank flies a circle of radius V^2/(g tan phi) in 2 pi V/(g tan phi)", "[guidance]") {
  const double v = 19.0;
  for (const double bank_deg : {5.0, 30.0, 45.0, 60.0, -30.0}) {
    const double bank = bank_deg * kDeg;
    const double radius = v * v / (kG * std::tan(std::abs(bank)));
    const double period = 2.0 * kPi * v / (kG * std::tan(std::abs(bank)));
    CHECK(TurnRadius(v, bank) == Approx(radius).epsilon(1e-14));
    CHECK(TurnPeriod(v, bank) == Approx(period).epsilon(1e-14));
    CHECK(TurnRate(v, bank) == Approx(kG / v * std::tan(bank)).epsilon(1e-14));

    // Integrate (n, e, psi) from the origin heading north for one period with RK4.
    const int steps = 4000;
    const double h = period / steps;
    Eigen::Vector3d x(0.0, 0.0, 0.0);
    double max_distance = 0.0, max_radius_error = 0.0;
    const Vec2 centre(0.0, bank > 0.0 ? radius : -radius);  // a right turn from north: centre to the east
    for (int k = 0; k < steps; ++k) {
      x = Rk4Step(x, h, [&](const Eigen::Vector3d& s) { return CoordinatedTurnRates(s(2), v, bank); });
      const Vec2 p = x.head<2>();
      max_distance = std::max(max_distance, p.norm());
      max_radius_error = std::max(max_radius_error, std::abs((p - centre).norm() - radius));
    }
    INFO("bank " << bank_deg << " deg: R = " << radius << " m, T = " << period << " s");
    // Radius: the diameter is the largest distance from the start; every point is R from the centre.
    CHECK(max_distance / 2.0 == Approx(radius).epsilon(1e-6));
    CHECK(max_radius_error / radius < 1e-6);
    // Period: after T the aircraft is back at the start with psi = +-2 pi.
    CHECK(x.head<2>().norm() / radius < 1e-6);
    CHECK(std::abs(std::abs(x(2)) - 2.0 * kPi) < 1e-9);
  }
}

TEST_CASE("Ground velocity and course follow the wind triangle, a turn in wind drifts by w T", "[guidance]") {
  const double v = 19.0;
  const Vec2 wind(3.0, -5.0);
  // Heading north in a wind from the north-east (blowing to the south-west... here to (3, -5)).
  CHECK(GroundVelocity(0.0, v, wind).x() == Approx(22.0));
  CHECK(GroundVelocity(0.0, v, wind).y() == Approx(-5.0));
  CHECK(GroundCourse(0.0, v, wind) == Approx(std::atan2(-5.0, 22.0)));
  CHECK(GroundCourse(0.5 * kPi, v, Vec2(0.0, 0.0)) == Approx(0.5 * kPi));
  CHECK(GroundCourse(kPi, v, Vec2(0.0, -4.0)) == Approx(-kPi + std::atan2(4.0, 19.0)));
  // A full turn in a steady wind: the air-relative circle closes, the ground track is displaced by w T.
  const double bank = 30.0 * kDeg;
  const double period = TurnPeriod(v, bank);
  const int steps = 4000;
  Eigen::Vector3d x(0.0, 0.0, 0.3);
  for (int k = 0; k < steps; ++k) {
    x = Rk4Step(x, period / steps, [&](const Eigen::Vector3d& s) { return CoordinatedTurnRates(s(2), v, bank, wind); });
  }
  CHECK((x.head<2>() - period * wind).norm() < 1e-6 * TurnRadius(v, bank));
}

TEST_CASE("Turn helpers: minimum radius, bank for a curvature, wrap and argument checks", "[guidance]") {
  CHECK(MinimumTurnRadius(19.0, 45.0 * kDeg) == Approx(19.0 * 19.0 / kG));
  CHECK(BankForCurvature(19.0, 1.0 / TurnRadius(19.0, 0.4)) == Approx(0.4));
  CHECK(BankForCurvature(19.0, -1.0 / TurnRadius(19.0, 0.4)) == Approx(-0.4));
  CHECK(std::isinf(TurnRadius(19.0, 0.0)));
  CHECK(WrapPi(3.0 * kPi) == Approx(kPi));
  CHECK(WrapPi(-kPi) == Approx(kPi));
  CHECK(WrapPi(-0.5 * kPi - 4.0 * kPi) == Approx(-0.5 * kPi));
  CHECK_THROWS_AS(TurnRate(0.0, 0.1), InvalidArgument);
  CHECK_THROWS_AS(TurnRate(19.0, 0.5 * kPi), InvalidArgument);
  CHECK_THROWS_AS(MinimumTurnRadius(19.0, 0.0), InvalidArgument);
}

TEST_CASE("The Frenet error dynamics reproduce the geometry of the kinematics about a circular path", "[guidance]") {
  // Path: a clockwise circle (curvature +1/Rp) about c; the aircraft flies a varying bank in wind.
  const double v = 19.0, rp = 150.0;
  const Vec2 c(200.0, -100.0), wind(4.0, -3.0);
  const double kappa = 1.0 / rp;
  auto bank = [](double t) { return 0.9 * std::sin(0.3 * t) + 0.2; };  // reaches 1.1 rad = 63 deg
  // Initial geometry: the aircraft 12 m inside the circle (right of the path) at bearing 0.3 rad from c.
  const double theta0 = 0.3, ey0 = 12.0, epsi0 = 0.25;
  const double chi_p0 = theta0 + 0.5 * kPi;
  Eigen::Vector4d world(c.x() + (rp - ey0) * std::cos(theta0), c.y() + (rp - ey0) * std::sin(theta0), chi_p0 + epsi0,
                        0.0);                            // (n, e, psi, t)
  Eigen::Vector4d frenet(rp * theta0, ey0, epsi0, 0.0);  // (s, e_y, e_psi, t), s from bearing 0
  auto world_rates = [&](const Eigen::Vector4d& x) {
    Eigen::Vector4d dx;
    dx << CoordinatedTurnRates(x(2), v, bank(x(3)), wind), 1.0;
    return dx;
  };
  auto frenet_rates = [&](const Eigen::Vector4d& x) {
    const double chi_p = kappa * x(0) + 0.5 * kPi;
    const PathErrorRates r = PathErrorDynamics(x(1), x(2), v, bank(x(3)), kappa, WindInPathFrame(wind, chi_p));
    return Eigen::Vector4d(r.along_track, r.cross_track, r.heading_error, 1.0);
  };
  const double h = 1e-3;
  for (int k = 0; k < 20000; ++k) {  // 20 s
    world = Rk4Step(world, h, world_rates);
    frenet = Rk4Step(frenet, h, frenet_rates);
  }
  const Vec2 r = world.head<2>() - c;
  const double theta = std::atan2(r.y(), r.x());
  const double ey = rp - r.norm();
  const double epsi = WrapPi(world(2) - (theta + 0.5 * kPi));
  CHECK(frenet(1) == Approx(ey).margin(1e-8));
  CHECK(WrapPi(frenet(2) - epsi) == Approx(0.0).margin(1e-10));
  CHECK(WrapPi(frenet(0) / rp - theta) == Approx(0.0).margin(1e-10));
}

TEST_CASE("The linearised path error dynamics are the Jacobian of the exact ones", "[guidance]") {
  const double v = 19.0;
  SECTION("Straight, wind-free flight gives the classic A, B, E") {
    const PathErrorLinearisation lin = LinearisePathError(SteadyPathFlight(v, 0.0), v);
    Eigen::Matrix2d a;
    a << 0.0, v, 0.0, 0.0;
    CHECK((lin.A - a).norm() == Approx(0.0).margin(1e-15));
    CHECK((lin.B - Eigen::Vector2d(0.0, kG / v)).norm() == Approx(0.0).margin(1e-15));
    CHECK((lin.E - Eigen::Vector2d(0.0, -v)).norm() == Approx(0.0).margin(1e-15));
    CHECK(lin.c.norm() == Approx(0.0).margin(1e-15));
  }
  SECTION("Steady flight is an equilibrium: straight and curved, with wind") {
    for (const double kappa : {0.0, 1.0 / 60.0, -1.0 / 40.0}) {
      const PathFrameWind wind{-3.0, 4.0};
      const PathErrorOperatingPoint op = SteadyPathFlight(v, kappa, wind);
      const PathErrorRates r = PathErrorDynamics(op.cross_track, op.heading_error, v, op.bank, kappa, wind);
      CHECK(r.cross_track == Approx(0.0).margin(1e-13));
      CHECK(r.heading_error == Approx(0.0).margin(1e-13));
      CHECK(op.heading_error == Approx(-std::asin(4.0 / v)));
    }
    // Curved flight at 60 deg of bank: B = g/(V cos^2 phi) = 4 g / V.
    const double kappa60 = kG * std::tan(60.0 * kDeg) / (v * v);
    const PathErrorOperatingPoint op = SteadyPathFlight(v, kappa60);
    CHECK(op.bank == Approx(60.0 * kDeg));
    CHECK(LinearisePathError(op, v).B(1) == Approx(4.0 * kG / v));
  }
  SECTION("Central differences at general operating points") {
    struct Case {
      double ey, epsi, bank, kappa, wt, wn;
    };
    for (const Case& cs : {Case{5.0, 0.3, 0.5, 1.0 / 80.0, 2.0, -3.0}, Case{-20.0, -0.7, -1.0, -1.0 / 50.0, -4.0, 1.0},
                           Case{0.0, 0.0, 1.04, 1.0 / 25.0, 0.0, 0.0}}) {
      PathErrorOperatingPoint op{cs.ey, cs.epsi, cs.bank, cs.kappa, {cs.wt, cs.wn}};
      const PathErrorLinearisation lin = LinearisePathError(op, v);
      auto f = [&](double ey, double epsi, double bank, double kappa) {
        const PathErrorRates r = PathErrorDynamics(ey, epsi, v, bank, kappa, op.wind);
        return Eigen::Vector2d(r.cross_track, r.heading_error);
      };
      const double h = 1e-6;
      Eigen::Matrix2d a;
      a.col(0) = (f(cs.ey + h, cs.epsi, cs.bank, cs.kappa) - f(cs.ey - h, cs.epsi, cs.bank, cs.kappa)) / (2 * h);
      a.col(1) = (f(cs.ey, cs.epsi + h, cs.bank, cs.kappa) - f(cs.ey, cs.epsi - h, cs.bank, cs.kappa)) / (2 * h);
      const Eigen::Vector2d b =
          (f(cs.ey, cs.epsi, cs.bank + h, cs.kappa) - f(cs.ey, cs.epsi, cs.bank - h, cs.kappa)) / (2 * h);
      const double hk = 1e-9;
      const Eigen::Vector2d e =
          (f(cs.ey, cs.epsi, cs.bank, cs.kappa + hk) - f(cs.ey, cs.epsi, cs.bank, cs.kappa - hk)) / (2 * hk);
      CHECK((lin.A - a).norm() < 1e-6);
      CHECK((lin.B - b).norm() < 1e-6);
      CHECK((lin.E - e).norm() < 1e-4);
      // The affine model is exact at the operating point.
      const Eigen::Vector2d model =
          lin.A * Eigen::Vector2d(cs.ey, cs.epsi) + lin.B * cs.bank + lin.E * cs.kappa + lin.c;
      CHECK((model - f(cs.ey, cs.epsi, cs.bank, cs.kappa)).norm() < 1e-12);
    }
  }
  CHECK_THROWS_AS(SteadyPathFlight(v, 0.0, {0.0, 20.0}), InvalidArgument);
  CHECK_THROWS_AS(PathErrorDynamics(60.0, 0.0, v, 0.0, 1.0 / 50.0), InvalidArgument);
}
