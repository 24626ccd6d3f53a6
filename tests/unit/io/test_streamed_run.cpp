// The streamed run (io::RunParts::stream: the trace written row by row, the summary read back
// from a spill) against the run held in memory: the same trace text and the same summary, value
// for value; the spill's move to a temporary file; and the simulator's memory flat in the run's
// length (the heap bytes a streamed Simulate asks for do not grow with the samples).
#include <catch2/catch.hpp>

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "allocation_counter.hpp"
#include "io/csv.hpp"
#include "io/runner.hpp"
#include "io/src/record_source.hpp"
#include "scenario/build.hpp"
#include "scenario/loader.hpp"

namespace streamed_run_test {
using namespace uavmpc;

std::string Config(const std::string& name) { return std::string(UAVMPC_SOURCE_DIR) + "/configs/" + name + ".yaml"; }

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// Every value of a and b equal (numbers bit for bit), but the controller's wall times.
void RequireSameSummary(const nlohmann::json& a, const nlohmann::json& b, const std::string& where) {
  INFO(where);
  if (where == "/controller_step_time_us") return;
  REQUIRE(a.type() == b.type());
  if (a.is_object()) {
    REQUIRE(a.size() == b.size());
    for (auto it = a.begin(); it != a.end(); ++it) {
      REQUIRE(b.contains(it.key()));
      RequireSameSummary(it.value(), b[it.key()], where + "/" + it.key());
    }
  } else if (a.is_array()) {
    REQUIRE(a.size() == b.size());
    for (std::size_t i = 0; i < a.size(); ++i) RequireSameSummary(a[i], b[i], where + "/" + std::to_string(i));
  } else {
    CHECK(a == b);
  }
}

/// Streams s into a trace file and compares the trace and the summary with the run in memory.
void CheckStreamedEqualsHeld(const scenario::Scenario& s, const std::string& label) {
  INFO(label);
  const io::RunOutput held = io::RunScenario(s, "test");
  static int run = 0;
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("uavmpc-streamed-" + std::to_string(::getpid()) + "-" + std::to_string(++run) + ".csv"))
                               .string();
  io::RunOutput streamed;
  {
    io::StagedFile file(path);
    io::RunParts parts;
    parts.stream = true;
    parts.trace_file = &file;
    streamed = io::RunScenario(s, "test", parts);
    file.Commit();
  }
  CHECK(streamed.result.trace.num_rows() == 0);  // nothing held
  CHECK(streamed.result.trace.columns() == held.result.trace.columns());
  CHECK(streamed.result.samples == held.result.trace.num_rows());
  CHECK(streamed.result.health.diverged == held.result.health.diverged);
  CHECK(ReadFile(path) == io::FormatTraceCsv(held.result.trace));
  std::remove(path.c_str());
  RequireSameSummary(nlohmann::json::parse(streamed.summary_json), nlohmann::json::parse(held.summary_json), "");
  REQUIRE(streamed.last_row.size() == static_cast<std::size_t>(held.result.trace.num_columns()));
  for (Index c = 0; c < held.result.trace.num_columns(); ++c)
    CHECK(streamed.last_row[static_cast<std::size_t>(c)] == held.result.trace.at(held.result.trace.num_rows() - 1, c));
}

/// A sink that drops everything (the simulator's own cost only).
class NullSink final : public sim::RecordSink {
 public:
  void Begin(const std::vector<std::string>&, Index, const sim::DenseLayout&) override {}
  void Dense(double, const double*, const double*, const double*) override {}
  void Sample(Index, const double*) override { ++rows; }
  void End(Index) override {}
  Index rows = 0;
};
}  // namespace streamed_run_test
using namespace streamed_run_test;

