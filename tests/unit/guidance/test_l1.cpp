// L1 nonlinear guidance (guidance/l1.hpp): the straight-line law against its linearised theory
// (damping zeta, natural frequency 2 pi / P), the capture of a 60 m offset with a bank lag, the
// steady offset under a bank bias with and without the cross-track integrator, loiter capture, and a
// fly-by route flown through the path tracker. Flights use the RK4 of flight.hpp.
#include <catch2/catch.hpp>
#include <cmath>
#include <complex>

#include "core/constants.hpp"
#include "core/error.hpp"
#include "flight.hpp"
#include "guidance/l1.hpp"
#include "guidance/path.hpp"

using namespace uavmpc;
using namespace uavmpc::guidance;
using guidance_test::Aircraft;
using guidance_test::AircraftState;
using guidance_test::Fly;
using guidance_test::Sample;

namespace {

L1Parameters WithoutIntegrator(double period = 17.0, double damping = 0.75) {
  L1Parameters p;
  p.period = period;
  p.damping = damping;
  p.xtrack_i_gain = 0.0;
  return p;
}

/// A north-bound line from (0, 0) to (100 km, 0) as a path; aircraft start at n = 500 m.
Path NorthLine() { return Path::Route({{Vec2(0, 0)}, {Vec2(100000, 0)}}, false); }

/// Flies the L1 law on a path through the tracker.
std::vector<Sample> FlyPath(const Path& path, const L1Parameters& params, const Aircraft& aircraft, AircraftState x0,
                            double duration, double dt = 0.02) {
  auto tracker = std::make_shared<PathTracker>(path);
  auto l1 = std::make_shared<L1Guidance>(params);
  return Fly(aircraft, x0, duration, dt, [=](double, const AircraftState& x, const Vec2& vg) {
    const TrackPoint tp = tracker->Update(x.head<2>());
    return l1->Update(x.head<2>(), vg, tp, dt).bank;
  });
}
}  // namespace

TEST_CASE("L1 commands zero bank on the line and turns back towards it from either side", "[guidance]") {
  L1Guidance l1;
  const L1Command on = l1.Line(Vec2(100, 0), Vec2(19, 0), Vec2(0, 0), Vec2(1000, 0), 0.02);
  CHECK(on.lateral_acceleration == 0.0);
  CHECK(on.bank == 0.0);
  CHECK(on.mode == L1Mode::kLine);
  CHECK(on.l1_distance == Approx(0.75 * 17.0 * 19.0 / kPi));
  CHECK((on.reference_point - Vec2(100.0 + on.l1_distance, 0.0)).norm() < 1e-9);
  CHECK(l1.Line(Vec2(100, 20), Vec2(19, 0), Vec2(0, 0), Vec2(1000, 0), 0.02).bank < 0.0);   // right of it: turn left
  CHECK(l1.Line(Vec2(100, -20), Vec2(19, 0), Vec2(0, 0), Vec2(1000, 0), 0.02).bank > 0.0);  // left of it: turn right
  // The reference point lies on the line, L1 ahead, inside the 45 deg capture cone.
  const L1Command off =
      L1Guidance(WithoutIntegrator()).Line(Vec2(100, 20), Vec2(19, 0), Vec2(0, 0), Vec2(1000, 0), 0.02);
  CHECK(off.reference_point.y() == Approx(0.0).margin(1e-9));
  CHECK((off.reference_point - Vec2(100, 20)).norm() == Approx(off.l1_distance));
  // Beyond the capture cone, the 45 deg limit: a = K V^2/L1 sin(45 deg) for a velocity along the line.
  const L1Command far =
      L1Guidance(WithoutIntegrator()).Line(Vec2(100, 500), Vec2(19, 0), Vec2(0, 0), Vec2(1000, 0), 0.02);
  CHECK(far.eta == Approx(-std::asin(0.7071)));
  CHECK(far.lateral_acceleration == Approx(-4.0 * 0.75 * 0.75 * 19.0 * 19.0 / far.l1_distance * 0.7071));
  // Far behind A and flying away: aim at A, eta clipped to 90 deg, bank at its limit.
  const L1Command behind = l1.Line(Vec2(-1000, 0), Vec2(-19, 0), Vec2(0, 0), Vec2(1000, 0), 0.02);
  CHECK(behind.mode == L1Mode::kToWaypoint);
  CHECK(std::abs(behind.eta) == Approx(0.5 * kPi));
  CHECK(std::abs(behind.bank) == Approx(45.0 * kDeg));
  // Parameters are checked.
  L1Parameters bad;
  bad.period = 0.0;
  CHECK_THROWS_AS(L1Guidance(bad), InvalidArgument);
  bad = L1Parameters{};
  bad.max_bank = 0.5 * kPi;
  CHECK_THROWS_AS(L1Guidance(bad), InvalidArgument);
  CHECK_THROWS_AS(l1.Line(Vec2(0, 0), Vec2(19, 0), Vec2(0, 0), Vec2(1, 0), -0.1), InvalidArgument);
  CHECK_THROWS_AS(l1.Loiter(Vec2(0, 0), Vec2(19, 0), Vec2(0, 0), 0.0, TurnDirection::kClockwise), InvalidArgument);
}

