// The path follower inside a mission run (mission/path_mpc_loop.hpp, controller type path_mpc):
// the state tap hands the controller [x_model; n; e; ψ] out of the mission plant's state (filter
// states skipped), records the path errors by the L1 hook's rules, and the scenario-built loop
// keeps the shipped missions clear of their keep-out regions (the figures of docs/path-mpc.md).
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <stdexcept>

#include "core/constants.hpp"
#include "io/runner.hpp"
#include "mission/hooks.hpp"
#include "mission/path_mpc_loop.hpp"
#include "scenario/build.hpp"
#include "scenario/loader.hpp"

using namespace uavmpc;
using guidance::Vec2;

namespace {

guidance::Path EastLine() {
  guidance::Waypoint a, b;
  b.position = Vec2(0.0, 1000.0);
  return guidance::Path::Route({a, b}, false, guidance::TurnLimits{19.0, 45.0 * kPi / 180.0});
}

std::string MissionConfig(const char* name) { return std::string(UAVMPC_SOURCE_DIR) + "/configs/" + name + ".yaml"; }

/// The trace column `name` of a run.
std::vector<double> Column(const io::RunOutput& run, const std::string& name) {
  const Vector c = run.result.trace.Column(name);
  return std::vector<double>(c.data(), c.data() + c.size());
}

}  // namespace

TEST_CASE("path mpc loop: the tap skips the filter states and records the L1 hook's path errors",
          "[mission][path_mpc]") {
  auto buffer = std::make_shared<mission::PathStateBuffer>();
  // Plant state: 2 model states, 3 filter states, then n, e, ψ (north index 5).
  mission::PlantStateTap tap(buffer, 2, 5, EastLine());
  Vector x(8);
  x << 0.1, 0.2, 9.0, 9.0, 9.0, -30.0, 250.0, 0.3;
  Matrix reference = Matrix::Zero(1, 1);
  Vector out(3);
  tap.Reset();
  tap.OnSample(0, 0.0, x, reference, out);
  Vector expected(5);
  expected << 0.1, 0.2, -30.0, 250.0, 0.3;
  CHECK(buffer->state == expected);
  CHECK(buffer->fresh);
  // The L1 hook's columns for the same path and position.
  mission::L1HookSettings hs;
  hs.north_index = 5;
  mission::L1GuidanceHook l1(EastLine(), hs);
  Vector l1_out(4);
  l1.Reset();
  l1.OnSample(0, 0.0, x, reference, l1_out);
  CHECK(out(0) == l1_out(0));  // cross_track: 30 m south, right of the eastbound line → +30
  CHECK(out(0) == Approx(30.0));
  CHECK(out(1) == l1_out(1));  // heading_error ψ − χ_p = 0.3 − π/2
  CHECK(out(1) == Approx(0.3 - kPi / 2));
  CHECK(out(2) == l1_out(2));  // along_track
  CHECK(out(2) == Approx(250.0));
  CHECK(tap.columns() == std::vector<std::string>{"cross_track", "heading_error", "along_track"});
}

TEST_CASE("path mpc loop: stepping without the tap's state of the sample is an error", "[mission][path_mpc]") {
  const auto s = scenario::LoadScenarioFile(MissionConfig("mission_mast_mpc"));
  auto run = scenario::BuildRun(s);
  REQUIRE(run.settings.hooks.size() == 2);  // the separation recorder, then the controller's tap
  CHECK(run.settings.hooks.back()->columns().front() == "cross_track");
  const Vector y = Vector::Zero(4), d(0);
  const Matrix r = Matrix::Zero(4, 1);
  CHECK_THROWS_AS(run.controller->Step(y, r, d), std::logic_error);
}

TEST_CASE("path mpc loop: the shipped path-MPC missions keep clear of their keep-out regions", "[mission][path_mpc]") {
  struct Case {
    const char* config;
    const char* region;
    bool pass_right;  // e_y > 0 at the closest approach
  };
  // Every region has a 5 m margin: the controller keeps the inflated boundary to within 1 m,
  // i.e. at least 4 m outside the physical obstacle or protected zone (measured: 0.02 m into the
  // margin for the mast, 0.11 m head-on, 0.65 m crossing: the linearised, frozen-speed prediction).
  for (const Case c : {Case{"mission_mast_mpc", "mast", true}, Case{"mission_headon_mpc", "intruder", true},
                       Case{"mission_crossing_mpc", "intruder", true}}) {
    DYNAMIC_SECTION(c.config) {
      const auto s = scenario::LoadScenarioFile(MissionConfig(c.config));
      const auto run = io::RunScenario(s, "test");
      const auto sep = Column(run, std::string("separation_") + c.region);
      const auto ey = Column(run, "cross_track");
      const auto status = Column(run, "qp_status");
      const auto closest = std::min_element(sep.begin(), sep.end());
      const std::size_t k = static_cast<std::size_t>(closest - sep.begin());
      INFO(c.config << ": minimum separation " << *closest << " m at sample " << k << ", e_y there " << ey[k]
                    << " m, final e_y " << ey.back() << " m");
      CHECK(*closest > -1.0);
      CHECK((c.pass_right ? ey[k] > 0.0 : ey[k] < 0.0));
      CHECK(std::abs(ey.back()) < 1.0);  // back on the line at the end
      // No QP fell back (status 1 = solved at every sample).
      CHECK(std::count(status.begin(), status.end(), 1.0) == static_cast<long>(status.size()));
      // Bank within 45° plus the soft limit's allowance.
      const auto phi = Column(run, "y_phi");
      double max_bank = 0.0;
      for (const double v : phi) max_bank = std::max(max_bank, std::abs(v));
      CHECK(max_bank <= 45.5 * kPi / 180.0);
    }
  }
}
