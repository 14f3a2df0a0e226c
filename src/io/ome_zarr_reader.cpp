// Reads one level of an OME-Zarr image into memory: chunk by chunk, straight into the sample
// buffer of the volume, a missing chunk standing for the array's fill value.
#include <lucent/core/parallel.h>
#include <lucent/io/file_util.h>
#include <lucent/io/ome_zarr.h>

#include <algorithm>
#include <atomic>
#include <cstring>
#include <mutex>
#include <optional>

#include "ome_zarr_metadata.h"
#include "samples.h"
#include "zarr_array.h"

namespace lucent::io {

namespace fs = std::filesystem;

namespace {

// Metadata files are small; a larger one is not what the reader expects.
constexpr std::uint64_t kMaxMetadataBytes = 16ull << 20;
// Chunks of one level: beyond this the layout is unusable (and each missing chunk costs a
// look-up); rechunking is the remedy.
constexpr std::uint64_t kMaxChunkCount = 1ull << 24;

Result<std::string> readText(const fs::path& path) {
    std::error_code ec;
    if (!fs::is_regular_file(path, ec))
        return makeError(ErrorCode::NotFound, "is missing (not an OME-Zarr image group?)", path);
    LUCENT_ASSIGN_OR_RETURN(auto bytes, readFile(path, kMaxMetadataBytes));
    return std::string(reinterpret_cast<const char*>(bytes.data()), bytes.size());
}

struct Grid {
    std::int64_t n[3];  // chunks along x, y, z
    std::int64_t c[3];  // chunk extents along x, y, z
    std::int64_t d[3];  // array extents along x, y, z
};

// The voxels [lo, hi) of the array (x, y, z) that a read fills.
struct Region {
    std::int64_t lo[3];
    std::int64_t hi[3];
    std::int64_t size(int a) const { return hi[a] - lo[a]; }
};

// Copies the part of one decoded chunk (C order, x fastest) that lies inside the region into
// `out` (the region, x fastest).
void placeChunk(const Grid& g,
                const Region& r,
                const std::int64_t ci[3],
                std::size_t elem,
                std::span<const std::byte> chunk,
                std::span<std::byte> out) {
    std::int64_t lo[3], hi[3];
    for (int a = 0; a < 3; ++a) {
        lo[a] = std::max(ci[a] * g.c[a], r.lo[a]);
        hi[a] = std::min({(ci[a] + 1) * g.c[a], g.d[a], r.hi[a]});
    }
    const std::int64_t nx = hi[0] - lo[0];
    for (std::int64_t z = lo[2]; z < hi[2]; ++z) {
        for (std::int64_t y = lo[1]; y < hi[1]; ++y) {
            const std::int64_t cz = z - ci[2] * g.c[2], cy = y - ci[1] * g.c[1];
            const std::size_t src =
                std::size_t((cz * g.c[1] + cy) * g.c[0] + (lo[0] - ci[0] * g.c[0])) * elem;
            const std::size_t dst =
                std::size_t(((z - r.lo[2]) * r.size(1) + (y - r.lo[1])) * r.size(0) +
                            (lo[0] - r.lo[0])) *
                elem;
            std::memcpy(out.data() + dst, chunk.data() + src, std::size_t(nx) * elem);
        }
    }
}

// The stored size a chunk may have: its raw size plus the codecs' worst-case overhead.
std::uint64_t maxStoredBytes(std::uint64_t raw) {
    return raw + raw / 8 + (64u << 10);
}

Result<Grid> chunkGrid(const fs::path& arrayDir, const zarr::ArrayMeta& meta) {
    const std::size_t n = meta.shape.size();
    Grid g{};
    std::uint64_t count = 1;
    for (int a = 0; a < 3; ++a) {
        const std::size_t d = n - 1 - std::size_t(a);
        g.d[a] = meta.shape[d];
        g.c[a] = meta.chunks[d];
        g.n[a] = (g.d[a] + g.c[a] - 1) / g.c[a];
        count *= std::uint64_t(g.n[a]);
    }
    if (count > kMaxChunkCount) {
        return makeError(ErrorCode::TooLarge,
                         std::to_string(count) + " chunks of " + std::to_string(g.c[0]) + "x" +
                             std::to_string(g.c[1]) + "x" + std::to_string(g.c[2]) +
                             " voxels are too many (at most " + std::to_string(kMaxChunkCount) +
                             "); rechunk the array",
                         arrayDir / ".zarray");
    }
    return g;
}

// The order of the layers of chunks a read visits along its outer axis: 0 .. count-1, or with
// a cache the inner layers first and the two at each end last, so that the faces a slab shares
// with its neighbours (out-of-core reads overlap there) are the freshest chunks in the cache
// when the next slab, on either side, is read.
std::vector<std::int64_t> layerOrder(std::int64_t count, bool facesLast) {
    std::vector<std::int64_t> order;
    const std::int64_t ends = facesLast && count > 4 ? 2 : 0;
    for (std::int64_t l = ends; l < count - ends; ++l) order.push_back(l);
    for (std::int64_t l = 0; l < ends; ++l) order.push_back(l);
    for (std::int64_t l = count - ends; l < count; ++l) order.push_back(l);
    return order;
}

// Reads the chunks that meet the region, in parallel, one layer of chunks at a time (along z;
// with a cache along the region's thinnest axis, the slabs' axis, after taking every chunk the
// cache holds before anything is evicted).
Result<void> readChunks(const fs::path& arrayDir,
                        const zarr::ArrayMeta& meta,
                        const Region& r,
                        std::span<std::byte> out,
                        const ReadOptions& options,
                        int level = 0,
                        ChunkCache* cache = nullptr) {
    const std::size_t n = meta.shape.size();
    LUCENT_ASSIGN_OR_RETURN(const Grid g, chunkGrid(arrayDir, meta));
    std::int64_t c0[3], c1[3], count[3];
    for (int a = 0; a < 3; ++a) {
        c0[a] = r.lo[a] / g.c[a];
        c1[a] = (r.hi[a] + g.c[a] - 1) / g.c[a];
        count[a] = c1[a] - c0[a];
    }
    const std::size_t elem = detail::elementSize(meta.type);
    const std::size_t chunkBytes = meta.chunkBytes();
    std::vector<std::byte> fill(chunkBytes);
    zarr::fillWithFillValue(meta, fill);

    // Layers along `outer`, each chunk of a layer one task over the other two axes (u fastest).
    int outer = 2;
    if (cache) {
        for (int a = 0; a < 3; ++a) {
            if (count[a] < count[outer])
                outer = a;
        }
    }
    const int u = outer == 0 ? 1 : 0, v = outer == 2 ? 1 : 2;
    const std::int64_t perLayer = count[u] * count[v];
    auto chunkAt = [&](std::int64_t layer, std::int64_t i, std::int64_t ci[3]) {
        ci[outer] = c0[outer] + layer;
        ci[u] = c0[u] + i % count[u];
        ci[v] = c0[v] + i / count[u];
        return (layer * count[v] + i / count[u]) * count[u] + i % count[u];
    };
    auto linearOf = [&](const std::int64_t ci[3]) {
        return (ci[2] * g.n[1] + ci[1]) * g.n[0] + ci[0];
    };
    // The chunks found in the cache, placed first (1: done).
    std::vector<char> done;
    if (cache) {
        done.assign(std::size_t(perLayer * count[outer]), 0);
        for (std::int64_t layer = 0; layer < count[outer]; ++layer) {
            for (std::int64_t i = 0; i < perLayer; ++i) {
                std::int64_t ci[3];
                const std::int64_t k = chunkAt(layer, i, ci);
                if (const auto hit = cache->find(level, linearOf(ci))) {
                    placeChunk(g, r, ci, elem, *hit, out);
                    done[std::size_t(k)] = 1;
                }
            }
        }
    }

    std::mutex errorMutex;
    std::optional<Error> firstError;
    std::atomic<bool> failed{false};
    const auto order = layerOrder(count[outer], cache != nullptr);
    for (std::size_t step = 0; step < order.size() && !failed; ++step) {
        const std::int64_t layer = order[step];
        parallelFor(
            perLayer,
            [&](std::int64_t i) {
                if (failed)
                    return;
                std::int64_t ci[3];
                const std::int64_t k = chunkAt(layer, i, ci);
                if (cache && done[std::size_t(k)])
                    return;
                std::vector<std::int64_t> index(n, 0);
                for (int a = 0; a < 3; ++a) index[n - 1 - std::size_t(a)] = ci[a];
                const fs::path file = arrayDir / zarr::chunkKey(index, meta.separator);
                auto placed = [&]() -> Result<void> {
                    std::error_code ec;
                    const auto status = fs::status(file, ec);
                    if (!fs::exists(status)) {
                        placeChunk(g, r, ci, elem, fill, out);
                        return {};
                    }
                    if (!fs::is_regular_file(status))
                        return makeError(ErrorCode::InvalidFormat, "chunk is not a file", file);
                    LUCENT_ASSIGN_OR_RETURN(auto stored,
                                            readFile(file, maxStoredBytes(chunkBytes)));
                    auto chunk = std::make_shared<std::vector<std::byte>>(chunkBytes);
                    LUCENT_TRY(zarr::decodeChunk(meta.codec, stored, *chunk, file));
                    placeChunk(g, r, ci, elem, *chunk, out);
                    if (cache)
                        cache->insert(level, linearOf(ci), std::move(chunk));
                    return {};
                }();
                if (!placed) {
                    std::lock_guard lock(errorMutex);
                    if (!firstError)
                        firstError = placed.error();
                    failed = true;
                }
            },
            options.threads);
        if (options.progress &&
            !options.progress(double(step + 1) / double(std::max<std::size_t>(order.size(), 1))))
            return makeError(ErrorCode::Cancelled, "cancelled", arrayDir);
    }
    if (firstError)
        return *firstError;
    return {};
}

Region wholeArray(const zarr::ArrayMeta& meta) {
    Region r{};
    const std::size_t n = meta.shape.size();
    for (int a = 0; a < 3; ++a) {
        r.lo[a] = 0;
        r.hi[a] = meta.shape[n - 1 - std::size_t(a)];
    }
    return r;
}

// What the decoding threads hold meanwhile: one stored and one decoded chunk each.
std::uint64_t decodingBytes(const zarr::ArrayMeta& meta, int threadOption) {
    const int threads = threadOption > 0 ? threadOption : defaultThreadCount();
    return std::uint64_t(threads) * (meta.chunkBytes() + maxStoredBytes(meta.chunkBytes()));
}

}  // namespace

bool looksLikeOmeZarr(const fs::path& folder) {
    std::error_code ec;
    if (!fs::is_directory(folder, ec))
        return false;
    const std::string name = folder.filename().empty() ? folder.parent_path().filename().string()
                                                       : folder.filename().string();
    if (name.ends_with(".ome.zarr"))
        return true;
    const fs::path attrs = folder / ".zattrs";
    if (!fs::is_regular_file(attrs, ec) || fs::file_size(attrs, ec) > kMaxMetadataBytes)
        return false;
    auto text = readText(attrs);
    return text && text->find("\"multiscales\"") != std::string::npos;
}

namespace {

// The group's .zattrs text; a zarr v3 store (NGFF 0.5) is refused, naming it.
Result<std::string> readGroupAttributes(const fs::path& folder) {
    std::error_code ec;
    if (!fs::exists(folder / ".zattrs", ec) && fs::exists(folder / "zarr.json", ec)) {
        return makeError(ErrorCode::Unsupported,
                         "is a zarr v3 store (OME-NGFF 0.5); Lucent reads NGFF 0.4 (zarr v2)",
                         folder);
    }
    return readText(folder / ".zattrs");
}

}  // namespace

Result<Volume> readOmeZarr(const fs::path& folder, const ReadOptions& options) {
    LUCENT_ASSIGN_OR_RETURN(const std::string zattrs, readGroupAttributes(folder));
    LUCENT_ASSIGN_OR_RETURN(auto ms, ome::parseMultiscales(zattrs, folder / ".zattrs"));
    const int level = options.omeZarrLevel;
    if (level < 0 || std::size_t(level) >= ms.datasets.size()) {
        return makeError(ErrorCode::InvalidArgument,
                         "level " + std::to_string(level) + " does not exist (the image has " +
                             std::to_string(ms.datasets.size()) + " levels, 0 to " +
                             std::to_string(ms.datasets.size() - 1) + ")",
                         folder);
    }
    const fs::path arrayDir = folder / ms.datasets[std::size_t(level)].path;
    const fs::path arrayFile = arrayDir / ".zarray";
    LUCENT_ASSIGN_OR_RETURN(const std::string zarray, readText(arrayFile));
    LUCENT_ASSIGN_OR_RETURN(auto meta, zarr::parseArrayMeta(zarray, arrayFile));
    LUCENT_ASSIGN_OR_RETURN(auto geometry, ome::levelGeometry(ms, level, meta, arrayFile));
    // Each decoding thread holds one stored and one decoded chunk: they count against the limit.
    const std::uint64_t held = decodingBytes(meta, options.threads);
    LUCENT_ASSIGN_OR_RETURN(
        auto volume, detail::buildVolume(geometry, meta.type, 1, meta.bigEndian, options.maxBytes,
                                         held, arrayFile, [&](std::span<std::byte> samples) {
                                             return readChunks(arrayDir, meta, wholeArray(meta),
                                                               samples, options);
                                         }));
    volume.info().sourceFormat = "ome-zarr";
    const auto& d = geometry.dims;
    volume.info().notes.push_back(
        "OME-Zarr level " + std::to_string(level) + " of " + std::to_string(ms.datasets.size()) +
        " (" + std::to_string(d.x) + "x" + std::to_string(d.y) + "x" + std::to_string(d.z) + ", " +
        zarr::toString(meta.codec) + " chunks)" +
        (ms.direction ? std::string() : "; NGFF has no orientation: x, y, z taken as L, P, S"));
    return volume;
}

}  // namespace lucent::io

