#include <lucent/volume/volume.h>
#include <sys/mman.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <string>
#include <type_traits>

namespace lucent {

const char* toString(VoxelType type) {
    switch (type) {
        case VoxelType::UInt8:
            return "uint8";
        case VoxelType::Int16:
            return "int16";
        case VoxelType::UInt16:
            return "uint16";
        case VoxelType::Float32:
            return "float32";
    }
    return "unknown";
}

std::optional<VoxelType> voxelTypeFromString(std::string_view name) {
    for (VoxelType t :
         {VoxelType::UInt8, VoxelType::Int16, VoxelType::UInt16, VoxelType::Float32}) {
        if (name == toString(t))
            return t;
    }
    return std::nullopt;
}

std::size_t bytesPerVoxel(VoxelType type) {
    switch (type) {
        case VoxelType::UInt8:
            return 1;
        case VoxelType::Int16:
        case VoxelType::UInt16:
            return 2;
        case VoxelType::Float32:
            return 4;
    }
    return 1;
}

Affine3 VolumeGeometry::worldFromIndex() const {
    return {direction * Mat3::diagonal(spacingMm), originMm};
}

Affine3 VolumeGeometry::indexFromWorld() const {
    return worldFromIndex().inverse();
}

Box3 VolumeGeometry::worldBounds() const {
    const Affine3 w = worldFromIndex();
    Box3 box{{1e300, 1e300, 1e300}, {-1e300, -1e300, -1e300}};
    for (int c = 0; c < 8; ++c) {
        const Vec3d corner{(c & 1) ? double(dims.x) - 0.5 : -0.5,
                           (c & 2) ? double(dims.y) - 0.5 : -0.5,
                           (c & 4) ? double(dims.z) - 0.5 : -0.5};
        const Vec3d p = w.apply(corner);
        for (int a = 0; a < 3; ++a) {
            box.lower[a] = std::min(box.lower[a], p[a]);
            box.upper[a] = std::max(box.upper[a], p[a]);
        }
    }
    return box;
}

std::string VolumeGeometry::orientationCode() const {
    // Each letter names the patient direction the axis points towards (DICOM/nibabel usage).
    static constexpr char kPositive[3] = {'L', 'P', 'S'};
    static constexpr char kNegative[3] = {'R', 'A', 'I'};
    std::string code;
    for (int axis = 0; axis < 3; ++axis) {
        const Vec3d d = direction.col(axis);
        int best = 0;
        for (int w = 1; w < 3; ++w) {
            if (std::abs(d[w]) > std::abs(d[best]))
                best = w;
        }
        code += d[best] >= 0 ? kPositive[best] : kNegative[best];
    }
    return code;
}

namespace {
bool finite(const Vec3d& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}
std::string vecText(const Vec3d& v) {
    return std::to_string(v.x) + "," + std::to_string(v.y) + "," + std::to_string(v.z);
}
}  // namespace

Result<void> VolumeGeometry::validate() const {
    if (dims.x <= 0 || dims.y <= 0 || dims.z <= 0) {
        return makeError(ErrorCode::InvalidFormat,
                         "dimensions " + std::to_string(dims.x) + "x" + std::to_string(dims.y) +
                             "x" + std::to_string(dims.z) + " must all be positive");
    }
    if (!finite(spacingMm) || spacingMm.x <= 0 || spacingMm.y <= 0 || spacingMm.z <= 0) {
        return makeError(ErrorCode::InvalidFormat,
                         "voxel spacing " + vecText(spacingMm) + " mm must be positive and finite");
    }
    if (!finite(originMm)) {
        return makeError(ErrorCode::InvalidFormat,
                         "origin " + vecText(originMm) + " is not finite");
    }
    for (int c = 0; c < 3; ++c) {
        if (!finite(direction.col(c))) {
            return makeError(ErrorCode::InvalidFormat, "direction matrix is not finite");
        }
    }
    const double det = direction.determinant();
    if (!(std::abs(det) > 1e-6)) {
        return makeError(ErrorCode::InvalidFormat,
                         "direction matrix is singular (axes are parallel)");
    }
    return {};
}

std::uint64_t availableMemoryBytes() {
    if (const char* e = std::getenv("LUCENT_AVAILABLE_MEMORY_MB"); e && *e) {
        char* end = nullptr;
        const double mb = std::strtod(e, &end);
        if (end && *end == '\0' && mb >= 0 && mb < 1e12)
            return std::uint64_t(mb * 1024.0 * 1024.0);
    }
    std::ifstream in("/proc/meminfo");
    std::uint64_t availableKb = 0, swapKb = 0;
    bool found = false;
    for (std::string key; in >> key;) {
        std::uint64_t kb = 0;
        if (!(in >> kb))
            break;
        if (key == "MemAvailable:") {
            availableKb = kb;
            found = true;
        } else if (key == "SwapFree:") {
            swapKb = kb;
        }
        in.ignore(std::numeric_limits<std::streamsize>::max(), '\n');
    }
    return found ? (availableKb + swapKb) * 1024 : std::numeric_limits<std::uint64_t>::max();
}

Result<void> checkVolumeSize(const Vec3i& dims, VoxelType type, std::uint64_t maxBytes) {
    if (dims.x <= 0 || dims.y <= 0 || dims.z <= 0) {
        return makeError(ErrorCode::InvalidFormat,
                         "dimensions " + std::to_string(dims.x) + "x" + std::to_string(dims.y) +
                             "x" + std::to_string(dims.z) + " must all be positive");
    }
    // Multiply in long double-free integer steps, checking for overflow against maxBytes.
    std::uint64_t bytes = bytesPerVoxel(type);
    for (std::int64_t d : {dims.x, dims.y, dims.z}) {
        const auto ud = static_cast<std::uint64_t>(d);
        if (bytes > maxBytes / ud) {
            return makeError(ErrorCode::TooLarge,
                             "volume of " + std::to_string(dims.x) + "x" + std::to_string(dims.y) +
                                 "x" + std::to_string(dims.z) + " " + toString(type) +
                                 " voxels exceeds the " + std::to_string(maxBytes >> 20) +
                                 " MiB memory limit (raise it with --max-memory)");
        }
        bytes *= ud;
    }
    // (Small volumes skip reading /proc/meminfo: they are created in loops.)
    if (const std::uint64_t available = bytes < (64ull << 20) ? bytes : availableMemoryBytes();
        bytes > available) {
        return makeError(ErrorCode::TooLarge,
                         "volume of " + std::to_string(dims.x) + "x" + std::to_string(dims.y) +
                             "x" + std::to_string(dims.z) + " " + toString(type) + " voxels (" +
                             std::to_string(bytes >> 20) + " MiB) does not fit in the " +
                             std::to_string(available >> 20) + " MiB of memory available");
    }
    // A limit above what a std::vector can hold (a caller's maxBytes near 2^64) would make
    // the allocation throw std::length_error instead of failing here.
    if (bytes > std::vector<std::byte>().max_size()) {
        return makeError(ErrorCode::TooLarge, "volume of " + std::to_string(bytes) +
                                                  " bytes is more than one buffer can hold");
    }
    return {};
}

Result<Volume> Volume::create(const VolumeGeometry& geometry,
                              VoxelType type,
                              std::uint64_t maxBytes) {
    LUCENT_TRY(geometry.validate());
    LUCENT_TRY(checkVolumeSize(geometry.dims, type, maxBytes));
    Volume v;
    v.geometry_ = geometry;
    v.type_ = type;
    v.bytes_.resize(static_cast<std::size_t>(geometry.voxelCount()) * bytesPerVoxel(type));
    std::memset(v.bytes_.data(), 0, v.bytes_.size());
    return v;
}

Result<Volume> Volume::createForOverwrite(const VolumeGeometry& geometry,
                                          VoxelType type,
                                          std::uint64_t maxBytes,
                                          std::size_t leadingBytes) {
    LUCENT_TRY(geometry.validate());
    LUCENT_TRY(checkVolumeSize(geometry.dims, type, maxBytes));
    Volume v;
    v.geometry_ = geometry;
    v.type_ = type;
    v.lead_ = leadingBytes;
    v.bytes_.resize(leadingBytes +
                    static_cast<std::size_t>(geometry.voxelCount()) * bytesPerVoxel(type));
    return v;
}

void Volume::adviseLargeBuffer(void* p, std::size_t bytes) {
    constexpr std::uintptr_t kPage = 4096;
    if (bytes < (std::size_t{32} << 20))
        return;
    const auto begin = (reinterpret_cast<std::uintptr_t>(p) + kPage - 1) & ~(kPage - 1);
    const auto end = (reinterpret_cast<std::uintptr_t>(p) + bytes) & ~(kPage - 1);
    // Advice only: where the kernel has no huge pages the buffer works as before.
#ifdef MADV_HUGEPAGE
    ::madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
#endif
}

Result<void> Volume::setGeometry(const VolumeGeometry& geometry) {
    const Vec3i& d = geometry.dims;
    if (d != geometry_.dims) {
        const Vec3i& h = geometry_.dims;
        return makeError(ErrorCode::InvalidArgument,
                         "new geometry has dimensions " + std::to_string(d.x) + "x" +
                             std::to_string(d.y) + "x" + std::to_string(d.z) +
                             ", expected the volume's " + std::to_string(h.x) + "x" +
                             std::to_string(h.y) + "x" + std::to_string(h.z));
    }
    if (auto valid = geometry.validate(); !valid)
        return makeError(ErrorCode::InvalidArgument, "new geometry: " + valid.error().message);
    geometry_ = geometry;
    return {};
}

double Volume::value(std::int64_t i, std::int64_t j, std::int64_t k) const {
    const auto idx = static_cast<std::size_t>(linearIndex(i, j, k));
    return visitVoxels(*this, [idx](auto span) { return static_cast<double>(span[idx]); });
}

void Volume::setValue(std::int64_t i, std::int64_t j, std::int64_t k, double v) {
    const auto idx = static_cast<std::size_t>(linearIndex(i, j, k));
    visitVoxels(*this, [idx, v](auto span) {
        using T = typename decltype(span)::element_type;
        if constexpr (std::is_integral_v<T>) {
            // Converting a double outside T's range to T is undefined (x86 stored 1e9 in an
            // int16 voxel as -13824): saturate, NaN as 0, truncate toward zero as before.
            constexpr double lo = double(std::numeric_limits<T>::lowest());
            constexpr double hi = double(std::numeric_limits<T>::max());
            span[idx] = std::isnan(v) ? T(0) : static_cast<T>(std::clamp(v, lo, hi));
        } else {
            span[idx] = static_cast<T>(v);
        }
    });
}

ValueRange Volume::range() const {
    return visitVoxels(*this, [](auto span) {
        double lo = std::numeric_limits<double>::infinity();
        double hi = -lo;
        for (auto v : span) {
            const double d = static_cast<double>(v);
            // NaN and +-inf are skipped: a range, window or background built from them is
            // not a number (slices of such float volumes used to fail).
            if constexpr (std::is_floating_point_v<std::remove_cvref_t<decltype(v)>>) {
                if (!std::isfinite(d))
                    continue;
            }
            if (d < lo)
                lo = d;
            if (d > hi)
                hi = d;
        }
        if (lo > hi)
            return ValueRange{0, 0};
        return ValueRange{lo, hi};
    });
}

Histogram Volume::histogram(int nBins) const {
    LUCENT_CHECK(nBins > 0);
    const ValueRange r = range();
    Histogram h;
    h.min = r.min;
    h.max = r.max > r.min ? r.max : r.min + 1;
    h.counts.assign(static_cast<std::size_t>(nBins), 0);
    const double scale = nBins / (h.max - h.min);
    visitVoxels(*this, [&](auto span) {
        for (auto v : span) {
            const double d = static_cast<double>(v);
            if (!std::isfinite(d))
                continue;  // outside range(), and inf has no bin
            auto bin = static_cast<std::int64_t>((d - h.min) * scale);
            bin = std::clamp<std::int64_t>(bin, 0, nBins - 1);
            ++h.counts[static_cast<std::size_t>(bin)];
        }
    });
    return h;
}

}  // namespace lucent
