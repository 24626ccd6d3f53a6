// Summary flattening, CSV cells, the sweep layout (resume, collect), comparison checks.
#include <unistd.h>
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "batch/compare.hpp"
#include "batch/sweep.hpp"
#include "batch/table.hpp"
#include "scenario/loader.hpp"

using namespace uavmpc;
using namespace uavmpc::batch;
namespace fs = std::filesystem;

namespace {
double Get(const Kpis& k, const std::string& name) {
  for (const auto& kv : k)
    if (kv.first == name) return kv.second;
  throw std::runtime_error("no KPI " + name);
}
bool Has(const Kpis& k, const std::string& name) {
  return std::any_of(k.begin(), k.end(), [&](const auto& kv) { return kv.first == name; });
}
std::string Slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
std::vector<std::string> LinesOf(const fs::path& p) {
  std::vector<std::string> v;
  std::ifstream in(p);
  for (std::string l; std::getline(in, l);) v.push_back(l);
  return v;
}
struct TempDir {
  fs::path path;
  explicit TempDir(const std::string& name)
      : path(fs::temp_directory_path() / ("uavmpc_test_" + name + std::to_string(::getpid()))) {
    fs::remove_all(path);
  }
  ~TempDir() { fs::remove_all(path); }
};
const std::string kFig4 = std::string(UAVMPC_SOURCE_DIR) + "/configs/paper_fig4.yaml";
}  // namespace

TEST_CASE("Summary flattening is generic: new keys appear, null is NaN, metadata and strings are left out", "[batch]") {
  const auto j = nlohmann::json::parse(R"({
    "scenario": {"name": "x", "hash_fnv1a64": "00ff"}, "provenance": {"version": "0.1"},
    "samples": 61, "metrics_computed_on": "controller samples",
    "outputs": {"p": {"unit": "deg/s", "settling_time": 0.35, "rise_time": null}},
    "inputs": {"delta_a": {"control_effort": 103.5}},
    "qp": {"solved": 12, "fallback_policy": "hold"},
    "margins": {"gain_db": 12.5, "stable": true, "crossings": [1.5, 2.5]}
  })");
  const Kpis k = FlattenSummary(j.dump());
  CHECK(Get(k, "p.settling_time") == 0.35);
  CHECK(std::isnan(Get(k, "p.rise_time")));
  CHECK(Get(k, "delta_a.control_effort") == 103.5);
  CHECK(Get(k, "qp.solved") == 12);
  CHECK(Get(k, "margins.gain_db") == 12.5);  // an analysis object the code has never heard of
  CHECK(Get(k, "margins.stable") == 1.0);
  CHECK(Get(k, "margins.crossings.1") == 2.5);
  CHECK_FALSE(Has(k, "samples"));
  CHECK_FALSE(Has(k, "scenario.hash_fnv1a64"));
  CHECK_FALSE(Has(k, "qp.fallback_policy"));
  CHECK_FALSE(Has(k, "p.unit"));
  // order: outputs, inputs, qp, then the others
  CHECK(k.front().first.rfind("p.", 0) == 0);
  CHECK(k.back().first.rfind("margins.", 0) == 0);
  // a signal named like a top-level key keeps its full path
  const auto clash = nlohmann::json::parse(R"({"outputs": {"qp": {"iae": 1}}, "qp": {"solved": 2}})");
  CHECK(Get(FlattenSummary(clash.dump()), "outputs.qp.iae") == 1);
  CHECK(KpiName(clash.dump(), "outputs.qp.iae") == "outputs.qp.iae");
  CHECK(KpiName(j.dump(), "outputs.p.iae") == "p.iae");
}

TEST_CASE("CSV cells are quoted per RFC 4180 and read back", "[batch]") {
  CHECK(CsvCell("plain") == "plain");
  CHECK(CsvCell("[1,2]") == "\"[1,2]\"");
  CHECK(CsvCell("say \"hi\"") == "\"say \"\"hi\"\"\"");
  CHECK(CsvNumber(std::nan("")) == "");
  CHECK(CsvNumber(0.1) == "0.1");
  const std::vector<std::string> cells{"1", "[1,2]", "", "a \"b\", c"};
  CHECK(ParseCsvRow(CsvRow(cells)) == cells);
  CHECK_THROWS(ParseCsvRow("\"open"));
}

