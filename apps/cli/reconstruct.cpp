// `lucent reconstruct SEQ -o OUT [--plus-config CONFIG.xml] [...]`: a 3D volume from tracked
// 2D ultrasound frames (a PLUS/IGSIO sequence metafile), as PLUS's VolumeReconstructor makes
// it. Flags override the config's VolumeReconstruction element.
#include <lucent/io/open.h>

#include <chrono>
#include <cstdio>

#include "reconstruct_flags.h"

namespace lucent::cli {

namespace {

struct ReconstructCommand {
    ReconstructFlags flags;
    std::string output;
};

Result<void> runReconstruct(const ReconstructCommand& c) {
    const std::string& out = c.output;
    // An OME-Zarr is a folder (io::writeOmeZarr, through writeVolume).
    const bool folder = out.ends_with(".ome.zarr");
    const auto start = std::chrono::steady_clock::now();
    LUCENT_ASSIGN_OR_RETURN(ReconstructJob job, prepareReconstruction(c.flags, {{out, folder}}));
    ProgressBar bar("reconstruct");
    job.options.progress = bar.callback();
    LUCENT_ASSIGN_OR_RETURN(
        ultrasound::Reconstruction rec,
        ultrasound::reconstructVolume(*job.sequence.images, job.placement.frames, job.settings,
                                      job.options));
    LUCENT_TRY(io::writeVolume(rec.volume, out));
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const Vec3i d = rec.volume.dims();
    const Vec3d s = job.settings.spacingMm;
    const double total = double(rec.volume.voxelCount());
    std::printf(
        "wrote %s: %lldx%lldx%lld at %g x %g x %g mm (%s axes), %zu of %zu frames, "
        "%.1f %% of voxels reached, %.1f %% filled as holes, %.2f s\n",
        out.c_str(), (long long)d.x, (long long)d.y, (long long)d.z, s.x, s.y, s.z,
        job.settings.referenceFrame.c_str(), job.placement.frames.size(),
        job.sequence.frames.size(), 100.0 * double(rec.filledVoxels) / total,
        100.0 * double(rec.holeFilledVoxels) / total, seconds);
    return {};
}

}  // namespace

void registerReconstruct(CLI::App& app) {
    auto c = std::make_shared<ReconstructCommand>();
    auto* cmd = app.add_subcommand(
        "reconstruct",
        "A 3D volume from tracked 2D ultrasound frames (PLUS/IGSIO sequence .igs.mha, .igs.mhd, "
        ".igs.nrrd), as PLUS's VolumeReconstructor makes it; flags override --plus-config");
    addReconstructFlags(*cmd, c->flags);
    cmd->add_option("-o,--output", c->output,
                    "Output volume (.mha, .mhd, .nrrd, .nii, .nii.gz, .ome.zarr)")
        ->required();
    cmd->callback([c] {
        auto done = runReconstruct(*c);
        exitCode() = done ? 0 : reportError(done.error());
    });
}

}  // namespace lucent::cli
