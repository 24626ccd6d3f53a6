// The NLopt wrapper (batch/optimize.hpp) on closed-form problems, and `tune` (batch/tune.hpp) on the
// paper's Fig. 4 scenario against an independent dense sweep of the same parameter.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "batch/grid.hpp"
#include "batch/optimize.hpp"
#include "batch/tune.hpp"
#include "scenario/loader.hpp"

using namespace uavmpc;
using namespace uavmpc::batch;

namespace {
const std::string kFig4 = std::string(UAVMPC_SOURCE_DIR) + "/configs/paper_fig4.yaml";

std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
double Get(const Kpis& k, const std::string& name) {
  for (const auto& kv : k)
    if (kv.first == name) return kv.second;
  throw std::runtime_error("no metric " + name);
}
OptimizeOptions Box(Algorithm a, std::vector<double> lo, std::vector<double> hi, std::vector<double> x0) {
  OptimizeOptions o;
  o.algorithm = a;
  o.lower = std::move(lo);
  o.upper = std::move(hi);
  o.start = std::move(x0);
  o.max_evals = 2000;
  o.xtol = 1e-9;
  return o;
}
const HistoryEntry& Best(const OptimizeResult& r) {
  REQUIRE(r.best >= 0);
  return r.history[static_cast<std::size_t>(r.best)];
}
}  // namespace

// xtol = 1e-9 of the range: every algorithm stops on a step (or trust radius) of about 2e-9; for these
// well-conditioned quadratics (Hessian eigenvalues 2 and 4) the distance to the minimiser at that stage
// is a small multiple of the last step, so 1e-5 leaves three decades of margin while still failing for
// any wrong answer (a bound mix-up, a wrong sign) by orders of magnitude.
TEST_CASE("Optimize finds the minimum of a bounded quadratic with every algorithm", "[batch][tune]") {
  for (const Algorithm a : {Algorithm::kCobyla, Algorithm::kBobyqa, Algorithm::kNelderMead, Algorithm::kSbplx}) {
    INFO(AlgorithmName(a));
    // Interior minimum at (0.3, -0.5).
    const auto f = [](const std::vector<double>& x) {
      Evaluation e;
      e.objective = (x[0] - 0.3) * (x[0] - 0.3) + 2 * (x[1] + 0.5) * (x[1] + 0.5);
      return e;
    };
    const auto r = Optimize(Box(a, {-1, -1}, {1, 1}, {0.9, 0.9}), f);
    CHECK(r.nlopt_code > 0);
    CHECK(r.best_feasible);
    CHECK(Best(r).x[0] == Approx(0.3).margin(1e-5));
    CHECK(Best(r).x[1] == Approx(-0.5).margin(1e-5));
    CHECK(Best(r).eval.objective < 1e-9);
    // The unconstrained minimum (2) outside the box [-1, 1]: the bound is active, x* = 1, f* = 1.
    const auto g = [](const std::vector<double>& x) {
      Evaluation e;
      e.objective = (x[0] - 2) * (x[0] - 2);
      return e;
    };
    const auto rb = Optimize(Box(a, {-1}, {1}, {0}), g);
    CHECK(Best(rb).x[0] == Approx(1.0).margin(1e-5));
    for (const auto& h : rb.history) CHECK((h.x[0] >= -1 && h.x[0] <= 1));  // NLopt keeps to the bounds
  }
}

