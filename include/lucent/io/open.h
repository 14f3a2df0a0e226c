// io::open: one entry point for every input format, detected by content (not only by
// extension). See docs/formats.md for what each reader supports.
#pragma once

#include <lucent/core/result.h>
#include <lucent/io/read_options.h>
#include <lucent/volume/volume.h>

#include <filesystem>
#include <string>

namespace lucent::io {

enum class Format { Dicom, ImageStack, Nifti, Nrrd, MetaImage, Raw, OmeZarr };
const char* toString(Format format);

// Looks at the path (directory contents, magic numbers, header keys) and names its format.
// A path containing '*' or '?' is a glob of image-stack slices.
Result<Format> detectFormat(const std::filesystem::path& path, const ReadOptions& options = {});

// Reads any supported input into a Volume in LPS millimetres with physical voxel values.
Result<Volume> open(const std::filesystem::path& path, const ReadOptions& options = {});

// Writes a volume; the format follows the extension (.nii, .nii.gz, .mha, .mhd, .nrrd,
// .ome.zarr with io::writeOmeZarr's defaults).
// The file is written to a temporary name and renamed into place.
Result<void> writeVolume(const Volume& volume, const std::filesystem::path& path);

}  // namespace lucent::io
