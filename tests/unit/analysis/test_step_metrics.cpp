// Tests of lib/analysis/step_metrics: closed-form step responses and hand-computed integrals.
#include <catch2/catch.hpp>
#include <cmath>
#include <functional>

#include "analysis/step_metrics.hpp"
#include "core/error.hpp"
#include "core/types.hpp"

using uavmpc::Index;
using uavmpc::InvalidArgument;
using uavmpc::Vector;
using namespace uavmpc::analysis;

namespace {

const double kPi = std::acos(-1.0);

Vector Grid(double t0, double t1, Index n) { return Vector::LinSpaced(n, t0, t1); }

Vector Sample(const Vector& t, const std::function<double(double)>& f) {
  Vector y(t.size());
  for (Index k = 0; k < t.size(); ++k) y[k] = f(t[k]);
  return y;
}

/// Root of a monotone function on [a, b] by bisection (independent of the code under test).
double Bisect(const std::function<double(double)>& f, double a, double b) {
  double fa = f(a);
  for (int i = 0; i < 200; ++i) {
    const double m = 0.5 * (a + b);
    const double fm = f(m);
    if ((fm > 0) == (fa > 0)) {
      a = m;
      fa = fm;
    } else {
      b = m;
    }
  }
  return 0.5 * (a + b);
}

/// Unit step response of wn^2 / (s^2 + 2 zeta wn s + wn^2), 0 < zeta < 1.
double SecondOrder(double t, double zeta, double wn) {
  const double wd = wn * std::sqrt(1.0 - zeta * zeta);
  return 1.0 - std::exp(-zeta * wn * t) * (std::cos(wd * t) + zeta / std::sqrt(1.0 - zeta * zeta) * std::sin(wd * t));
}

}  // namespace

TEST_CASE("StepInfo: first-order lag matches T ln 9 and T ln 50", "[analysis][step]") {
  const double T = 2.0;
  const Vector t = Grid(0.0, 40.0, 200001);
  const Vector y = Sample(t, [&](double s) { return 1.0 - std::exp(-s / T); });
  const StepInfo si = ComputeStepInfo(t, y, 0.0, 1.0);
  CHECK(si.rise_time == Approx(T * std::log(9.0)).margin(1e-7));
  CHECK(si.settling_time == Approx(T * std::log(50.0)).margin(1e-7));
  // Peak error is |y(0) - 1| = 1, so the 2 % transient band equals the settling band here.
  CHECK(si.transient_time == Approx(T * std::log(50.0)).margin(1e-7));
  CHECK(si.overshoot == 0.0);
  CHECK(si.undershoot == 0.0);
  CHECK(si.settling_min == Approx(0.9).margin(1e-12));  // the interpolated crossing point
  CHECK(si.settling_max == Approx(1.0 - std::exp(-20.0)).margin(1e-12));
  CHECK(si.peak == Approx(1.0 - std::exp(-20.0)).margin(1e-12));
  CHECK(si.peak_time == Approx(40.0));
  CHECK(si.steady_state_error == Approx(std::exp(-20.0)).margin(1e-15));
}

TEST_CASE("StepInfo: custom threshold and rise limits", "[analysis][step]") {
  const double T = 0.5;
  const Vector t = Grid(0.0, 10.0, 100001);
  const Vector y = Sample(t, [&](double s) { return 1.0 - std::exp(-s / T); });
  StepInfoOptions opt;
  opt.settling_threshold = 0.05;
  opt.rise_low = 0.05;
  opt.rise_high = 0.95;
  const StepInfo si = ComputeStepInfo(t, y, 0.0, 1.0, opt);
  CHECK(si.rise_time == Approx(T * std::log(0.95 / 0.05)).margin(1e-7));
  CHECK(si.settling_time == Approx(T * std::log(20.0)).margin(1e-7));
}

