// `lucent reconstruct SEQ -o OUT [--plus-config CONFIG.xml] [...]`: a 3D volume from tracked
// 2D ultrasound frames (a PLUS/IGSIO sequence metafile), as PLUS's VolumeReconstructor makes
// it. Flags override the config's VolumeReconstruction element.
#include <lucent/io/open.h>
#include <lucent/ultrasound/frame_placement.h>
#include <lucent/ultrasound/plus_config.h>
#include <lucent/ultrasound/reconstruction.h>
#include <lucent/ultrasound/tracked_sequence.h>

#include <chrono>
#include <cstdio>
#include <sstream>

#include "cli_common.h"

namespace lucent::cli {

namespace {

using namespace lucent::ultrasound;

struct ReconstructCommand {
    InputOptions input;
    std::string output, plusConfig, imageToProbe, imageFrame, referenceFrame;
    std::string spacing, origin, dims, clip, fan, interpolation, compounding, fillHoles;
    int stickLength = 9, sticks = 1, kernelSize = 3;
    double kernelStdev = 1, minKnown = 0;
};

Result<std::vector<double>> parseNumbers(const std::string& text,
                                         std::size_t count,
                                         const std::string& flag) {
    std::string spaced = text;
    for (char& ch : spaced) ch = ch == ',' ? ' ' : ch;
    std::istringstream in(spaced);
    std::vector<double> v;
    for (double x; in >> x;) v.push_back(x);
    if (!in.eof() || v.size() != count ||
        std::any_of(v.begin(), v.end(), [](double x) { return !std::isfinite(x); }))
        return makeError(ErrorCode::InvalidArgument, flag + " needs " + std::to_string(count) +
                                                         " finite numbers, got '" + text + "'");
    return v;
}

Result<Vec3d> parseSpacing(const std::string& text) {
    std::string spaced = text;
    for (char& ch : spaced) ch = ch == ',' ? ' ' : ch;
    std::istringstream in(spaced);
    std::vector<double> v;
    for (double x; in >> x;) v.push_back(x);
    if (in.eof() && v.size() == 1)
        return Vec3d{v[0], v[0], v[0]};
    LUCENT_ASSIGN_OR_RETURN(std::vector<double> s, parseNumbers(text, 3, "--spacing"));
    return Vec3d{s[0], s[1], s[2]};
}

Result<FrameTransform> parseImageToProbe(const std::string& text) {
    LUCENT_ASSIGN_OR_RETURN(std::vector<double> m, parseNumbers(text, 16, "--image-to-probe"));
    if (m[12] != 0 || m[13] != 0 || m[14] != 0 || m[15] != 1)
        return makeError(ErrorCode::InvalidArgument,
                         "--image-to-probe must be affine: its last row 0 0 0 1");
    FrameTransform t{"Image", "Probe", {}};
    for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) t.matrix.linear.m[r][c] = m[std::size_t(4 * r + c)];
    }
    t.matrix.translation = {m[3], m[7], m[11]};
    return t;
}

Result<HoleFillingElement::Type> holeFillingType(const std::string& name) {
    using Type = HoleFillingElement::Type;
    if (name == "stick")
        return Type::Stick;
    if (name == "nearest")
        return Type::NearestNeighbor;
    if (name == "gaussian")
        return Type::Gaussian;
    if (name == "gaussian-accumulation")
        return Type::GaussianAccumulation;
    if (name == "inverse-distance")
        return Type::DistanceWeightInverse;
    return makeError(ErrorCode::InvalidArgument,
                     "--fill-holes must be none, stick, nearest, gaussian, "
                     "gaussian-accumulation or inverse-distance, got '" +
                         name + "'");
}

