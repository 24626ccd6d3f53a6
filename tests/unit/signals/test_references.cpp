// Reference signals of issue 5 against their closed forms at many instants, switching instants
// included (signals/signal.hpp).
#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>

#include "scenario/loader.hpp"
#include "signals/signal.hpp"

using namespace uavmpc;
using signals::Segment;
using signals::Signal;
using signals::SignalComponent;
using K = SignalComponent::Kind;

namespace {
SignalComponent Make(K kind, double time, double value) {
  SignalComponent c;
  c.kind = kind;
  c.time = time;
  c.value = value;
  return c;
}
/// Instants 0, 0.001, … 10 plus the given switching instants and their neighbours ±1e-7.
std::vector<double> Instants(std::vector<double> switches) {
  std::vector<double> t;
  for (int i = 0; i <= 10000; ++i) t.push_back(i * 1e-3);
  for (double s : switches) t.insert(t.end(), {s, s - 1e-7, s + 1e-7});
  return t;
}
}  // namespace

TEST_CASE("A ramp is slope times elapsed time, capped after its duration", "[signals]") {
  auto c = Make(K::kRamp, 1.5, 2.0);
  c.duration = 3.0;
  const Signal s({c});
  for (double t : Instants({1.5, 4.5})) {
    const double expected = t < 1.5 ? 0.0 : 2.0 * std::min(t - 1.5, 3.0);
    CHECK(s.Evaluate(t) == Approx(expected).margin(1e-12));
  }
  const Signal unbounded({Make(K::kRamp, 0.0, -0.5)});
  CHECK(unbounded.Evaluate(100.0) == Approx(-50.0));
}

TEST_CASE("The exponential approach gives the flare and the roll-rate forms", "[signals]") {
  // Flare h = h0 e^{-t/tau}: initial h0 plus a change of -h0.
  const double h0 = 30.0, tau = 4.0;
  const Signal flare({Make(K::kConstant, 0.0, h0), [&] {
                        auto c = Make(K::kExponential, 0.0, -h0);
                        c.tau = tau;
                        return c;
                      }()});
  // Roll rate r_f (1 - e^{-(t-2)/0.3}) from t = 2 s.
  auto rc = Make(K::kExponential, 2.0, 5.0);
  rc.tau = 0.3;
  const Signal roll({rc});
  for (double t : Instants({0.0, 2.0})) {
    CHECK(flare.Evaluate(t) == Approx(h0 * std::exp(-t / tau)).margin(1e-12));
    CHECK(roll.Evaluate(t) == Approx(t < 2.0 ? 0.0 : 5.0 * (1.0 - std::exp(-(t - 2.0) / 0.3))).margin(1e-12));
  }
}

TEST_CASE("A doublet is +A for one width, -A for the next, then 0", "[signals]") {
  auto c = Make(K::kDoublet, 1.0, 3.0);
  c.width = 0.5;
  const Signal s({c});
  for (double t : Instants({1.0, 1.5, 2.0})) {
    const double expected = t < 1.0 - 1e-8 ? 0.0 : t < 1.5 - 1e-8 ? 3.0 : t < 2.0 - 1e-8 ? -3.0 : 0.0;
    CHECK(s.Evaluate(t) == Approx(expected));
  }
  // Switching instants computed as k·dt are seen at the sample (tolerance 1e-9).
  CHECK(s.Evaluate(15 * 0.1) == -3.0);
  CHECK(s.Evaluate(20 * 0.1) == 0.0);
}

TEST_CASE("Segments chain continuously: step, ramp and exponential from the value reached", "[signals]") {
  SignalComponent c;
  c.kind = K::kSegments;
  c.value = 1.0;                                                     // before the first segment
  c.segments = {{Segment::Kind::kRamp, 1.0, 5.0, 2.0, 0.0},          // 1 → 5 over [1, 3]
                {Segment::Kind::kExponential, 4.0, -1.0, 0.0, 0.5},  // from 5 towards -1
                {Segment::Kind::kStep, 6.0, 2.0, 0.0, 0.0},          // jump to 2
                {Segment::Kind::kRamp, 7.0, 0.0, 10.0, 0.0}};        // 2 → 0 over 10 s
  const Signal s({c});
  for (double t : Instants({1.0, 3.0, 4.0, 6.0, 7.0})) {
    double expected;
    if (t < 1.0)
      expected = 1.0;
    else if (t < 4.0)
      expected = t >= 3.0 ? 5.0 : 1.0 + 4.0 * (t - 1.0) / 2.0;
    else if (t < 6.0)
      expected = -1.0 + 6.0 * std::exp(-(t - 4.0) / 0.5);
    else if (t < 7.0)
      expected = 2.0;
    else
      expected = 2.0 - 2.0 * (t - 7.0) / 10.0;
    CHECK(s.Evaluate(t) == Approx(expected).margin(1e-9));
  }
  // Continuity at a ramp and exponential start, exact jump at the step.
  CHECK(s.Evaluate(4.0) == Approx(5.0));
  CHECK(s.Evaluate(6.0) == 2.0);
  CHECK(s.Evaluate(6.0 - 1e-6) == Approx(-1.0 + 6.0 * std::exp(-2.0 / 0.5)).epsilon(1e-5));
}