TEST_CASE("StepInfo: underdamped second order overshoot and peak time", "[analysis][step]") {
  const double zeta = 0.3;
  const double wn = 2.0;
  const double wd = wn * std::sqrt(1.0 - zeta * zeta);
  const Vector t = Grid(0.0, 30.0, 300001);  // h = 1e-4
  const Vector y = Sample(t, [&](double s) { return SecondOrder(s, zeta, wn); });
  const StepInfo si = ComputeStepInfo(t, y, 0.0, 1.0);
  const double os = 100.0 * std::exp(-zeta * kPi / std::sqrt(1.0 - zeta * zeta));
  CHECK(si.overshoot == Approx(os).margin(1e-6));
  CHECK(si.peak_time == Approx(kPi / wd).margin(1e-4));
  CHECK(si.peak == Approx(1.0 + os / 100.0).margin(1e-8));
  CHECK(si.settling_max == Approx(1.0 + os / 100.0).margin(1e-8));
  CHECK(si.undershoot == 0.0);
  // First undershoot below 1 after the peak (second extremum at 2 pi / wd).
  CHECK(si.settling_min == Approx(1.0 - std::exp(-zeta * wn * 2.0 * kPi / wd)).margin(1e-8));
  // Settling time: the exact response is on the 2 % band boundary there and inside afterwards.
  REQUIRE(std::isfinite(si.settling_time));
  CHECK(std::abs(SecondOrder(si.settling_time, zeta, wn) - 1.0) == Approx(0.02).margin(1e-7));
  const Vector later = Grid(si.settling_time + 1e-3, 30.0, 50000);
  CHECK(((Sample(later, [&](double s) { return SecondOrder(s, zeta, wn); }).array() - 1.0).abs() <= 0.02).all());
  // ...and outside it shortly before (it is the last exit).
  const Vector before = Grid(si.settling_time - 1.0, si.settling_time - 1e-3, 2000);
  CHECK(((Sample(before, [&](double s) { return SecondOrder(s, zeta, wn); }).array() - 1.0).abs() > 0.02).any());
  // Rise time 10 % -> 90 %: first crossings found by bisection on the exact response.
  const double t10 = Bisect([&](double s) { return SecondOrder(s, zeta, wn) - 0.1; }, 0.0, kPi / wd);
  const double t90 = Bisect([&](double s) { return SecondOrder(s, zeta, wn) - 0.9; }, 0.0, kPi / wd);
  CHECK(si.rise_time == Approx(t90 - t10).margin(1e-7));
}

TEST_CASE("StepInfo: negative step measures overshoot in the step direction", "[analysis][step]") {
  const double zeta = 0.3;
  const double wn = 2.0;
  const Vector t = Grid(0.0, 30.0, 300001);
  const double y0 = 3.0;
  const double yf = -1.0;  // Delta = -4
  const Vector s = Sample(t, [&](double x) { return SecondOrder(x, zeta, wn); });
  const Vector y = (y0 + (yf - y0) * s.array()).matrix();
  const StepInfo neg = ComputeStepInfo(t, y, y0, yf);
  const StepInfo pos = ComputeStepInfo(t, s, 0.0, 1.0);
  const double os = 100.0 * std::exp(-zeta * kPi / std::sqrt(1.0 - zeta * zeta));
  CHECK(neg.overshoot == Approx(os).margin(1e-6));
  CHECK(neg.overshoot > 30.0);
  CHECK(neg.undershoot == 0.0);
  CHECK(neg.rise_time == Approx(pos.rise_time).margin(1e-9));
  CHECK(neg.settling_time == Approx(pos.settling_time).margin(1e-9));
  CHECK(neg.transient_time == Approx(pos.transient_time).margin(1e-9));
  CHECK(neg.peak == Approx(4.0 * (1.0 + os / 100.0)).margin(1e-7));  // max |y - y_init|
  CHECK(neg.peak_time == Approx(pos.peak_time).margin(1e-12));
  CHECK(neg.settling_min == Approx(yf - 4.0 * os / 100.0).margin(1e-7));
  CHECK(neg.settling_max ==
        Approx(y0 + (yf - y0) * (1.0 - std::exp(-zeta * wn * 2.0 * kPi / (wn * std::sqrt(1 - zeta * zeta)))))
            .margin(1e-7));
  CHECK(neg.steady_state_error == Approx(yf - y[y.size() - 1]));
}

