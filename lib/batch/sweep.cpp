#include "batch/sweep.hpp"

#include "batch/montecarlo.hpp"

#include <fmt/format.h>
#include <sys/stat.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <thread>
#include <unordered_map>

#include "core/deadline.hpp"
#include "core/error.hpp"
#include "io/csv.hpp"
#include "io/runner.hpp"
#include "io/summary.hpp"
#include "io/trace_meta.hpp"
#include "scenario/loader.hpp"

namespace uavmpc::batch {
namespace fs = std::filesystem;
namespace {

constexpr const char* kFormat = "uavmpc-sweep-1";

std::string PointName(std::size_t index, std::size_t n) {
  std::size_t width = 1;
  for (std::size_t m = n > 0 ? n - 1 : 0; m >= 10; m /= 10) ++width;
  return fmt::format("{:0{}}", index, std::max<std::size_t>(4, width));
}

/// A failed point's exit code and message, formatted as `uavmpc run` prints it.
std::pair<int, std::string> Classify(std::exception_ptr e) {
  try {
    std::rethrow_exception(e);
  } catch (const scenario::ScenarioError& x) {
    return {kPointScenario, std::string("error: ") + x.what()};
  } catch (const NumericalError& x) {
    return {kPointNumerical, std::string("numerical error: ") + x.what()};
  } catch (const IoError& x) {
    return {kPointIo, std::string("I/O error: ") + x.what()};
  } catch (const std::exception& x) {
    return {kPointInternal, std::string("internal error (please report): ") + x.what()};
  } catch (...) {
    return {kPointInternal, "internal error (please report): unknown exception"};
  }
}

/// The values drawn for point i's seed, one per uncertain parameter, as the text its override and
/// its summary.csv cell carry (montecarlo.hpp; the seed axis is required with --uncertain).
std::vector<std::string> UncertainValues(const Grid& grid, const std::vector<UncertainParameter>& uncertain,
                                         std::size_t i) {
  std::vector<std::string> out;
  if (uncertain.empty()) return out;
  const auto& axes = grid.axes();
  const auto it = std::find_if(axes.begin(), axes.end(), [](const GridAxis& a) { return a.key == "seed"; });
  if (it == axes.end()) throw UsageError("--uncertain needs --seeds (one draw of every parameter per seed)");
  const std::string seed_text = grid.Values(i)[static_cast<std::size_t>(it - axes.begin())];
  const auto seed = ParseNumber(seed_text);
  if (!seed || *seed < 0 || *seed != std::floor(*seed) || *seed > 9.007199254740992e15)
    throw UsageError("--uncertain: the seed '" + seed_text + "' is not a whole number >= 0");
  for (std::size_t j = 0; j < uncertain.size(); ++j)
    out.push_back(CsvNumber(DrawUncertain(uncertain[j], j, static_cast<std::uint64_t>(*seed))));
  return out;
}

std::vector<std::string> PointOverrides(const SweepOptions& o, const Grid& grid, std::size_t i) {
  std::vector<std::string> v = o.fixed_overrides;
  for (auto& s : grid.Overrides(i)) v.push_back(std::move(s));
  const auto drawn = UncertainValues(grid, o.uncertain, i);
  for (std::size_t j = 0; j < drawn.size(); ++j) v.push_back(o.uncertain[j].key + "=" + drawn[j]);
  return v;
}

std::vector<std::string> UncertainSpecs(const std::vector<UncertainParameter>& uncertain) {
  std::vector<std::string> specs;
  for (const auto& u : uncertain) specs.push_back(u.spec);
  return specs;
}

nlohmann::json SweepJson(const SweepOptions& o, const std::string& base_text, const Grid& grid) {
  nlohmann::json j;
  j["format"] = kFormat;
  j["scenario"] = o.scenario_path;
  j["scenario_fnv1a64"] = io::Fnv1a64(base_text);
  j["set"] = o.fixed_overrides;
  j["grid"] = nlohmann::json::array();
  for (const auto& a : grid.axes()) j["grid"].push_back({{"key", a.key}, {"values", a.values}});
  j["points"] = grid.num_points();
  j["uncertain"] = UncertainSpecs(o.uncertain);
  j["traces"] = o.write_traces;
  j["command_line"] = o.command_line;
  return j;
}

nlohmann::json ReadSweepJson(const std::string& dir) {
  const std::string path = (fs::path(dir) / "sweep.json").string();
  if (!fs::exists(path)) throw UsageError(dir + ": not a sweep directory (no sweep.json)");
  try {
    auto j = nlohmann::json::parse(io::ReadTextFile(path));
    if (!j.is_object() || j.value("format", "") != kFormat) throw UsageError(path + ": not a uavmpc sweep file");
    return j;
  } catch (const nlohmann::json::exception& e) {
    throw UsageError(path + ": unreadable: " + e.what());
  }
}

Grid GridFromJson(const nlohmann::json& j, const std::string& where) {
  try {
    std::vector<GridAxis> axes;
    for (const auto& a : j.at("grid"))
      axes.push_back({a.at("key").get<std::string>(), a.at("values").get<std::vector<std::string>>()});
    Grid g(axes);
    if (g.num_points() != j.at("points").get<std::size_t>()) throw UsageError(where + ": inconsistent point count");
    return g;
  } catch (const nlohmann::json::exception& e) {
    throw UsageError(where + ": unreadable: " + e.what());
  }
}

/// Creates DIR (refusing a non-empty one unless resuming) and writes or checks sweep.json.
void PrepareDir(const SweepOptions& o, const std::string& base_text, const Grid& grid) {
  const fs::path dir(o.dir);
  const nlohmann::json want = SweepJson(o, base_text, grid);
  std::error_code ec;
  const bool exists = fs::exists(dir, ec);
  if (exists && !fs::is_directory(dir, ec)) throw UsageError(o.dir + ": exists and is not a directory");
  const bool empty = !exists || fs::is_empty(dir, ec);
  if (!empty && !o.resume)
    throw UsageError(o.dir + ": not empty (an earlier sweep?); use --resume to continue it, or another directory");
  if (!empty) {
    const nlohmann::json have = ReadSweepJson(o.dir);
    for (const char* key : {"scenario_fnv1a64", "set", "grid", "points", "uncertain"}) {
      const nlohmann::json none = std::string(key) == "uncertain" ? nlohmann::json::array() : nlohmann::json();
      if (have.value(key, none) == want[key]) continue;
      const std::string what = std::string(key) == "scenario_fnv1a64"
                                   ? fmt::format("the scenario {} has changed since the sweep started", o.scenario_path)
                                   : fmt::format("{} differs (sweep: {}, now: {})", key,
                                                 have.value(key, nlohmann::json()).dump(), want[key].dump());
      throw UsageError(fmt::format("--resume {}: not the same sweep: {}", o.dir, what));
    }
    return;
  }
  fs::create_directories(dir / "points", ec);
  if (ec) throw IoError(o.dir + ": cannot create the directory: " + ec.message());
  io::WriteFileAtomic((dir / "sweep.json").string(), want.dump(2) + "\n");
}

/// The first point that loads; if none does, rethrows the error of point 0 (a typo in a key fails
/// every point: report it once, write nothing).
void PrecheckLoads(const SweepOptions& o, const std::string& base_text, const Grid& grid) {
  std::exception_ptr first;
  for (std::size_t i = 0; i < grid.num_points(); ++i) {
    try {
      scenario::LoadScenarioText(base_text, o.scenario_path, PointOverrides(o, grid, i));
      return;
    } catch (const scenario::ScenarioError&) {
      if (!first) first = std::current_exception();
    }
  }
  if (first) std::rethrow_exception(first);
}

void RemoveIfExists(const fs::path& p) {
  std::error_code ec;
  fs::remove(p, ec);
}

/// A file written line by line to PATH.partial, renamed to PATH by Commit().
class StreamFile {
 public:
  explicit StreamFile(std::string path) : path_(std::move(path)), partial_(path_ + ".partial") {
    file_ = std::fopen(partial_.c_str(), "wb");
    if (!file_) throw IoError(partial_ + ": cannot write");
  }
  ~StreamFile() {
    if (file_) std::fclose(file_);
  }
  StreamFile(const StreamFile&) = delete;
  StreamFile& operator=(const StreamFile&) = delete;
  void Line(const std::string& s) {
    if (std::fwrite(s.data(), 1, s.size(), file_) != s.size() || std::fputc('\n', file_) == EOF)
      throw IoError(partial_ + ": cannot write");
  }
  void Flush() { std::fflush(file_); }
  void Commit() {
    const bool ok = std::fclose(file_) == 0;
    file_ = nullptr;
    if (!ok || std::rename(partial_.c_str(), path_.c_str()) != 0) throw IoError(path_ + ": cannot write");
  }

