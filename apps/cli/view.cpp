// `lucent view [INPUT] [--screenshot OUT.png] [--scene FILE] ...`: runs the Qt viewer. The CLI
// does not link Qt: it executes `lucent-view` from the folder the `lucent` binary is in,
// passing every argument through unchanged.
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "cli_common.h"

namespace lucent::cli {

namespace {

int runView(const std::vector<std::string>& args) {
    std::error_code ec;
    const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
    const std::filesystem::path viewer = self.parent_path() / "lucent-view";
    if (ec || !std::filesystem::exists(viewer)) {
        std::fprintf(
            stderr,
            "lucent: the viewer was not built (no lucent-view next to lucent; install qt6-base-dev "
            "and rebuild)\n");
        return 3;
    }
    const std::string program = viewer.string();
    std::vector<char*> argv;
    argv.push_back(const_cast<char*>(program.c_str()));
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    std::fflush(stdout);
    std::fflush(stderr);
    ::execv(program.c_str(), argv.data());
    std::fprintf(stderr, "lucent: cannot run %s: %s\n", program.c_str(), std::strerror(errno));
    return 4;
}

}  // namespace

void registerView(CLI::App& app) {
    auto* cmd = app.add_subcommand(
        "view", "Open the Qt viewer (lucent-view); --screenshot OUT.png renders headless");
    // Everything after `view` belongs to lucent-view, which parses it itself.
    cmd->prefix_command();
    cmd->set_help_flag();
    cmd->callback([cmd] { exitCode() = runView(cmd->remaining()); });
}

}  // namespace lucent::cli