TEST_CASE("StepInfo: nonzero y_init and a record starting at t0 != 0", "[analysis][step]") {
  const double T = 1.5;
  const double t0 = 10.0;
  const Vector t = Grid(t0, t0 + 30.0, 150001);
  const Vector y = Sample(t, [&](double s) { return 5.0 + 2.0 * (1.0 - std::exp(-(s - t0) / T)); });
  const StepInfo si = ComputeStepInfo(t, y, 5.0, 7.0);
  CHECK(si.rise_time == Approx(T * std::log(9.0)).margin(1e-7));
  CHECK(si.settling_time == Approx(T * std::log(50.0)).margin(1e-7));  // measured from t(0)
  CHECK(si.peak == Approx(2.0 * (1.0 - std::exp(-20.0))).margin(1e-12));
  CHECK(si.peak_time == Approx(30.0));
  CHECK(si.settling_min == Approx(5.0 + 0.9 * 2.0).margin(1e-12));
  CHECK(si.overshoot == 0.0);
  CHECK(si.undershoot == 0.0);
}

TEST_CASE("StepInfo: non-minimum-phase (1-s)/(s+1)^2 undershoot", "[analysis][step]") {
  // y(t) = 1 - (1 + 2t) e^{-t}; minimum at t = 1/2, y = 1 - 2 e^{-1/2}; y < 1 for all t.
  const auto f = [](double s) { return 1.0 - (1.0 + 2.0 * s) * std::exp(-s); };
  const Vector t = Grid(0.0, 25.0, 250001);
  const Vector y = Sample(t, f);
  const StepInfo si = ComputeStepInfo(t, y, 0.0, 1.0);
  CHECK(si.undershoot == Approx(100.0 * (2.0 * std::exp(-0.5) - 1.0)).margin(1e-6));
  CHECK(si.overshoot == 0.0);
  const double t10 = Bisect([&](double s) { return f(s) - 0.1; }, 0.5, 25.0);
  const double t90 = Bisect([&](double s) { return f(s) - 0.9; }, 0.5, 25.0);
  CHECK(si.rise_time == Approx(t90 - t10).margin(1e-7));
  const double ts = Bisect([&](double s) { return (1.0 + 2.0 * s) * std::exp(-s) - 0.02; }, 0.5, 25.0);
  CHECK(si.settling_time == Approx(ts).margin(1e-7));
  // Peak of |y - y_init| is near the end (|min| = 0.213 < 1).
  CHECK(si.peak == Approx(f(25.0)).margin(1e-12));
  // Transient band is relative to the peak error max |y - 1| = max (1+2t)e^{-t} = 2 e^{-1/2} (t =
  // 1/2).
  const double tt =
      Bisect([&](double s) { return (1.0 + 2.0 * s) * std::exp(-s) - 0.02 * 2.0 * std::exp(-0.5); }, 0.5, 25.0);
  CHECK(si.transient_time == Approx(tt).margin(1e-7));
}

TEST_CASE("StepInfo: undefined indices are NaN", "[analysis][step]") {
  SECTION("sustained oscillation never settles") {
    const Vector t = Grid(0.0, 20.0, 2001);
    const Vector y = Sample(t, [](double s) { return 1.0 + 0.5 * std::sin(s + 0.3); });
    const StepInfo si = ComputeStepInfo(t, y, 0.0, 1.0);
    CHECK(std::isnan(si.settling_time));
    CHECK(std::isfinite(si.rise_time));
    CHECK(si.overshoot == Approx(50.0).margin(1e-3));
  }
  SECTION("slow ramp never rises and never settles") {
    const Vector t = Grid(0.0, 5.0, 501);
    const Vector y = t / 10.0;
    const StepInfo si = ComputeStepInfo(t, y, 0.0, 1.0);
    CHECK(std::isnan(si.rise_time));
    CHECK(std::isnan(si.settling_time));
    CHECK(std::isnan(si.transient_time));
    CHECK(std::isnan(si.settling_min));
    CHECK(std::isnan(si.settling_max));
    CHECK(si.overshoot == 0.0);
    CHECK(si.steady_state_error == Approx(0.5));
  }
  SECTION("y_final == y_init") {
    const Vector t = Grid(0.0, 5.0, 51);
    const Vector y = Sample(t, [](double s) { return 2.0 + std::exp(-s) * std::sin(3 * s); });
    const StepInfo si = ComputeStepInfo(t, y, 2.0, 2.0);
    CHECK(std::isnan(si.rise_time));
    CHECK(std::isnan(si.settling_time));
    CHECK(std::isnan(si.overshoot));
    CHECK(std::isnan(si.undershoot));
    CHECK(std::isnan(si.settling_min));
    CHECK(std::isfinite(si.transient_time));
    CHECK(std::isfinite(si.peak));
  }
  SECTION("already settled from the start") {
    const Vector t = Grid(0.0, 1.0, 11);
    const Vector y = Vector::Constant(11, 1.0);
    const StepInfo si = ComputeStepInfo(t, y, 0.0, 1.0);
    CHECK(si.settling_time == 0.0);
    CHECK(si.rise_time == 0.0);
  }
}

