// Per-manoeuvre segmentation (analysis/maneuvers.hpp) against closed forms: a first-order lag
// y' = (r - y)/T driven by a doublet and by a ramp-and-hold, sampled finely, has on every step
// rise time T ln 9, 2 % settling time T ln 50 and no overshoot, whatever level the step starts
// from; the segmentation finds the changes where the reference was built to have them.
#include <catch2/catch.hpp>
#include <cmath>

#include "analysis/maneuvers.hpp"
#include "core/error.hpp"

namespace {
namespace ua = uavmpc::analysis;
using uavmpc::Index;
using uavmpc::Vector;
using Approx = Catch::Detail::Approx;

/// Samples t_k = k h of r (given) and of the lag's exact response to r held over each interval
/// (the plant at rest at y0). The lag is advanced exactly: y_{k+1} = r_k + (y_k - r_k) e^{-h/T}.
struct Record {
  Vector t, r, y;
};
template <class R>
Record Lag(double T, double h, Index K, double y0, R reference) {
  Record rec{Vector(K), Vector(K), Vector(K)};
  double y = y0;
  for (Index k = 0; k < K; ++k) {
    rec.t(k) = static_cast<double>(k) * h;
    rec.r(k) = reference(rec.t(k));
    rec.y(k) = y;
    y = rec.r(k) + (y - rec.r(k)) * std::exp(-h / T);
  }
  return rec;
}

ua::StepInfo Indices(const Record& rec, const ua::Maneuver& m) {
  const Index n = m.last - m.first + 1;
  return ua::ComputeStepInfo(rec.t.segment(m.first, n), rec.y.segment(m.first, n), rec.y(m.first), m.to);
}
}  // namespace

TEST_CASE("Manoeuvres of a doublet on a first-order lag: each step has the closed-form indices") {
  const double T = 0.25, h = 1e-3;
  // 0 -> +1 at t = 1, +1 -> -1 at t = 3, -1 -> 0 at t = 5 (a doublet), record to t = 8.
  const Record rec = Lag(T, h, 8001, 0.0, [](double t) {
    return t < 1 - 1e-12 ? 0.0 : t < 3 - 1e-12 ? 1.0 : t < 5 - 1e-12 ? -1.0 : 0.0;
  });
  const auto ms = ua::FindManeuvers(rec.t, rec.r, rec.y);
  REQUIRE(ms.size() == 3);  // y(0) = r(0): the record's start is a hold, not a manoeuvre
  const double starts[] = {1.0, 3.0, 5.0}, to[] = {1.0, -1.0, 0.0}, from[] = {0.0, 1.0, -1.0};
  for (std::size_t i = 0; i < 3; ++i) {
    CAPTURE(i);
    CHECK(ms[i].kind == "step");
    CHECK(rec.t(ms[i].first) == Approx(starts[i]));
    CHECK(ms[i].from == from[i]);
    CHECK(ms[i].to == to[i]);
    CHECK(ms[i].settles);
    if (i + 1 < 3) CHECK(ms[i].last == ms[i + 1].first);
    const ua::StepInfo si = Indices(rec, ms[i]);
    // Sampled at h = T/250: the interpolated crossings are within h^2/T of the closed form.
    CHECK(si.rise_time == Approx(T * std::log(9.0)).margin(1e-5));
    CHECK(si.settling_time == Approx(T * std::log(50.0)).margin(1e-5));
    CHECK(si.overshoot == Approx(0.0).margin(1e-9));
  }
  CHECK(ms.back().last == rec.t.size() - 1);
  // The whole run has no net step: its indices are undefined, and say why.
  const ua::StepInfo whole = ua::ComputeStepInfo(rec.t, rec.y, 0.0, 0.0);
  const auto why = ua::UndefinedStepIndices(whole, 0.0, 0.0, {});
  CHECK(std::isnan(whole.rise_time));
  REQUIRE(why.count("rise_time") == 1);
  CHECK(why.at("rise_time").find("no net step") != std::string::npos);
  CHECK(why.count("peak") == 0);  // defined on any record
}

TEST_CASE("Manoeuvres: an initial offset, a ramp that starts at its last level, a ramp still running") {
  const double T = 0.1, h = 1e-3;
  // r = 1 from t = 0 on a plant at rest (Fig. 4's case), a ramp 1 -> 3 over [4, 6], held to t = 10.
  auto ramp = [](double t) { return t <= 4 ? 1.0 : t < 6 ? 1.0 + (t - 4) : 3.0; };
  const Record rec = Lag(T, h, 10001, 0.0, ramp);
  const auto ms = ua::FindManeuvers(rec.t, rec.r, rec.y);
  REQUIRE(ms.size() == 2);
  CHECK(ms[0].kind == "initial");
  CHECK(ms[0].from == 0.0);
  CHECK(ms[0].to == 1.0);
  CHECK(ms[0].first == 0);
  const ua::StepInfo first = Indices(rec, ms[0]);
  CHECK(first.rise_time == Approx(T * std::log(9.0)).margin(1e-5));
  CHECK(first.settling_time == Approx(T * std::log(50.0)).margin(1e-5));
  CHECK(ms[1].kind == "ramp");
  CHECK(rec.t(ms[1].first) == Approx(4.0));  // the last sample at the old level
  CHECK(ms[1].change_end == Approx(6.0));
  CHECK(ms[1].to == Approx(3.0));
  CHECK(ms[1].settles);
  // The lag on the unit-slope ramp from rest at 1: y = 1 + s - T (1 - e^{-s/T}), s = t - 4; after
  // the ramp y = 3 - T e^{-(t-6)/T} (to e^{-20}). Rise: the s where y - 1 = 0.2 and 1.8; 2 %
  // settling (band 0.04): 2 + T ln(T/0.04). The held reference delays the samples by h/2.
  auto crossing = [T](double target) {
    double s = target;
    for (int i = 0; i < 50; ++i) s -= (s - T + T * std::exp(-s / T) - target) / (1 - std::exp(-s / T));
    return s;
  };
  const ua::StepInfo second = Indices(rec, ms[1]);
  CHECK(second.rise_time == Approx(crossing(1.8) - crossing(0.2)).margin(2e-3));
  CHECK(second.settling_time == Approx(2.0 + T * std::log(T / 0.04)).margin(2e-3));
  CHECK(second.overshoot == Approx(0.0).margin(1e-9));

  // The same ramp cut at t = 5: the reference is still changing at the end of the record.
  const Record cut{rec.t.head(5001), rec.r.head(5001), rec.y.head(5001)};
  const auto mc = ua::FindManeuvers(cut.t, cut.r, cut.y);
  REQUIRE(mc.size() == 2);
  CHECK_FALSE(mc[1].settles);
}

TEST_CASE("Manoeuvres: a constant reference on a plant at it has none and bad records are refused") {
  const Vector t = Vector::LinSpaced(11, 0, 1), r = Vector::Constant(11, 2.0), y = Vector::Constant(11, 2.0);
  CHECK(ua::FindManeuvers(t, r, y).empty());
  CHECK_THROWS_AS(ua::FindManeuvers(t.head(1), r.head(1), y.head(1)), uavmpc::InvalidArgument);
  CHECK_THROWS_AS(ua::FindManeuvers(t, r.head(5), y), uavmpc::InvalidArgument);
  Vector bad = t;
  bad(3) = bad(2);
  CHECK_THROWS_AS(ua::FindManeuvers(bad, r, y), uavmpc::InvalidArgument);
  // A step at the record's last sample leaves nothing to measure.
  Vector late = r;
  late(10) = 3.0;
  CHECK(ua::FindManeuvers(t, late, y).empty());
}