TEST_CASE("Optimize with COBYLA meets an active inequality constraint at the KKT point", "[batch][tune]") {
  // min x² + y² s.t. x + y ≥ 1 (g = 1 − x − y ≤ 0): x* = y* = 1/2, f* = 1/2, multiplier λ = 1
  // (∇f = (1, 1) = λ ∇(x + y)). Every feasible point has f ≥ 1/2, so the best feasible objective can
  // only be at or above it; within 1e-6 of it means within ~1e-6 of the KKT point along the boundary.
  const auto f = [](const std::vector<double>& x) {
    Evaluation e;
    e.objective = x[0] * x[0] + x[1] * x[1];
    e.constraints = {1 - x[0] - x[1]};
    return e;
  };
  auto o = Box(Algorithm::kCobyla, {-2, -2}, {2, 2}, {-1.5, 1.8});
  o.num_constraints = 1;
  const auto r = Optimize(o, f);
  REQUIRE(r.best_feasible);
  const auto& b = Best(r);
  CHECK(b.eval.constraints[0] <= 0.0);
  CHECK(b.eval.objective >= 0.5);
  CHECK(b.eval.objective == Approx(0.5).margin(1e-6));
  CHECK(b.x[0] == Approx(0.5).margin(1e-3));
  CHECK(b.x[1] == Approx(0.5).margin(1e-3));
  // Infeasible evaluations are recorded but never chosen while a feasible one exists.
  for (const auto& h : r.history) CHECK(h.feasible == (h.eval.constraints[0] <= 0.0));
  // Deterministic: the same problem gives the same evaluations.
  const auto r2 = Optimize(o, f);
  REQUIRE(r2.history.size() == r.history.size());
  for (std::size_t i = 0; i < r.history.size(); ++i) CHECK(r2.history[i].x == r.history[i].x);

  o.algorithm = Algorithm::kBobyqa;  // bounds only: constraints are a usage error
  CHECK_THROWS_AS(Optimize(o, f), UsageError);
}

TEST_CASE("Optimize treats failed evaluations as infeasible and never picks them", "[batch][tune]") {
  // (x − 0.1)² on [0, 1], but every x < 0.4 fails: the best point approaches 0.4 from above.
  int calls = 0;
  const auto f = [&](const std::vector<double>& x) {
    ++calls;
    Evaluation e;
    if (x[0] < 0.4) {
      e.ok = false;
      e.error = "run failed";
      e.objective = std::nan("");  // the wrapper must not pass it on
      return e;
    }
    e.objective = (x[0] - 0.1) * (x[0] - 0.1);
    return e;
  };
  auto o = Box(Algorithm::kCobyla, {0}, {1}, {0.9});
  o.max_evals = 200;
  const auto r = Optimize(o, f);
  REQUIRE(r.best_feasible);
  CHECK(Best(r).x[0] >= 0.4);
  CHECK(Best(r).x[0] < 0.45);
  CHECK(static_cast<int>(r.history.size()) == calls);
  bool saw_failure = false;
  for (const auto& h : r.history)
    if (!h.eval.ok) {
      saw_failure = true;
      CHECK_FALSE(h.feasible);
      CHECK(h.eval.error == "run failed");
    }
  CHECK(saw_failure);
  // Nothing ever succeeds: no best point.
  const auto none = Optimize(Box(Algorithm::kNelderMead, {0}, {1}, {0.5}), [](const std::vector<double>&) {
    Evaluation e;
    e.ok = false;
    return e;
  });
  CHECK(none.best == -1);
  CHECK_FALSE(none.best_feasible);
  // An exception from the function stops NLopt and reaches the caller.
  CHECK_THROWS_WITH(Optimize(Box(Algorithm::kSbplx, {0}, {1}, {0.5}),
                             [](const std::vector<double>&) -> Evaluation { throw std::logic_error("bug"); }),
                    "bug");
}

