// Monte Carlo campaigns (batch/montecarlo.hpp): the statistics against closed forms, the draws'
// determinism and moments, statistics.csv from a hand-made table.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "batch/grid.hpp"
#include "batch/montecarlo.hpp"
#include "batch/table.hpp"

using namespace uavmpc;
using namespace uavmpc::batch;
using Approx = Catch::Detail::Approx;

TEST_CASE("Monte Carlo statistics: mean, sample std and type-7 percentiles of 1..n in closed form",
          "[batch][montecarlo]") {
  for (int n : {1, 2, 5, 21, 100}) {
    INFO(n);
    std::vector<double> v;
    for (int i = n; i >= 1; --i) v.push_back(i);  // unsorted on purpose
    const auto s = ComputeStatistics(v);
    CHECK(s.n == static_cast<std::size_t>(n));
    CHECK(s.mean == Approx((n + 1) / 2.0));
    CHECK(s.std == Approx(n > 1 ? std::sqrt(n * (n + 1) / 12.0) : 0.0));  // var of 1..n with n − 1
    CHECK(s.min == 1.0);
    CHECK(s.max == n);
    // Type 7 on 1..n: p_q = 1 + (n − 1) q exactly.
    CHECK(s.p5 == Approx(1 + (n - 1) * 0.05));
    CHECK(s.p50 == Approx(1 + (n - 1) * 0.5));
    CHECK(s.p95 == Approx(1 + (n - 1) * 0.95));
  }
  // numpy.percentile([3, 1, 4, 1, 5], [5, 50, 95]) = [1, 3, 4.8].
  const auto s = ComputeStatistics({3, 1, 4, 1, 5});
  CHECK(s.p5 == Approx(1.0));
  CHECK(s.p50 == Approx(3.0));
  CHECK(s.p95 == Approx(4.8));
  CHECK(ComputeStatistics({}).n == 0);
  // Two-pass variance: no cancellation around a large mean.
  CHECK(ComputeStatistics({1e9 + 1, 1e9 + 2, 1e9 + 3}).std == Approx(1.0).epsilon(1e-12));
}

TEST_CASE("Monte Carlo draws: deterministic per seed and key, with the requested moments", "[batch][montecarlo]") {
  const auto normal = ParseUncertainParameter("plant.state_space.A[1][1]=normal:-19.9:2");
  const auto uniform = ParseUncertainParameter("controller.move_weight = uniform:0.5:1.5");
  CHECK(normal.key == "plant.state_space.A[1][1]");
  CHECK(uniform.key == "controller.move_weight");
  CHECK(DrawUncertain(normal, 0, 7) == DrawUncertain(normal, 0, 7));
  CHECK(DrawUncertain(normal, 0, 7) != DrawUncertain(normal, 0, 8));
  CHECK(DrawUncertain(normal, 0, 7) != DrawUncertain(normal, 1, 7));  // another parameter: another stream
  const int n = 40000;
  std::vector<double> a, b, u;
  for (int seed = 1; seed <= n; ++seed) {
    a.push_back(DrawUncertain(normal, 0, static_cast<std::uint64_t>(seed)));
    b.push_back(DrawUncertain(normal, 1, static_cast<std::uint64_t>(seed)));
    u.push_back(DrawUncertain(uniform, 0, static_cast<std::uint64_t>(seed)));
  }
  const auto sa = ComputeStatistics(a), su = ComputeStatistics(u);
  CHECK(std::abs(sa.mean + 19.9) < 4 * 2.0 / std::sqrt(n));  // 4 standard errors
  CHECK(sa.std == Approx(2.0).epsilon(0.02));
  CHECK(sa.p50 == Approx(-19.9).margin(0.05));
  CHECK(sa.p95 - sa.p50 == Approx(1.6449 * 2.0).epsilon(0.03));  // the normal's 95 % point
  CHECK(su.min >= 0.5);
  CHECK(su.max <= 1.5);
  CHECK(su.mean == Approx(1.0).margin(4 * std::sqrt(1.0 / 12) / std::sqrt(n)));
  CHECK(su.std == Approx(std::sqrt(1.0 / 12)).epsilon(0.02));
  double cov = 0.0;  // two parameters at the same seed are uncorrelated
  for (int i = 0; i < n; ++i)
    cov += (a[static_cast<std::size_t>(i)] - sa.mean) * (b[static_cast<std::size_t>(i)] + 19.9);
  CHECK(std::abs(cov / n / 4.0) < 4.0 / std::sqrt(n));
  // A zero standard deviation is the mean itself.
  CHECK(DrawUncertain(ParseUncertainParameter("k=normal:3:0"), 0, 5) == 3.0);

  for (const char* bad :
       {"k", "=normal:0:1", "k=normal:0", "k=normal:0:-1", "k=uniform:2:1", "k=beta:1:2", "k=normal:a:1"})
    CHECK_THROWS_AS(ParseUncertainParameter(bad), UsageError);
}

