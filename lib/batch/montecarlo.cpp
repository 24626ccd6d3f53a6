#include "batch/montecarlo.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <map>
#include <optional>

#include "batch/grid.hpp"
#include "batch/table.hpp"
#include "core/constants.hpp"
#include "core/error.hpp"

namespace uavmpc::batch {
namespace {

std::uint64_t SplitMix64(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

/// A uniform in (0, 1): the top 53 bits, offset by half a step (never 0, so log() is finite).
double Uniform(std::uint64_t& state) { return (static_cast<double>(SplitMix64(state) >> 11) + 0.5) * 0x1.0p-53; }

std::uint64_t Fnv1a(const std::string& text) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (unsigned char c : text) h = (h ^ c) * 0x100000001b3ULL;
  return h;
}

}  // namespace

UncertainParameter ParseUncertainParameter(const std::string& spec) {
  auto fail = [&](const std::string& why) -> UncertainParameter {
    throw UsageError("--uncertain " + spec + ": " + why + " (expected KEY=normal:MEAN:STD or KEY=uniform:LO:HI)");
  };
  UncertainParameter p;
  p.spec = spec;
  const auto eq = spec.find('=');
  if (eq == std::string::npos || eq == 0) return fail("no KEY=");
  p.key = Trim(spec.substr(0, eq));
  const std::string rest = spec.substr(eq + 1);
  std::vector<std::string> parts;
  for (std::size_t start = 0;;) {
    const auto colon = rest.find(':', start);
    parts.push_back(Trim(rest.substr(start, colon == std::string::npos ? std::string::npos : colon - start)));
    if (colon == std::string::npos) break;
    start = colon + 1;
  }
  if (parts.size() != 3) return fail("a distribution and two numbers");
  const auto a = ParseNumber(parts[1]), b = ParseNumber(parts[2]);
  if (!a || !b) return fail("'" + parts[1] + "' and '" + parts[2] + "' must be numbers");
  p.a = *a;
  p.b = *b;
  if (parts[0] == "normal") {
    p.kind = UncertainParameter::Kind::kNormal;
    if (p.b < 0) return fail("the standard deviation must be >= 0");
  } else if (parts[0] == "uniform") {
    p.kind = UncertainParameter::Kind::kUniform;
    if (p.a > p.b) return fail("LO must not exceed HI");
  } else {
    return fail("unknown distribution '" + parts[0] + "'");
  }
  return p;
}

std::vector<UncertainParameter> ParseUncertainFile(const std::string& text, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw UsageError(fmt::format("{}:{}: YAML error: {}", source, e.mark.line + 1, e.msg));
  }
  if (!root.IsSequence())
    throw UsageError(source + ": must be a YAML list of {key, distribution, mean, std | min, max}");
  std::vector<UncertainParameter> out;
  for (std::size_t i = 0; i < root.size(); ++i) {
    const YAML::Node e = root[i];
    const std::string at = fmt::format("{}:{}: [{}]", source, e.Mark().line + 1, i);
    if (!e.IsMap()) throw UsageError(at + ": must be a map {key, distribution, ...}");
    auto scalar = [&](const char* name) {
      const YAML::Node v = e[name];
      if (!v || !v.IsScalar()) throw UsageError(at + "." + name + ": required (a scalar)");
      return v.as<std::string>();
    };
    const std::string dist = scalar("distribution");
    const char* a = dist == "uniform" ? "min" : "mean";
    const char* b = dist == "uniform" ? "max" : "std";
    for (auto it = e.begin(); it != e.end(); ++it) {
      const std::string k = it->first.as<std::string>();
      if (k != "key" && k != "distribution" && k != a && k != b)
        throw UsageError(
            fmt::format("{}.{}: unknown key (a {} entry has key, distribution, {}, {})", at, k, dist, a, b));
    }
    try {
      out.push_back(ParseUncertainParameter(scalar("key") + "=" + dist + ":" + scalar(a) + ":" + scalar(b)));
    } catch (const UsageError& x) {
      throw UsageError(at + ": " + x.what());
    }
  }
  return out;
}

std::vector<std::uint64_t> ParseSeedRange(const std::string& text) {
  const auto colon = text.find(':');
  const auto lo = ParseNumber(text.substr(0, colon));
  const auto hi = colon == std::string::npos ? std::optional<double>() : ParseNumber(text.substr(colon + 1));
  if (!lo || !hi || *lo < 0 || *hi < *lo || *lo != std::floor(*lo) || *hi != std::floor(*hi) || *hi > 9e15)
    throw UsageError("--seeds " + text + ": expected FIRST:LAST, whole numbers 0 <= FIRST <= LAST");
  if (*hi - *lo + 1 > 1e6) throw UsageError("--seeds " + text + ": at most 1000000 seeds");
  std::vector<std::uint64_t> seeds;
  for (auto s = static_cast<std::uint64_t>(*lo); s <= static_cast<std::uint64_t>(*hi); ++s) seeds.push_back(s);
  return seeds;
}

double DrawUncertain(const UncertainParameter& p, std::size_t index, std::uint64_t seed) {
  std::uint64_t state =
      seed * 0xD1B54A32D192ED03ULL ^ (static_cast<std::uint64_t>(index) + 1) * 0x9E3779B97F4A7C15ULL ^ Fnv1a(p.key);
  const double u1 = Uniform(state), u2 = Uniform(state);
  if (p.kind == UncertainParameter::Kind::kUniform) return p.a + (p.b - p.a) * u1;
  return p.a + p.b * std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * kPi * u2);  // Box–Muller
}