TEST_CASE("A streamed run writes the trace and the summary of the run held in memory", "[io][streaming]") {
  // DMC (Fig. 4), a disturbance input with turbulence, dead time, MPC + Kalman with faults and
  // reconfiguration, the path MPC past a mast (sample hooks rewrite the reference window) and the
  // L1 cascade; every one with its default dense output.
  for (const char* name :
       {"paper_fig4", "paper_fig4_turbulence", "roll_rate_dead_time", "trainer60_bank_mpc_aileron_stuck",
        "trainer60_bank_mpc_phi_dropout", "mission_mast_mpc", "mission_route_l1"})
    CheckStreamedEqualsHeld(scenario::LoadScenarioFile(Config(name), {}), name);
  // A run that diverges: its record ends at the last healthy sample, in both.
  CheckStreamedEqualsHeld(
      scenario::LoadScenarioFile(Config("paper_fig4"),
                                 {"simulation.duration=200", "plant.transfer_function.denominator=[-0.0502, 1]",
                                  "simulation.divergence_bound=1e3"}),
      "diverging");
}

TEST_CASE("A streamed ten-minute mission spills its record to a file and still agrees", "[io][streaming]") {
  // 120 s of the route at 50 Hz: 6001 rows of about 30 columns and 60 001 dense points, beyond the
  // spill's 1 MB in memory, so both streams move to their temporary files.
  const auto s = scenario::LoadScenarioFile(Config("long/mission_route_mpc_600s"), {"simulation.duration=120"});
  CheckStreamedEqualsHeld(s, "route 120 s");
}

TEST_CASE("The spill keeps records in memory up to its cap, then in a temporary file", "[io][streaming]") {
  io::detail::SpillStream small(10);  // 10 values in memory
  std::vector<double> v(3);
  for (int k = 0; k < 100; ++k) {
    v = {static_cast<double>(k), -0.5 * k, 1e300 / (k + 1)};
    small.Put(v.data(), v.size());
    CHECK(small.on_disk() == (k >= 3));  // the fourth record passes the cap
  }
  small.Flush();
  for (int pass = 0; pass < 2; ++pass) {  // read back twice: the stream rewinds
    int k = 0;
    small.ForEach(3, 100, [&](const double* r) {
      CHECK(r[0] == static_cast<double>(k));
      CHECK(r[1] == -0.5 * k);
      CHECK(r[2] == 1e300 / (k + 1));
      ++k;
    });
    CHECK(k == 100);
  }
  io::detail::SpillStream mem;  // under the cap: no file
  mem.Put(v.data(), v.size());
  CHECK_FALSE(mem.on_disk());
}

TEST_CASE("A streamed simulation asks for the same heap whatever its length", "[io][streaming][allocation]") {
  // The bytes Simulate allocates for 20 s and for 400 s at 50 Hz, with a sink that drops the
  // record: MPC on the Kalman estimate of noisy φ and r, and the path MPC on the closed route past
  // two masts (sample hooks, keep-out rows). Neither has a disturbance input, whose samples are the
  // one table that grows with a run.
  for (const char* name : {"long/trainer60_bank_mpc_600s", "long/mission_route_mpc_600s"}) {
    std::vector<long> bytes;
    for (const char* d : {"simulation.duration=20", "simulation.duration=400"}) {
      auto setup = scenario::BuildRun(scenario::LoadScenarioFile(Config(name), {d}));
      NullSink sink;
      setup.settings.sink = &sink;
      testing::AllocationCounter counter;
      const auto r = setup.flight.plant
                         ? sim::Simulate(setup.flight, *setup.controller, setup.references, setup.disturbances,
                                         setup.measured, setup.names, setup.settings)
                         : sim::Simulate(setup.plant, *setup.controller, setup.references, setup.disturbances,
                                         setup.measured, setup.names, setup.settings);
      counter.Stop();
      bytes.push_back(counter.bytes());
      CHECK(sink.rows == r.samples);
      CHECK(r.trace.num_rows() == 0);
    }
    INFO(name << ": heap bytes asked for: 20 s " << bytes[0] << ", 400 s " << bytes[1]);
    if (!testing::CountsMalloc()) WARN("malloc is not counted here (AddressSanitizer): Eigen's storage is not seen");
    CHECK(bytes[1] == bytes[0]);
  }
}