TEST_CASE("Monte Carlo statistics.csv: groups, counts and statistics from a summary table", "[batch][montecarlo]") {
  const auto dir = std::filesystem::temp_directory_path() / "uavmpc_montecarlo_test";
  std::filesystem::create_directories(dir);
  const std::string summary = (dir / "summary.csv").string(), out = (dir / "statistics.csv").string();
  {
    std::ofstream f(summary);
    f << "index,point,w,seed,status,exit_code,warnings,p.iae,p.rise_time,error\n"
         "0,0000,1,1,ok,0,0,1.0,0.2,\n"
         "1,0001,1,2,ok,0,0,2.0,,\n"  // an undefined rise time
         "2,0002,1,3,ok,0,0,6.0,0.4,\n"
         "3,0003,2,1,diverged,6,0,,,\"diverged: at t = 4 s\"\n"
         "4,0004,2,2,failed,3,0,,,numerical error\n"
         "5,0005,2,3,ok,0,0,5.0,0.3,\n";
  }
  WriteStatistics(summary, {"w"}, out);
  std::ifstream in(out);
  std::vector<std::vector<std::string>> rows;
  for (std::string line; std::getline(in, line);) rows.push_back(ParseCsvRow(line));
  REQUIRE(rows.size() == 5);  // header + 2 groups × 2 KPIs
  CHECK(rows[0] == std::vector<std::string>{"w", "kpi", "runs", "ok", "failed", "diverged", "missing", "n", "mean",
                                            "std", "min", "p5", "p50", "p95", "max"});
  auto num = [](const std::string& s) { return std::stod(s); };
  // w = 1, p.iae over {1, 2, 6}: mean 3, std sqrt(7), p50 2, p95 2 + 0.9·4 = 5.6.
  CHECK(rows[1][0] == "1");
  CHECK(rows[1][1] == "p.iae");
  CHECK(std::vector<std::string>(rows[1].begin() + 2, rows[1].begin() + 8) ==
        std::vector<std::string>{"3", "3", "0", "0", "0", "3"});
  CHECK(num(rows[1][8]) == Approx(3.0));
  CHECK(num(rows[1][9]) == Approx(std::sqrt(7.0)));
  CHECK(num(rows[1][12]) == Approx(2.0));
  CHECK(num(rows[1][13]) == Approx(5.6));
  CHECK(num(rows[1][14]) == Approx(6.0));
  // w = 1, p.rise_time: the undefined cell is left out (n = 2).
  CHECK(rows[2][7] == "2");
  CHECK(num(rows[2][8]) == Approx(0.3));
  // w = 2: 3 runs, 1 ok, 1 failed, 1 diverged; statistics of the one ok run.
  CHECK(std::vector<std::string>(rows[3].begin(), rows[3].begin() + 8) ==
        std::vector<std::string>{"2", "p.iae", "3", "1", "1", "1", "0", "1"});
  CHECK(num(rows[3][8]) == Approx(5.0));
  CHECK(num(rows[3][9]) == 0.0);
  std::filesystem::remove_all(dir);
}
