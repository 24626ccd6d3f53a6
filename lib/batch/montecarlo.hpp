#pragma once
/// Monte Carlo campaigns on top of sweeps (issue 13, item 5; docs/batch.md, "Monte Carlo"):
/// uncertain scenario parameters drawn once per seed, and per-group statistics of every KPI over
/// the seeds.
///
/// A campaign is a sweep whose last (fastest) axis is `seed` (`sweep --seeds A:B`): every grid
/// point runs once per seed, with the seed's sensor noise and turbulence (the scenario's `seed`)
/// and, for each `--uncertain KEY=DIST`, the value drawn for that seed. statistics.csv groups the
/// rows of summary.csv by the grid keys other than `seed`.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace uavmpc::batch {

/// `--uncertain KEY=normal:MEAN:STD` (Gaussian, STD ≥ 0) or `KEY=uniform:LO:HI` (LO ≤ HI).
struct UncertainParameter {
  enum class Kind { kNormal, kUniform };
  std::string spec;  ///< as given
  std::string key;   ///< scenario key path (a --set path)
  Kind kind = Kind::kNormal;
  double a = 0.0, b = 0.0;  ///< MEAN, STD or LO, HI
};

/// Throws UsageError naming the spec.
UncertainParameter ParseUncertainParameter(const std::string& spec);

/// `--uncertain-file FILE`: a YAML list of {key, distribution: normal, mean, std} or {key,
/// distribution: uniform, min, max} (docs/batch.md). Errors name source:line and the entry's key;
/// throws UsageError.
std::vector<UncertainParameter> ParseUncertainFile(const std::string& text, const std::string& source);

/// `--seeds FIRST:LAST` (whole numbers, 0 ≤ FIRST ≤ LAST, at most 10^6 seeds): the seeds in order.
/// Throws UsageError.
std::vector<std::uint64_t> ParseSeedRange(const std::string& text);

/// The value of parameter `index` (its position in the list) drawn for `seed`: a pure function of
/// (seed, index, key), so the same for any -j, any order of the points and any machine
/// (splitmix64 to two uniforms, then Box–Muller for a Gaussian; no std:: distribution, whose
/// algorithm the standard leaves open).
double DrawUncertain(const UncertainParameter& p, std::size_t index, std::uint64_t seed);

/// Statistics of one KPI over a group's runs (its ok runs with a defined value).
struct KpiStatistics {
  std::size_t n = 0;
  double mean = 0.0;
  double std = 0.0;  ///< sample standard deviation (n − 1; 0 for n = 1)
  double min = 0.0, p5 = 0.0, p50 = 0.0, p95 = 0.0, max = 0.0;
};
/// Percentiles by linear interpolation between order statistics (Hyndman–Fan type 7, numpy's and
/// R's default): p_q = x_(⌊h⌋) + (h − ⌊h⌋)(x_(⌊h⌋+1) − x_(⌊h⌋)), h = (n − 1)q, 0-based. Empty → n = 0.
KpiStatistics ComputeStatistics(std::vector<double> values);

/// statistics.csv from summary.csv (docs/batch.md): one row per group (the values of group_keys,
/// the grid keys other than seed) and KPI, with the group's counts of runs, ok, failed, diverged
/// and missing, and the KpiStatistics of the KPI's defined values over its ok runs. Rows of a group
/// must be contiguous in summary.csv (the seed axis is the fastest), so memory holds one group at a
/// time. Throws IoError, InvalidArgument for a table without the columns.
void WriteStatistics(const std::string& summary_csv, const std::vector<std::string>& group_keys,
                     const std::string& output);

}  // namespace uavmpc::batch