TEST_CASE("A log-scaled parameter is optimised in log10 and mapped back into its bounds", "[batch][tune]") {
  // f(w) = (ln w − ln 0.05)² + 1 over w in [1e-4, 100] on the log scale: the minimiser w* = 0.05. In
  // the optimiser's variable x = log10 w this is a quadratic with minimum at log10 0.05; xtol 1e-9
  // of the 6-decade range is a step of 6e-9 in x, so x* to 1e-6 and w* to a relative 2.3e-6 (ln 10 · 1e-6)
  // are three decades above the stopping scale. On a linear scale the start 1 is 1e4 times the
  // distance of w* from the lower bound; the log scale makes it one decade of six.
  const TuneParameter p = ParseTuneParameter("k=1e-4:100:log");
  CHECK(ToOptimizer(p, 1e-4) == Approx(-4.0));
  CHECK(ToOptimizer(p, 100) == Approx(2.0));
  CHECK(FromOptimizer(p, std::log10(100.0) + 1e-15) <= 100.0);  // clipped into the bounds
  CHECK(FromOptimizer(p, -1.0) == Approx(0.1));
  for (const Algorithm a : {Algorithm::kCobyla, Algorithm::kBobyqa, Algorithm::kNelderMead, Algorithm::kSbplx}) {
    INFO(AlgorithmName(a));
    const auto f = [&](const std::vector<double>& x) {
      const double w = FromOptimizer(p, x[0]);
      REQUIRE(w >= 1e-4);
      REQUIRE(w <= 100);
      Evaluation e;
      e.objective = std::pow(std::log(w) - std::log(0.05), 2) + 1;
      return e;
    };
    const auto r = Optimize(Box(a, {ToOptimizer(p, p.lower)}, {ToOptimizer(p, p.upper)}, {ToOptimizer(p, 1.0)}), f);
    CHECK(FromOptimizer(p, Best(r).x[0]) == Approx(0.05).epsilon(1e-5));
  }
}

TEST_CASE("Tune parameter and requirement specs are parsed strictly", "[batch][tune]") {
  const auto p = ParseTuneParameter("controller.move_weight=0.01:10:log@2");
  CHECK(p.key == "controller.move_weight");
  CHECK(p.lower == 0.01);
  CHECK(p.upper == 10);
  CHECK(p.log);
  REQUIRE(p.start);
  CHECK(*p.start == 2);
  CHECK_FALSE(ParseTuneParameter("a.b=-1:1").log);
  for (const char* bad : {"a.b", "=1:2", "a.b=1", "a.b=2:1", "a.b=1:1", "a.b=0:1:log", "a.b=1:2:lin", "a.b=x:2",
                          "a.b=1:2:log:3", "a.b=1:2@5", "a.b=1:2@", "a.b=1:inf"}) {
    INFO(bad);
    CHECK_THROWS_AS(ParseTuneParameter(bad), UsageError);
  }
  const auto r = ParseRequirement("p.overshoot_percent <= 2");
  CHECK(r.metric == "p.overshoot_percent");
  CHECK(r.at_most);
  CHECK(r.bound == 2);
  CHECK_FALSE(ParseRequirement("margins.gain_margin_db>=6").at_most);
  for (const char* bad : {"p.iae", "p.iae<2", "<=2", "p.iae<=", "p.iae<=x", "p.iae<=1>=2"}) {
    INFO(bad);
    CHECK_THROWS_AS(ParseRequirement(bad), UsageError);
  }
  CHECK_THROWS_AS(ParseAlgorithm("lbfgs"), UsageError);
  CHECK(ParseAlgorithm("COBYLA") == Algorithm::kCobyla);
}

