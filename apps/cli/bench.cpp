// STUB: replaced by the real `lucent bench`.
#include "cli_common.h"

namespace lucent::cli {
void registerBench(CLI::App& app) {
    auto* cmd = app.add_subcommand("bench", "(not implemented yet)");
    cmd->callback([] {
        std::fprintf(stderr, "lucent: bench is not implemented yet\n");
        exitCode() = 3;
    });
}
}  // namespace lucent::cli
