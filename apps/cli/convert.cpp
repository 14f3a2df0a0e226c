// `lucent convert INPUT OUT.(nii|nii.gz|mha|mhd|nrrd|ome.zarr)`: rewrite a volume with its full
// geometry.
#include <lucent/io/ome_zarr.h>
#include <lucent/io/open.h>

#include <cstdio>
#include <filesystem>

#include "cli_common.h"

namespace lucent::cli {

namespace {

struct ConvertOptions {
    InputOptions input;
    std::string output;
    std::string compression;  // OME-Zarr only
    bool compressionGiven = false;
    bool labels = false;  // OME-Zarr only
};

bool isOmeZarr(const std::string& path) {
    return path.ends_with(".ome.zarr") || path.ends_with(".ome.zarr/");
}

int runConvert(const ConvertOptions& o) {
    const bool zarr = isOmeZarr(o.output);
    if (!zarr && (o.compressionGiven || o.labels)) {
        std::fprintf(stderr,
                     "lucent convert: --compression and --labels apply to .ome.zarr outputs "
                     "only\n");
        return 1;
    }
    io::OmeZarrWriteOptions zarrOptions;
    if (o.compressionGiven) {
        auto c = io::omeZarrCompressionFromString(o.compression);
        if (!c) {
            std::fprintf(stderr, "lucent convert: --compression: %s\n", c.error().message.c_str());
            return 1;
        }
        zarrOptions.compression = *c;
    }
    zarrOptions.labels = o.labels;
    zarrOptions.warn = [](const std::string& line) { std::fprintf(stderr, "%s\n", line.c_str()); };
    if (auto ok = checkOutputs({o.input.input}, {{o.output, zarr}}); !ok)
        return reportError(ok.error());
    auto volume = loadInput(o.input);
    if (!volume)
        return reportError(volume.error());
    auto written = zarr ? io::writeOmeZarr(*volume, o.output, zarrOptions)
                        : io::writeVolume(*volume, o.output);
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
    auto* cmd = app.add_subcommand(
        "convert",
        "Write a volume as NIfTI (.nii/.nii.gz), MetaImage (.mha/.mhd), "
        "NRRD (.nrrd) or an OME-Zarr pyramid (.ome.zarr) with its full geometry");
    addInputOptions(*cmd, options->input);
    cmd->add_option("OUTPUT", options->output,
                    "Output file: .nii, .nii.gz, .mha, .mhd, .nrrd, or a .ome.zarr folder")
        ->required();
    cmd->add_option("--compression", options->compression,
                    "OME-Zarr chunks: blosc-zstd (default), zlib or none (all lossless)");
    cmd->add_flag("--labels", options->labels,
                  "OME-Zarr: a label map; coarser levels take the nearest label, not a mean");
    cmd->callback([options, cmd] {
        options->compressionGiven = cmd->count("--compression") > 0;
        exitCode() = runConvert(*options);
    });
}

}  // namespace lucent::cli
