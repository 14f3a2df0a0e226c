// `lucent phantom OUT`: write the deterministic CT head phantom (HU, with left/anterior/superior
// markers) in any volume format, or as a DICOM series into a folder.
#include <lucent/io/dicom.h>
#include <lucent/io/ome_zarr.h>
#include <lucent/io/open.h>
#include <lucent/volume/phantom.h>
#include <lucent/volume/phantom_slab.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "cli_common.h"

namespace lucent::cli {

namespace {

struct PhantomCliOptions {
    std::string output;
    std::string dims = "160,192,160";
    std::string spacing = "1.2,1.2,1.2";
    bool dicom = false;
    std::string slices;  // "Z0,Z1": only slices [Z0, Z1) of the phantom
};

// The phantom as an OME-Zarr pyramid, generated and written a slab at a time: the memory held
// is the writer's layers plus one slab, whatever the phantom's size.
Result<void> writePhantomOmeZarr(const HeadPhantomOptions& options, const std::string& output) {
    io::OmeZarrWriteOptions write;
    write.warn = [](const std::string& line) {
        std::fprintf(stderr, "lucent: %s\n", line.c_str());
    };
    VolumeGeometry g;
    g.dims = options.dims;
    g.spacingMm = options.spacingMm;
    {
        // The phantom's own geometry (its first slice's origin is the volume's).
        LUCENT_ASSIGN_OR_RETURN(const Volume first, makeHeadPhantomSlab(options, 0, 1));
        g = first.geometry();
        g.dims = options.dims;
    }
    const std::int64_t slabSlices = 16;
    const std::uint64_t held = io::OmeZarrStreamWriter::bufferBytes(g, VoxelType::Int16, write) +
                               std::uint64_t(g.dims.x * g.dims.y) * 2 * std::uint64_t(slabSlices);
    if (held > kDefaultMaxVolumeBytes) {
        return makeError(ErrorCode::InvalidArgument,
                         "--dims: writing the pyramid would hold " + std::to_string(held >> 20) +
                             " MiB (at most " + std::to_string(kDefaultMaxVolumeBytes >> 20) +
                             " MiB); use fewer voxels per slice");
    }
    LUCENT_ASSIGN_OR_RETURN(auto writer,
                            io::OmeZarrStreamWriter::create(output, g, VoxelType::Int16, write));
    ProgressBar bar("writing");
    for (std::int64_t z0 = 0; z0 < g.dims.z; z0 += slabSlices) {
        const std::int64_t z1 = std::min(g.dims.z, z0 + slabSlices);
        LUCENT_ASSIGN_OR_RETURN(const Volume slab, makeHeadPhantomSlab(options, z0, z1));
        LUCENT_TRY(writer.append(slab));
        bar.update(double(z1) / double(g.dims.z));
    }
    return writer.finish();
}

int runPhantom(const PhantomCliOptions& o) {
    auto dims = parseTriple(o.dims, "--dims");
    if (!dims)
        return reportError(dims.error());
    auto spacing = parseTriple(o.spacing, "--spacing");
    if (!spacing)
        return reportError(spacing.error());
    // An OME-Zarr is written slab by slab (writePhantomOmeZarr): it may exceed memory.
    const bool streamed = !o.dicom && o.output.ends_with(".ome.zarr");
    const double maxSide = streamed || !o.slices.empty() ? 65536 : 2048;
    if (dims->x < 8 || dims->y < 8 || dims->z < 8 || dims->x > maxSide || dims->y > maxSide ||
        dims->z > maxSide) {
        return reportError(makeError(ErrorCode::InvalidArgument,
                                     maxSide > 2048
                                         ? "--dims must be between 8 and 65536 per axis"
                                         : "--dims must be between 8 and 2048 per axis"));
    }
    // --slices: part of a phantom of any size (compared with out-of-core renders of it).
    std::int64_t z0 = 0, z1 = std::int64_t(dims->z);
    if (!o.slices.empty()) {
        double a = 0, b = 0;
        char tail = 0;
        if (streamed || std::sscanf(o.slices.c_str(), "%lf,%lf%c", &a, &b, &tail) != 2 ||
            !(a >= 0 && a < b && b <= dims->z) || a != std::floor(a) || b != std::floor(b)) {
            return reportError(makeError(ErrorCode::InvalidArgument,
                                         "--slices must be Z0,Z1 with 0 <= Z0 < Z1 <= the z of "
                                         "--dims (not with .ome.zarr)"));
        }
        z0 = std::int64_t(a);
        z1 = std::int64_t(b);
    }
    // int16 voxels, at most the default memory limit of a loaded volume.
    const double bytes = dims->x * dims->y * double(z1 - z0) * 2;
    if (!streamed && bytes > double(kDefaultMaxVolumeBytes)) {
        return reportError(makeError(ErrorCode::InvalidArgument,
                                     "--dims " + o.dims + " would be " +
                                         std::to_string(std::uint64_t(bytes) >> 20) +
                                         " MiB of int16 voxels; the limit is " +
                                         std::to_string(kDefaultMaxVolumeBytes >> 20) + " MiB"));
    }
    if (spacing->x <= 0 || spacing->y <= 0 || spacing->z <= 0) {
        return reportError(makeError(ErrorCode::InvalidArgument, "--spacing must be positive"));
    }
    // The phantom reads no input; the guard still refuses a folder path for a file output.
    if (auto ok = checkOutputs({}, {{o.output, o.dicom || streamed}}); !ok)
        return reportError(ok.error());
    HeadPhantomOptions options;
    options.dims = {std::int64_t(dims->x), std::int64_t(dims->y), std::int64_t(dims->z)};
    options.spacingMm = *spacing;
    if (streamed) {
        if (auto written = writePhantomOmeZarr(options, o.output); !written)
            return reportError(written.error());
    } else {
        auto volume =
            o.slices.empty() ? makeHeadPhantom(options) : makeHeadPhantomSlab(options, z0, z1);
        if (!volume)
            return reportError(volume.error());
        auto written =
            o.dicom ? io::writeDicomSeries(*volume, o.output) : io::writeVolume(*volume, o.output);
        if (!written)
            return reportError(written.error());
    }
    const PhantomMarkers m = headPhantomMarkers(options);
    std::printf(
        "wrote %s: head phantom %lldx%lldx%lld, %.3g mm; markers (LPS mm) left %.1f,%.1f,%.1f "
        "anterior %.1f,%.1f,%.1f superior %.1f,%.1f,%.1f\n",
        o.output.c_str(), (long long)options.dims.x, (long long)options.dims.y,
        (long long)options.dims.z, options.spacingMm.x, m.leftMm.x, m.leftMm.y, m.leftMm.z,
        m.anteriorMm.x, m.anteriorMm.y, m.anteriorMm.z, m.superiorMm.x, m.superiorMm.y,
        m.superiorMm.z);
    return 0;
}

}  // namespace

void registerPhantom(CLI::App& app) {
    auto options = std::make_shared<PhantomCliOptions>();
    auto* cmd = app.add_subcommand("phantom",
                                   "Write the built-in CT head phantom (HU) with markers on the "
                                   "patient's left, anterior and superior sides");
    cmd->add_option("OUTPUT", options->output,
                    "Output .nii, .nii.gz, .mha, .mhd, .nrrd file or .ome.zarr folder (or a folder "
                    "with --dicom)")
        ->required();
    cmd->add_option("--dims", options->dims,
                    "Voxel counts X,Y,Z (8..2048 each, at most 8 GiB of int16 voxels; .ome.zarr: "
                    "8..65536 each, written slab by slab, any size)")
        ->default_val("160,192,160");
    cmd->add_option("--spacing", options->spacing, "Voxel spacing X,Y,Z in mm")
        ->default_val("1.2,1.2,1.2");
    cmd->add_option("--slices", options->slices,
                    "Z0,Z1: write only slices Z0..Z1-1 of the phantom (at their place in it)");
    cmd->add_flag("--dicom", options->dicom,
                  "Write a DICOM CT series (one file per slice) into the OUTPUT folder");
    cmd->callback([options] { exitCode() = runPhantom(*options); });
}

}  // namespace lucent::cli
