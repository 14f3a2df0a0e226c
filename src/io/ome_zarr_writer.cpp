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

json transformsOf(const VolumeGeometry& g) {
    const Vec3d s = g.spacingMm, o = g.originMm;
    return json::array({{{"type", "scale"}, {"scale", {s.z, s.y, s.x}}},
                        {{"type", "translation"}, {"translation", {o.z, o.y, o.x}}}});
}

// The next coarser level's geometry (as halve makes it).
VolumeGeometry halvedGeometry(const VolumeGeometry& in) {
    VolumeGeometry g = in;
    g.dims = {(in.dims.x + 1) / 2, (in.dims.y + 1) / 2, (in.dims.z + 1) / 2};
    for (int a = 0; a < 3; ++a) g.spacingMm[a] = 2 * in.spacingMm[a];
    g.originMm = in.worldFromIndex().apply(Vec3d{0.5, 0.5, 0.5});
    return g;
}

// The levels' geometries: level 0, then halved until the largest side fits coarsestSide.
std::vector<VolumeGeometry> pyramidOf(const VolumeGeometry& level0, int coarsestSide) {
    std::vector<VolumeGeometry> levels{level0};
    for (int l = 0;; ++l) {
        const Vec3i d = levels.back().dims;
        if (std::max({d.x, d.y, d.z}) <= coarsestSide || l >= 30)
            break;
        levels.push_back(halvedGeometry(levels.back()));
    }
    return levels;
}

// The group's .zattrs: the multiscales of these levels, and Lucent's own attribute (the
// direction when it is not the identity, level 0's value range).
std::string zattrsFor(const std::vector<VolumeGeometry>& levels,
                      const ValueRange& range,
                      const fs::path& folder,
                      const OmeZarrWriteOptions& options) {
    json datasets = json::array();
    for (std::size_t l = 0; l < levels.size(); ++l) {
        datasets.push_back(
            {{"path", std::to_string(l)}, {"coordinateTransformations", transformsOf(levels[l])}});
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
    const Mat3& direction = levels.front().direction;
    if (!(direction == Mat3::identity())) {
        json dir = json::array();
        for (int c = 0; c < 3; ++c) {
            const Vec3d col = direction.col(c);
            dir.push_back({col.x, col.y, col.z});
        }
        attrs["lucent"]["direction"] = dir;
        if (options.warn) {
            options.warn(folder.string() +
                         ": the volume's axes are not x = L, y = P, z = S; its direction is "
                         "kept in a \"lucent\" attribute that other NGFF readers ignore");
        }
    }
    // Out-of-core renders scale shading with the whole volume's range (render/out_of_core.h).
    attrs["lucent"]["valueRange"] = {range.min, range.max};
    return attrs.dump(4) + "\n";
}

zarr::Codec codecOf(OmeZarrCompression compression) {
    return compression == OmeZarrCompression::BloscZstd ? zarr::Codec::Blosc
           : compression == OmeZarrCompression::Zlib    ? zarr::Codec::Zlib
                                                        : zarr::Codec::None;
}

Result<void> checkWriteOptions(const OmeZarrWriteOptions& options, const fs::path& folder) {
    if (options.chunkSize < 1 || options.chunkSize > 1024)
        return makeError(ErrorCode::InvalidArgument, "chunk size must be 1 to 1024", folder);
    if (options.coarsestSide < 1)
        return makeError(ErrorCode::InvalidArgument, "coarsest side must be at least 1", folder);
    // Replaces nothing: an earlier pyramid holds folders, which AtomicFolder never deletes.
    std::error_code ec;
    if (fs::is_directory(folder, ec) && !fs::is_empty(folder, ec)) {
        return makeError(ErrorCode::InvalidArgument,
                         "exists and is not empty; Lucent never replaces a folder with an "
                         "OME-Zarr (remove it or choose a new name)",
                         folder);
    }
    return {};
}

}  // namespace

