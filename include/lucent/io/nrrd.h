// NRRD reading (.nrrd attached, .nhdr detached; raw or gzip) and writing.
#pragma once

#include <lucent/core/result.h>
#include <lucent/io/read_options.h>
#include <lucent/volume/volume.h>

#include <cstddef>
#include <filesystem>
#include <span>

namespace lucent::io {

// True if the first bytes of a file look like Nrrd (used by io::detectFormat).
bool looksLikeNrrd(std::span<const std::byte> head);

Result<Volume> readNrrd(const std::filesystem::path& path, const ReadOptions& options = {});

// In-memory entry point (used by the fuzzer). `path` names the data in messages and is the
// base for any detached data files.
Result<Volume> readNrrdBytes(std::span<const std::byte> data,
                             const ReadOptions& options,
                             const std::filesystem::path& path);

// As above; with confineDataFiles, detached data files must be plain names inside
// path.parent_path() (no absolute paths, no ".."), so untrusted headers (the fuzzer's) cannot
// make the reader open arbitrary files.
Result<Volume> readNrrdBytes(std::span<const std::byte> data,
                             const ReadOptions& options,
                             const std::filesystem::path& path,
                             bool confineDataFiles);

// Attached .nrrd, gzip encoding, "space: left-posterior-superior" with space directions and
// space origin printed with 17 significant digits (exact round trip); written atomically.
Result<void> writeNrrd(const Volume& volume, const std::filesystem::path& path);

}  // namespace lucent::io
