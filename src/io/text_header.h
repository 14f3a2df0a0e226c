// Helpers shared by the text-header formats (NRRD, MetaImage): token parsing, raw sample
// decoding into Lucent storage types, bounded decompression into a known size, and detached
// data files (resolution, confinement, printf-style file-name patterns).
#pragma once

#include <lucent/core/math.h>
#include <lucent/core/result.h>
#include <lucent/volume/volume.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace lucent::io::detail {

// --- text ---------------------------------------------------------------------------------
std::string_view trim(std::string_view s);
std::vector<std::string_view> splitWords(std::string_view s);
std::string toLower(std::string_view s);
bool equalsIgnoreCase(std::string_view a, std::string_view b);
// The whole token must be a number; "nan", "inf" are accepted (the caller decides).
std::optional<double> parseDouble(std::string_view token);
std::optional<std::int64_t> parseInt(std::string_view token);
// Every word must be a number; nullopt otherwise.
std::optional<std::vector<double>> parseDoubles(std::string_view s);
std::optional<std::vector<std::int64_t>> parseInts(std::string_view s);
// %.17g: enough digits for an exact double round trip.
std::string formatDouble(double v);
// A header value quoted in a message, shortened to a readable length.
std::string showValue(std::string_view s);

// The error with its path set (errors from volume helpers carry none).
Error withPath(Error e, const std::filesystem::path& path);

// --- samples ------------------------------------------------------------------------------
enum class ElementType {
    Int8,
    UInt8,
    Int16,
    UInt16,
    Int32,
    UInt32,
    Int64,
    UInt64,
    Float32,
    Float64
};
std::size_t elementSize(ElementType type);
const char* toString(ElementType type);

// Bytes of `components` samples per voxel of `type` over dims, refused (TooLarge) beyond
// maxBytes, and also refused when the Lucent volume built from them would exceed maxBytes.
// Nothing is allocated.
Result<std::uint64_t> sampleBytes(const Vec3i& dims,
                                  std::uint64_t components,
                                  ElementType type,
                                  std::uint64_t maxBytes,
                                  const std::filesystem::path& path);

// Builds a Volume from raw samples (i fastest; `components` interleaved samples per voxel of
// which the first is kept). Types Lucent stores natively are copied; int8 becomes int16;
// wider integers become the narrowest exact Lucent type their range fits (int16, uint16) or
// float32; float64 becomes float32. A conversion is recorded in info().notes.
// `samples` must hold exactly voxelCount * components * elementSize(type) bytes.
Result<Volume> volumeFromSamples(const VolumeGeometry& geometry,
                                 ElementType type,
                                 bool bigEndian,
                                 std::span<const std::byte> samples,
                                 std::size_t components,
                                 std::uint64_t maxBytes,
                                 const std::filesystem::path& path);

// Allocates the destination of the samples, lets `fill` write exactly
// voxelCount * components * elementSize(type) bytes into it, and returns the Volume. When
// Lucent stores the type natively (one component) `fill` writes straight into the voxel
// buffer; otherwise into a temporary buffer that volumeFromSamples converts. Sizes are
// checked against maxBytes before anything is allocated.
// `heldBytes` are what the caller keeps in memory meanwhile (the file's content): the
// peak - held bytes, the voxel buffer and any temporary sample buffer - must fit maxBytes.
Result<Volume> buildVolume(const VolumeGeometry& geometry,
                           ElementType type,
                           std::size_t components,
                           bool bigEndian,
                           std::uint64_t maxBytes,
                           std::uint64_t heldBytes,
                           const std::filesystem::path& path,
                           const std::function<Result<void>(std::span<std::byte>)>& fill);

// Compresses in chunks (no 4 GiB limit) as gzip or zlib.
std::vector<std::byte> compress(std::span<const std::byte> data, bool gzip);

// --- detached data files ------------------------------------------------------------------
struct DataFileRules {
    std::filesystem::path baseDir;  // relative names resolve here (the header's folder)
    // Only plain names inside baseDir (no absolute paths, no "..", no sub-folders); the
    // fuzzers use this so that no header can make them read an arbitrary file.
    bool confined = false;
    std::filesystem::path headerPath;  // for messages
    // Otherwise names may hold sub-folders, but the file they name (symbolic links resolved)
    // must lie inside baseDir unless this is set (ReadOptions::allowExternalData): a header
    // from elsewhere must not make a batch job copy /etc/shadow into its output.
    bool allowExternal = false;
};

// The path of a detached data file named in a header.
Result<std::filesystem::path> resolveDataFile(std::string_view name, const DataFileRules& rules);

// The size of a detached data file; NotFound / InvalidFormat as readDataFile says.
Result<std::uint64_t> dataFileSize(const std::filesystem::path& file, const DataFileRules& rules);

// Refuses (Truncated) before anything is allocated when `available` stored bytes cannot hold
// `needed` sample bytes: raw data must be at least as long, and deflate expands at most
// ~1032:1.
Result<void> checkAvailable(std::uint64_t needed,
                            std::uint64_t available,
                            bool compressed,
                            const std::filesystem::path& path);

// Reads a regular file (not a device or pipe) of at most maxBytes; NotFound names the file
// and the header that refers to it.
Result<std::vector<std::byte>> readDataFile(const std::filesystem::path& file,
                                            std::uint64_t maxBytes,
                                            const DataFileRules& rules);

// How many detached files a header may name: one per voxel at most, and never more than 65536.
std::size_t maxDataFiles(const Vec3i& dims);

// The file names of a printf-style pattern ("slice%03d.raw") for min..max by step (step may
// be negative, never zero). At most maxCount names. Only one %d-like conversion is allowed.
Result<std::vector<std::string>> expandFilePattern(std::string_view pattern,
                                                   std::int64_t first,
                                                   std::int64_t last,
                                                   std::int64_t step,
                                                   std::size_t maxCount,
                                                   const std::filesystem::path& headerPath);

// Takes `wanted` bytes out of one data file's content after skipping `skip` bytes; skip = -1
// means the wanted bytes are the last of the file. Truncated when the file is too short.
Result<std::span<const std::byte>> dataSlice(std::span<const std::byte> content,
                                             std::int64_t skip,
                                             std::uint64_t wanted,
                                             const std::filesystem::path& file);

// --- geometry -----------------------------------------------------------------------------
// Spacing and unit direction from three axis vectors (columns of direction * diag(spacing)).
// InvalidFormat when an axis vector is zero or not finite, or when the axes are parallel.
Result<void> geometryFromAxes(const Vec3d axes[3],
                              VolumeGeometry& geometry,
                              const std::filesystem::path& path);

}  // namespace lucent::io::detail
