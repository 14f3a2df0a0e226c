// STUB: replaced by the real `lucent presets`.
#include "cli_common.h"

namespace lucent::cli {
void registerPresets(CLI::App& app) {
    auto* cmd = app.add_subcommand("presets", "(not implemented yet)");
    cmd->callback([] {
        std::fprintf(stderr, "lucent: presets is not implemented yet\n");
        exitCode() = 3;
    });
}
}  // namespace lucent::cli