TEST_CASE("Linearised about a straight line the L1 loop has damping zeta and natural frequency 2 pi / P",
          "[guidance]") {
  // State (e_y, eps = chi - chi_p) with ideal bank (psi_dot = a / V, no wind):
  //   e_y' = V sin eps,  eps' = a(e_y, eps) / V.  Theory: [0 V; -w^2/V -2 zeta w], w = 2 pi / P.
  for (const double v : {12.0, 19.0, 30.0}) {
    for (const auto& [period, damping] : {std::pair{17.0, 0.75}, std::pair{10.0, 0.6}, std::pair{25.0, 0.9}}) {
      L1Guidance l1(WithoutIntegrator(period, damping));
      auto f = [&](double ey, double eps) {
        const Vec2 vg = v * CourseVector(eps);
        const double a = l1.Line(Vec2(500, ey), vg, Vec2(0, 0), Vec2(10000, 0), 0.02).lateral_acceleration;
        return Eigen::Vector2d(v * std::sin(eps), a / v);
      };
      const double h = 1e-5;
      Eigen::Matrix2d jac;
      jac.col(0) = (f(h, 0.0) - f(-h, 0.0)) / (2.0 * h);
      jac.col(1) = (f(0.0, h) - f(0.0, -h)) / (2.0 * h);
      const double w = 2.0 * kPi / period;
      Eigen::Matrix2d theory;
      theory << 0.0, v, -w * w / v, -2.0 * damping * w;
      INFO("V = " << v << " P = " << period << " zeta = " << damping);
      CHECK((jac - theory).norm() < 1e-6 * theory.norm());
      const Eigen::Vector2cd poles = jac.eigenvalues();
      for (int i = 0; i < 2; ++i) {
        CHECK(std::abs(poles(i)) == Approx(w).epsilon(1e-6));                           // natural frequency
        CHECK(-poles(i).real() / std::abs(poles(i)) == Approx(damping).epsilon(1e-6));  // damping ratio
      }
    }
  }
}

TEST_CASE("A small offset decays as the linear second-order response of the L1 theory", "[guidance]") {
  // Ideal bank, e_y(0) = 0.5 m, on course: e(t) = e0 e^{-zeta w t} (cos w_d t + zeta w / w_d sin w_d t).
  const L1Parameters params = WithoutIntegrator();
  const Aircraft aircraft;  // V = 19 m/s, ideal bank
  const double e0 = 0.5;
  const auto flight = FlyPath(NorthLine(), params, aircraft, AircraftState(500.0, e0, 0.0, 0.0), 60.0, 0.005);
  const double w = 2.0 * kPi / params.period, z = params.damping, wd = w * std::sqrt(1.0 - z * z);
  double worst = 0.0;
  for (const Sample& s : flight) {
    const double t = s.time;
    const double theory = e0 * std::exp(-z * w * t) * (std::cos(wd * t) + z * w / wd * std::sin(wd * t));
    worst = std::max(worst, std::abs(s.state(1) - theory));
  }
  INFO("largest deviation from the linear response: " << worst << " m");
  CHECK(worst < 0.005 * e0);
}

