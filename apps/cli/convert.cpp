// STUB: replaced by the real `lucent convert`.
#include "cli_common.h"

namespace lucent::cli {
void registerConvert(CLI::App& app) {
    auto* cmd = app.add_subcommand("convert", "(not implemented yet)");
    cmd->callback([] {
        std::fprintf(stderr, "lucent: convert is not implemented yet\n");
        exitCode() = 3;
    });
}
}  // namespace lucent::cli