TEST_CASE("A table interpolates linearly and holds its end values", "[signals]") {
  SignalComponent c;
  c.kind = K::kTable;
  c.times = {0.0, 1.0, 3.0, 3.5};
  c.values = {0.0, 2.0, -2.0, -2.0};
  const Signal s({c});
  for (double t : Instants({0.0, 1.0, 3.0, 3.5})) {
    double expected;
    if (t <= 1.0)
      expected = 2.0 * std::max(t, 0.0);
    else if (t <= 3.0)
      expected = 2.0 - 2.0 * (t - 1.0);
    else
      expected = -2.0;
    CHECK(s.Evaluate(t) == Approx(expected).margin(1e-12));
  }
  CHECK(s.Evaluate(-1.0) == 0.0);
}

TEST_CASE("Scenario references: the new types load, sum with an initial value and round-trip", "[signals]") {
  const std::string dir = "/tmp/uavmpc_ref_test";
  std::system(("mkdir -p " + dir).c_str());
  {
    std::ofstream csv(dir + "/ref.csv");
    csv << "t,phi_cmd,other\n0,0,9\n1,0.5,9\n2,0.5,9\n";
  }
  const std::string text = R"(
plant:
  transfer_function: {numerator: [1.1965], denominator: [0.0502, 1]}
  inputs: [{name: u, unit: deg}]
  outputs: [{name: p, unit: deg/s}]
references:
  p:
    - {type: exponential, initial: 10, value: 4, tau: 2, time: 1}
    - {type: ramp, time: 0, value: 3, duration: 1.5}
    - {type: doublet, time: 2, amplitude: 1, width: 0.5}
    - {type: table, file: ref.csv, column: phi_cmd}
    - type: segments
      initial: -1
      segments: [{time: 1, type: ramp, value: 1, duration: 1}]
simulation: {duration: 1, sample_time: 0.1}
controller: {type: dmc, model_horizon: 20}
)";
  const auto s = scenario::LoadScenarioText(text, dir + "/s.yaml");
  const auto& r = s.references.at("p");
  for (double t : {0.0, 0.7, 1.0, 1.3, 1.5, 2.2, 2.7, 3.5, 5.0}) {
    const double expected = (t < 1 ? 10.0 : 4.0 + 6.0 * std::exp(-(t - 1) / 2)) + 2.0 * std::min(t, 1.5) +
                            (t >= 2 && t < 2.5   ? 1.0
                             : t >= 2.5 && t < 3 ? -1.0
                                                 : 0.0) +
                            (t < 1 ? 0.5 * t : 0.5) +
                            (t < 1   ? -1.0
                             : t < 2 ? -1.0 + 2.0 * (t - 1)
                                     : 1.0);
    CHECK(r.Evaluate(t) == Approx(expected).margin(1e-12));
  }
  // The printed configuration loads to the same signal.
  const auto again = scenario::LoadScenarioText(scenario::ToYaml(s), dir + "/s.yaml");
  for (double t : {0.0, 0.7, 1.3, 2.2, 2.7, 5.0}) CHECK(again.references.at("p").Evaluate(t) == Approx(r.Evaluate(t)));
}

TEST_CASE("A bad reference table is a located error", "[signals]") {
  const std::string dir = "/tmp/uavmpc_ref_test_bad";
  std::system(("mkdir -p " + dir).c_str());
  {
    std::ofstream csv(dir + "/bad.csv");
    csv << "t,v\n0,1\n1,x\n";
    std::ofstream back(dir + "/back.csv");
    back << "0,1\n2,1\n1,1\n";
  }
  auto load = [&](const std::string& file) {
    const std::string text =
        "plant:\n  transfer_function: {numerator: [1], denominator: [1, 1]}\n"
        "  inputs: [{name: u, unit: deg}]\n  outputs: [{name: p, unit: deg}]\n"
        "references:\n  p: {type: table, file: " +
        file +
        "}\n"
        "simulation: {duration: 1, sample_time: 0.1}\ncontroller: {type: dmc, model_horizon: 20}\n";
    scenario::LoadScenarioText(text, dir + "/s.yaml");
  };
  CHECK_THROWS_WITH(load("bad.csv"), Catch::Contains("bad.csv:3: the value 'x' is not a finite number"));
  CHECK_THROWS_WITH(load("back.csv"), Catch::Contains("times must be strictly increasing"));
  CHECK_THROWS_WITH(load("missing.csv"), Catch::Contains("cannot open the CSV file"));
  CHECK_THROWS_WITH(load("missing.csv"), Catch::Contains("s.yaml:6:"));
}
