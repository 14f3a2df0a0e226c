// Nifti reading and writing.
#pragma once

#include <lucent/core/result.h>
#include <lucent/io/read_options.h>
#include <lucent/volume/volume.h>

#include <cstddef>
#include <filesystem>
#include <span>

namespace lucent::io {

// True if the first bytes of a file look like Nifti (used by io::detectFormat).
bool looksLikeNifti(std::span<const std::byte> head);

Result<Volume> readNifti(const std::filesystem::path& path, const ReadOptions& options = {});

// In-memory entry point (used by the fuzzer). `path` names the data in messages and is the
// base for any detached data files.
Result<Volume> readNiftiBytes(std::span<const std::byte> data,
                              const ReadOptions& options,
                              const std::filesystem::path& path);

Result<void> writeNifti(const Volume& volume, const std::filesystem::path& path);

}  // namespace lucent::io
