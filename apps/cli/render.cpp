// STUB: replaced by the real `lucent render`.
#include "cli_common.h"

namespace lucent::cli {
void registerRender(CLI::App& app) {
    auto* cmd = app.add_subcommand("render", "(not implemented yet)");
    cmd->callback([] {
        std::fprintf(stderr, "lucent: render is not implemented yet\n");
        exitCode() = 3;
    });
}
}  // namespace lucent::cli
