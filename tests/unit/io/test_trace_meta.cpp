// The trace's metadata sidecar (io/trace_meta.hpp): what a run writes, read back field by field, and a
// foreign or broken sidecar read without trusting its types.
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/error.hpp"
#include "io/trace_meta.hpp"
#include "scenario/loader.hpp"

using namespace uavmpc;
namespace fs = std::filesystem;

namespace trace_meta_test {
struct TempDir {
  fs::path path = fs::temp_directory_path() / ("uavmpc_meta_" + std::to_string(::getpid()));
  TempDir() { fs::create_directories(path); }
  ~TempDir() { fs::remove_all(path); }
  std::string Trace(const std::string& meta_text) const {
    std::ofstream(path / "t.meta.json") << meta_text;
    return (path / "t.csv").string();
  }
};
}  // namespace trace_meta_test
using trace_meta_test::TempDir;

TEST_CASE("The trace sidecar of a run: units, labels, limits, and the same back from its file", "[io][trace_meta]") {
  const auto s = scenario::LoadScenarioFile(std::string(UAVMPC_SOURCE_DIR) + "/configs/paper_fig4_constrained.yaml");
  const io::TraceMeta m = io::MakeTraceMeta(s, {"t", "r_p", "y_p", "u_delta_a", "du_delta_a", "qp_status"});
  CHECK(m.found);
  CHECK(m.name == "paper_fig4_constrained");
  CHECK(m.sample_time == 0.1);
  CHECK(m.units.at("t") == "s");
  CHECK(m.units.at("y_p") == "deg/s");
  CHECK(m.units.at("du_delta_a") == "deg");
  CHECK(m.units.at("qp_status").empty());
  CHECK(m.signals.at("r_p") == "p reference");
  CHECK(m.signals.at("du_delta_a") == "delta_a move");
  REQUIRE(m.limits.count("delta_a") == 1);
  CHECK(m.limits.at("delta_a").min == -4.5);
  CHECK(m.limits.at("delta_a").max == 4.5);
  CHECK(m.limits.count("p") == 0);  // no output limit: not written

  const std::string text = io::TraceMetaText(m);
  CHECK(text.rfind("{\n  \"format\": \"uavmpc trace metadata\",\n", 0) == 0);
  CHECK(text.back() == '\n');
  TempDir dir;
  const io::TraceMeta back = io::ReadTraceMeta(dir.Trace(text));
  CHECK(back.found);
  CHECK(back.name == m.name);
  CHECK(back.description == m.description);
  CHECK(back.file == m.file);
  CHECK(back.sample_time == m.sample_time);
  CHECK(back.units == m.units);
  CHECK(back.signals == m.signals);
  REQUIRE(back.limits.size() == m.limits.size());
  CHECK(back.limits.at("delta_a").min == -4.5);
  CHECK(back.limits.at("delta_a").max == 4.5);
  CHECK(io::TraceMetaText(back) == text);
}

TEST_CASE("A foreign or broken trace sidecar", "[io][trace_meta]") {
  TempDir dir;
  CHECK_FALSE(io::ReadTraceMeta((dir.path / "none.csv").string()).found);
  const auto m = io::ReadTraceMeta(
      dir.Trace(R"({"units": {"a": 3, "b": "m"}, "limits": {"x": {"min": "low", "max": 2}, "y": 1}, "scenario": 7})"));
  CHECK(m.found);
  CHECK(m.units == std::map<std::string, std::string>{{"b", "m"}});
  REQUIRE(m.limits.size() == 1);
  CHECK(std::isinf(m.limits.at("x").min));
  CHECK(m.limits.at("x").max == 2);
  CHECK(m.name.empty());
  CHECK_THROWS_AS(io::ReadTraceMeta(dir.Trace("{\"units\": ")), IoError);
  CHECK_THROWS_AS(io::ReadTraceMeta(dir.Trace("[1, 2]")), IoError);
}
