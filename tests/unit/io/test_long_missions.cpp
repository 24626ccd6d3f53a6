// The 10-minute configs of configs/long/ (issue 11, item 9; issue 16, item 1) run with integrator
// method zoh; no golden holds their 10 MB traces. Here each is shortened to 60 s and its trace under
// zoh compared with CVODE's (the integrator of record, BDF at rtol 1e-11), column by column, and the
// full-length file is checked to load as a 30 001-sample run.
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
        scenario::LoadScenarioFile(file, {"simulation.duration=60", "simulation.integrator.method=bdf"}), "test");
    const auto& a = zoh.result.trace;
    const auto& b = cvode.result.trace;
    REQUIRE(a.columns() == b.columns());
    REQUIRE(a.num_rows() == 3001);
    double worst = 0.0;
    std::string where;
    for (Index c = 0; c < static_cast<Index>(a.columns().size()); ++c) {
      const std::string& column = a.columns()[static_cast<std::size_t>(c)];
      if (column.rfind("qp_", 0) == 0 || column == "course") continue;  // course wraps at ±π
      for (Index k = 0; k < a.num_rows(); ++k) {
        const double d = std::abs(a.at(k, c) - b.at(k, c)) / std::max(1.0, std::abs(b.at(k, c)));
        if (d > worst) worst = d, where = column + " at t = " + std::to_string(a.at(k, 0));
      }
    }
    CAPTURE(name, worst, where);
    CHECK(worst < 1e-6);
    const auto sa = nlohmann::json::parse(zoh.summary_json), sb = nlohmann::json::parse(cvode.summary_json);
    CHECK(sa["integrator"]["method"] == "zoh");
    // One exponential per piece length (Δt or Δt/10 between dense points, and Δt/20 for the RK4
    // stages of the mission plant), however long the run: ulps of t must not add more.
    CHECK(sa["integrator"]["exponentials"].get<long>() <= 3);
    CHECK(sb["integrator"]["library"] == "SUNDIALS CVODE");
    const double ya = sa["outputs"]["phi"]["ise"].get<double>(), yb = sb["outputs"]["phi"]["ise"].get<double>();
    CHECK(std::abs(ya - yb) <= 1e-7 * std::abs(yb));
    CHECK(yb > 0.0);
  }
}