 private:
  std::string path_, partial_;
  std::FILE* file_ = nullptr;
};

/// A campaign (a seed axis): DIR/statistics.csv over the seeds of each point of the other axes.
void WriteCampaignStatistics(const std::string& dir, const Grid& grid, const std::string& summary_csv) {
  std::vector<std::string> groups;
  bool seeds = false;
  for (const auto& a : grid.axes()) {
    if (a.key == "seed")
      seeds = true;
    else
      groups.push_back(a.key);
  }
  if (seeds) WriteStatistics(summary_csv, groups, (fs::path(dir) / "statistics.csv").string());
}

std::vector<std::string> FixedHeader(const Grid& grid, const std::vector<UncertainParameter>& uncertain) {
  std::vector<std::string> h{"index", "point"};
  for (const auto& a : grid.axes()) h.push_back(a.key);
  for (const auto& u : uncertain) h.push_back(u.key);
  h.insert(h.end(), {"status", "exit_code", "warnings"});
  return h;
}

std::vector<std::string> RowCells(std::size_t index, const Grid& grid, const std::vector<UncertainParameter>& uncertain,
                                  const PointStatus& p, const std::vector<std::string>& kpi_names,
                                  const std::unordered_map<std::string, std::size_t>& kpi_column, bool* extra) {
  std::vector<std::string> cells{std::to_string(index), PointName(index, grid.num_points())};
  for (auto& v : grid.Values(index)) cells.push_back(std::move(v));
  for (auto& v : UncertainValues(grid, uncertain, index)) cells.push_back(std::move(v));
  cells.push_back(p.status);
  cells.push_back(p.exit_code >= 0 ? std::to_string(p.exit_code) : "");
  cells.push_back(std::to_string(p.warnings));
  const std::size_t base = cells.size();
  cells.resize(base + kpi_names.size());
  for (const auto& [name, value] : p.kpis) {
    const auto it = kpi_column.find(name);
    if (it == kpi_column.end()) {
      if (extra) *extra = true;
      continue;
    }
    cells[base + it->second] = CsvNumber(value);
  }
  std::string msg = p.message;
  std::replace(msg.begin(), msg.end(), '\n', ' ');
  cells.push_back(msg);
  return cells;
}

/// Streams rows in index order as points finish (in any order). The KPI columns are those of the
/// first ok point to arrive; rows are held back until they are known.
class SummaryWriter {
 public:
  SummaryWriter(const std::string& path, const Grid& grid, const std::vector<UncertainParameter>& uncertain)
      : file_(path), grid_(grid), uncertain_(uncertain) {}

