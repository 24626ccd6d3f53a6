// Limit violations, time in saturation, move limits, time to change; and the dense-output step
// indices of a first-order lag against the closed forms (rise 2.197 T, 2 % settling 3.912 T).
#include <catch2/catch.hpp>
#include <cmath>

#include "analysis/step_metrics.hpp"
#include "analysis/time_domain.hpp"
#include "core/error.hpp"
#include "models/transfer_function.hpp"
#include "sim/simulator.hpp"

using namespace uavmpc;
using namespace uavmpc::analysis;
using Approx = Catch::Detail::Approx;

namespace {
Vector V(std::initializer_list<double> v) {
  Vector x(static_cast<Index>(v.size()));
  Index i = 0;
  for (double d : v) x(i++) = d;
  return x;
}

/// Holds u = 1 from t = 0 (open loop).
class Hold final : public control::Controller {
 public:
  explicit Hold(double dt) : dt_(dt), u_(Vector::Ones(1)) {}
  double sample_period() const override { return dt_; }
  Index num_inputs() const override { return 1; }
  Index num_outputs() const override { return 1; }
  int preview_length() const override { return 0; }
  const Vector& Step(const Eigen::Ref<const Vector>&, const Eigen::Ref<const Matrix>&,
                     const Eigen::Ref<const Vector>&) override {
    return u_;
  }
  const control::StepInfo& last_step() const override { return info_; }

 private:
  double dt_;
  Vector u_;
  control::StepInfo info_;
};
}  // namespace

TEST_CASE("Limit violation of a piecewise-linear and of a held signal", "[analysis][time]") {
  // y = t on [0, 2]: above 1.5 from t = 1.5, by at most 0.5.
  const auto v = ComputeLimitViolation(V({0, 2}), V({0, 2}), 1.5, true, false);
  CHECK(v.largest == Approx(0.5));
  CHECK(v.duration == Approx(0.5));
  CHECK(v.first_time == Approx(1.5));
  // A triangle 0 → 2 → 0 over [0, 2] against the lower limit 0.5: below on [0, 0.25] and [1.75, 2].
  const auto lo = ComputeLimitViolation(V({0, 1, 2}), V({0, 2, 0}), 0.5, false, false);
  CHECK(lo.largest == Approx(0.5));
  CHECK(lo.duration == Approx(0.5));
  CHECK(lo.first_time == 0.0);
  // Held: u = 0, 2, 2, 0 on t = 0..3 against 1: beyond over [1, 3).
  const auto h = ComputeLimitViolation(V({0, 1, 2, 3}), V({0, 2, 2, 0}), 1.0, true, true);
  CHECK(h.largest == Approx(1.0));
  CHECK(h.duration == Approx(2.0));
  CHECK(h.first_time == Approx(1.0));
  // On the limit (within 1e-9 relative) is not a violation; an infinite limit never is.
  const auto on = ComputeLimitViolation(V({0, 1}), V({4.5, 4.5 + 1e-12}), 4.5, true, false);
  CHECK(on.largest == 0.0);
  CHECK(on.duration == 0.0);
  CHECK(std::isnan(on.first_time));
  CHECK(ComputeLimitViolation(V({0, 1}), V({1e9, 1e9}), INFINITY, true, false).duration == 0.0);
  CHECK_THROWS_AS(ComputeLimitViolation(V({0, 0}), V({1, 1}), 1.0, true, false), InvalidArgument);
}

TEST_CASE("Time in saturation and move-limit violations", "[analysis][time]") {
  const Vector t = V({0, 0.1, 0.2, 0.3, 0.4});
  const Vector u = V({1, 4.5, 4.5, -4.5, 4.5});  // the last sample holds over nothing
  CHECK(TimeInSaturation(t, u, -4.5, 4.5) == Approx(0.3));
  CHECK(TimeInSaturation(t, u, -INFINITY, 4.5) == Approx(0.2));
  CHECK(TimeInSaturation(t, u, -INFINITY, INFINITY) == 0.0);
  const auto mv = ComputeMoveViolation(V({1, 3.5, 0, -9, 9}), 1.0);
  CHECK(mv.samples == 3);
  CHECK(mv.largest == Approx(8.0));
  CHECK(ComputeMoveViolation(V({1, 1 + 1e-12}), 1.0).samples == 0);
}

TEST_CASE("Time to change: first crossing, interpolated, either sign", "[analysis][time]") {
  CHECK(TimeToChange(V({0, 1, 2}), V({0, 40, 80}), 60.0) == Approx(1.5));
  CHECK(TimeToChange(V({1, 2, 3}), V({10, -30, -70}), 60.0) == Approx(1.5));  // 40 at τ = 1, 80 at τ = 2
  CHECK(std::isnan(TimeToChange(V({0, 1}), V({0, 10}), 60.0)));
}

TEST_CASE("Dense output: a first-order lag's rise time 2.197 T and settling time 3.912 T", "[analysis][time][dense]") {
  // T = 0.05 s at Δt = 0.1 s: the controller samples alone cannot resolve either index
  // (the response is at 86 % after one sample); the dense record (200 points per sample) can.
  const double T = 0.05, dt = 0.1;
  const auto m = models::ToStateSpace({{1.0}, {T, 1.0}, 0.0});
  sim::PlantModel plant{m, 1, -1, {}, Vector(), Vector(), {}, {}};
  Hold ctrl(dt);
  sim::SimulationSettings set;
  set.duration = 1.0;
  set.sample_period = dt;
  set.dense_subdivisions = 200;
  const auto r = sim::Simulate(plant, ctrl, {signals::Signal()}, {}, {}, {{"y"}, {"u"}, {}}, set);
  const Vector y = r.dense.y.col(0);
  // The record starts at t = 0 with u(0⁻) = 0, so the step acts from t = 0.
  const auto si = ComputeStepInfo(r.dense.t, y, 0.0, 1.0);
  CHECK(si.rise_time == Approx(std::log(9.0) * T).epsilon(1e-4));       // 2.197 T
  CHECK(si.settling_time == Approx(std::log(50.0) * T).epsilon(1e-4));  // 3.912 T
  CHECK(si.overshoot == 0.0);
  const auto sampled = ComputeStepInfo(r.trace.Column("t"), r.trace.Column("y_y"), 0.0, 1.0);
  CHECK(std::abs(sampled.rise_time / (std::log(9.0) * T) - 1.0) > 0.05);  // > 5 % off on the samples alone
}