TEST_CASE("L1 captures a 60 m offset through a first-order bank lag", "[guidance]") {
  // Bank lag tau = 0.5 s, V = 19 m/s, the ArduPilot defaults (P 17 s, zeta 0.75, integrator 0.02, 45 deg).
  Aircraft aircraft;
  aircraft.bank_lag = 0.5;
  const L1Parameters params;
  const auto flight = FlyPath(NorthLine(), params, aircraft, AircraftState(500.0, 60.0, 0.0, 0.0), 120.0);
  double capture = -1.0, overshoot = 0.0, max_bank = 0.0;
  for (const Sample& s : flight) {
    if (std::abs(s.state(1)) > 1.0)
      capture = -1.0;
    else if (capture < 0.0)
      capture = s.time;
    overshoot = std::max(overshoot, -s.state(1));
    max_bank = std::max(max_bank, std::abs(s.state(3)));
  }
  INFO("capture time (|e_y| <= 1 m from then on) " << capture << " s, overshoot " << overshoot << " m, max bank "
                                                   << max_bank / kDeg << " deg");
  REQUIRE(capture > 0.0);
  CHECK(capture < 2.0 * params.period);
  CHECK(overshoot < 0.05 * 60.0);
  CHECK(max_bank <= params.max_bank + 1e-12);
  CHECK(std::abs(flight.back().state(1)) < 0.05);
}

TEST_CASE("A bank bias leaves the steady offset g tan(b) L1^2 / (K V^2), the cross-track integrator removes it",
          "[guidance]") {
  // The aircraft flies phi_cmd + b: straight flight needs a = -g tan b = -K V^2 e / L1^2.
  const double v = 19.0, bias = 2.0 * kDeg;
  Aircraft aircraft;
  auto fly = [&](const L1Parameters& params, double duration) {
    auto tracker = std::make_shared<PathTracker>(NorthLine());
    auto l1 = std::make_shared<L1Guidance>(params);
    return Fly(aircraft, AircraftState(500.0, 0.0, 0.0, 0.0), duration, 0.02,
               [=](double, const AircraftState& x, const Vec2& vg) {
                 return l1->Update(x.head<2>(), vg, tracker->Update(x.head<2>()), 0.02).bank + bias;
               });
  };
  const L1Parameters plain = WithoutIntegrator();
  const double l1_distance = L1Guidance(plain).L1Distance(v);
  const double k = 4.0 * plain.damping * plain.damping;
  const double expected = kStandardGravity * std::tan(bias) * l1_distance * l1_distance / (k * v * v);
  const auto without = fly(plain, 200.0);
  INFO("steady offset without the integrator " << without.back().state(1) << " m, theory " << expected << " m");
  CHECK(without.back().state(1) == Approx(expected).epsilon(1e-4));
  const auto with = fly(L1Parameters{}, 600.0);
  INFO("offset after 600 s with NAVL1_XTRACK_I = 0.02: " << with.back().state(1) << " m");
  CHECK(std::abs(with.back().state(1)) < 0.05 * expected);
  // The offset decays with the slow real root of the linearised loop with the integrator,
  //   lambda^3 + 2 zeta w lambda^2 + w^2 lambda + w^2 k_i = 0   (docs/guidance.md),
  // once the fast pair has died out (|eta1| < 5 deg and |I| < 0.1 throughout: the linear regime).
  const double w = 2.0 * kPi / plain.period, ki = L1Parameters{}.xtrack_i_gain;
  Eigen::Matrix3d companion;
  companion << -2.0 * plain.damping * w, -w * w, -w * w * ki, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0;
  const Eigen::Vector3cd roots = companion.eigenvalues();
  double slow = 0.0;
  for (int i = 0; i < 3; ++i) {
    if (std::abs(roots(i).imag()) < 1e-12) slow = roots(i).real();
  }
  const auto at = [&](double t) { return with[static_cast<std::size_t>(t / 0.02 + 0.5)].state(1); };
  const double rate = std::log(at(300.0) / at(150.0)) / 150.0;
  INFO("measured decay rate " << rate << " 1/s, slow root " << slow << " 1/s");
  CHECK(rate == Approx(slow).epsilon(0.01));
}