TEST_CASE("StepInfo: coarse samples interpolate the last band exit exactly", "[analysis][step]") {
  // Piecewise linear: exits the 2 % band (|y-1| <= 0.02) between t=2 (y=1.1) and t=3 (y=1.0).
  Vector t(4), y(4);
  t << 0, 1, 2, 3;
  y << 0, 0.5, 1.1, 1.0;
  const StepInfo si = ComputeStepInfo(t, y, 0.0, 1.0);
  CHECK(si.settling_time == Approx(2.0 + 0.08 / 0.1).margin(1e-12));
  // 10 % at t = 0.2, 90 % at t = 1 + 0.4/0.6.
  CHECK(si.rise_time == Approx(1.0 + 0.4 / 0.6 - 0.2).margin(1e-12));
  CHECK(si.overshoot == Approx(10.0).margin(1e-12));
  CHECK(si.peak_time == 2.0);
}

TEST_CASE("IntegralIndices: e = exp(-t) over a long horizon", "[analysis][integral]") {
  const Vector t = Grid(0.0, 30.0, 30001);  // h = 1e-3
  const Vector r = Sample(t, [](double s) { return std::exp(-s); });
  const Vector y = Vector::Zero(t.size());
  const IntegralIndices ii = ComputeIntegralIndices(t, r, y);
  CHECK(ii.iae == Approx(1.0).margin(1e-6));
  CHECK(ii.ise == Approx(0.5).margin(1e-6));
  CHECK(ii.itae == Approx(1.0).margin(1e-6));
  CHECK(ii.itse == Approx(0.25).margin(1e-6));
  // e = y - r of opposite sign gives the same indices.
  const IntegralIndices jj = ComputeIntegralIndices(t, y, r);
  CHECK(jj.iae == Approx(ii.iae));
  CHECK(jj.itse == Approx(ii.itse));
}

TEST_CASE("IntegralIndices: sign-changing piecewise-linear error, hand-computed", "[analysis][integral]") {
  // e = [2, -2, 2, 2] at t = [0, 1, 3, 4] (zero crossings at t = 0.5 and t = 2).
  // IAE = 0.5 + 2 + 2 = 5; ISE = 4/3 + 8/3 + 4 = 8;
  // ITAE = (1/12 + 5/12) + (4/3 + 8/3) + 7 = 11.5; ITSE = 2/3 + 16/3 + 14 = 20.
  // (Trapezoids without splitting would give IAE = 8.)
  Vector e(4), y(4);
  e << 2, -2, 2, 2;
  y << 1, 2, 3, 4;
  const Vector r = e + y;
  for (const double t0 : {0.0, 5.0}) {  // times are measured from t(0)
    Vector t(4);
    t << 0, 1, 3, 4;
    t.array() += t0;
    const IntegralIndices ii = ComputeIntegralIndices(t, r, y);
    CHECK(ii.iae == Approx(5.0).margin(1e-12));
    CHECK(ii.ise == Approx(8.0).margin(1e-12));
    CHECK(ii.itae == Approx(11.5).margin(1e-12));
    CHECK(ii.itse == Approx(20.0).margin(1e-12));
  }
  // A crossing that lands on a sample (e = 0 there) needs no split.
  Vector t2(3), e2(3);
  t2 << 0, 1, 2;
  e2 << -1, 0, 1;
  const IntegralIndices jj = ComputeIntegralIndices(t2, e2, Vector::Zero(3));
  CHECK(jj.iae == Approx(1.0).margin(1e-12));
  CHECK(jj.itae == Approx(1.0).margin(1e-12));  // int_0^1 t(1-t) + int_1^2 t(t-1) = 1/6 + 5/6
}

