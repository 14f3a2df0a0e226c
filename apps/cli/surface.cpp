// STUB: replaced by the real `lucent surface`.
#include "cli_common.h"

namespace lucent::cli {
void registerSurface(CLI::App& app) {
    auto* cmd = app.add_subcommand("surface", "(not implemented yet)");
    cmd->allow_extras();
    cmd->callback([] {
        std::fprintf(stderr, "lucent: surface is not implemented yet\n");
        exitCode() = 3;
    });
}
}  // namespace lucent::cli