TEST_CASE("A sweep runs every point, marks failures, streams summary.csv in index order", "[batch]") {
  TempDir tmp("sweep");
  SweepOptions o;
  o.scenario_path = kFig4;
  o.axes = {ParseGridSpec("controller.prediction_horizon=0,10,20"), ParseGridSpec("controller.move_weight=0.5,1")};
  o.dir = tmp.path.string();
  o.jobs = 2;
  const auto r = RunSweep(o, {});
  CHECK(r.points == 6);
  CHECK(r.ok == 4);
  CHECK(r.failed == 2);  // P = 0 is invalid
  CHECK(r.first_failure.find("point 0 (controller.prediction_horizon=0 controller.move_weight=0.5)") == 0);
  const auto lines = LinesOf(tmp.path / "summary.csv");
  REQUIRE(lines.size() == 7);
  const auto header = ParseCsvRow(lines[0]);
  CHECK(header[0] == "index");
  CHECK(header[2] == "controller.prediction_horizon");
  CHECK(header[3] == "controller.move_weight");
  CHECK(header[4] == "status");
  CHECK(header.back() == "error");
  const auto settle = std::find(header.begin(), header.end(), "p.settling_time") - header.begin();
  REQUIRE(settle < static_cast<long>(header.size()));
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const auto row = ParseCsvRow(lines[i]);
    REQUIRE(row.size() == header.size());
    CHECK(row[0] == std::to_string(i - 1));
    if (row[2] == "0") {
      CHECK(row[4] == "failed");
      CHECK(row[5] == "2");
      CHECK(row.back().find("controller.prediction_horizon: must be >= 1") != std::string::npos);
      CHECK(row[settle].empty());
    } else {
      CHECK(row[4] == "ok");
      CHECK(std::stod(row[settle]) > 0.0);
    }
  }
  // point 3 = (P 10, uwt 1): its scenario as run reproduces it
  const auto p3 = tmp.path / "points" / "0003";
  CHECK(fs::exists(p3 / "trace.csv"));
  const auto s = scenario::LoadScenarioFile((p3 / "scenario.yaml").string());
  CHECK(std::get<scenario::DmcSpec>(s.controller).prediction_horizon == 10);
  CHECK(fs::exists(tmp.path / "points" / "0000" / "exit_code"));
  CHECK_FALSE(fs::exists(tmp.path / "points" / "0000" / "summary.json"));
  CHECK_FALSE(fs::exists(tmp.path / "summary.csv.partial"));

  // A new sweep never overwrites: a non-empty directory needs --resume.
  CHECK_THROWS_AS(RunSweep(o, {}), UsageError);
  // --resume of a different grid is refused, naming what differs.
  SweepOptions other = o;
  other.resume = true;
  other.axes[1] = ParseGridSpec("controller.move_weight=0.5,2");
  try {
    RunSweep(other, {});
    FAIL("no error");
  } catch (const UsageError& e) {
    CHECK(std::string(e.what()).find("not the same sweep: grid differs") != std::string::npos);
  }

  // --resume reruns only unfinished points: remove one point's summary, mark another as an I/O failure.
  fs::remove(p3 / "summary.json");
  const auto p5 = tmp.path / "points" / "0005";
  const auto trace5_time = fs::last_write_time(p5 / "trace.csv");
  const auto p2 = tmp.path / "points" / "0002";
  fs::remove(p2 / "summary.json");
  { std::ofstream(p2 / "exit_code") << "4\n"; }
  CHECK(ReadPointStatus(p3.string()).status == "missing");
  CHECK(ReadPointStatus(p2.string()).exit_code == 4);
  CHECK_FALSE(ResumeSkips(ReadPointStatus(p2.string())));
  CHECK(ResumeSkips(ReadPointStatus((tmp.path / "points" / "0000").string())));  // scenario errors are final
  o.resume = true;
  const auto r2 = RunSweep(o, {});
  CHECK(r2.skipped == 4);  // points 0, 1 (P = 0), 4, 5
  CHECK(r2.ok == 4);
  CHECK(fs::exists(p3 / "summary.json"));
  CHECK(fs::exists(p2 / "summary.json"));
  CHECK_FALSE(fs::exists(p2 / "exit_code"));
  CHECK(fs::last_write_time(p5 / "trace.csv") == trace5_time);  // not rerun
  // the same table, except the timing KPIs of the rerun points
  CHECK(LinesOf(tmp.path / "summary.csv").size() == 7);

  // collect builds the same table from the directories
  const std::string streamed = Slurp(tmp.path / "summary.csv");
  fs::remove(tmp.path / "summary.csv");
  const auto c = Collect(tmp.path.string(), "");
  CHECK(c.ok == 4);
  CHECK(c.failed == 2);
  CHECK(c.missing == 0);
  CHECK(Slurp(tmp.path / "summary.csv") == streamed);
}