Result<void> writeOmeZarr(const Volume& volume,
                          const fs::path& folder,
                          const OmeZarrWriteOptions& options) {
    LUCENT_TRY(checkWriteOptions(options, folder));
    if (volume.voxelCount() <= 0)
        return makeError(ErrorCode::InvalidArgument, "the volume is empty", folder);
    const zarr::Codec codec = codecOf(options.compression);
    LUCENT_ASSIGN_OR_RETURN(auto out,
                            AtomicFolder::create(folder, [](const std::string&) { return false; }));

    const Volume* level = &volume;
    std::optional<Volume> coarser;
    const auto levels = pyramidOf(volume.geometry(), options.coarsestSide);
    for (std::size_t l = 0; l < levels.size(); ++l) {
        LUCENT_TRY(writeLevel(*level, out.path() / std::to_string(l), codec, options));
        if (l + 1 == levels.size())
            break;
        LUCENT_ASSIGN_OR_RETURN(auto next, halve(*level, options.labels, options.threads));
        coarser = std::move(next);
        level = &*coarser;
    }
    LUCENT_TRY(
        writeText(out.path() / ".zattrs", zattrsFor(levels, volume.range(), folder, options)));
    LUCENT_TRY(writeText(out.path() / ".zgroup", "{\n    \"zarr_format\": 2\n}\n"));
    return out.commit();
}

}  // namespace lucent::io

namespace lucent::io {

// One level of a streamed pyramid: its layer of chunks being filled, and (for the next level)
// the slice waiting for its pair.
struct StreamLevel {
    VolumeGeometry geometry;
    fs::path dir;
    std::int64_t c[3] = {1, 1, 1};   // chunk extents x, y, z
    std::int64_t n[3] = {1, 1, 1};   // chunks along x, y, z
    std::vector<std::byte> layer;    // c[2] slices of x * y voxels
    std::int64_t filled = 0;         // slices in the layer
    std::int64_t received = 0;       // slices of the level so far
    std::vector<std::byte> pending;  // the even slice of a pair (next level), if hasPending
    bool hasPending = false;
};

struct OmeZarrStreamWriter::Impl {
    Impl(AtomicFolder o, fs::path f, OmeZarrWriteOptions opt)
        : out(std::move(o)), folder(std::move(f)), options(std::move(opt)) {}

    AtomicFolder out;
    fs::path folder;
    OmeZarrWriteOptions options;
    zarr::Codec codec = zarr::Codec::None;
    VoxelType type = VoxelType::Int16;
    std::size_t elem = 2;
    std::vector<VolumeGeometry> geometries;
    std::vector<StreamLevel> levels;
    ValueRange range{std::numeric_limits<double>::infinity(),
                     -std::numeric_limits<double>::infinity()};

    std::size_t sliceBytes(const StreamLevel& l) const {
        return std::size_t(l.geometry.dims.x * l.geometry.dims.y) * elem;
    }

    // Writes the layer's chunks (all-zero ones left out, as writeLevel does).
    Result<void> flush(StreamLevel& l) {
        const std::int64_t cz = (l.received - 1) / l.c[2];
        const Vec3i d = l.geometry.dims;
        std::error_code ec;
        for (std::int64_t y = 0; y < l.n[1]; ++y) {
            fs::create_directories(l.dir / std::to_string(cz) / std::to_string(y), ec);
            if (ec)
                return makeError(ErrorCode::Io, "cannot create folder: " + ec.message(), l.dir);
        }
        std::mutex errorMutex;
        std::optional<Error> firstError;
        parallelFor(
            l.n[0] * l.n[1],
            [&](std::int64_t idx) {
                const std::int64_t cx = idx % l.n[0], cy = idx / l.n[0];
                std::vector<std::byte> raw(std::size_t(l.c[0] * l.c[1] * l.c[2]) * elem);
                const std::int64_t x0 = cx * l.c[0], y0 = cy * l.c[1];
                const std::int64_t nx = std::min(l.c[0], d.x - x0);
                for (std::int64_t z = 0; z < l.filled; ++z) {
                    for (std::int64_t y = 0; y < std::min(l.c[1], d.y - y0); ++y) {
                        std::memcpy(
                            raw.data() + std::size_t((z * l.c[1] + y) * l.c[0]) * elem,
                            l.layer.data() + std::size_t((z * d.y + y0 + y) * d.x + x0) * elem,
                            std::size_t(nx) * elem);
                    }
                }
                if (std::all_of(raw.begin(), raw.end(),
                                [](std::byte b) { return b == std::byte{0}; }))
                    return;
                auto written = [&]() -> Result<void> {
                    LUCENT_ASSIGN_OR_RETURN(auto stored, zarr::encodeChunk(codec, raw, elem));
                    const std::int64_t key[3] = {cz, cy, cx};
                    return writeBytes(l.dir / zarr::chunkKey(key, '/'), stored);
                }();
                if (!written) {
                    std::lock_guard lock(errorMutex);
                    if (!firstError)
                        firstError = written.error();
                }
            },
            options.threads);
        l.filled = 0;
        if (firstError)
            return *firstError;
        return {};
    }

