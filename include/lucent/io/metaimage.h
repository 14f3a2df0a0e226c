// MetaImage (ITK MetaIO) reading and writing: .mha (attached data) and .mhd (detached data).
#pragma once

#include <lucent/core/result.h>
#include <lucent/io/read_options.h>
#include <lucent/volume/volume.h>

#include <cstddef>
#include <filesystem>
#include <span>

namespace lucent::io {

// True if the first bytes of a file look like MetaImage (used by io::detectFormat).
bool looksLikeMetaImage(std::span<const std::byte> head);

Result<Volume> readMetaImage(const std::filesystem::path& path, const ReadOptions& options = {});

// In-memory entry point (used by the fuzzer). `path` names the data in messages and is the
// base for any detached data files.
Result<Volume> readMetaImageBytes(std::span<const std::byte> data,
                                  const ReadOptions& options,
                                  const std::filesystem::path& path);

// As above; with confineDataFiles, detached data files must be plain names inside
// path.parent_path() (no absolute paths, no ".."), so untrusted headers (the fuzzer's) cannot
// make the reader open arbitrary files.
Result<Volume> readMetaImageBytes(std::span<const std::byte> data,
                                  const ReadOptions& options,
                                  const std::filesystem::path& path,
                                  bool confineDataFiles);

// ".mha": one file, LOCAL data compressed with zlib (CompressedData = True). ".mhd": the header
// plus an uncompressed "<stem>.<16 hex>.raw" beside it, a name unique to each write, so the
// pair can never mismatch (concurrent writers, interruptions); the data file of the header
// replaced is removed when it has such a name. Full geometry with 17 significant digits; both
// files are written atomically.
Result<void> writeMetaImage(const Volume& volume, const std::filesystem::path& path);

}  // namespace lucent::io
