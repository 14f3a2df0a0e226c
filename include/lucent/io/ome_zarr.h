// OME-Zarr (OME-NGFF 0.4) reading and writing: a folder holding a multiscale image group
// (.zattrs "multiscales") whose levels are zarr v2 arrays. The reader loads one level into
// memory; the writer makes a pyramid any NGFF reader can open. See docs/formats.md.
#pragma once

#include <lucent/core/result.h>
#include <lucent/io/read_options.h>
#include <lucent/volume/volume.h>

#include <filesystem>
#include <functional>
#include <string>
#include <string_view>

namespace lucent::io {

// True for a folder named *.ome.zarr or holding a .zattrs with "multiscales".
bool looksLikeOmeZarr(const std::filesystem::path& folder);

// Reads level options.omeZarrLevel (0: full resolution) of the first multiscale image: the
// three space axes (z, y, x) become k, j, i; a leading t or c axis must have size 1. Spacing
// and origin come from the level's scale/translation, converted to mm from the axes' units;
// the direction is the identity (NGFF has no orientation), unless Lucent wrote one.
Result<Volume> readOmeZarr(const std::filesystem::path& folder, const ReadOptions& options = {});

// The checks readOmeZarr makes on the metadata, from the group's .zattrs and the chosen
// level's .zarray as text, without reading chunks (the fuzzer's entry point). Returns the
// level's geometry.
Result<VolumeGeometry> omeZarrGeometryFromJson(std::string_view zattrs,
                                               std::string_view zarray,
                                               int level,
                                               const std::filesystem::path& path);

enum class OmeZarrCompression { BloscZstd, Zlib, None };
// "blosc-zstd", "zlib", "none".
const char* toString(OmeZarrCompression compression);
Result<OmeZarrCompression> omeZarrCompressionFromString(std::string_view name);

struct OmeZarrWriteOptions {
    OmeZarrCompression compression = OmeZarrCompression::BloscZstd;
    int chunkSize = 64;     // chunks of chunkSize^3 voxels (fewer along a shorter side)
    int coarsestSide = 64;  // levels halve until the largest side is at most this
    bool labels = false;    // a label map: coarser levels take the nearest voxel, not a mean
    int threads = 0;        // 0 = all cores
    // Receives notes (one line each), e.g. that a non-identity direction is kept only in
    // Lucent's own attribute.
    std::function<void(const std::string&)> warn;
};

// Writes the volume as an NGFF 0.4 multiscale pyramid: level "0" the volume itself, each next
// level half the size (2x2x2 mean, or nearest for labels), with lossless chunks. The folder is
// written beside the target and renamed into place; an existing file or non-empty folder is
// never replaced.
Result<void> writeOmeZarr(const Volume& volume,
                          const std::filesystem::path& folder,
                          const OmeZarrWriteOptions& options = {});

}  // namespace lucent::io