    // The next level's slice from slices a and b (b null at an odd end), as halve computes it.
    template <class T>
    void halveSlices(const StreamLevel& in,
                     const std::byte* a,
                     const std::byte* b,
                     std::vector<std::byte>& outBytes) const {
        const Vec3i d = in.geometry.dims;
        const std::int64_t ox = (d.x + 1) / 2, oy = (d.y + 1) / 2;
        outBytes.resize(std::size_t(ox * oy) * sizeof(T));
        const T* src[2] = {reinterpret_cast<const T*>(a), reinterpret_cast<const T*>(b)};
        T* dst = reinterpret_cast<T*>(outBytes.data());
        const int nz = b ? 2 : 1;
        const bool labels = options.labels;
        parallelFor(
            oy,
            [&](std::int64_t j) {
                for (std::int64_t i = 0; i < ox; ++i) {
                    T result{};
                    if (labels) {
                        result = src[0][std::size_t(2 * j * d.x + 2 * i)];
                    } else {
                        double sum = 0;
                        int n = 0;
                        for (int z = 0; z < nz; ++z)
                            for (std::int64_t y = 2 * j; y < std::min(2 * j + 2, d.y); ++y)
                                for (std::int64_t x = 2 * i; x < std::min(2 * i + 2, d.x); ++x) {
                                    sum += double(src[z][std::size_t(y * d.x + x)]);
                                    ++n;
                                }
                        result = roundToVoxel<T>(sum / n);
                    }
                    dst[std::size_t(j * ox + i)] = result;
                }
            },
            options.threads);
    }

    void halve(const StreamLevel& in,
               const std::byte* a,
               const std::byte* b,
               std::vector<std::byte>& next) const {
        switch (type) {
            case VoxelType::UInt8:
                halveSlices<std::uint8_t>(in, a, b, next);
                break;
            case VoxelType::Int16:
                halveSlices<std::int16_t>(in, a, b, next);
                break;
            case VoxelType::UInt16:
                halveSlices<std::uint16_t>(in, a, b, next);
                break;
            case VoxelType::Float32:
                halveSlices<float>(in, a, b, next);
                break;
        }
    }

