// Headerless raw voxel files: dims, type, byte order and spacing come from ReadOptions.
#pragma once

#include <lucent/core/result.h>
#include <lucent/io/read_options.h>
#include <lucent/volume/volume.h>

#include <filesystem>

namespace lucent::io {

Result<Volume> readRaw(const std::filesystem::path& path, const ReadOptions& options);

}  // namespace lucent::io