TEST_CASE("Tune on paper Fig. 4 matches a dense sweep of the log-scaled move weight", "[batch][tune]") {
  // min IAE of p over the move weight in [0.01, 10] (log scale) s.t. the largest aileron move ≤ 4 deg
  // (active: a smaller weight moves harder) and overshoot ≤ 2 % (inactive). IAE grows with the weight,
  // so the optimum is where the largest move reaches 4 (near 0.49).
  TuneOptions o;
  o.scenario_path = kFig4;
  o.parameters = {ParseTuneParameter("controller.move_weight=0.01:10:log")};
  o.objective = "p.iae";
  o.requirements = {ParseRequirement("p.overshoot_percent<=2"), ParseRequirement("delta_a.largest_move<=4")};
  o.max_evals = 40;
  const TuneResult t = RunTune(o);
  REQUIRE(t.feasible);
  const auto j = nlohmann::json::parse(t.report_json);
  CHECK(j["parameters"][0]["scale"] == "log10");
  CHECK(j["parameters"][0]["start"].get<double>() == 1.0);  // the scenario's value
  CHECK(j["history"][0]["parameters"]["controller.move_weight"].get<double>() == 1.0);
  const double w = j["parameters"][0]["best"].get<double>();
  const double iae = j["objective"]["best"].get<double>();
  CHECK(j["requirements"][1]["value"].get<double>() <= 4.0);
  CHECK(static_cast<int>(j["evaluations"].get<int>()) <= 40);

  // The independent check: 200 log-spaced weights through the scenario loader and runner.
  const std::string text = Slurp(kFig4);
  double best_feasible = HUGE_VAL, best_infeasible_above = -HUGE_VAL;
  for (int i = 0; i < 200; ++i) {
    const double wi = std::pow(10.0, -2.0 + 3.0 * i / 199.0);
    const Kpis m = EvaluateMetrics(text, kFig4, {"controller.move_weight=" + CsvNumber(wi)}, false);
    const double v = Get(m, "p.iae");
    const bool ok = Get(m, "p.overshoot_percent") <= 2 && Get(m, "delta_a.largest_move") <= 4;
    if (ok)
      best_feasible = std::min(best_feasible, v);
    else
      best_infeasible_above = std::max(best_infeasible_above, v);  // IAE of the heaviest infeasible weight
  }
  REQUIRE(std::isfinite(best_feasible));
  // The tuned point is at least as good as the sweep's best feasible point (COBYLA locates the
  // boundary more finely than a 3.5 % grid step) and no better than the grid point just beyond the
  // boundary, which is infeasible.
  CHECK(iae <= best_feasible + 1e-12);
  CHECK(iae > best_infeasible_above);
  CHECK(w > 0.45);
  CHECK(w < 0.53);
  // The tuned scenario reproduces the reported objective exactly.
  const Kpis again = EvaluateMetrics(t.tuned_yaml, "tuned.yaml", {}, false);
  CHECK(Get(again, "p.iae") == iae);
}

TEST_CASE("Tune rejects unknown keys, non-numeric keys, unknown metrics and constraints without COBYLA",
          "[batch][tune]") {
  auto base = [] {
    TuneOptions o;
    o.scenario_path = kFig4;
    o.parameters = {ParseTuneParameter("controller.move_weight=0.01:10:log")};
    o.objective = "p.iae";
    o.max_evals = 3;
    return o;
  };
  auto o = base();
  o.parameters = {ParseTuneParameter("controller.no_such_key=0:1")};
  CHECK_THROWS_AS(RunTune(o), UsageError);
  o = base();
  o.parameters = {ParseTuneParameter("controller.type=0:1")};
  CHECK_THROWS_WITH(RunTune(o), Catch::Contains("is not numeric"));
  o = base();
  o.objective = "p.iea";
  CHECK_THROWS_WITH(RunTune(o), Catch::Contains("unknown metric 'p.iea'") && Catch::Contains("p.iae"));
  o = base();
  o.algorithm = Algorithm::kBobyqa;
  o.requirements = {ParseRequirement("p.overshoot_percent<=2")};
  CHECK_THROWS_AS(RunTune(o), UsageError);
  // A whole-number key is rounded: the prediction horizon is run at integers only.
  o = base();
  o.parameters = {ParseTuneParameter("controller.prediction_horizon=10:60")};
  const auto t = RunTune(o);
  const auto report = nlohmann::json::parse(t.report_json);
  CHECK(report["parameters"][0]["integer"].get<bool>());
  for (const auto& h : report["history"]) {
    const double p = h["parameters"]["controller.prediction_horizon"].get<double>();
    CHECK(p == std::round(p));
  }
}

