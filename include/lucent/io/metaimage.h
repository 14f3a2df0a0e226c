// MetaImage reading and writing.
#pragma once

#include <cstddef>
#include <filesystem>
#include <span>

#include <lucent/core/result.h>
#include <lucent/io/read_options.h>
#include <lucent/volume/volume.h>

namespace lucent::io {

// True if the first bytes of a file look like MetaImage (used by io::detectFormat).
bool looksLikeMetaImage(std::span<const std::byte> head);

Result<Volume> readMetaImage(const std::filesystem::path& path, const ReadOptions& options = {});

// In-memory entry point (used by the fuzzer). `path` names the data in messages and is the
// base for any detached data files.
Result<Volume> readMetaImageBytes(std::span<const std::byte> data,
                             const ReadOptions& options,
                             const std::filesystem::path& path);

Result<void> writeMetaImage(const Volume& volume, const std::filesystem::path& path);

}  // namespace lucent::io
