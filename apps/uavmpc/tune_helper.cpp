// uavmpc tune in the static-PIE build of the tool (apps/uavmpc/CMakeLists.txt, UAVMPC_STATIC_PIE):
// the search needs NLopt, which Debian ships as a shared library only, and a static binary cannot
// load it. This registration hands the whole command line to the sibling executable uavmpc-tune
// (the same tool linked dynamically, with NLopt and every other command), found next to this
// executable: `uavmpc tune ARGS` is `uavmpc-tune tune ARGS` with the same argv[0], so its help,
// messages, outputs and exit codes are the ones the dynamic tool gives.
#include <fmt/format.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <string>
#include <system_error>

#include "app.hpp"

namespace uavmpc::app {
namespace {

/// The helper's path: uavmpc-tune beside the running executable (/proc/self/exe, symlinks
/// resolved, so a link to the tool in another directory still finds it).
std::string HelperPath() {
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) return "uavmpc-tune";
  return (self.parent_path() / "uavmpc-tune").string();
}

}  // namespace

void RegisterTune(CLI::App& app, Context& ctx) {
  auto* cmd = app.add_subcommand("tune", kTuneDescription);
  // Every argument after `tune`, --help included, is the helper's to parse.
  cmd->prefix_command();
  cmd->set_help_flag();
  cmd->callback([&ctx] {
    ctx.action = [&ctx] {
      const std::string helper = HelperPath();
      ::execv(helper.c_str(), ctx.argv);
      const int error = errno;  // execv returns only on failure
      fmt::print(stderr,
                 "error: uavmpc tune runs {} (built and installed with uavmpc, as the search needs the shared "
                 "NLopt library), which cannot be started: {}\n",
                 helper, std::strerror(error));
      return kUnavailable;
    };
  });
}

}  // namespace uavmpc::app