// The flags given on top of the config's settings.
Result<void> applyFlags(const ReconstructCommand& c, ReconstructionSettings& s) {
    if (!c.spacing.empty()) {
        LUCENT_ASSIGN_OR_RETURN(s.spacingMm, parseSpacing(c.spacing));
    }
    if (!c.origin.empty()) {
        LUCENT_ASSIGN_OR_RETURN(s.originMm, parseTriple(c.origin, "--origin"));
    }
    if (!c.dims.empty()) {
        LUCENT_ASSIGN_OR_RETURN(std::vector<double> d, parseNumbers(c.dims, 3, "--dims"));
        for (double x : d) {
            if (x < 1 || x > 1e5 || x != std::floor(x))
                return makeError(ErrorCode::InvalidArgument,
                                 "--dims must be three whole numbers from 1 to 100000");
        }
        s.dims = Vec3i{std::int64_t(d[0]), std::int64_t(d[1]), std::int64_t(d[2])};
    }
    if (!c.clip.empty()) {
        LUCENT_ASSIGN_OR_RETURN(std::vector<double> r, parseNumbers(c.clip, 4, "--clip"));
        s.clip = ClipRectangle{int(r[0]), int(r[1]), int(r[2]), int(r[3])};
    }
    if (!c.fan.empty()) {
        LUCENT_ASSIGN_OR_RETURN(std::vector<double> f, parseNumbers(c.fan, 6, "--fan"));
        s.fan = FanMask{{f[0], f[1]}, {f[2], f[3]}, f[4], f[5]};
    }
    if (!c.interpolation.empty()) {
        if (c.interpolation == "nearest") {
            s.interpolation = Interpolation::NearestNeighbor;
        } else if (c.interpolation == "linear") {
            s.interpolation = Interpolation::Linear;
        } else {
            return makeError(
                ErrorCode::InvalidArgument,
                "--interpolation must be nearest or linear, got '" + c.interpolation + "'");
        }
    }
    if (!c.compounding.empty()) {
        if (c.compounding == "mean") {
            s.compounding = Compounding::Mean;
        } else if (c.compounding == "max") {
            s.compounding = Compounding::Maximum;
        } else if (c.compounding == "latest") {
            s.compounding = Compounding::Latest;
        } else {
            return makeError(
                ErrorCode::InvalidArgument,
                "--compounding must be mean, max or latest, got '" + c.compounding + "'");
        }
    }
    if (!c.fillHoles.empty()) {
        s.fillHoles = c.fillHoles != "none";
        s.holeFilling.clear();
        if (s.fillHoles) {
            HoleFillingElement e;
            LUCENT_ASSIGN_OR_RETURN(e.type, holeFillingType(c.fillHoles));
            e.stickLengthLimit = c.stickLength;
            e.numberOfSticksToUse = c.sticks;
            e.size = c.kernelSize;
            e.stdevVoxels = c.kernelStdev;
            e.minimumKnownVoxelsRatio = c.minKnown;
            s.holeFilling.push_back(e);
        }
    }
    if (!c.imageFrame.empty())
        s.imageFrame = c.imageFrame;
    if (!c.referenceFrame.empty())
        s.referenceFrame = c.referenceFrame;
    return {};
}

void warn(const std::string& message) {
    ::dprintf(diagnosticFd(), "lucent: note: %s\n", message.c_str());
}

