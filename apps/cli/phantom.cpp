// STUB: replaced by the real `lucent phantom`.
#include "cli_common.h"

namespace lucent::cli {
void registerPhantom(CLI::App& app) {
    auto* cmd = app.add_subcommand("phantom", "(not implemented yet)");
    cmd->callback([] {
        std::fprintf(stderr, "lucent: phantom is not implemented yet\n");
        exitCode() = 3;
    });
}
}  // namespace lucent::cli