TEST_CASE("Tune records a diverged run as a failed evaluation, never as a result", "[batch][tune]") {
  // The controller's model fixed, the plant's gain negative: the loop is unstable and the run ends
  // early (its metrics cover the run up to the divergence only), so it must count as failed.
  const std::string model = "controller.model={transfer_function: {numerator: [1.1965], denominator: [0.0502, 1]}}";
  std::string diverged;
  const std::string text = scenario::ReadScenarioText(kFig4);
  (void)EvaluateMetrics(text, kFig4, {model, "plant.transfer_function.numerator=[-1]"}, false, &diverged);
  CHECK(diverged.find("the closed loop diverged at t = ") != std::string::npos);
  diverged.clear();
  (void)EvaluateMetrics(text, kFig4, {model, "plant.transfer_function.numerator=[1]"}, false, &diverged);
  CHECK(diverged.empty());

  TuneOptions o;
  o.scenario_path = kFig4;
  o.fixed_overrides = {model};
  o.parameters = {ParseTuneParameter("plant.transfer_function.numerator[0]=-1.2:-1")};  // all unstable
  o.objective = "p.iae";
  o.max_evals = 8;
  const TuneResult t = RunTune(o);
  INFO(t.history_csv);
  CHECK_FALSE(t.feasible);
  CHECK(t.best_overrides.empty());
  CHECK(t.tuned_yaml.empty());
  std::istringstream rows(t.history_csv);
  std::string row;
  std::getline(rows, row);  // header
  int n = 0;
  for (; std::getline(rows, row); ++n)
    CHECK(row.find(",0,\"diverged: the closed loop diverged at t = ") != std::string::npos);
  CHECK(n >= 2);
}

TEST_CASE("Tune over seeds: the campaign metrics are the statistics of the single runs", "[batch][tune]") {
  const std::string turb = std::string(UAVMPC_SOURCE_DIR) + "/configs/paper_fig4_turbulence.yaml";
  const std::string text = scenario::ReadScenarioText(turb);
  const std::vector<std::uint64_t> seeds{3, 4, 5, 6, 7};
  const auto gain = ParseUncertainParameter("plant.transfer_function.numerator[0]=normal:1.1965:0.1");
  std::string error;
  const Kpis m = EvaluateCampaignMetrics(text, turb, {}, seeds, {gain}, false, &error);
  REQUIRE(error.empty());
  auto get = [](const Kpis& k, const std::string& name) {
    for (const auto& kv : k)
      if (kv.first == name) return kv.second;
    FAIL("no metric " << name);
    return 0.0;
  };
  // Independent: each seed run alone with its draw, then the statistics by hand.
  std::vector<double> iae;
  for (const auto seed : seeds) {
    const Kpis one = EvaluateMetrics(text, turb,
                                     {"seed=" + std::to_string(seed), "plant.transfer_function.numerator[0]=" +
                                                                          CsvNumber(DrawUncertain(gain, 0, seed))},
                                     false);
    iae.push_back(get(one, "p.iae"));
  }
  double mean = 0.0;
  for (double v : iae) mean += v / iae.size();
  CHECK(get(m, "p.iae:mean") == Approx(mean).epsilon(1e-12));
  CHECK(get(m, "p.iae:max") == *std::max_element(iae.begin(), iae.end()));
  CHECK(get(m, "p.iae:p50") == Approx(ComputeStatistics(iae).p50).epsilon(1e-12));
  CHECK(get(m, "p.iae:std") > 0.0);  // the seeds differ
  // A seed that diverges fails the whole evaluation and is named.
  const std::string model = "controller.model={transfer_function: {numerator: [1.1965], denominator: [0.0502, 1]}}";
  const auto wild = ParseUncertainParameter("plant.transfer_function.numerator[0]=uniform:-1.5:1.5");
  const Kpis bad = EvaluateCampaignMetrics(scenario::ReadScenarioText(kFig4), kFig4, {model}, {1, 2, 3, 4, 5, 6, 7, 8},
                                           {wild}, false, &error);
  CHECK(bad.empty());
  CHECK(error.rfind("diverged at seed ", 0) == 0);
}
