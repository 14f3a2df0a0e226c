// STUB: replaced by the real `lucent slice`.
#include "cli_common.h"

namespace lucent::cli {
void registerSlice(CLI::App& app) {
    auto* cmd = app.add_subcommand("slice", "(not implemented yet)");
    cmd->allow_extras();
    cmd->callback([] {
        std::fprintf(stderr, "lucent: slice is not implemented yet\n");
        exitCode() = 3;
    });
}
}  // namespace lucent::cli
