// Stacks of 2D image slices (JPG/PNG/BMP/TIFF, 8 or 16 bit; RGB converted to luminance),
// in natural numeric file order, with user-given spacing and orientation.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <lucent/core/result.h>
#include <lucent/io/read_options.h>
#include <lucent/volume/volume.h>

namespace lucent::io {

// True if the file's magic number is PNG, JPEG, BMP or TIFF.
bool isSliceImageFile(const std::filesystem::path& path);

// "img9" < "img10": digit runs compare by value.
bool naturalLess(const std::string& a, const std::string& b);

// The slice files of a directory or glob pattern ("dir/img*.jpg"), in natural order.
Result<std::vector<std::filesystem::path>> listStackFiles(const std::filesystem::path& dirOrGlob);

Result<Volume> readImageStack(const std::filesystem::path& dirOrGlob, const ReadOptions& options = {});

}  // namespace lucent::io
