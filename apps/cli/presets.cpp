// `lucent presets`: lists the appearance presets with their one-line descriptions.
#include <lucent/transfer/presets.h>

#include <cstdio>

#include "cli_common.h"

namespace lucent::cli {
void registerPresets(CLI::App& app) {
    auto* cmd = app.add_subcommand("presets", "List the appearance presets (for render --preset)");
    cmd->callback([] {
        for (const auto& name : transfer::presetNames()) {
            auto preset = transfer::loadPreset(name);
            if (!preset) {
                exitCode() = reportError(preset.error());
                return;
            }
            std::printf(
                "%-16s %s%s\n", name.c_str(), preset->description.c_str(),
                preset->defaultMode.empty() ? "" : (" [mode " + preset->defaultMode + "]").c_str());
        }
        exitCode() = 0;
    });
}
}  // namespace lucent::cli
