// Sweep grids: value lists, MATLAB-like ranges, errors, the Cartesian product order.
#include <catch2/catch.hpp>
#include <string>
#include <vector>

#include "batch/grid.hpp"

using namespace uavmpc::batch;
using Values = std::vector<std::string>;

namespace {
std::string Error(const std::string& spec) {
  try {
    ParseGridSpec(spec);
  } catch (const GridError& e) {
    return e.what();
  }
  return "(no error)";
}
}  // namespace

TEST_CASE("Grid lists: top-level commas split, brackets and quotes protect, a semicolon takes over", "[batch]") {
  CHECK(ParseGridSpec("controller.prediction_horizon=10,20,50").values == Values{"10", "20", "50"});
  CHECK(ParseGridSpec("a.b= 1 , 2 ").values == Values{"1", "2"});
  const auto blocks = ParseGridSpec("controller.control_horizon=[1,2],[2,3],5");
  CHECK(blocks.key == "controller.control_horizon");
  CHECK(blocks.values == Values{"[1,2]", "[2,3]", "5"});
  CHECK(ParseGridSpec("a={x: 1, y: 2},'p,q'").values == Values{"{x: 1, y: 2}", "'p,q'"});
  CHECK(ParseGridSpec("a=1, 2; 3").values == Values{"1, 2", "3"});
  CHECK(ParseGridSpec("disturbances[0].signal.value=10").values == Values{"10"});
}

TEST_CASE("Grid ranges are inclusive, exact in decimal, integers stay integers", "[batch]") {
  const auto r = ParseGridSpec("controller.move_weight=0.1:0.1:1").values;
  REQUIRE(r.size() == 10);  // MATLAB: 0.1:0.1:1 has 10 elements
  CHECK(r.front() == "0.1");
  CHECK(r[2] == "0.3");  // not 0.30000000000000004
  CHECK(r.back() == "1");
  CHECK(ParseGridSpec("p=10:10:50").values == Values{"10", "20", "30", "40", "50"});
  CHECK(ParseGridSpec("p=1:2:6").values == Values{"1", "3", "5"});  // stop not on the grid: not reached
  CHECK(ParseGridSpec("p=10:-5:0").values == Values{"10", "5", "0"});
  CHECK(ParseGridSpec("p=-1:0.5:0").values == Values{"-1", "-0.5", "0"});
  CHECK(ParseGridSpec("p=3:1:3").values == Values{"3"});
  CHECK(ParseGridSpec("w=0.001:0.001:1").values.size() == 1000);
  // Exponent notation: floating point with a tolerance; the stop value is hit exactly.
  const auto e = ParseGridSpec("w=1e-1:1e-1:1e0").values;
  REQUIRE(e.size() == 10);
  CHECK(e.back() == "1");
  // Lists and ranges mix.
  CHECK(ParseGridSpec("p=5,10:10:30,100").values == Values{"5", "10", "20", "30", "100"});
  // Not a range: kept as a YAML value.
  CHECK(ParseGridSpec("a=1:2").values == Values{"1:2"});
}

TEST_CASE("Bad grid specs are errors that quote the spec", "[batch]") {
  CHECK(Error("controller.move_weight").find("--grid 'controller.move_weight': a grid reads key.path=") == 0);
  CHECK(Error("=1,2").find("the key is empty") != std::string::npos);
  CHECK(Error("a.b=").find("no values") != std::string::npos);
  CHECK(Error("a.b=1,,2").find("--grid 'a.b=1,,2': empty value") == 0);
  CHECK(Error("a.b=[1,2").find("unbalanced brackets") != std::string::npos);
  CHECK(Error("a.b=1:0:5").find("range '1:0:5': the step is 0") != std::string::npos);
  CHECK(Error("a.b=5:1:1").find("the step points away") != std::string::npos);
  CHECK(Error("a.b=0:1e-9:1e3").find("at most") != std::string::npos);
  CHECK(Error("a b=1").find("the character ' '") != std::string::npos);
  CHECK_THROWS_AS(Grid({{"a", {"1"}}, {"a", {"2"}}}), GridError);
}

TEST_CASE("Sweep files: one spec per line, comments, located errors", "[batch]") {
  const auto axes = ParseSweepFile(
      "# horizons\ncontroller.prediction_horizon=10,20\n\n  controller.move_weight=0.5:0.5:1\n", "f.grid");
  REQUIRE(axes.size() == 2);
  CHECK(axes[1].values == Values{"0.5", "1"});
  try {
    ParseSweepFile("a=1\nb=2:0:3\n", "f.grid");
    FAIL("no error");
  } catch (const GridError& e) {
    CHECK(std::string(e.what()).find("f.grid:2: --grid 'b=2:0:3'") == 0);
  }
  CHECK_THROWS_AS(ParseSweepFile("# nothing\n", "e.grid"), GridError);
}

TEST_CASE("Cartesian product: the last axis varies fastest", "[batch]") {
  const Grid g({{"a", {"1", "2"}}, {"b", {"x", "y", "z"}}});
  REQUIRE(g.num_points() == 6);
  CHECK(g.Values(0) == Values{"1", "x"});
  CHECK(g.Values(1) == Values{"1", "y"});
  CHECK(g.Values(2) == Values{"1", "z"});
  CHECK(g.Values(3) == Values{"2", "x"});
  CHECK(g.Values(5) == Values{"2", "z"});
  CHECK(g.Overrides(4) == Values{"a=2", "b=y"});
  // every combination exactly once
  std::vector<std::string> seen;
  for (std::size_t i = 0; i < g.num_points(); ++i) seen.push_back(g.Values(i)[0] + g.Values(i)[1]);
  std::sort(seen.begin(), seen.end());
  CHECK(std::unique(seen.begin(), seen.end()) == seen.end());
  CHECK(Grid().num_points() == 1);
}
