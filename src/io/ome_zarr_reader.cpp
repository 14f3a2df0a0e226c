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

// Copies the part of one decoded chunk (C order, x fastest) that lies inside the array into
// `out` (the whole level, x fastest).
void placeChunk(const Grid& g,
                const std::int64_t ci[3],
                std::size_t elem,
                std::span<const std::byte> chunk,
                std::span<std::byte> out) {
    const std::int64_t x0 = ci[0] * g.c[0], y0 = ci[1] * g.c[1], z0 = ci[2] * g.c[2];
    const std::int64_t nx = std::min(g.c[0], g.d[0] - x0);
    const std::int64_t ny = std::min(g.c[1], g.d[1] - y0);
    const std::int64_t nz = std::min(g.c[2], g.d[2] - z0);
    for (std::int64_t z = 0; z < nz; ++z) {
        for (std::int64_t y = 0; y < ny; ++y) {
            const std::size_t src = std::size_t((z * g.c[1] + y) * g.c[0]) * elem;
            const std::size_t dst =
                std::size_t(((z0 + z) * g.d[1] + (y0 + y)) * g.d[0] + x0) * elem;
            std::memcpy(out.data() + dst, chunk.data() + src, std::size_t(nx) * elem);
        }
    }
}

// The stored size a chunk may have: its raw size plus the codecs' worst-case overhead.
std::uint64_t maxStoredBytes(std::uint64_t raw) {
    return raw + raw / 8 + (64u << 10);
}

Result<void> readChunks(const fs::path& arrayDir,
                        const zarr::ArrayMeta& meta,
                        std::span<std::byte> out,
                        const ReadOptions& options) {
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
    const std::size_t elem = detail::elementSize(meta.type);
    const std::size_t chunkBytes = meta.chunkBytes();
    std::vector<std::byte> fill(chunkBytes);
    zarr::fillWithFillValue(meta, fill);

    std::mutex errorMutex;
    std::optional<Error> firstError;
    std::atomic<bool> failed{false};
    const std::int64_t perSlab = g.n[0] * g.n[1];
    for (std::int64_t cz = 0; cz < g.n[2] && !failed; ++cz) {
        parallelFor(
            perSlab,
            [&](std::int64_t i) {
                if (failed)
                    return;
                const std::int64_t ci[3] = {i % g.n[0], i / g.n[0], cz};
                std::vector<std::int64_t> index(n, 0);
                for (int a = 0; a < 3; ++a) index[n - 1 - std::size_t(a)] = ci[a];
                const fs::path file = arrayDir / zarr::chunkKey(index, meta.separator);
                auto placed = [&]() -> Result<void> {
                    std::error_code ec;
                    const auto status = fs::status(file, ec);
                    if (!fs::exists(status)) {
                        placeChunk(g, ci, elem, fill, out);
                        return {};
                    }
                    if (!fs::is_regular_file(status))
                        return makeError(ErrorCode::InvalidFormat, "chunk is not a file", file);
                    LUCENT_ASSIGN_OR_RETURN(auto stored,
                                            readFile(file, maxStoredBytes(chunkBytes)));
                    std::vector<std::byte> chunk(chunkBytes);
                    LUCENT_TRY(zarr::decodeChunk(meta.codec, stored, chunk, file));
                    placeChunk(g, ci, elem, chunk, out);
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
        if (options.progress && !options.progress(double(cz + 1) / double(g.n[2])))
            return makeError(ErrorCode::Cancelled, "cancelled", arrayDir);
    }
    if (firstError)
        return *firstError;
    return {};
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

Result<Volume> readOmeZarr(const fs::path& folder, const ReadOptions& options) {
    std::error_code ec;
    if (!fs::exists(folder / ".zattrs", ec) && fs::exists(folder / "zarr.json", ec)) {
        return makeError(ErrorCode::Unsupported,
                         "is a zarr v3 store (OME-NGFF 0.5); Lucent reads NGFF 0.4 (zarr v2)",
                         folder);
    }
    LUCENT_ASSIGN_OR_RETURN(const std::string zattrs, readText(folder / ".zattrs"));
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
    const int threads = options.threads > 0 ? options.threads : defaultThreadCount();
    const std::uint64_t held =
        std::uint64_t(threads) * (meta.chunkBytes() + maxStoredBytes(meta.chunkBytes()));
    LUCENT_ASSIGN_OR_RETURN(
        auto volume, detail::buildVolume(geometry, meta.type, 1, meta.bigEndian, options.maxBytes,
                                         held, arrayFile, [&](std::span<std::byte> samples) {
                                             return readChunks(arrayDir, meta, samples, options);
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
