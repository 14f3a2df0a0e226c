#include "cli_common.h"

#include <fcntl.h>
#include <lucent/io/open.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <sstream>

namespace lucent::cli {

int& exitCode() {
    static int code = 0;
    return code;
}

void addInputOptions(CLI::App& command, InputOptions& o) {
    command
        .add_option("INPUT", o.input,
                    "DICOM folder, image-stack folder or glob, or a "
                    ".dcm/.nii/.nii.gz/.mha/.mhd/.nrrd/.nhdr/.raw file")
        ->required();
    command.add_option("--spacing", o.spacing,
                       "Voxel spacing X,Y,Z in mm for image stacks and raw files (other formats "
                       "keep their own, with a warning)");
    command.add_option("--series", o.series,
                       "SeriesInstanceUID to read from a DICOM folder (default: most images)");
    command.add_flag("--single-file", o.singleFile,
                     "DICOM: read only the given file, not the series it belongs to in its folder");
    command.add_flag("--flip-slices", o.flipSlices, "Image stacks: files run superior to inferior");
    command
        .add_option("--stack-orientation", o.stackOrientation,
                    "Image stacks: three letters naming where the column, row and file axes point "
                    "(LPS = axial, the default; PIL = sagittal; LIP = coronal)")
        ->default_val("LPS");
    command.add_option("--raw-dims", o.rawDims, "Raw files: dimensions X,Y,Z");
    command.add_option("--raw-type", o.rawType, "Raw files: uint8|int16|uint16|float32");
    command.add_option("--endian", o.endian, "Raw files: little|big")->default_val("little");
    command.add_option("--raw-header", o.rawHeaderBytes,
                       "Raw files: bytes to skip before the voxels");
    command.add_flag(
        "--refuse-uneven", o.refuseUneven,
        "DICOM: refuse series with uneven or missing slices instead of resampling them");
    command.add_flag("--allow-external-data", o.allowExternalData,
                     "MetaImage/NRRD: read data files outside the header's folder");
    command
        .add_option("--max-memory", o.maxMemoryMb,
                    "Refuse volumes larger than this many MiB (above 0, at most 1 PiB); `surface` "
                    "also bounds "
                    "its mesh by it")
        ->default_val(double(kDefaultMaxVolumeBytes >> 20));
    command.add_option("--threads", o.threads, "Worker threads (0 = all cores)")->default_val(0);
    command.add_flag("--verbose", verbose(),
                     "Also show the libraries' own messages (codecs, GDCM) on stderr");
}

Result<Vec3d> parseTriple(const std::string& text, const std::string& optionName) {
    Vec3d v;
    std::istringstream in(text);
    char comma1 = 0, comma2 = 0;
    std::string rest;
    if (!(in >> v.x >> comma1 >> v.y >> comma2 >> v.z) || comma1 != ',' || comma2 != ',' ||
        (in >> rest)) {
        return makeError(ErrorCode::InvalidArgument,
                         optionName + " expects three comma-separated numbers, got '" + text + "'");
    }
    if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z)) {
        return makeError(ErrorCode::InvalidArgument,
                         optionName + " values must be finite, got '" + text + "'");
    }
    return v;
}

std::string& currentInput() {
    static std::string input;
    return input;
}

Result<io::ReadOptions> toReadOptions(const InputOptions& o) {
    currentInput() = o.input;
    io::ReadOptions r;
    if (!o.spacing.empty()) {
        LUCENT_ASSIGN_OR_RETURN(const Vec3d s, parseTriple(o.spacing, "--spacing"));
        if (s.x <= 0 || s.y <= 0 || s.z <= 0) {
            return makeError(ErrorCode::InvalidArgument,
                             "--spacing values must be positive, got '" + o.spacing + "'");
        }
        r.spacingMm = s;
    }
    if (!o.series.empty())
        r.seriesUid = o.series;
    r.singleFile = o.singleFile;
    r.flipSlices = o.flipSlices;
    r.stackOrientation = o.stackOrientation;
    if (!o.rawDims.empty()) {
        LUCENT_ASSIGN_OR_RETURN(const Vec3d d, parseTriple(o.rawDims, "--raw-dims"));
        if (d.x < 1 || d.y < 1 || d.z < 1 || d.x != std::floor(d.x) || d.y != std::floor(d.y) ||
            d.z != std::floor(d.z)) {
            return makeError(ErrorCode::InvalidArgument,
                             "--raw-dims must be three positive integers");
        }
        r.rawDims = Vec3i{std::int64_t(d.x), std::int64_t(d.y), std::int64_t(d.z)};
        if (o.rawType.empty())
            return makeError(ErrorCode::InvalidArgument, "--raw-dims needs --raw-type");
    }
    if (!o.rawType.empty()) {
        r.rawType = voxelTypeFromString(o.rawType);
        if (!r.rawType) {
            return makeError(
                ErrorCode::InvalidArgument,
                "--raw-type must be uint8, int16, uint16 or float32, got '" + o.rawType + "'");
        }
    }
    if (o.endian == "little") {
        r.rawEndian = io::Endian::Little;
    } else if (o.endian == "big") {
        r.rawEndian = io::Endian::Big;
    } else {
        return makeError(ErrorCode::InvalidArgument,
                         "--endian must be little or big, got '" + o.endian + "'");
    }
    r.rawHeaderBytes = o.rawHeaderBytes;
    r.unevenSlices =
        o.refuseUneven ? io::UnevenSlicePolicy::Refuse : io::UnevenSlicePolicy::Resample;
    // Finite and at most 1 PiB, so the byte count fits (inf or 1e300 used to overflow to 0).
    constexpr double kMaxMemoryMb = double(1ull << 30);
    if (!(o.maxMemoryMb > 0 && o.maxMemoryMb <= kMaxMemoryMb)) {
        return makeError(
            ErrorCode::InvalidArgument,
            "--max-memory must be a number of MiB above 0 and at most 1073741824 (1 PiB)");
    }
    r.maxBytes = static_cast<std::uint64_t>(o.maxMemoryMb * 1024.0 * 1024.0);
    r.allowExternalData = o.allowExternalData;
    if (o.threads < 0 || o.threads > 1024) {
        return makeError(ErrorCode::InvalidArgument, "--threads must be 0 (all cores) to 1024");
    }
    r.threads = o.threads;
    r.warn = [](const std::string& message) {
        ::dprintf(diagnosticFd(), "lucent: warning: %s\n", message.c_str());
    };
    return r;
}

