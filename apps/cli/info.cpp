// STUB: replaced by the real `lucent info`.
#include "cli_common.h"

namespace lucent::cli {
void registerInfo(CLI::App& app) {
    auto* cmd = app.add_subcommand("info", "(not implemented yet)");
    cmd->callback([] {
        std::fprintf(stderr, "lucent: info is not implemented yet\n");
        exitCode() = 3;
    });
}
}  // namespace lucent::cli
