// uavmpc tune in the static-PIE build of the tool (apps/uavmpc/CMakeLists.txt, UAVMPC_STATIC_PIE):
// the search needs NLopt, which Debian ships as a shared library only, and a static binary cannot
// load it. This file hands the whole command line to the sibling executable uavmpc-tune (the same
// tool linked dynamically, with NLopt and every other command), found next to this executable:
// `uavmpc tune ARGS` is `uavmpc-tune tune ARGS` with the same argv[0], so its help, messages,
// outputs and exit codes are the ones the dynamic tool gives. main.cpp calls the hand-over before
// it builds the command line; the registration below only lists tune in `uavmpc --help`.
#include <fmt/format.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <system_error>

#include "app.hpp"

namespace uavmpc::app {
namespace {

/// Set in the helper's environment: a helper that is itself a forwarding tool (a copy of this
/// executable installed as uavmpc-tune) would otherwise exec itself forever.
constexpr const char* kForwardedVariable = "UAVMPC_TUNE_FORWARDED";

/// The directory of the running executable: /proc/self/exe with symlinks resolved (a link to the
/// tool elsewhere still finds the helper), else argv[0]'s directory if argv[0] is a path; empty
/// if neither is known (never the current directory by accident).
std::filesystem::path OwnDirectory(const char* argv0) {
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) return self.parent_path();
  const std::string a = argv0 != nullptr ? argv0 : "";
  if (a.find('/') == std::string::npos) return {};
  return std::filesystem::path(a).parent_path();
}

int ExecHelper(char** argv) {
  if (std::getenv(kForwardedVariable) != nullptr) {
    fmt::print(stderr,
               "error: uavmpc tune: the uavmpc-tune beside this executable hands tune over again (it is a copy of "
               "the static uavmpc, not the dynamically linked tool built with it)\n");
    return kUnavailable;
  }
  const std::filesystem::path dir = OwnDirectory(argv[0]);
  if (dir.empty()) {
    fmt::print(stderr,
               "error: uavmpc tune runs uavmpc-tune from this executable's directory, which cannot be found "
               "(/proc/self/exe is unreadable and argv[0] is not a path)\n");
    return kUnavailable;
  }
  const std::string helper = (dir / "uavmpc-tune").string();
  ::setenv(kForwardedVariable, "1", 1);
  ::execv(helper.c_str(), argv);
  const int error = errno;  // execv returns only on failure
  fmt::print(stderr,
             "error: uavmpc tune runs {} (built and installed with uavmpc, as the search needs the shared "
             "NLopt library), which cannot be started: {}\n",
             helper, std::strerror(error));
  return kUnavailable;
}

}  // namespace

TuneForwarder TuneRunsElsewhere() { return &ExecHelper; }

void RegisterTune(CLI::App& app, Context& ctx) {
  // Reached only when tune is not argv[1] (main.cpp hands that over first): the listing of
  // `uavmpc --help`, or a command line CLI11 will refuse anyway. Should CLI11 still select tune,
  // the arguments go to the helper as they are.
  auto* cmd = app.add_subcommand("tune", kTuneDescription);
  cmd->prefix_command();
  cmd->set_help_flag();
  cmd->callback([&ctx] { ctx.action = [&ctx] { return ExecHelper(ctx.argv); }; });
}

}  // namespace uavmpc::app