TEST_CASE("Emitted jobs reproduce the in-process sweep, collect marks missing points", "[batch]") {
  TempDir tmp("jobs");
  SweepOptions o;
  o.scenario_path = kFig4;
  o.axes = {ParseGridSpec("controller.prediction_horizon=0,10,20")};
  o.dir = tmp.path.string();
  std::vector<std::string> jobs;
  CHECK(EmitJobs(o, "/opt/uavmpc", [&](const std::string& l) { jobs.push_back(l); }) == 2);  // P = 0 fails to load
  REQUIRE(jobs.size() == 2);
  const auto abs = fs::absolute(tmp.path).string();
  CHECK(jobs[0] == "/opt/uavmpc run " + abs + "/points/0001/scenario.yaml -o " + abs +
                       "/points/0001/trace.csv --summary " + abs + "/points/0001/summary.json");
  CHECK(fs::exists(tmp.path / "points" / "0002" / "scenario.yaml"));
  const auto c = Collect(tmp.path.string(), "");
  CHECK(c.failed == 1);
  CHECK(c.missing == 2);
  const auto lines = LinesOf(tmp.path / "summary.csv");
  REQUIRE(lines.size() == 4);
  CHECK(ParseCsvRow(lines[2])[3] == "missing");
  CHECK(ParseCsvRow(lines[2])[4] == "");
  CHECK(ParseCsvRow(lines[1])[3] == "failed");
  CHECK(ParseCsvRow(lines[1])[4] == "2");
  CHECK(ShellQuote("a b'c") == "'a b'\\''c'");
  CHECK(ShellQuote("/x/y.csv") == "/x/y.csv");
}

TEST_CASE("Compare: the same task is required, every difference is named with its key path", "[batch]") {
  using V = std::vector<std::string>;
  const auto a = scenario::ToYaml(scenario::LoadScenarioFile(kFig4));
  const auto b =
      scenario::ToYaml(scenario::LoadScenarioFile(kFig4, {"controller.prediction_horizon=20", "name=other"}));
  CHECK(TaskDifferences(a, b).empty());
  const auto c = scenario::ToYaml(scenario::LoadScenarioFile(kFig4, {"plant.transfer_function.numerator=[1.2]"}));
  CHECK(TaskDifferences(a, c) == V{"plant.transfer_function.numerator: [1.1965] vs [1.2]"});
  const auto d =
      scenario::ToYaml(scenario::LoadScenarioFile(kFig4, {"simulation.duration=5", "simulation.sample_time=0.05"}));
  CHECK(TaskDifferences(a, d) == V{"simulation.duration: 6 vs 5", "simulation.sample_time: 0.1 vs 0.05"});
  const auto dist = scenario::ToYaml(
      scenario::LoadScenarioFile(std::string(UAVMPC_SOURCE_DIR) + "/configs/paper_fig4_disturbance.yaml"));
  const auto dist2 = scenario::ToYaml(scenario::LoadScenarioFile(
      std::string(UAVMPC_SOURCE_DIR) + "/configs/paper_fig4_disturbance.yaml", {"disturbances[0].signal.value=5"}));
  const auto dd = TaskDifferences(dist, dist2);
  REQUIRE(dd.size() == 1);
  CHECK(dd[0].find("disturbances[0].signal.value: ") == 0);
  const auto ad = TaskDifferences(a, dist);
  REQUIRE_FALSE(ad.empty());
  CHECK(ad[0].find("disturbances") == 0);
  // Another plant: the key each side has is named once, at its top, with what it holds.
  const auto pid =
      scenario::ToYaml(scenario::LoadScenarioFile(std::string(UAVMPC_SOURCE_DIR) + "/configs/trainer60_bank_pid.yaml"));
  const auto ap = TaskDifferences(a, pid);
  CHECK(std::find(ap.begin(), ap.end(),
                  "plant.transfer_function: only in the first ({numerator: [1.1965], denominator: [0.0502, 1], "
                  "dead_time: 0})") != ap.end());
  CHECK(std::count_if(ap.begin(), ap.end(), [](const std::string& x) {
          return x.rfind("plant.state_space: only in the second", 0) == 0;
        }) == 1);
}

TEST_CASE("KPI units: from the index name and its signal's unit", "[batch]") {
  const std::vector<std::pair<std::string, std::string>> u{{"p", "deg/s"}, {"delta_a", "deg"}, {"phi", "rad"}};
  CHECK(KpiUnit("p.settling_time", u) == "s");
  CHECK(KpiUnit("p.overshoot_percent", u) == "%");
  CHECK(KpiUnit("p.peak", u) == "deg/s");
  CHECK(KpiUnit("p.iae", u) == "deg/s·s");
  CHECK(KpiUnit("p.ise", u) == "deg/s²·s");
  CHECK(KpiUnit("phi.maneuvers.1.steady_state_error", u) == "rad");
  CHECK(KpiUnit("phi.maneuvers.1.rise_time", u) == "s");
  CHECK(KpiUnit("delta_a.control_effort", u) == "deg²·s");
  CHECK(KpiUnit("delta_a.saturation.fraction", u) == "");
  CHECK(KpiUnit("delta_a.saturation.command.time", u) == "s");
  CHECK(KpiUnit("delta_a.limits.max.limit", u) == "deg");
  CHECK(KpiUnit("outputs.p.peak", u) == "deg/s");
  CHECK(KpiUnit("qp.infeasible", u) == "");
  CHECK(KpiUnit("controller_step_time_us.max", u) == "us");
  CHECK(KpiUnit("mission.cross_track.rms", u) == "m");
  CHECK(KpiUnit("mission.capture_time", u) == "s");
  CHECK(KpiUnit("unknown.thing", u) == "");
}
