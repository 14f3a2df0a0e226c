#include "reconstruct_flags.h"

#include <lucent/io/open.h>
#include <lucent/ultrasound/motorized_sweep.h>
#include <lucent/ultrasound/plus_config.h>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace lucent::cli {

namespace {

using namespace lucent::ultrasound;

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
Result<void> applyFlags(const ReconstructFlags& c, ReconstructionSettings& s) {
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

// Untracked frames placed by a motorised sweep's motion (the frames' own spacing, or
// --pixel-size, is the in-plane pixel size).
Result<ReconstructJob> prepareSweep(const ReconstructFlags& c,
                                    const io::ReadOptions& readOptions,
                                    ReconstructJob job) {
    LUCENT_ASSIGN_OR_RETURN(Volume frames, loadInput(c.input.input, readOptions));
    Sweep sweep;
    sweep.kind = c.sweep == "fan" ? SweepKind::Fan : SweepKind::Linear;
    sweep.stepMm = c.sweepStepMm;
    sweep.tiltDeg = c.sweepTiltDeg;
    sweep.angleDeg = c.sweepAngleDeg;
    sweep.pixelSizeMm = c.pixelSizeMm != 0 ? c.pixelSizeMm : frames.spacingMm().x;
    LUCENT_ASSIGN_OR_RETURN(job.placement.frames, placeSweep(frames.dims().z, sweep));
    warn("the frames are placed as a motorised " + c.sweep +
         " sweep; freehand frames without tracking cannot be placed, and a reconstruction of "
         "them is only as right as this assumed motion");
    job.sequence.images = std::make_shared<const Volume>(std::move(frames));
    job.sequence.frames.resize(std::size_t(job.sequence.images->dims().z));
    return job;
}

}  // namespace

void addReconstructFlags(CLI::App& command, ReconstructFlags& flags) {
    command.add_option("INPUT", flags.input.input, "Tracked-frame sequence")->required();
    command.add_option("--plus-config", flags.plusConfig,
                       "PLUS device-set XML: calibration (CoordinateDefinitions) and the "
                       "VolumeReconstruction element");
    command.add_option("--image-to-probe", flags.imageToProbe,
                       "The ImageToProbe calibration, 16 numbers row by row (pixels to mm)");
    command
        .add_option("--sweep", flags.sweep,
                    "Untracked frames (an image stack): place them as a motorised linear or fan "
                    "sweep")
        ->check(CLI::IsMember({"linear", "fan"}));
    command.add_option("--step", flags.sweepStepMm, "Linear sweep: mm between frames")
        ->default_val(1);
    command.add_option("--tilt", flags.sweepTiltDeg, "Linear sweep: frame tilt in degrees")
        ->default_val(0);
    command.add_option("--angle", flags.sweepAngleDeg, "Fan sweep: total angle in degrees")
        ->default_val(60);
    command.add_option("--pixel-size", flags.pixelSizeMm,
                       "Sweep: in-plane pixel size in mm (default: the frames' spacing)");
    command.add_option("--image-from", flags.imageFrame,
                       "The frames' coordinate frame (default Image)");
    command.add_option("--image-to", flags.referenceFrame,
                       "The output's coordinate frame (default Reference; e.g. Tracker)");
    command.add_option("--spacing", flags.spacing,
                       "Output voxel spacing in mm: S or X,Y,Z (default 1)");
    command.add_option("--origin", flags.origin,
                       "Output origin X,Y,Z in mm (default: the frames' bounding box)");
    command.add_option("--dims", flags.dims, "Output dimensions X,Y,Z (default: the bounding box)");
    command.add_option("--clip", flags.clip,
                       "Clip rectangle X,Y,W,H in pixels (default: whole frame)");
    command.add_option("--fan", flags.fan,
                       "Fan mask A1,A2,OX,OY,R0,R1: angles in degrees from the depth axis, origin "
                       "and radii in pixels");
    command.add_option("--interpolation", flags.interpolation, "nearest (default) or linear");
    command.add_option("--compounding", flags.compounding, "mean (default), max or latest");
    command.add_option("--fill-holes", flags.fillHoles,
                       "none, stick, nearest, gaussian, gaussian-accumulation or inverse-distance");
    command
        .add_option("--stick-length", flags.stickLength, "Sticks: farthest end in voxels (1..64)")
        ->default_val(9);
    command.add_option("--sticks", flags.sticks, "Sticks: average of the shortest N (1..13)")
        ->default_val(1);
    command.add_option("--kernel-size", flags.kernelSize, "Kernels: odd width in voxels (3..15)")
        ->default_val(3);
    command.add_option("--kernel-stdev", flags.kernelStdev, "Gaussian kernels: stdev in voxels")
        ->default_val(1);
    command
        .add_option("--min-known", flags.minKnown,
                    "Kernels: fill only where this share of the neighbours is known (0..1)")
        ->default_val(0);
    command
        .add_option("--max-memory", flags.input.maxMemoryMb,
                    "Refuse outputs needing more than this many MiB (with working buffers)")
        ->default_val(double(kDefaultMaxVolumeBytes >> 20));
    command.add_option("--threads", flags.input.threads, "Worker threads (0 = all cores)")
        ->default_val(0);
}

Result<ReconstructJob> prepareReconstruction(const ReconstructFlags& c,
                                             const std::vector<io::OutputPath>& outputs) {
    LUCENT_ASSIGN_OR_RETURN(io::ReadOptions readOptions, toReadOptions(c.input));
    std::vector<std::string> texts;
    if (!c.plusConfig.empty())
        texts.push_back(c.plusConfig);
    LUCENT_TRY(checkOutputs({c.input.input}, outputs, texts));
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
    ReconstructJob job;
    job.settings = config.reconstruction;
    LUCENT_TRY(applyFlags(c, job.settings));
    if (!c.sweep.empty())
        return prepareSweep(c, readOptions, std::move(job));
    Result<TrackedSequence> sequence =
        std::filesystem::is_directory(c.input.input)
            ? makeError(ErrorCode::InvalidFormat, "is a folder of images without tracking",
                        c.input.input)
            : readTrackedSequence(c.input.input, readOptions);
    if (!sequence) {
        Error e = sequence.error();
        if (e.code == ErrorCode::InvalidFormat && e.message.find("tracking") != std::string::npos)
            e.message +=
                "; for frames from a motorised sweep give --sweep linear --step MM or "
                "--sweep fan --angle DEG (freehand frames cannot be placed untracked)";
        return e;
    }
    job.sequence = std::move(sequence).value();
    Result<Placement> placed = placeFrames(job.sequence, config.coordinateDefinitions,
                                           job.settings.imageFrame, job.settings.referenceFrame);
    if (!placed) {
        Error e = placed.error();
        e.path = c.input.input;  // the sequence whose transforms do not reach
        return e;
    }
    job.placement = std::move(placed).value();
    for (const std::string& note : job.placement.notes) warn(note);
    job.options.maxBytes = readOptions.maxBytes;
    job.options.threads = c.input.threads;
    return job;
}

}  // namespace lucent::cli
