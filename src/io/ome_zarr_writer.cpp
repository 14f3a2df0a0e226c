// Writes an OME-NGFF 0.4 multiscale pyramid: level 0 is the volume, each next level halves it
// (2x2x2 mean, nearest for label maps) until its largest side fits coarsestSide.
#include <lucent/core/parallel.h>
#include <lucent/io/atomic_folder.h>
#include <lucent/io/ome_zarr.h>

#include <algorithm>
#include <cstring>
#include <fstream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>

#include "zarr_array.h"

namespace lucent::io {

namespace fs = std::filesystem;
using nlohmann::json;

const char* toString(OmeZarrCompression compression) {
    switch (compression) {
        case OmeZarrCompression::BloscZstd:
            return "blosc-zstd";
        case OmeZarrCompression::Zlib:
            return "zlib";
        case OmeZarrCompression::None:
            return "none";
    }
    return "unknown";
}

Result<OmeZarrCompression> omeZarrCompressionFromString(std::string_view name) {
    for (auto c :
         {OmeZarrCompression::BloscZstd, OmeZarrCompression::Zlib, OmeZarrCompression::None}) {
        if (name == toString(c))
            return c;
    }
    return makeError(ErrorCode::InvalidArgument, "compression '" + std::string(name) +
                                                     "' is not one of blosc-zstd, zlib, none");
}

namespace {

detail::ElementType elementTypeOf(VoxelType type) {
    switch (type) {
        case VoxelType::UInt8:
            return detail::ElementType::UInt8;
        case VoxelType::Int16:
            return detail::ElementType::Int16;
        case VoxelType::UInt16:
            return detail::ElementType::UInt16;
        case VoxelType::Float32:
            break;
    }
    return detail::ElementType::Float32;
}

// The next coarser level: 2x2x2 blocks (fewer at an odd edge) averaged, or their first voxel
// for labels. Geometry: twice the spacing, the origin at the block's centre.
Result<Volume> halve(const Volume& in, bool labels, int threads) {
    const Vec3i d = in.dims();
    VolumeGeometry g = in.geometry();
    g.dims = {(d.x + 1) / 2, (d.y + 1) / 2, (d.z + 1) / 2};
    for (int a = 0; a < 3; ++a) {
        const double s = in.spacingMm()[a];
        g.spacingMm[a] = 2 * s;
    }
    // The new voxel (0,0,0) is centred between the old (0,0,0) and (1,1,1).
    g.originMm = in.worldFromIndex().apply(Vec3d{0.5, 0.5, 0.5});
    LUCENT_ASSIGN_OR_RETURN(auto out, Volume::create(g, in.type(), ~std::uint64_t(0)));
    out.info() = in.info();
    auto run = [&]<class T>(std::span<const T> src, std::span<T> dst) {
        parallelFor(
            g.dims.z,
            [&](std::int64_t k) {
                for (std::int64_t j = 0; j < g.dims.y; ++j) {
                    for (std::int64_t i = 0; i < g.dims.x; ++i) {
                        T result{};
                        if (labels) {
                            result = src[std::size_t(in.linearIndex(2 * i, 2 * j, 2 * k))];
                        } else {
                            double sum = 0;
                            int n = 0;
                            for (std::int64_t z = 2 * k; z < std::min(2 * k + 2, d.z); ++z)
                                for (std::int64_t y = 2 * j; y < std::min(2 * j + 2, d.y); ++y)
                                    for (std::int64_t x = 2 * i; x < std::min(2 * i + 2, d.x);
                                         ++x) {
                                        sum += double(src[std::size_t(in.linearIndex(x, y, z))]);
                                        ++n;
                                    }
                            result = roundToVoxel<T>(sum / n);
                        }
                        dst[std::size_t(out.linearIndex(i, j, k))] = result;
                    }
                }
            },
            threads);
    };
    switch (in.type()) {
        case VoxelType::UInt8:
            run(in.voxels<std::uint8_t>(), out.voxels<std::uint8_t>());
            break;
        case VoxelType::Int16:
            run(in.voxels<std::int16_t>(), out.voxels<std::int16_t>());
            break;
        case VoxelType::UInt16:
            run(in.voxels<std::uint16_t>(), out.voxels<std::uint16_t>());
            break;
        case VoxelType::Float32:
            run(in.voxels<float>(), out.voxels<float>());
            break;
    }
    return out;
}

Result<void> writeBytes(const fs::path& path, std::span<const std::byte> bytes) {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
    out.close();
    if (!out)
        return makeError(ErrorCode::Io, "cannot write", path);
    return {};
}

Result<void> writeText(const fs::path& path, const std::string& text) {
    return writeBytes(path, {reinterpret_cast<const std::byte*>(text.data()), text.size()});
}

// One level as a zarr v2 array in `dir`: chunks of chunk^3 (z/y/x keys), all-zero chunks
// left out (they read as the fill value 0).
Result<void> writeLevel(const Volume& v,
                        const fs::path& dir,
                        zarr::Codec codec,
                        const OmeZarrWriteOptions& options) {
    std::error_code ec;
    fs::create_directory(dir, ec);
    if (ec)
        return makeError(ErrorCode::Io, "cannot create folder: " + ec.message(), dir);
    const Vec3i d = v.dims();
    const std::int64_t c[3] = {std::min<std::int64_t>(options.chunkSize, d.x),
                               std::min<std::int64_t>(options.chunkSize, d.y),
                               std::min<std::int64_t>(options.chunkSize, d.z)};
    zarr::ArrayMeta meta;
    meta.shape = {d.z, d.y, d.x};
    meta.chunks = {c[2], c[1], c[0]};
    meta.type = elementTypeOf(v.type());
    meta.codec = codec;
    meta.separator = '/';
    LUCENT_TRY(writeText(dir / ".zarray", zarr::arrayMetaToJson(meta)));

    const std::int64_t n[3] = {(d.x + c[0] - 1) / c[0], (d.y + c[1] - 1) / c[1],
                               (d.z + c[2] - 1) / c[2]};
    for (std::int64_t z = 0; z < n[2]; ++z) {
        for (std::int64_t y = 0; y < n[1]; ++y) {
            fs::create_directories(dir / std::to_string(z) / std::to_string(y), ec);
            if (ec)
                return makeError(ErrorCode::Io, "cannot create folder: " + ec.message(), dir);
        }
    }
    const std::size_t elem = bytesPerVoxel(v.type());
    std::mutex errorMutex;
    std::optional<Error> firstError;
    parallelFor(
        n[0] * n[1] * n[2],
        [&](std::int64_t idx) {
            const std::int64_t ci[3] = {idx % n[0], (idx / n[0]) % n[1], idx / (n[0] * n[1])};
            std::vector<std::byte> raw(std::size_t(c[0] * c[1] * c[2]) * elem);  // zero padded
            const std::int64_t x0 = ci[0] * c[0], y0 = ci[1] * c[1], z0 = ci[2] * c[2];
            const std::int64_t nx = std::min(c[0], d.x - x0);
            for (std::int64_t z = 0; z < std::min(c[2], d.z - z0); ++z) {
                for (std::int64_t y = 0; y < std::min(c[1], d.y - y0); ++y) {
                    std::memcpy(
                        raw.data() + std::size_t((z * c[1] + y) * c[0]) * elem,
                        v.bytes().data() + std::size_t(v.linearIndex(x0, y0 + y, z0 + z)) * elem,
                        std::size_t(nx) * elem);
                }
            }
            if (std::all_of(raw.begin(), raw.end(), [](std::byte b) { return b == std::byte{0}; }))
                return;
            auto written = [&]() -> Result<void> {
                LUCENT_ASSIGN_OR_RETURN(auto stored, zarr::encodeChunk(codec, raw, elem));
                const std::int64_t key[3] = {ci[2], ci[1], ci[0]};
                return writeBytes(dir / zarr::chunkKey(key, '/'), stored);
            }();
            if (!written) {
                std::lock_guard lock(errorMutex);
                if (!firstError)
                    firstError = written.error();
            }
        },
        options.threads);
    if (firstError)
        return *firstError;
    return {};
}

json transformsOf(const Volume& v) {
    const Vec3d s = v.spacingMm(), o = v.originMm();
    return json::array({{{"type", "scale"}, {"scale", {s.z, s.y, s.x}}},
                        {{"type", "translation"}, {"translation", {o.z, o.y, o.x}}}});
}

}  // namespace

Result<void> writeOmeZarr(const Volume& volume,
                          const fs::path& folder,
                          const OmeZarrWriteOptions& options) {
    if (options.chunkSize < 1 || options.chunkSize > 1024)
        return makeError(ErrorCode::InvalidArgument, "chunk size must be 1 to 1024", folder);
    if (options.coarsestSide < 1)
        return makeError(ErrorCode::InvalidArgument, "coarsest side must be at least 1", folder);
    if (volume.voxelCount() <= 0)
        return makeError(ErrorCode::InvalidArgument, "the volume is empty", folder);
    const zarr::Codec codec = options.compression == OmeZarrCompression::BloscZstd
                                  ? zarr::Codec::Blosc
                              : options.compression == OmeZarrCompression::Zlib ? zarr::Codec::Zlib
                                                                                : zarr::Codec::None;
    // Replaces nothing: an earlier pyramid holds folders, which AtomicFolder never deletes.
    std::error_code ec;
    if (fs::is_directory(folder, ec) && !fs::is_empty(folder, ec)) {
        return makeError(ErrorCode::InvalidArgument,
                         "exists and is not empty; Lucent never replaces a folder with an "
                         "OME-Zarr (remove it or choose a new name)",
                         folder);
    }
    LUCENT_ASSIGN_OR_RETURN(auto out,
                            AtomicFolder::create(folder, [](const std::string&) { return false; }));

    json datasets = json::array();
    const Volume* level = &volume;
    std::optional<Volume> coarser;
    for (int l = 0;; ++l) {
        const std::string name = std::to_string(l);
        LUCENT_TRY(writeLevel(*level, out.path() / name, codec, options));
        datasets.push_back({{"path", name}, {"coordinateTransformations", transformsOf(*level)}});
        const Vec3i d = level->dims();
        if (std::max({d.x, d.y, d.z}) <= options.coarsestSide || l >= 30)
            break;
        LUCENT_ASSIGN_OR_RETURN(auto next, halve(*level, options.labels, options.threads));
        coarser = std::move(next);
        level = &*coarser;
    }
    json axes = json::array();
    for (const char* a : {"z", "y", "x"})
        axes.push_back({{"name", a}, {"type", "space"}, {"unit", "millimeter"}});
    // No "name": the files stay the same whatever the folder is called.
    json ms = {{"version", "0.4"},
               {"axes", axes},
               {"datasets", datasets},
               {"type", options.labels ? "nearest" : "mean"},
               {"metadata",
                {{"method", options.labels ? "2x2x2 nearest (first voxel)"
                                           : "2x2x2 mean, rounded for integers"}}}};
    json attrs = {{"multiscales", json::array({ms})}};
    if (!(volume.direction() == Mat3::identity())) {
        json dir = json::array();
        for (int c = 0; c < 3; ++c) {
            const Vec3d col = volume.direction().col(c);
            dir.push_back({col.x, col.y, col.z});
        }
        attrs["lucent"] = {{"direction", dir}};
        if (options.warn) {
            options.warn(folder.string() +
                         ": the volume's axes are not x = L, y = P, z = S; its direction is "
                         "kept in a \"lucent\" attribute that other NGFF readers ignore");
        }
    }
    LUCENT_TRY(writeText(out.path() / ".zattrs", attrs.dump(4) + "\n"));
    LUCENT_TRY(writeText(out.path() / ".zgroup", "{\n    \"zarr_format\": 2\n}\n"));
    return out.commit();
}

}  // namespace lucent::io
