// Pieces every `lucent` subcommand shares: the input options of DESIGN.md's CLI contract,
// loading with a progress bar and warnings, error reporting with the contract's exit codes.
#pragma once

#include <lucent/core/parallel.h>
#include <lucent/core/result.h>
#include <lucent/io/output_guard.h>
#include <lucent/io/read_options.h>
#include <lucent/volume/volume.h>

#include <CLI/CLI.hpp>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace lucent::cli {

struct InputOptions {
    std::string input;
    std::string spacing;      // "X,Y,Z" mm
    std::string series;       // SeriesInstanceUID
    bool singleFile = false;  // one .dcm of a series: read only it
    bool flipSlices = false;
    std::string stackOrientation = "LPS";
    std::string rawDims;  // "X,Y,Z"
    std::string rawType;  // uint8|int16|uint16|float32
    std::string endian = "little";
    std::uint64_t rawHeaderBytes = 0;
    bool refuseUneven = false;
    bool allowExternalData = false;  // detached headers may name files outside their folder
    double maxMemoryMb = double(kDefaultMaxVolumeBytes >> 20);
    int threads = 0;
};

// Adds INPUT (positional, required) and every reader option to a subcommand.
void addInputOptions(CLI::App& command, InputOptions& options);

// Parses "a,b,c" into three numbers; the error names the option.
Result<Vec3d> parseTriple(const std::string& text, const std::string& optionName);

Result<io::ReadOptions> toReadOptions(const InputOptions& options);

// io::open with a progress bar on a terminal and warnings printed to stderr.
Result<Volume> loadInput(const InputOptions& options);
// The same with reader options already made (toReadOptions, a scene's settings over them).
Result<Volume> loadInput(const std::string& path, io::ReadOptions options);

// Refuses (InvalidArgument, exit 1) outputs that are, replace or lie inside one of the inputs;
// see io::checkOutputs. Every subcommand calls it before loading anything. `textFiles` (--tf,
// --scene, --curve) count only when they are regular files: a folder or device there is
// refused by the text reader, with the message that says so.
Result<void> checkOutputs(const std::vector<std::string>& inputs,
                          const std::vector<io::OutputPath>& outputs,
                          const std::vector<std::string>& textFiles = {});

// io::open with library output muted: codecs inside GDCM (its 12-bit libjpeg, OpenJPEG) print
// straight to stderr, so fd 2 points at /dev/null while the file is read (unless --verbose)
// and Lucent's own lines (warnings, progress) go to the real stderr, diagnosticFd().
Result<Volume> openQuietly(const std::string& path, const io::ReadOptions& options);
int& diagnosticFd();
bool& verbose();  // --verbose: let the libraries' own messages through

// The INPUT being read or worked on (set by toReadOptions), for messages that arise far from
// it, such as main()'s "out of memory".
std::string& currentInput();

// Prints "lucent: <file>: <problem>" on stderr and returns the contract's exit code.
int reportError(const Error& error);

// A one-line progress bar on stderr, shown only when stderr is a terminal.
class ProgressBar {
public:
    explicit ProgressBar(std::string label);
    ~ProgressBar();
    ProgressBar(const ProgressBar&) = delete;
    ProgressBar& operator=(const ProgressBar&) = delete;
    void update(double fraction);
    ProgressFn callback();

private:
    std::string label_;
    bool enabled_ = false;
    int lastPercent_ = -1;
};

// Each subcommand file defines one of these; main() calls them all. The callback a
// subcommand installs stores its exit code here.
int& exitCode();
void registerInfo(CLI::App& app);
void registerConvert(CLI::App& app);
void registerPhantom(CLI::App& app);
void registerRender(CLI::App& app);
void registerPresets(CLI::App& app);
void registerBench(CLI::App& app);
void registerSlice(CLI::App& app);
void registerSurface(CLI::App& app);
void registerView(CLI::App& app);
void registerStats(CLI::App& app);
void registerCenterline(CLI::App& app);
void registerReconstruct(CLI::App& app);

}  // namespace lucent::cli
