// OME-Zarr (OME-NGFF 0.4) reading and writing: a folder holding a multiscale image group
// (.zattrs "multiscales") whose levels are zarr v2 arrays. The reader loads one level into
// memory; the writer makes a pyramid any NGFF reader can open. See docs/formats.md.
#pragma once

#include <lucent/core/result.h>
#include <lucent/io/read_options.h>
#include <lucent/volume/volume.h>

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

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

// Decoded chunks kept across reads of one OmeZarrImage (out-of-core frames: a turntable reads
// the same chunks every frame, and neighbouring slabs share the chunks of their overlap).
// Least recently used out first; never holds more than its budget (a chunk larger than the
// budget is not kept). Thread-safe: readRegion's decoding threads share it.
class ChunkCache {
public:
    explicit ChunkCache(std::uint64_t budgetBytes);
    ~ChunkCache();
    ChunkCache(const ChunkCache&) = delete;
    ChunkCache& operator=(const ChunkCache&) = delete;

    using Chunk = std::shared_ptr<const std::vector<std::byte>>;
    // level and chunk (its linear index in the level's chunk grid) name an entry.
    Chunk find(int level, std::int64_t chunk);
    void insert(int level, std::int64_t chunk, Chunk bytes);

    std::uint64_t budgetBytes() const { return budget_; }
    std::uint64_t bytes() const;      // held now
    std::uint64_t peakBytes() const;  // the most ever held
    std::int64_t hits() const;        // chunks found
    std::int64_t misses() const;      // chunks looked for and not found (read from disk)

private:
    struct State;
    std::uint64_t budget_;
    std::unique_ptr<State> state_;
};

// An OME-Zarr image opened for reading parts of its levels (out-of-core rendering): the
// metadata of every level is read and checked once; readRegion reads the chunks of a box.
class OmeZarrImage {
public:
    static Result<OmeZarrImage> open(const std::filesystem::path& folder);

    const std::filesystem::path& folder() const { return folder_; }
    int levelCount() const;
    const VolumeGeometry& geometry(int level) const;
    // The level's chunk extents along x, y, z.
    Vec3i chunkSize(int level) const;
    // The type readRegion gives the level's voxels; fails (Unsupported) for a dtype whose
    // Lucent type depends on the whole level's values (u4, i4, u8, i8).
    Result<VoxelType> voxelType(int level) const;
    // The memory the decoding threads take besides the volume (one stored and one decoded
    // chunk each).
    std::uint64_t decodingBytes(int level, int threads) const;
    // Level 0's value range when the writer recorded it (Lucent's "lucent" attribute).
    std::optional<ValueRange> valueRange() const { return valueRange_; }

    // Voxels [lower, upper) of a level as a volume whose voxel (0, 0, 0) is the level's voxel
    // `lower` (same spacing and direction); a missing chunk reads as the fill value.
    // options.maxBytes bounds the volume plus the decoding buffers; options.threads and
    // options.progress apply. With a cache (may be null), chunks found there are not read,
    // and those read are offered to it; the cache's bytes are the caller's to budget.
    Result<Volume> readRegion(int level,
                              const Vec3i& lower,
                              const Vec3i& upper,
                              const ReadOptions& options = {},
                              ChunkCache* cache = nullptr) const;

    struct Level;

private:
    std::filesystem::path folder_;
    std::shared_ptr<const std::vector<Level>> levels_;
    std::optional<ValueRange> valueRange_;
};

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

// The same pyramid written from level 0's slices handed over in order, so that a volume
// larger than memory can be written (a procedural phantom slab by slab): each level holds one
// layer of chunks (chunkSize slices) and one slice waiting for its pair; a full layer is
// written and halved into the next level at once. The files are those writeOmeZarr writes
// for the whole volume.
class OmeZarrStreamWriter {
public:
    static Result<OmeZarrStreamWriter> create(const std::filesystem::path& folder,
                                              const VolumeGeometry& geometry,
                                              VoxelType type,
                                              const OmeZarrWriteOptions& options = {});
    // The memory the writer holds for such a pyramid (its layers and pending slices).
    static std::uint64_t bufferBytes(const VolumeGeometry& geometry,
                                     VoxelType type,
                                     const OmeZarrWriteOptions& options = {});
    OmeZarrStreamWriter(OmeZarrStreamWriter&&) noexcept;
    OmeZarrStreamWriter& operator=(OmeZarrStreamWriter&&) noexcept;
    ~OmeZarrStreamWriter();

    // The next slab of level 0 (its x and y extents and type the pyramid's; any number of
    // slices up to the rest).
    Result<void> append(const Volume& slab);
    std::int64_t slicesAppended() const;
    // Writes the metadata and moves the folder into place; fails unless every slice came.
    Result<void> finish();

    struct Impl;

private:
    explicit OmeZarrStreamWriter(std::unique_ptr<Impl> impl);
    std::unique_ptr<Impl> impl_;
};

}  // namespace lucent::io