  void Add(std::size_t index, PointStatus p) {
    if (!header_ && p.status == "ok") WriteHeader(p.kpis);
    pending_.emplace(index, std::move(p));
    if (header_) Drain();
  }
  /// Returns true if some point had KPIs outside the header.
  bool Finish() {
    if (!header_) WriteHeader({});
    Drain();
    file_.Commit();
    return extra_;
  }

 private:
  void WriteHeader(const Kpis& kpis) {
    auto h = FixedHeader(grid_, uncertain_);
    for (const auto& kv : kpis) {
      kpi_column_.emplace(kv.first, names_.size());
      names_.push_back(kv.first);
      h.push_back(kv.first);
    }
    h.push_back("error");
    file_.Line(CsvRow(h));
    header_ = true;
  }
  void Drain() {
    bool wrote = false;
    for (auto it = pending_.find(next_); it != pending_.end(); it = pending_.find(next_)) {
      file_.Line(CsvRow(RowCells(next_, grid_, uncertain_, it->second, names_, kpi_column_, &extra_)));
      pending_.erase(it);
      ++next_;
      wrote = true;
    }
    if (wrote) file_.Flush();
  }

  StreamFile file_;
  const Grid& grid_;
  const std::vector<UncertainParameter>& uncertain_;
  bool header_ = false, extra_ = false;
  std::size_t next_ = 0;
  std::map<std::size_t, PointStatus> pending_;
  std::vector<std::string> names_;
  std::unordered_map<std::string, std::size_t> kpi_column_;
};

/// Runs one point in its directory. Never throws for a failure of the point itself.
PointStatus RunPoint(const SweepOptions& o, scenario::ScenarioLoader& loader, const Grid& grid, std::size_t i) {
  const fs::path dir = fs::path(o.dir) / "points" / PointName(i, grid.num_points());
  PointStatus st;
  const auto overrides = PointOverrides(o, grid, i);
  std::string point_label;
  for (const auto& s : grid.Overrides(i)) point_label += " " + s;
  try {
    std::error_code ec;
    // A directory just made holds nothing to remove (a fresh sweep: four system calls fewer a
    // point). mkdir(2) first: its parent `points/` exists in every sweep (create_directories would
    // stat the path and its parent before making it).
    const bool made = ::mkdir(dir.c_str(), 0777) == 0;
    if (!made && !(errno == EEXIST && fs::is_directory(dir, ec))) {
      fs::create_directories(dir, ec);
      if (ec) throw IoError(dir.string() + ": cannot create the directory: " + ec.message());
    } else if (!made) {
      for (const char* f : {"summary.json", "exit_code", "error.txt", "warnings.txt"}) RemoveIfExists(dir / f);
    }
  } catch (...) {
    auto [code, msg] = Classify(std::current_exception());
    return {"failed", code, msg, 0, {}};
  }
  std::string effective_yaml;
  try {
    const scenario::Scenario s = loader.Load(overrides);
    io::RunParts parts;
    parts.max_record_bytes = o.max_record_bytes;
    parts.stream = true;       // the point's trace straight to its file: memory flat in the mission length
    parts.summary_indent = 2;  // summary.json as written
    parts.summary_kpis = true;
    std::optional<io::StagedFile> trace_file;
    if (o.write_traces) parts.trace_file = &trace_file.emplace((dir / "trace.csv").string());
    io::RunOutput out =
        io::RunScenario(s, o.command_line + "  # point " + std::to_string(i) + ":" + point_label, parts);
    effective_yaml = std::move(out.effective_yaml);
    io::WriteFileAtomic((dir / "scenario.yaml").string(), effective_yaml);
    if (trace_file) {
      trace_file->Commit();
      io::WriteFileAtomic((dir / "trace.meta.json").string(), io::TraceMetaText(s, out.result.trace.columns()));
    }
    if (!out.warnings.empty()) {
      std::string w;
      for (const auto& x : out.warnings) w += "warning: " + x + "\n";
      io::WriteFileAtomic((dir / "warnings.txt").string(), w);
    }
    st.warnings = static_cast<int>(out.warnings.size());
    if (out.result.health.diverged) {  // never "ok": the status, the exit code and the message first
      st.status = "diverged";
      st.exit_code = kPointDiverged;
      st.message = "diverged: " + out.result.health.message;
      io::WriteFileAtomic((dir / "error.txt").string(), st.message + "\n");
      io::WriteFileAtomic((dir / "exit_code").string(), std::to_string(st.exit_code) + "\n");
    } else {
      st.status = "ok";
      st.exit_code = kPointOk;
      st.kpis = std::move(out.summary_kpis);
    }
    io::WriteFileAtomic((dir / "summary.json").string(), out.summary_json + "\n");  // last: "finished"
    return st;
  } catch (const TimeLimitExceeded&) {
    throw;  // ends the sweep (--timeout); the finished points stay for --resume
  } catch (...) {
    auto [code, msg] = Classify(std::current_exception());
    st = {"failed", code, msg, 0, {}};
  }
  try {  // record the failure; a point that cannot even record it stays "missing" on disk
    if (!effective_yaml.empty()) io::WriteFileAtomic((dir / "scenario.yaml").string(), effective_yaml);
    io::WriteFileAtomic((dir / "error.txt").string(), st.message + "\n");
    io::WriteFileAtomic((dir / "exit_code").string(), std::to_string(st.exit_code) + "\n");
  } catch (const std::exception&) {
  }
  return st;
}

}  // namespace

std::string ShellQuote(const std::string& arg) {
  if (!arg.empty() &&
      arg.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-./=:,+@%") ==
          std::string::npos)
    return arg;
  std::string q = "'";
  for (char c : arg) {
    if (c == '\'')
      q += "'\\''";
    else
      q += c;
  }
  return q + "'";
}

PointStatus ReadPointStatus(const std::string& point_dir) {
  const fs::path dir(point_dir);
  PointStatus st;
  std::error_code ec;
  if (fs::exists(dir / "warnings.txt", ec)) {
    std::ifstream in(dir / "warnings.txt");
    for (std::string line; std::getline(in, line);) st.warnings += line.rfind("warning:", 0) == 0;
  }
  if (fs::exists(dir / "summary.json", ec)) {
    try {
      const std::string text = io::ReadTextFile((dir / "summary.json").string());
      const auto summary = nlohmann::json::parse(text);
      if (summary.value("run_status", "ok") == "diverged") {
        st.status = "diverged";
        st.exit_code = kPointDiverged;
        st.message = "diverged: " + summary["divergence"].value("message", std::string());
        return st;
      }
      st.kpis = FlattenSummary(text);
      st.status = "ok";
      st.exit_code = kPointOk;
      return st;
    } catch (const nlohmann::json::exception&) {
      // a truncated file (an external job killed while writing): treat as not finished
    } catch (const InvalidArgument&) {
    }
  }
  if (fs::exists(dir / "exit_code", ec)) {
    st.status = "failed";
    try {
      st.exit_code = std::stoi(io::ReadTextFile((dir / "exit_code").string()));
    } catch (const std::exception&) {
      st.exit_code = kPointInternal;
    }
    if (fs::exists(dir / "error.txt", ec)) {
      st.message = io::ReadTextFile((dir / "error.txt").string());
      while (!st.message.empty() && (st.message.back() == '\n' || st.message.back() == '\r')) st.message.pop_back();
    }
    return st;
  }
  st.status = "missing";
  st.exit_code = -1;
  st.warnings = 0;
  return st;
}

bool ResumeSkips(const PointStatus& s) {
  return s.status == "ok" || s.status == "diverged" ||
         (s.status == "failed" && (s.exit_code == kPointScenario || s.exit_code == kPointNumerical));
}

SweepReport RunSweep(const SweepOptions& o, const std::function<void(const SweepProgress&)>& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::string base_text = scenario::ReadScenarioText(o.scenario_path);
  const Grid grid(o.axes);
  PrecheckLoads(o, base_text, grid);
  PrepareDir(o, base_text, grid);

  const std::size_t n = grid.num_points();
  SweepReport report;
  report.points = n;
  report.summary_csv = (fs::path(o.dir) / "summary.csv").string();
  SummaryWriter writer(report.summary_csv, grid, o.uncertain);

  std::mutex mu;
  std::condition_variable cv;
  std::atomic<std::size_t> next{0};
  std::atomic<bool> stop{false};
  std::exception_ptr fatal;
  std::size_t done = 0, lowest_failed = n;

  auto worker = [&] {
    scenario::ScenarioLoader loader(base_text, o.scenario_path);  // the base text parsed once per thread
    for (std::size_t i = next++; i < n && !stop; i = next++) {
      PointStatus st;
      bool skipped = false;
      if (o.resume) {
        st = ReadPointStatus((fs::path(o.dir) / "points" / PointName(i, n)).string());
        skipped = ResumeSkips(st);
      }
      if (!skipped) {
        try {
          st = RunPoint(o, loader, grid, i);
        } catch (...) {  // --timeout
          std::lock_guard<std::mutex> lock(mu);
          if (!fatal) fatal = std::current_exception();
          stop = true;
          cv.notify_one();
          return;
        }
      }
      std::lock_guard<std::mutex> lock(mu);
      ++done;
      if (skipped) ++report.skipped;
      if (st.status == "ok")
        ++report.ok;
      else if (st.status == "diverged")
        ++report.diverged;
      else
        ++report.failed;
      if (st.warnings > 0) ++report.with_warnings;
      if (st.status != "ok" && i < lowest_failed) {
        lowest_failed = i;
        std::string label;
        for (const auto& s : grid.Overrides(i)) label += (label.empty() ? "" : " ") + s;
        report.first_failure = fmt::format("point {} ({}): {}", i, label, st.message);
      }
      try {
        writer.Add(i, std::move(st));
      } catch (...) {
        if (!fatal) fatal = std::current_exception();
        stop = true;
      }
      if (done == n || stop) cv.notify_one();  // progress polls every 100 ms: no wake-up per point
    }
  };
  const int jobs = std::max(1, std::min<int>(o.jobs, static_cast<int>(std::min<std::size_t>(n, 1024))));
  std::vector<std::thread> threads;
  for (int k = 0; k < jobs; ++k) threads.emplace_back(worker);
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  {
    std::unique_lock<std::mutex> lock(mu);
    double last_report = 0.0;
    while (done < n && !stop) {
      cv.wait_for(lock, std::chrono::milliseconds(100));
      if (progress && elapsed() - last_report >= 0.1) {  // at most 10 redraws a second
        last_report = elapsed();
        const SweepProgress p{done, n, report.failed, report.skipped, elapsed()};
        lock.unlock();
        progress(p);
        lock.lock();
      }
    }
  }
  for (auto& t : threads) t.join();
  if (fatal) std::rethrow_exception(fatal);
  if (writer.Finish()) {
    Collect(o.dir, report.summary_csv);  // (it writes statistics.csv too)
    report.rebuilt = true;
  } else {
    WriteCampaignStatistics(o.dir, grid, report.summary_csv);
  }
  report.wall_s = elapsed();
  if (progress) progress({done, n, report.failed, report.skipped, report.wall_s});
  return report;
}

std::size_t EmitJobs(const SweepOptions& o, const std::string& executable,
                     const std::function<void(const std::string&)>& emit) {
  const std::string base_text = scenario::ReadScenarioText(o.scenario_path);
  const Grid grid(o.axes);
  PrecheckLoads(o, base_text, grid);
  PrepareDir(o, base_text, grid);
  const std::size_t n = grid.num_points();
  const fs::path root = fs::absolute(o.dir);
  std::size_t jobs = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const fs::path dir = root / "points" / PointName(i, n);
    if (o.resume && ResumeSkips(ReadPointStatus(dir.string()))) continue;
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec) throw IoError(dir.string() + ": cannot create the directory: " + ec.message());
    for (const char* f : {"summary.json", "exit_code", "error.txt", "warnings.txt"}) RemoveIfExists(dir / f);
    std::string yaml;
    try {
      yaml = scenario::ToYaml(scenario::LoadScenarioText(base_text, o.scenario_path, PointOverrides(o, grid, i)));
    } catch (const scenario::ScenarioError& e) {
      io::WriteFileAtomic((dir / "error.txt").string(), std::string("error: ") + e.what() + "\n");
      io::WriteFileAtomic((dir / "exit_code").string(), std::to_string(kPointScenario) + "\n");
      continue;
    }
    io::WriteFileAtomic((dir / "scenario.yaml").string(), yaml);
    std::string line = ShellQuote(executable) + " run " + ShellQuote((dir / "scenario.yaml").string());
    if (o.write_traces) line += " -o " + ShellQuote((dir / "trace.csv").string());
    line += " --summary " + ShellQuote((dir / "summary.json").string());
    emit(line);
    ++jobs;
  }
  return jobs;
}

