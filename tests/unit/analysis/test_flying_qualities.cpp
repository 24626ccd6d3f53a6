// MIL-F-8785C levels (docs/analysis.md, "Flying qualities") and mode identification on the open-loop eq. 48
// lateral model of the Trainer-60 (modes listed in docs/analysis.md).
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

#include "analysis/flying_qualities.hpp"
#include "analysis/linear_loop.hpp"
#include "core/linalg.hpp"

using namespace uavmpc;
using namespace uavmpc::analysis;
using Approx = Catch::Detail::Approx;

namespace {
Matrix Eq48() {
  Matrix A(4, 4);                     // states v [m/s], p, r [rad/s], phi [rad]
  A << -0.7724, 0, -18.9671, 9.0867,  //
      1.9247, -19.9149, 7.7565, 0,    //
      69.1314, -23.8689, -2.5966, 0,  //
      0, 1, 0, 0;
  return A;
}
}  // namespace

TEST_CASE("Eq. 48 open-loop lateral modes: roll, spiral and Dutch roll identified", "[analysis][fq]") {
  const auto m = IdentifyLateralModes(Eq48(), true, 0.0, {0, 1, 2, 3});
  REQUIRE(m.roll_found);
  REQUIRE(m.spiral_found);
  REQUIRE(m.dutch_roll_found);
  CHECK(m.roll_s.real() == Approx(-17.538).margin(5e-4));
  CHECK(m.roll_time_constant == Approx(0.057).margin(5e-4));
  CHECK(m.spiral_s.real() == Approx(0.1913).margin(5e-5));
  CHECK(m.spiral_time_to_double == Approx(3.62).margin(5e-3));
  CHECK(m.dutch_roll_s.real() == Approx(-2.969).margin(5e-4));
  CHECK(m.dutch_roll_s.imag() == Approx(38.171).margin(5e-4));
  CHECK(m.dutch_roll_wn == Approx(38.29).margin(5e-3));
  CHECK(m.dutch_roll_zeta == Approx(0.0775).margin(5e-5));
  CHECK(m.dutch_roll_zeta_wn == Approx(2.969).margin(5e-4));
  // docs/analysis.md, "Flying qualities": Dutch roll Level 2, roll mode Level 1, spiral worse than Level 3 (cat. B).
  const auto fq = GradeFlyingQualities(FlightPhase::kB, m, std::nullopt);
  CHECK(fq.dutch_roll == 2);
  CHECK(fq.roll_mode == 1);
  CHECK(fq.spiral == 4);
  CHECK(fq.time_to_bank == 0);  // not simulated: not graded
  CHECK(LevelName(fq.spiral) == "worse than Level 3");
}

TEST_CASE("The same modes from the sampled (discrete) system via s = ln z / dt", "[analysis][fq]") {
  const double dt = 0.005;
  const Matrix Phi = linalg::Expm(Eq48() * dt);
  const auto m = IdentifyLateralModes(Phi, false, dt, {0, 1, 2, 3});
  CHECK(m.roll_s.real() == Approx(-17.538).margin(5e-4));
  CHECK(m.spiral_s.real() == Approx(0.1913).margin(5e-5));
  CHECK(m.dutch_roll_wn == Approx(38.29).margin(5e-3));
}

TEST_CASE("MIL-F-8785C tables: boundaries of every level", "[analysis][fq]") {
  using P = FlightPhase;
  // Dutch roll (Table VI): min ζ, ζωn, ωn.
  CHECK(GradeDutchRoll(P::kA, 0.19, 0.35, 1.0) == 1);
  CHECK(GradeDutchRoll(P::kA, 0.189, 0.35, 1.0) == 2);
  CHECK(GradeDutchRoll(P::kB, 0.08, 0.15, 0.4) == 1);
  CHECK(GradeDutchRoll(P::kC, 0.08, 0.15, 0.99) == 2);
  CHECK(GradeDutchRoll(P::kC, 0.08, 0.15, 1.0) == 1);
  CHECK(GradeDutchRoll(P::kB, 0.02, 0.05, 0.4) == 2);
  CHECK(GradeDutchRoll(P::kB, 0.019, 0.05, 0.4) == 3);
  CHECK(GradeDutchRoll(P::kB, 0.0, 0.0, 0.4) == 3);
  CHECK(GradeDutchRoll(P::kB, -0.01, 0.0, 5.0) == 4);
  CHECK(GradeDutchRoll(P::kB, 0.5, 0.5, 0.39) == 4);
  // Roll mode (Table VII): max τ_R.
  CHECK(GradeRollMode(P::kA, 1.0) == 1);
  CHECK(GradeRollMode(P::kA, 1.01) == 2);
  CHECK(GradeRollMode(P::kC, 1.4) == 2);
  CHECK(GradeRollMode(P::kB, 1.4) == 1);
  CHECK(GradeRollMode(P::kB, 3.0) == 2);
  CHECK(GradeRollMode(P::kB, 3.01) == 3);
  CHECK(GradeRollMode(P::kA, 10.0) == 3);
  CHECK(GradeRollMode(P::kA, 10.5) == 4);
  // Spiral (Table VIII): min T2; stable is Level 1.
  CHECK(GradeSpiral(P::kA, 12.0) == 1);
  CHECK(GradeSpiral(P::kB, 12.0) == 2);
  CHECK(GradeSpiral(P::kB, 20.0) == 1);
  CHECK(GradeSpiral(P::kC, 8.0) == 2);
  CHECK(GradeSpiral(P::kC, 7.9) == 3);
  CHECK(GradeSpiral(P::kC, 4.0) == 3);
  CHECK(GradeSpiral(P::kC, 3.9) == 4);
  CHECK(GradeSpiral(P::kB, std::numeric_limits<double>::infinity()) == 1);
  // Time to bank (Table IXa, Class I).
  CHECK(TimeToBankAngle(P::kA) == 60.0);
  CHECK(TimeToBankAngle(P::kB) == 60.0);
  CHECK(TimeToBankAngle(P::kC) == 30.0);
  CHECK(GradeTimeToBank(P::kA, 1.3) == 1);
  CHECK(GradeTimeToBank(P::kA, 1.7) == 2);
  CHECK(GradeTimeToBank(P::kA, 2.6) == 3);
  CHECK(GradeTimeToBank(P::kA, 2.61) == 4);
  CHECK(GradeTimeToBank(P::kB, 1.7) == 1);
  CHECK(GradeTimeToBank(P::kB, 2.5) == 2);
  CHECK(GradeTimeToBank(P::kB, 3.4) == 3);
  CHECK(GradeTimeToBank(P::kC, 1.3) == 1);
  CHECK(GradeTimeToBank(P::kC, 1.8) == 2);
  CHECK(GradeTimeToBank(P::kC, 2.6) == 3);
  CHECK(GradeTimeToBank(P::kC, std::nan("")) == 4);  // never reached
  // docs/analysis.md, "Flying qualities": aileron-step time to bank 1.17 s (30°, cat. C) and 1.50 s (60°, cat. B):
  // Level 1.
  CHECK(GradeTimeToBank(P::kC, 1.17) == 1);
  CHECK(GradeTimeToBank(P::kB, 1.50) == 1);
  // MIL-F-9490D.
  CHECK(MeetsMilF9490D(6.0, 45.0));
  CHECK_FALSE(MeetsMilF9490D(5.9, 60.0));
  CHECK_FALSE(MeetsMilF9490D(10.0, 44.9));
}
