// The whole `uavmpc run` process (issue 2, criterion 10 (c): `uavmpc run configs/paper_fig4.yaml`
// ≤ 10 ms), measured as the user sees it: posix_spawn of the built tool, wait for its exit, wall
// time (the child's CPU is not in the benchmark's own CPU clock, hence UseRealTime). Beside it the
// same for `uavmpc --version` (process start-up alone) and /bin/true (the machine's cost of
// starting any process), so a figure can be read against the machine it was measured on.
//   build/tests/benchmarks/uavmpc_bench --benchmark_filter=Process --benchmark_repetitions=5
#include <benchmark/benchmark.h>
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

extern char** environ;

namespace {

/// Spawns argv[0] with argv (stdout to /dev/null, stderr inherited) and waits; throws unless it
/// exits with 0.
void SpawnAndWait(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  argv.reserve(args.size() + 1);
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) {
    throw std::runtime_error("posix_spawn failed: " + args[0]);
  }
  int status = 0;
  if (waitpid(pid, &status, 0) != pid || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    throw std::runtime_error(args[0] + " did not exit with 0");
  }
}

/// Times the process args once per iteration, after a warm-up run (the page cache). `prepare`, if
/// given, runs before the warm-up and before each timed run, outside the timing (deleting what the
/// previous run wrote).
void RunProcess(benchmark::State& state, const std::vector<std::string>& args,
                const std::function<void()>& prepare = nullptr) {
  try {
    if (prepare) prepare();
    SpawnAndWait(args);
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
    return;
  }
  for (auto _ : state) {
    if (prepare) {
      state.PauseTiming();
      prepare();
      state.ResumeTiming();
    }
    SpawnAndWait(args);
  }
}

std::string Tmp(const char* name) { return "/tmp/uavmpc_bench_" + std::to_string(getpid()) + "_" + name; }

void BM_Process_run_paper_fig4(benchmark::State& state) {
  const std::string csv = Tmp("fig4.csv");
  const std::string json = Tmp("fig4.json");
  RunProcess(state, {UAVMPC_BINARY, "run", UAVMPC_SOURCE_DIR "/configs/paper_fig4.yaml", "-o", csv, "--summary", json});
  std::remove(csv.c_str());
  std::remove(json.c_str());
  std::remove(Tmp("fig4.meta.json").c_str());
  state.SetLabel("uavmpc run configs/paper_fig4.yaml -o CSV --summary JSON (target <= 10 ms)");
}
BENCHMARK(BM_Process_run_paper_fig4)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_Process_run_paper_fig4_trace_only(benchmark::State& state) {
  const std::string csv = Tmp("fig4_only.csv");
  RunProcess(state, {UAVMPC_BINARY, "run", UAVMPC_SOURCE_DIR "/configs/paper_fig4.yaml", "-o", csv});
  std::remove(csv.c_str());
  std::remove(Tmp("fig4_only.meta.json").c_str());
  state.SetLabel(
      "uavmpc run configs/paper_fig4.yaml -o CSV, replacing the CSV and its .meta.json (issue 16 asks <= 2 ms above "
      "/bin/true)");
}
BENCHMARK(BM_Process_run_paper_fig4_trace_only)->Unit(benchmark::kMillisecond)->UseRealTime();

/// The same run writing a new CSV each time: the previous trace and sidecar are deleted outside
/// the timing. Replacing an existing file costs more on ext4, which writes the new data back
/// before the rename (auto_da_alloc) so that a crash leaves the old or the new file.
void BM_Process_run_paper_fig4_new_trace(benchmark::State& state) {
  const std::string csv = Tmp("fig4_new.csv");
  const std::string meta = Tmp("fig4_new.meta.json");
  const auto remove_outputs = [&csv, &meta] {
    std::remove(csv.c_str());
    std::remove(meta.c_str());
  };
  RunProcess(state, {UAVMPC_BINARY, "run", UAVMPC_SOURCE_DIR "/configs/paper_fig4.yaml", "-o", csv}, remove_outputs);
  std::remove(csv.c_str());
  std::remove(meta.c_str());
  state.SetLabel("uavmpc run configs/paper_fig4.yaml -o CSV, a new CSV and .meta.json each time");
}
BENCHMARK(BM_Process_run_paper_fig4_new_trace)->Unit(benchmark::kMillisecond)->UseRealTime();

/// Issue 16 item 3: a 1000-point sweep of paper_fig4 on two threads, a trace, a summary, the
/// effective scenario and the trace's sidecar written per point (into a fresh directory each
/// time: the directory's removal is outside the timing). The counter runs_per_s is the throughput
/// (target >= 3000 runs/s on 2 cores).
void BM_Process_sweep_paper_fig4_1000(benchmark::State& state) {
  const std::string dir = Tmp("sweep");
  const std::vector<std::string> args = {UAVMPC_BINARY,
                                         "sweep",
                                         UAVMPC_SOURCE_DIR "/configs/paper_fig4.yaml",
                                         "--grid",
                                         "controller.move_weight=0.001:0.001:1",
                                         "-j",
                                         "2",
                                         "-o",
                                         dir,
                                         "--quiet"};
  RunProcess(state, args, [&dir] { std::filesystem::remove_all(dir); });
  std::filesystem::remove_all(dir);
  state.counters["runs_per_s"] =
      benchmark::Counter(1000.0 * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.SetLabel("uavmpc sweep paper_fig4, 1000 points, -j 2 (issue 16: >= 3000 runs/s)");
}
BENCHMARK(BM_Process_sweep_paper_fig4_1000)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(5);

void BM_Process_version(benchmark::State& state) {
  RunProcess(state, {UAVMPC_BINARY, "--version"});
  state.SetLabel("uavmpc --version (start-up alone)");
}
BENCHMARK(BM_Process_version)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_Process_bin_true(benchmark::State& state) {
  RunProcess(state, {"/bin/true"});
  state.SetLabel("/bin/true (this machine's process start)");
}
BENCHMARK(BM_Process_bin_true)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