KpiStatistics ComputeStatistics(std::vector<double> v) {
  KpiStatistics s;
  s.n = v.size();
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  double sum = 0.0;
  for (double x : v) sum += x;
  s.mean = sum / static_cast<double>(s.n);
  double ss = 0.0;
  for (double x : v) ss += (x - s.mean) * (x - s.mean);  // two-pass: no cancellation
  s.std = s.n > 1 ? std::sqrt(ss / static_cast<double>(s.n - 1)) : 0.0;
  auto quantile = [&](double q) {
    const double h = static_cast<double>(s.n - 1) * q;
    const auto lo = static_cast<std::size_t>(std::floor(h));
    const std::size_t hi = std::min(lo + 1, s.n - 1);
    return v[lo] + (h - static_cast<double>(lo)) * (v[hi] - v[lo]);
  };
  s.min = v.front();
  s.max = v.back();
  s.p5 = quantile(0.05);
  s.p50 = quantile(0.50);
  s.p95 = quantile(0.95);
  return s;
}

void WriteStatistics(const std::string& summary_csv, const std::vector<std::string>& group_keys,
                     const std::string& output) {
  std::ifstream in(summary_csv);
  if (!in) throw IoError(summary_csv + ": cannot read");
  std::string line;
  if (!std::getline(in, line)) throw IoError(summary_csv + ": empty");
  const auto header = ParseCsvRow(line);
  auto column = [&](const std::string& name) {
    const auto it = std::find(header.begin(), header.end(), name);
    if (it == header.end()) throw InvalidArgument(summary_csv + ": no column '" + name + "'");
    return static_cast<std::size_t>(it - header.begin());
  };
  std::vector<std::size_t> group_cols;
  for (const auto& k : group_keys) group_cols.push_back(column(k));
  const std::size_t status_col = column("status"), warnings_col = column("warnings"), error_col = column("error");
  // The KPI columns: between warnings and error.
  std::vector<std::size_t> kpi_cols;
  for (std::size_t c = warnings_col + 1; c < error_col; ++c) kpi_cols.push_back(c);

  const std::string partial = output + ".partial";
  std::FILE* out = std::fopen(partial.c_str(), "wb");
  if (!out) throw IoError(partial + ": cannot write");
  auto write = [&](const std::vector<std::string>& cells) {
    const std::string row = CsvRow(cells) + "\n";
    if (std::fwrite(row.data(), 1, row.size(), out) != row.size()) {
      std::fclose(out);
      throw IoError(partial + ": cannot write");
    }
  };
  std::vector<std::string> h = group_keys;
  for (const char* c :
       {"kpi", "runs", "ok", "failed", "diverged", "missing", "n", "mean", "std", "min", "p5", "p50", "p95", "max"})
    h.push_back(c);
  write(h);

  struct Group {
    std::vector<std::string> key;
    std::size_t runs = 0, ok = 0, failed = 0, diverged = 0, missing = 0;
    std::vector<std::vector<double>> values;  ///< per KPI column
  } g;
  bool open = false;
  auto flush = [&] {
    if (!open) return;
    auto counts = [&](std::vector<std::string>& cells) {
      for (std::size_t x : {g.runs, g.ok, g.failed, g.diverged, g.missing}) cells.push_back(std::to_string(x));
    };
    for (std::size_t k = 0; k < kpi_cols.size(); ++k) {
      std::vector<std::string> cells = g.key;
      cells.push_back(header[kpi_cols[k]]);
      counts(cells);
      const KpiStatistics s = ComputeStatistics(std::move(g.values[k]));
      cells.push_back(std::to_string(s.n));
      for (double x : {s.mean, s.std, s.min, s.p5, s.p50, s.p95, s.max}) cells.push_back(s.n ? CsvNumber(x) : "");
      write(cells);
    }
    if (kpi_cols.empty()) {  // no run succeeded anywhere: the counts alone
      std::vector<std::string> cells = g.key;
      cells.push_back("");
      counts(cells);
      cells.insert(cells.end(), 8, "");
      cells[cells.size() - 8] = "0";
      write(cells);
    }
  };
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    const auto cells = ParseCsvRow(line);
    if (cells.size() != header.size()) {
      std::fclose(out);
      throw InvalidArgument(summary_csv + ": a row has " + std::to_string(cells.size()) + " cells, the header " +
                            std::to_string(header.size()));
    }
    std::vector<std::string> key;
    for (auto c : group_cols) key.push_back(cells[c]);
    if (!open || key != g.key) {
      flush();
      g = Group{key, 0, 0, 0, 0, 0, std::vector<std::vector<double>>(kpi_cols.size())};
      open = true;
    }
    ++g.runs;
    const std::string& status = cells[status_col];
    if (status == "ok") {
      ++g.ok;
      for (std::size_t k = 0; k < kpi_cols.size(); ++k) {
        const auto v = ParseNumber(cells[kpi_cols[k]]);
        if (v) g.values[k].push_back(*v);
      }
    } else if (status == "diverged") {
      ++g.diverged;
    } else if (status == "missing") {
      ++g.missing;
    } else {
      ++g.failed;
    }
  }
  flush();
  if (std::fclose(out) != 0 || std::rename(partial.c_str(), output.c_str()) != 0)
    throw IoError(output + ": cannot write");
}

}  // namespace uavmpc::batch
