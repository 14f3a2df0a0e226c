// STUB: `lucent bench render`, wired once the renderer lands.
#include "cli_common.h"

namespace lucent::cli {
void registerBenchRender(CLI::App& bench) {
    auto* cmd = bench.add_subcommand("render", "(not implemented yet)");
    cmd->allow_extras();
    cmd->callback([] {
        std::fprintf(stderr, "lucent: bench render is not implemented yet\n");
        exitCode() = 3;
    });
}
}  // namespace lucent::cli
