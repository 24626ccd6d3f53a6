// PID roll/bank autopilot: closed forms (P loop pole, derivative filter recursions), Linearize
// against the closed-loop pole, anti-windup.
#include <catch2/catch.hpp>
#include <cmath>

#include "analysis/linear_loop.hpp"
#include "control/lq/lq_design.hpp"
#include "control/pid/pid_controller.hpp"
#include "models/discretize.hpp"

using namespace uavmpc;
using namespace uavmpc::control;
using Approx = Catch::Detail::Approx;

namespace {

constexpr double kA = 19.9149, kB = 23.8289, kDt = 0.01;  // ṗ = −a p + b u (eq. 49 with its sign flipped)

PidSettings Single(double kp, double ki, double kd, double tf) {
  PidSettings s;
  s.sample_period = kDt;
  s.num_inputs = 1;
  s.num_outputs = 1;
  s.inner.enabled = true;
  s.inner.output = 0;
  s.inner.input = 0;
  s.inner.kp = kp;
  s.inner.ki = ki;
  s.inner.kd = kd;
  s.inner.tf = tf;
  return s;
}

Matrix Ref(double r) { return Matrix::Constant(1, 1, r); }

}  // namespace

TEST_CASE("PID: a P loop on a first-order plant has the closed-loop pole phi - gamma kp", "[pid]") {
  const double kp = 0.6, r = 1.0;
  const double phi = std::exp(-kA * kDt), gamma = kB * (1 - phi) / kA, pole = phi - gamma * kp;
  PidController c(Single(kp, 0, 0, 0));
  // The exact ZOH recursion of the plant: the error to the steady state shrinks by `pole` per sample.
  const double y_ss = gamma * kp * r / (1 - phi + gamma * kp);
  double y = 0.0, prev = y - y_ss;
  const Vector none(0);
  for (int k = 0; k < 30; ++k) {
    const double u = c.Step(Vector::Constant(1, y), Ref(r), none)(0);
    y = phi * y + gamma * u;
    CHECK((y - y_ss) == Approx(pole * prev).epsilon(1e-12).margin(1e-14));  // round-off of y ≈ 0.5
    prev = y - y_ss;
  }
  // Linearize: the analysed closed loop has the same pole (the other states sit at the origin).
  const auto lin = c.Linearize();
  REQUIRE(lin);
  const models::ContinuousLti plant(Matrix::Constant(1, 1, -kA), Matrix::Constant(1, 1, kB), Matrix::Identity(1, 1),
                                    Matrix::Zero(1, 1));
  const auto eig = lq::Eigenvalues(analysis::ClosedLoopMatrix(analysis::SamplePlant(plant, {0.0}, kDt), *lin));
  int at_pole = 0;
  for (const auto& z : eig) {
    if (std::abs(z - pole) < 1e-12)
      ++at_pole;
    else
      CHECK(std::abs(z) < 1e-12);
  }
  CHECK(at_pole == 1);
}

TEST_CASE("PID: the filtered derivative follows its closed-form recursion (Tustin and backward Euler)", "[pid]") {
  // u = D on a ramp y = c t (kp = ki = 0, e = 0): D_k = −kd c (1 − ρ^k), with
  // ρ = (2tf − Δt)/(2tf + Δt) (Tustin) or tf/(tf + Δt) (backward Euler).
  const double kd = 0.8, tf = 0.05, c = 2.0;
  for (auto disc : {PidDiscretisation::kTustin, PidDiscretisation::kBackwardEuler}) {
    auto s = Single(0, 0, kd, tf);
    s.discretisation = disc;
    PidController ctrl(s);
    const double rho = disc == PidDiscretisation::kTustin ? (2 * tf - kDt) / (2 * tf + kDt) : tf / (tf + kDt);
    for (int k = 0; k < 40; ++k) {
      const double y = c * k * kDt;
      const double u = ctrl.Step(Vector::Constant(1, y), Ref(y), Vector(0))(0);
      CHECK(u == Approx(-kd * c * (1 - std::pow(rho, k))).epsilon(1e-12).margin(1e-14));
    }
  }
}

TEST_CASE("PID anti-windup: after a long saturation the input leaves the limit at once (clamping, back-calculation)",
          "[pid]") {
  // PI on the first-order plant with |u| ≤ 1, an unreachable set-point (10 > b/a) for 5 s, then 0.
  const double phi = std::exp(-kA * kDt), gamma = kB * (1 - phi) / kA;
  auto recovery = [&](AntiWindup aw) {
    auto s = Single(0.5, 20.0, 0, 0);
    s.u_min = Vector::Constant(1, -1.0);
    s.u_max = Vector::Constant(1, 1.0);
    s.anti_windup = aw;
    PidController c(s);
    double y = 0.0, umax_seen = -1e9;
    int k = 0;
    for (; k < 500; ++k) {
      const double u = c.Step(Vector::Constant(1, y), Ref(10.0), Vector(0))(0);
      umax_seen = std::max(umax_seen, std::abs(u));
      y = phi * y + gamma * u;
    }
    CHECK(umax_seen <= 1.0);
    for (int j = 0; j < 1000; ++j) {
      const double u = c.Step(Vector::Constant(1, y), Ref(0.0), Vector(0))(0);
      CHECK(std::abs(u) <= 1.0);
      if (u < 1.0) return j * kDt;  // time until the input leaves the upper limit
      y = phi * y + gamma * u;
    }
    return 1e9;
  };
  const double clamp = recovery(AntiWindup::kClamping), back = recovery(AntiWindup::kBackCalculation),
               none = recovery(AntiWindup::kNone);
  CHECK(clamp <= 0.02);
  CHECK(back <= 0.05);
  // Without anti-windup the integral wound up to ≈ ki·5 s·(10 − 1.2) ≈ 880 and needs seconds to unwind.
  CHECK(none > 1.0);
}

TEST_CASE("PID cascade: the bank loop commands roll rate within its limit", "[pid]") {
  PidSettings s;
  s.sample_period = kDt;
  s.num_inputs = 1;
  s.num_outputs = 2;  // phi, p
  s.outer.enabled = true;
  s.outer.output = 0;
  s.outer.kp = 4.0;
  s.outer.limit = 1.0;
  s.inner = Single(-1.5, 0, 0, 0).inner;
  s.inner.output = 1;
  PidController c(s);
  // φ error 2 rad → rate command saturates at 1 rad/s; with p = 0.2 the aileron is −1.5·(1 − 0.2).
  Vector y(2);
  y << 0.0, 0.2;
  Matrix r = Matrix::Zero(2, 1);
  r(0, 0) = 2.0;
  CHECK(c.Step(y, r, Vector(0))(0) == Approx(-1.5 * (1.0 - 0.2)).epsilon(1e-14));
}