TEST_CASE("ControlEffort: zero-order hold and piecewise-linear", "[analysis][integral]") {
  Vector t(3), u(3);
  t << 0, 1, 3;
  u << 1, 2, 5;
  CHECK(ControlEffort(t, u, true) == Approx(1.0 * 1.0 + 4.0 * 2.0).margin(1e-12));  // 9
  // Piecewise-linear: (1 + 2 + 4)/3 + 2 (4 + 10 + 25)/3 = 7/3 + 26.
  CHECK(ControlEffort(t, u, false) == Approx(7.0 / 3.0 + 26.0).margin(1e-12));
  // The last sample holds over nothing under ZOH.
  u[2] = 100.0;
  CHECK(ControlEffort(t, u, true) == Approx(9.0).margin(1e-12));
  // Continuous signal: both converge to int_0^pi sin^2 = pi/2.
  const Vector tt = Grid(0.0, kPi, 100001);
  const Vector us = Sample(tt, [](double s) { return std::sin(s); });
  CHECK(ControlEffort(tt, us, false) == Approx(kPi / 2).margin(1e-8));
  CHECK(ControlEffort(tt, us, true) == Approx(kPi / 2).margin(1e-4));
}

TEST_CASE("TotalVariation", "[analysis][integral]") {
  Vector u(4);
  u << 0, 1, -1, 2;
  CHECK(TotalVariation(u) == Approx(6.0));
  CHECK(TotalVariation(Vector::Constant(1, 3.0)) == 0.0);
}

TEST_CASE("Step and integral metrics reject bad arguments", "[analysis][errors]") {
  Vector t(3), y(3), y2(2), t_flat(3), t_back(3), one(1);
  t << 0, 1, 2;
  y << 0, 1, 1;
  y2 << 0, 1;
  t_flat << 0, 1, 1;
  t_back << 0, 2, 1;
  one << 0;
  Vector y_nan = y;
  y_nan[1] = std::nan("");

  CHECK_THROWS_AS(ComputeStepInfo(t, y2, 0, 1), InvalidArgument);
  CHECK_THROWS_AS(ComputeStepInfo(t_flat, y, 0, 1), InvalidArgument);
  CHECK_THROWS_AS(ComputeStepInfo(t_back, y, 0, 1), InvalidArgument);
  CHECK_THROWS_AS(ComputeStepInfo(one, one, 0, 1), InvalidArgument);
  CHECK_THROWS_AS(ComputeStepInfo(t, y_nan, 0, 1), InvalidArgument);
  CHECK_THROWS_AS(ComputeStepInfo(t, y, 0, std::nan("")), InvalidArgument);
  StepInfoOptions bad;
  bad.settling_threshold = 0.0;
  CHECK_THROWS_AS(ComputeStepInfo(t, y, 0, 1, bad), InvalidArgument);
  bad = {};
  bad.settling_threshold = 1.0;
  CHECK_THROWS_AS(ComputeStepInfo(t, y, 0, 1, bad), InvalidArgument);
  bad = {};
  bad.rise_low = 0.9;
  bad.rise_high = 0.1;
  CHECK_THROWS_AS(ComputeStepInfo(t, y, 0, 1, bad), InvalidArgument);
  bad = {};
  bad.rise_high = 1.5;
  CHECK_THROWS_AS(ComputeStepInfo(t, y, 0, 1, bad), InvalidArgument);
  bad = {};
  bad.rise_low = -0.1;
  CHECK_THROWS_AS(ComputeStepInfo(t, y, 0, 1, bad), InvalidArgument);
  CHECK_NOTHROW(ComputeStepInfo(t, y, 0, 1));

  CHECK_THROWS_AS(ComputeIntegralIndices(t, y, y2), InvalidArgument);
  CHECK_THROWS_AS(ComputeIntegralIndices(t, y2, y), InvalidArgument);
  CHECK_THROWS_AS(ComputeIntegralIndices(t_flat, y, y), InvalidArgument);
  CHECK_THROWS_AS(ComputeIntegralIndices(one, one, one), InvalidArgument);
  CHECK_THROWS_AS(ComputeIntegralIndices(t, y_nan, y), InvalidArgument);

  CHECK_THROWS_AS(ControlEffort(t, y2, true), InvalidArgument);
  CHECK_THROWS_AS(ControlEffort(t_back, y, false), InvalidArgument);
  CHECK_THROWS_AS(ControlEffort(one, one, true), InvalidArgument);

  CHECK_THROWS_AS(TotalVariation(Vector()), InvalidArgument);
  CHECK_THROWS_AS(TotalVariation(y_nan), InvalidArgument);
}