Result<Volume> loadInput(const InputOptions& options) {
    LUCENT_ASSIGN_OR_RETURN(io::ReadOptions readOptions, toReadOptions(options));
    return loadInput(options.input, std::move(readOptions));
}

Result<Volume> loadInput(const std::string& path, io::ReadOptions readOptions) {
    ProgressBar bar("loading");
    readOptions.progress = bar.callback();
    return openQuietly(path, readOptions);
}

int& diagnosticFd() {
    static int fd = 2;
    return fd;
}

bool& verbose() {
    static bool on = false;
    return on;
}

namespace {

// Points fd 2 at /dev/null for its lifetime; diagnosticFd() is the real stderr meanwhile.
class MutedStderr {
public:
    MutedStderr() {
        if (verbose())
            return;
        std::fflush(stderr);
        saved_ = ::fcntl(2, F_DUPFD_CLOEXEC, 3);
        const int null = ::open("/dev/null", O_WRONLY | O_CLOEXEC);
        if (saved_ < 0 || null < 0 || ::dup2(null, 2) < 0) {
            if (saved_ >= 0)
                ::close(saved_);
            saved_ = -1;
        } else {
            diagnosticFd() = saved_;
        }
        if (null >= 0)
            ::close(null);
    }
    ~MutedStderr() {
        if (saved_ < 0)
            return;
        std::fflush(stderr);
        ::dup2(saved_, 2);
        ::close(saved_);
        diagnosticFd() = 2;
    }
    MutedStderr(const MutedStderr&) = delete;
    MutedStderr& operator=(const MutedStderr&) = delete;

private:
    int saved_ = -1;
};

}  // namespace

Result<Volume> openQuietly(const std::string& path, const io::ReadOptions& options) {
    MutedStderr muted;
    auto volume = io::open(path, options);
    // A volume larger than the machine's memory (checkVolumeSize) can still be rendered out
    // of core once it is an OME-Zarr pyramid. `convert` loads its input whole, so it has to
    // run where the volume fits: say so rather than suggest a command that fails here.
    if (!volume && volume.error().code == ErrorCode::TooLarge &&
        volume.error().message.find("of memory available") != std::string::npos) {
        const std::string& m = volume.error().message;
        return makeError(ErrorCode::TooLarge,
                         (m.starts_with(path) ? m : path + ": " + m) +
                             "; to render it out of core, convert it where it fits: lucent "
                             "convert " +
                             path + " out.ome.zarr");
    }
    return volume;
}

Result<void> checkOutputs(const std::vector<std::string>& inputs,
                          const std::vector<io::OutputPath>& outputs,
                          const std::vector<std::string>& textFiles) {
    std::vector<std::filesystem::path> paths;
    for (const auto& input : inputs) {
        if (!input.empty())
            paths.emplace_back(input);
    }
    for (const auto& file : textFiles) {
        std::error_code ec;
        if (!file.empty() && std::filesystem::is_regular_file(file, ec))
            paths.emplace_back(file);
    }
    return io::checkOutputs(paths, outputs);
}

int reportError(const Error& error) {
    std::fprintf(stderr, "lucent: %s\n", error.describe().c_str());
    return exitCodeFor(error.code);
}

ProgressBar::ProgressBar(std::string label)
    : label_(std::move(label)), enabled_(::isatty(2) == 1) {}

ProgressBar::~ProgressBar() {
    if (enabled_ && lastPercent_ >= 0)
        ::dprintf(diagnosticFd(), "\r\033[K");
}

void ProgressBar::update(double fraction) {
    if (!enabled_)
        return;
    const int percent = static_cast<int>(std::clamp(fraction, 0.0, 1.0) * 100.0);
    if (percent == lastPercent_)
        return;
    lastPercent_ = percent;
    constexpr int kWidth = 30;
    const int filled = percent * kWidth / 100;
    ::dprintf(diagnosticFd(), "\r%s [%.*s%*s] %3d%%", label_.c_str(), filled,
              "##############################", kWidth - filled, "", percent);
}

ProgressFn ProgressBar::callback() {
    return [this](double f) {
        update(f);
        return true;
    };
}

}  // namespace lucent::cli