namespace lucent::io {

struct OmeZarrImage::Level {
    fs::path arrayDir;
    zarr::ArrayMeta meta;
    VolumeGeometry geometry;
};

Result<OmeZarrImage> OmeZarrImage::open(const fs::path& folder) {
    LUCENT_ASSIGN_OR_RETURN(const std::string zattrs, readGroupAttributes(folder));
    LUCENT_ASSIGN_OR_RETURN(auto ms, ome::parseMultiscales(zattrs, folder / ".zattrs"));
    auto levels = std::make_shared<std::vector<Level>>();
    for (std::size_t l = 0; l < ms.datasets.size(); ++l) {
        Level level;
        level.arrayDir = folder / ms.datasets[l].path;
        const fs::path arrayFile = level.arrayDir / ".zarray";
        LUCENT_ASSIGN_OR_RETURN(const std::string zarray, readText(arrayFile));
        LUCENT_ASSIGN_OR_RETURN(level.meta, zarr::parseArrayMeta(zarray, arrayFile));
        LUCENT_ASSIGN_OR_RETURN(level.geometry,
                                ome::levelGeometry(ms, int(l), level.meta, arrayFile));
        LUCENT_TRY(chunkGrid(level.arrayDir, level.meta));
        levels->push_back(std::move(level));
    }
    OmeZarrImage image;
    image.folder_ = folder;
    image.levels_ = std::move(levels);
    image.valueRange_ = ome::recordedValueRange(zattrs);
    return image;
}

int OmeZarrImage::levelCount() const {
    return levels_ ? int(levels_->size()) : 0;
}

const VolumeGeometry& OmeZarrImage::geometry(int level) const {
    return (*levels_)[std::size_t(level)].geometry;
}

Vec3i OmeZarrImage::chunkSize(int level) const {
    const auto& c = (*levels_)[std::size_t(level)].meta.chunks;
    const std::size_t n = c.size();
    return {c[n - 1], c[n - 2], c[n - 3]};
}

Result<VoxelType> OmeZarrImage::voxelType(int level) const {
    const Level& l = (*levels_)[std::size_t(level)];
    using E = detail::ElementType;
    switch (l.meta.type) {
        case E::UInt8:
            return VoxelType::UInt8;
        case E::Int8:
        case E::Int16:
            return VoxelType::Int16;
        case E::UInt16:
            return VoxelType::UInt16;
        case E::Float32:
        case E::Float64:
            return VoxelType::Float32;
        default:
            break;
    }
    return makeError(ErrorCode::Unsupported,
                     "dtype " + zarr::dtypeString(l.meta.type, l.meta.bigEndian) +
                         " cannot be read in parts (its Lucent type depends on the whole "
                         "level's values); convert it with `lucent convert`",
                     l.arrayDir / ".zarray");
}

std::uint64_t OmeZarrImage::decodingBytes(int level, int threads) const {
    return io::decodingBytes((*levels_)[std::size_t(level)].meta, threads);
}

Result<Volume> OmeZarrImage::readRegion(int level,
                                        const Vec3i& lower,
                                        const Vec3i& upper,
                                        const ReadOptions& options,
                                        ChunkCache* cache) const {
    if (!levels_ || level < 0 || level >= levelCount())
        return makeError(ErrorCode::InvalidArgument, "no such level", folder_);
    const Level& l = (*levels_)[std::size_t(level)];
    LUCENT_TRY(voxelType(level));
    Region r{};
    for (int a = 0; a < 3; ++a) {
        if (!(lower[a] >= 0 && lower[a] < upper[a] && upper[a] <= l.geometry.dims[a]))
            return makeError(ErrorCode::InvalidArgument, "region outside the level", l.arrayDir);
        r.lo[a] = lower[a];
        r.hi[a] = upper[a];
    }
    VolumeGeometry g = l.geometry;
    g.dims = upper - lower;
    g.originMm = l.geometry.worldFromIndex().apply(toDouble(lower));
    const fs::path arrayFile = l.arrayDir / ".zarray";
    LUCENT_ASSIGN_OR_RETURN(
        auto volume, detail::buildVolume(g, l.meta.type, 1, l.meta.bigEndian, options.maxBytes,
                                         decodingBytes(level, options.threads), arrayFile,
                                         [&](std::span<std::byte> samples) {
                                             return readChunks(l.arrayDir, l.meta, r, samples,
                                                               options, level, cache);
                                         }));
    volume.info().sourceFormat = "ome-zarr";
    return volume;
}

}  // namespace lucent::io