    // One slice of level li: into its layer (written when full or the level is complete),
    // and paired into the next level.
    Result<void> feed(std::size_t li, const std::byte* slice) {
        StreamLevel& l = levels[li];
        const std::size_t bytes = sliceBytes(l);
        std::memcpy(l.layer.data() + std::size_t(l.filled) * bytes, slice, bytes);
        ++l.filled;
        ++l.received;
        const bool complete = l.received == l.geometry.dims.z;
        if (l.filled == l.c[2] || complete)
            LUCENT_TRY(flush(l));
        if (li + 1 == levels.size())
            return {};
        std::vector<std::byte> next;
        if (l.hasPending) {
            halve(l, l.pending.data(), slice, next);
            l.hasPending = false;
        } else if (complete) {
            halve(l, slice, nullptr, next);
        } else {
            l.pending.assign(slice, slice + bytes);
            l.hasPending = true;
            return {};
        }
        return feed(li + 1, next.data());
    }
};

OmeZarrStreamWriter::OmeZarrStreamWriter(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
OmeZarrStreamWriter::OmeZarrStreamWriter(OmeZarrStreamWriter&&) noexcept = default;
OmeZarrStreamWriter& OmeZarrStreamWriter::operator=(OmeZarrStreamWriter&&) noexcept = default;
OmeZarrStreamWriter::~OmeZarrStreamWriter() = default;

std::uint64_t OmeZarrStreamWriter::bufferBytes(const VolumeGeometry& geometry,
                                               VoxelType type,
                                               const OmeZarrWriteOptions& options) {
    std::uint64_t total = 0;
    for (const auto& g : pyramidOf(geometry, std::max(options.coarsestSide, 1))) {
        const std::uint64_t slice =
            std::uint64_t(g.dims.x) * std::uint64_t(g.dims.y) * bytesPerVoxel(type);
        total += slice * std::uint64_t(std::min<std::int64_t>(options.chunkSize, g.dims.z) + 2);
    }
    return total;
}

Result<OmeZarrStreamWriter> OmeZarrStreamWriter::create(const fs::path& folder,
                                                        const VolumeGeometry& geometry,
                                                        VoxelType type,
                                                        const OmeZarrWriteOptions& options) {
    LUCENT_TRY(checkWriteOptions(options, folder));
    LUCENT_TRY(geometry.validate());
    LUCENT_ASSIGN_OR_RETURN(auto out,
                            AtomicFolder::create(folder, [](const std::string&) { return false; }));
    auto impl = std::make_unique<Impl>(std::move(out), folder, options);
    impl->codec = codecOf(options.compression);
    impl->type = type;
    impl->elem = bytesPerVoxel(type);
    impl->geometries = pyramidOf(geometry, options.coarsestSide);
    for (std::size_t li = 0; li < impl->geometries.size(); ++li) {
        StreamLevel l;
        l.geometry = impl->geometries[li];
        l.dir = impl->out.path() / std::to_string(li);
        const Vec3i d = l.geometry.dims;
        for (int a = 0; a < 3; ++a) {
            l.c[a] = std::min<std::int64_t>(options.chunkSize, d[a]);
            l.n[a] = (d[a] + l.c[a] - 1) / l.c[a];
        }
        std::error_code ec;
        fs::create_directory(l.dir, ec);
        if (ec)
            return makeError(ErrorCode::Io, "cannot create folder: " + ec.message(), l.dir);
        zarr::ArrayMeta meta;
        meta.shape = {d.z, d.y, d.x};
        meta.chunks = {l.c[2], l.c[1], l.c[0]};
        meta.type = elementTypeOf(type);
        meta.codec = impl->codec;
        meta.separator = '/';
        LUCENT_TRY(writeText(l.dir / ".zarray", zarr::arrayMetaToJson(meta)));
        l.layer.resize(impl->sliceBytes(l) * std::size_t(l.c[2]));
        impl->levels.push_back(std::move(l));
    }
    return OmeZarrStreamWriter(std::move(impl));
}

std::int64_t OmeZarrStreamWriter::slicesAppended() const {
    return impl_->levels.front().received;
}

Result<void> OmeZarrStreamWriter::append(const Volume& slab) {
    Impl& m = *impl_;
    const StreamLevel& l0 = m.levels.front();
    const Vec3i d = l0.geometry.dims;
    if (slab.type() != m.type || slab.dims().x != d.x || slab.dims().y != d.y ||
        l0.received + slab.dims().z > d.z) {
        return makeError(ErrorCode::InvalidArgument,
                         "a slab of another type or size than the pyramid's level 0", m.folder);
    }
    const ValueRange r = slab.range();
    m.range.min = std::min(m.range.min, r.min);
    m.range.max = std::max(m.range.max, r.max);
    const std::size_t bytes = m.sliceBytes(l0);
    for (std::int64_t z = 0; z < slab.dims().z; ++z)
        LUCENT_TRY(m.feed(0, slab.bytes().data() + std::size_t(z) * bytes));
    return {};
}

Result<void> OmeZarrStreamWriter::finish() {
    Impl& m = *impl_;
    for (const StreamLevel& l : m.levels) {
        if (l.received != l.geometry.dims.z) {
            return makeError(ErrorCode::InvalidArgument,
                             std::to_string(m.levels.front().received) + " of " +
                                 std::to_string(m.levels.front().geometry.dims.z) +
                                 " slices were written",
                             m.folder);
        }
    }
    const ValueRange range = m.range.min <= m.range.max ? m.range : ValueRange{0, 0};
    LUCENT_TRY(
        writeText(m.out.path() / ".zattrs", zattrsFor(m.geometries, range, m.folder, m.options)));
    LUCENT_TRY(writeText(m.out.path() / ".zgroup", "{\n    \"zarr_format\": 2\n}\n"));
    return m.out.commit();
}

}  // namespace lucent::io