Result<void> runReconstruct(const ReconstructCommand& c) {
    const std::string& out = c.output;
    if (out.ends_with(".ome.zarr"))
        return makeError(ErrorCode::Unsupported,
                         "OME-Zarr output is not written yet; use .mha, .nrrd or .nii.gz", out);
    LUCENT_ASSIGN_OR_RETURN(io::ReadOptions readOptions, toReadOptions(c.input));
    std::vector<std::string> texts;
    if (!c.plusConfig.empty())
        texts.push_back(c.plusConfig);
    LUCENT_TRY(checkOutputs({c.input.input}, {{out}}, texts));

    PlusConfig config;
    if (!c.plusConfig.empty()) {
        LUCENT_ASSIGN_OR_RETURN(config, readPlusConfig(c.plusConfig));
        for (const std::string& note : config.notes) warn(c.plusConfig + ": " + note);
    }
    if (!c.imageToProbe.empty()) {
        LUCENT_ASSIGN_OR_RETURN(FrameTransform t, parseImageToProbe(c.imageToProbe));
        std::erase_if(config.coordinateDefinitions,
                      [](const FrameTransform& d) { return d.from == "Image" && d.to == "Probe"; });
        config.coordinateDefinitions.push_back(t);
    }
    ReconstructionSettings settings = config.reconstruction;
    LUCENT_TRY(applyFlags(c, settings));

    const auto start = std::chrono::steady_clock::now();
    LUCENT_ASSIGN_OR_RETURN(TrackedSequence seq, readTrackedSequence(c.input.input, readOptions));
    Result<Placement> placed = placeFrames(seq, config.coordinateDefinitions, settings.imageFrame,
                                           settings.referenceFrame);
    if (!placed) {
        Error e = placed.error();
        e.path = c.input.input;  // the sequence whose transforms do not reach
        return e;
    }
    const Placement& placement = *placed;
    for (const std::string& note : placement.notes) warn(note);
    ReconstructionOptions options;
    options.maxBytes = readOptions.maxBytes;
    options.threads = c.input.threads;
    ProgressBar bar("reconstruct");
    options.progress = bar.callback();
    LUCENT_ASSIGN_OR_RETURN(Reconstruction rec,
                            reconstructVolume(*seq.images, placement.frames, settings, options));
    LUCENT_TRY(io::writeVolume(rec.volume, out));
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const Vec3i d = rec.volume.dims();
    const double total = double(rec.volume.voxelCount());
    std::printf(
        "wrote %s: %lldx%lldx%lld at %g x %g x %g mm (%s axes), %zu of %zu frames, "
        "%.1f %% of voxels reached, %.1f %% filled as holes, %.2f s\n",
        out.c_str(), (long long)d.x, (long long)d.y, (long long)d.z, settings.spacingMm.x,
        settings.spacingMm.y, settings.spacingMm.z, settings.referenceFrame.c_str(),
        placement.frames.size(), seq.frames.size(), 100.0 * double(rec.filledVoxels) / total,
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
    cmd->add_option("INPUT", c->input.input, "Tracked-frame sequence")->required();
    cmd->add_option("-o,--output", c->output, "Output volume (.mha, .mhd, .nrrd, .nii, .nii.gz)")
        ->required();
    cmd->add_option("--plus-config", c->plusConfig,
                    "PLUS device-set XML: calibration (CoordinateDefinitions) and the "
                    "VolumeReconstruction element");
    cmd->add_option("--image-to-probe", c->imageToProbe,
                    "The ImageToProbe calibration, 16 numbers row by row (pixels to mm)");
    cmd->add_option("--image-from", c->imageFrame, "The frames' coordinate frame (default Image)");
    cmd->add_option("--image-to", c->referenceFrame,
                    "The output's coordinate frame (default Reference; e.g. Tracker)");
    cmd->add_option("--spacing", c->spacing, "Output voxel spacing in mm: S or X,Y,Z (default 1)");
    cmd->add_option("--origin", c->origin,
                    "Output origin X,Y,Z in mm (default: the frames' bounding box)");
    cmd->add_option("--dims", c->dims, "Output dimensions X,Y,Z (default: the bounding box)");
    cmd->add_option("--clip", c->clip, "Clip rectangle X,Y,W,H in pixels (default: whole frame)");
    cmd->add_option("--fan", c->fan,
                    "Fan mask A1,A2,OX,OY,R0,R1: angles in degrees from the depth axis, origin "
                    "and radii in pixels");
    cmd->add_option("--interpolation", c->interpolation, "nearest (default) or linear");
    cmd->add_option("--compounding", c->compounding, "mean (default), max or latest");
    cmd->add_option("--fill-holes", c->fillHoles,
                    "none, stick, nearest, gaussian, gaussian-accumulation or inverse-distance");
    cmd->add_option("--stick-length", c->stickLength, "Sticks: farthest end in voxels (1..64)")
        ->default_val(9);
    cmd->add_option("--sticks", c->sticks, "Sticks: average of the shortest N (1..13)")
        ->default_val(1);
    cmd->add_option("--kernel-size", c->kernelSize, "Kernels: odd width in voxels (3..15)")
        ->default_val(3);
    cmd->add_option("--kernel-stdev", c->kernelStdev, "Gaussian kernels: stdev in voxels")
        ->default_val(1);
    cmd->add_option("--min-known", c->minKnown,
                    "Kernels: fill only where this share of the neighbours is known (0..1)")
        ->default_val(0);
    cmd->add_option("--max-memory", c->input.maxMemoryMb,
                    "Refuse outputs needing more than this many MiB (with working buffers)")
        ->default_val(double(kDefaultMaxVolumeBytes >> 20));
    cmd->add_option("--threads", c->input.threads, "Worker threads (0 = all cores)")
        ->default_val(0);
    cmd->callback([c] {
        auto done = runReconstruct(*c);
        exitCode() = done ? 0 : reportError(done.error());
    });
}

}  // namespace lucent::cli