TEST_CASE("Loiter: captured from outside and inside, the aircraft settles on the radius in either direction",
          "[guidance]") {
  Aircraft aircraft;
  aircraft.bank_lag = 0.5;
  const Vec2 centre(300, -200);
  const double radius = 80.0;
  for (const TurnDirection direction : {TurnDirection::kClockwise, TurnDirection::kCounterClockwise}) {
    for (const AircraftState& x0 : {AircraftState(300 + 600, -200, 0.5 * kPi, 0.0), AircraftState(300, -200, 0.0, 0.0),
                                    AircraftState(300 - 40, -200, 0.0, 0.0)}) {
      L1Guidance l1;
      bool captured = false;
      const auto flight = Fly(aircraft, x0, 240.0, 0.02, [&](double, const AircraftState& x, const Vec2& vg) {
        const L1Command c = l1.Loiter(x.head<2>(), vg, centre, radius, direction);
        captured = captured || c.mode == L1Mode::kLoiterCircle;
        return c.bank;
      });
      double worst = 0.0;
      const double sign = direction == TurnDirection::kClockwise ? 1.0 : -1.0;
      for (const Sample& s : flight) {
        if (s.time < 180.0) continue;
        const Vec2 r = s.state.head<2>() - centre;
        worst = std::max(worst, std::abs(r.norm() - radius));
        REQUIRE(sign * Cross(r, aircraft.GroundVelocity(s.state)) > 0.0);  // going round the right way
      }
      INFO("start " << x0.transpose() << ": radius error over the last 60 s " << worst << " m");
      CHECK(captured);
      CHECK(worst < 0.1);
    }
  }
  // On the circle at the tangential speed the command is the centripetal acceleration V^2 / R.
  const L1Command on =
      L1Guidance().Loiter(centre + Vec2(radius, 0), Vec2(0, 19), centre, radius, TurnDirection::kClockwise);
  CHECK(on.mode == L1Mode::kLoiterCircle);
  CHECK(on.lateral_acceleration == Approx(19.0 * 19.0 / radius));
  CHECK(on.bank == Approx(std::atan(19.0 * 19.0 / (radius * kStandardGravity))));
}

TEST_CASE("L1 flies a fly-by route through the tracker: the loiter law on the arcs, the route completes",
          "[guidance]") {
  Aircraft aircraft;
  aircraft.bank_lag = 0.5;
  const TurnLimits limits{19.0, 30.0 * kDeg};  // fly-by radius R_min at 30 deg: 63.8 m, L1 flies them at < 45 deg
  const Path path =
      Path::Route({{Vec2(0, 0)}, {Vec2(800, 0)}, {Vec2(800, 700)}, {Vec2(100, 300)}, {Vec2(-200, 900)}}, false, limits);
  auto tracker = std::make_shared<PathTracker>(path);
  L1Guidance l1;
  double worst = 0.0;
  bool arc_used_loiter = false;
  const auto flight =
      Fly(aircraft, AircraftState(0, 0, 0, 0), 200.0, 0.02, [&](double, const AircraftState& x, const Vec2& vg) {
        const TrackPoint tp = tracker->Update(x.head<2>());
        if (!tp.complete) worst = std::max(worst, std::abs(tp.cross_track));
        const L1Command c = l1.Update(x.head<2>(), vg, tp, 0.02);
        if (tp.kind == PathSegment::Kind::kArc) {
          arc_used_loiter = arc_used_loiter || c.mode == L1Mode::kLoiterCircle;
          const L1Command direct =
              L1Guidance().Loiter(x.head<2>(), vg, tp.centre, tp.radius,
                                  tp.curvature > 0 ? TurnDirection::kClockwise : TurnDirection::kCounterClockwise);
          REQUIRE(c.lateral_acceleration == direct.lateral_acceleration);
        }
        return c.bank;
      });
  INFO("largest |e_y| along the route: " << worst << " m");
  CHECK(tracker->last().complete);
  CHECK(arc_used_loiter);
  CHECK(worst < 15.0);
}
