// Headerless raw voxels: the caller supplies dims, voxel type, byte order, header bytes to skip
// and spacing. Identity direction, origin 0.
#include <lucent/io/file_util.h>
#include <lucent/io/raw.h>

#include <string>

#include "io/header_tokens.h"

namespace lucent::io {

namespace fs = std::filesystem;

Result<Volume> readRaw(const fs::path& path, const ReadOptions& options) {
    if (!options.rawDims || !options.rawType) {
        return makeError(
            ErrorCode::InvalidArgument,
            "raw file needs its dimensions and voxel type (--raw-dims X,Y,Z --raw-type TYPE)",
            path);
    }
    std::error_code ec;
    if (!fs::exists(path, ec))
        return makeError(ErrorCode::NotFound, "file does not exist", path);
    if (fs::is_directory(path, ec))
        return makeError(ErrorCode::InvalidFormat, "is a directory, expected a file", path);

    VolumeGeometry geometry;
    geometry.dims = *options.rawDims;
    if (options.spacingMm) {
        geometry.spacingMm = *options.spacingMm;
    } else {
        options.warning(path.string() +
                        ": no voxel spacing given; assuming 1,1,1 mm (use --spacing X,Y,Z)");
    }
    // The volume helpers' errors carry no path: this file's is added.
    LUCENT_TRY(detail::withPath(geometry.validate(), path));
    const VoxelType type = *options.rawType;
    if (auto size = checkVolumeSize(geometry.dims, type, options.maxBytes); !size) {
        return makeError(size.error().code, size.error().message, path);
    }

    const std::uint64_t fileSize = fs::file_size(path, ec);
    if (ec)
        return makeError(ErrorCode::Io, "cannot read file size: " + ec.message(), path);
    const auto dataBytes = static_cast<std::uint64_t>(geometry.voxelCount()) * bytesPerVoxel(type);
    const std::string layout = std::to_string(geometry.dims.x) + "x" +
                               std::to_string(geometry.dims.y) + "x" +
                               std::to_string(geometry.dims.z) + " " + toString(type);
    // Compared by subtraction: header + data may not fit in 64 bits.
    if (options.rawHeaderBytes > fileSize) {
        return makeError(ErrorCode::InvalidFormat,
                         "the " + std::to_string(options.rawHeaderBytes) +
                             " header bytes to skip (--raw-header) are more than the file's " +
                             std::to_string(fileSize) + " bytes",
                         path);
    }
    if (fileSize - options.rawHeaderBytes < dataBytes) {
        return makeError(ErrorCode::Truncated,
                         "file has " + std::to_string(fileSize - options.rawHeaderBytes) +
                             " bytes after the " + std::to_string(options.rawHeaderBytes) +
                             " header bytes, but " + layout + " voxels need " +
                             std::to_string(dataBytes),
                         path);
    }
    const std::uint64_t need = options.rawHeaderBytes + dataBytes;
    if (fileSize > need) {
        options.warning(path.string() + ": file has " + std::to_string(fileSize) + " bytes, " +
                        std::to_string(fileSize - need) + " more than " +
                        std::to_string(options.rawHeaderBytes) + " header bytes + " + layout +
                        " voxels; the rest is ignored");
    }

    LUCENT_ASSIGN_OR_RETURN(
        Volume volume,
        detail::withPath(Volume::createForOverwrite(geometry, type, options.maxBytes), path));
    LUCENT_TRY(readFileInto(path, options.rawHeaderBytes, volume.bytes(), options.progress,
                            options.threads));
    auto out = volume.bytes();
    const bool fileLittle = options.rawEndian == Endian::Little;
    if (fileLittle != hostIsLittleEndian())
        swapBytesInPlace(out, bytesPerVoxel(type));
    volume.info().sourceFormat = "raw";
    return volume;
}

}  // namespace lucent::io
