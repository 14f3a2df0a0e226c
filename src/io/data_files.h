// Detached data files named by a header (NRRD "data file", MetaImage ElementDataFile): where
// a name resolves, the external-data check (--allow-external-data), size checks before
// reading, printf-style file-name patterns, and byte skips.
#pragma once

#include <lucent/core/math.h>
#include <lucent/core/result.h>
#include <lucent/io/file_util.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace lucent::io::detail {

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

// Reads a regular file (not a device or pipe) of at most maxBytes, mapped when large;
// NotFound names the file and the header that refers to it.
Result<FileBytes> readDataFile(const std::filesystem::path& file,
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

}  // namespace lucent::io::detail
