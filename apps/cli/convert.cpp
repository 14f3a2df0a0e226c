// `lucent convert INPUT OUT.(nii|nii.gz|mha|mhd|nrrd)`: rewrite a volume with its full geometry.
#include <lucent/io/open.h>

#include <cstdio>
#include <filesystem>

#include "cli_common.h"

namespace lucent::cli {

namespace {

struct ConvertOptions {
    InputOptions input;
    std::string output;
};

int runConvert(const ConvertOptions& o) {
    if (auto ok = checkOutputs({o.input.input}, {{o.output}}); !ok)
        return reportError(ok.error());
    auto volume = loadInput(o.input);
    if (!volume)
        return reportError(volume.error());
    auto written = io::writeVolume(*volume, o.output);
    if (!written)
        return reportError(written.error());
    const auto& d = volume->dims();
    std::printf("wrote %s (%lldx%lldx%lld %s)\n", o.output.c_str(), (long long)d.x, (long long)d.y,
                (long long)d.z, toString(volume->type()));
    return 0;
}

}  // namespace

void registerConvert(CLI::App& app) {
    auto options = std::make_shared<ConvertOptions>();
    auto* cmd =
        app.add_subcommand("convert",
                           "Write a volume as NIfTI (.nii/.nii.gz), MetaImage (.mha/.mhd) or "
                           "NRRD (.nrrd) with its full geometry");
    addInputOptions(*cmd, options->input);
    cmd->add_option("OUTPUT", options->output, "Output file: .nii, .nii.gz, .mha, .mhd or .nrrd")
        ->required();
    cmd->callback([options] { exitCode() = runConvert(*options); });
}

}  // namespace lucent::cli
