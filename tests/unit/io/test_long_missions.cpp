// The 10-minute configs of configs/long/ (issue 11, item 9; issue 16, item 1) run with integrator
// method zoh; no golden holds their 10 MB traces. Here each is shortened to 60 s and its trace under
// zoh compared, column by column, with CVODE's (the integrator of record) at rtol 1e-13, and the
// full-length file is checked to load as a 30 001-sample run.
//
// Bounds: 1e-6 (m, rad, m/s) on positions, angles and the plant outputs; 1e-5 rad on the surface
// commands and moves, which the path MPC's QP amplifies next to an active keep-out row. Measured
// (route past two masts): zoh 5.0e-8 m in east, 3.1e-6 rad in δr — CVODE's own default (rtol
// 1e-11) is 2.8e-8 m and 1.6e-6 rad from the same reference; the bank-turn mission 5.6e-9.
#include <catch2/catch.hpp>
#include <cmath>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "io/runner.hpp"
#include "scenario/loader.hpp"

using namespace uavmpc;

TEST_CASE("Long missions: zoh and CVODE give the same 60 s trace within 1e-6", "[io][zoh]") {
  for (const char* name : {"trainer60_bank_mpc_600s", "mission_route_mpc_600s"}) {
    const std::string file = std::string(UAVMPC_SOURCE_DIR) + "/configs/long/" + name + ".yaml";
    const auto full = scenario::LoadScenarioFile(file, {});
    CHECK(full.simulation.duration == 600.0);
    CHECK(full.simulation.sample_time == 0.02);
    CHECK(full.simulation.integrator.method == ode::Method::kZoh);

    const auto zoh = io::RunScenario(scenario::LoadScenarioFile(file, {"simulation.duration=60"}), "test");
    const auto cvode = io::RunScenario(
        scenario::LoadScenarioFile(file, {"simulation.duration=60", "simulation.integrator.method=bdf",
                                          "simulation.integrator.rtol=1e-13", "simulation.integrator.atol=1e-14"}),
        "test");
    const auto& a = zoh.result.trace;
    const auto& b = cvode.result.trace;
    REQUIRE(a.columns() == b.columns());
    REQUIRE(a.num_rows() == 3001);
    for (Index c = 0; c < static_cast<Index>(a.columns().size()); ++c) {
      const std::string& column = a.columns()[static_cast<std::size_t>(c)];
      if (column.rfind("qp_", 0) == 0 || column == "course") continue;  // course wraps at ±π
      const bool command = column.rfind("u_", 0) == 0 || column.rfind("du_", 0) == 0;
      const double bound = command ? 1e-5 : 1e-6;
      double worst = 0.0, at = 0.0;
      for (Index k = 0; k < a.num_rows(); ++k) {
        const double d = std::abs(a.at(k, c) - b.at(k, c)) / std::max(1.0, std::abs(b.at(k, c)));
        if (d > worst) worst = d, at = a.at(k, 0);
      }
      CAPTURE(name, column, worst, at);
      CHECK(worst <= bound);
    }
    const auto sa = nlohmann::json::parse(zoh.summary_json), sb = nlohmann::json::parse(cvode.summary_json);
    CHECK(sa["integrator"]["method"] == "zoh");
    // One exponential per piece length (Δt or Δt/10 between dense points, and Δt/20 for the RK4
    // stages of the mission plant), however long the run: ulps of t must not add more.
    CHECK(sa["integrator"]["exponentials"].get<long>() <= 3);
    CHECK(sb["integrator"]["library"] == "SUNDIALS CVODE");
    const double ya = sa["outputs"]["phi"]["ise"].get<double>(), yb = sb["outputs"]["phi"]["ise"].get<double>();
    CHECK(std::abs(ya - yb) <= 1e-7 * std::abs(yb));
    CHECK(yb > 0.0);
    if (sa.contains("mission")) {  // the route: its first mast is passed within the first 60 s, close to
      const auto& mast = sa["mission"]["separation"]["mast_south"];  // its margin (the keep-out rows act)
      CHECK(std::abs(mast["min"].get<double>()) < 1.0);
      CHECK(mast["min"].get<double>() ==
            Approx(sb["mission"]["separation"]["mast_south"]["min"].get<double>()).margin(1e-6));
    }
  }
}