CollectReport Collect(const std::string& dir, const std::string& output,
                      const std::function<void(const std::string&)>& sink) {
  const nlohmann::json spec = ReadSweepJson(dir);
  const Grid grid = GridFromJson(spec, (fs::path(dir) / "sweep.json").string());
  std::vector<UncertainParameter> uncertain;
  for (const auto& u : spec.value("uncertain", std::vector<std::string>()))
    uncertain.push_back(ParseUncertainParameter(u));
  const std::size_t n = grid.num_points();
  auto point_dir = [&](std::size_t i) { return (fs::path(dir) / "points" / PointName(i, n)).string(); };
  // Pass 1: the union of KPI names, in order of first appearance.
  std::vector<std::string> names;
  std::unordered_map<std::string, std::size_t> column;
  for (std::size_t i = 0; i < n; ++i)
    for (const auto& kv : ReadPointStatus(point_dir(i)).kpis)
      if (column.emplace(kv.first, names.size()).second) names.push_back(kv.first);
  // Pass 2: the rows.
  CollectReport report;
  report.points = n;
  report.output = output.empty() ? (fs::path(dir) / "summary.csv").string() : output;
  std::unique_ptr<StreamFile> file;
  if (!sink) file = std::make_unique<StreamFile>(report.output);
  auto line = [&](const std::string& s) {
    if (sink)
      sink(s + "\n");
    else
      file->Line(s);
  };
  auto header = FixedHeader(grid, uncertain);
  header.insert(header.end(), names.begin(), names.end());
  header.push_back("error");
  line(CsvRow(header));
  for (std::size_t i = 0; i < n; ++i) {
    const PointStatus st = ReadPointStatus(point_dir(i));
    report.ok += st.status == "ok";
    report.failed += st.status == "failed";
    report.missing += st.status == "missing";
    report.diverged += st.status == "diverged";
    if (st.status == "missing") report.missing_points.push_back(PointName(i, n));
    line(CsvRow(RowCells(i, grid, uncertain, st, names, column, nullptr)));
  }
  if (file) {
    file->Commit();
    if (fs::path(report.output) == fs::path(dir) / "summary.csv") WriteCampaignStatistics(dir, grid, report.output);
  }
  return report;
}

}  // namespace uavmpc::batch
