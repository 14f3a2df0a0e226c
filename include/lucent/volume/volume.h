// Volume: a regular 3D grid of voxels with its geometry in patient space (LPS millimetres).
// It knows nothing about transfer functions or cameras (data is separate from appearance).
#pragma once

#include <lucent/core/check.h>
#include <lucent/core/math.h>
#include <lucent/core/result.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <new>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

namespace lucent {

enum class VoxelType { UInt8, Int16, UInt16, Float32 };

// "uint8", "int16", "uint16", "float32": the names `lucent info --json` prints.
const char* toString(VoxelType type);
std::optional<VoxelType> voxelTypeFromString(std::string_view name);
std::size_t bytesPerVoxel(VoxelType type);

template <class T>
constexpr VoxelType voxelTypeOf();
template <>
constexpr VoxelType voxelTypeOf<std::uint8_t>() {
    return VoxelType::UInt8;
}
template <>
constexpr VoxelType voxelTypeOf<std::int16_t>() {
    return VoxelType::Int16;
}
template <>
constexpr VoxelType voxelTypeOf<std::uint16_t>() {
    return VoxelType::UInt16;
}
template <>
constexpr VoxelType voxelTypeOf<float>() {
    return VoxelType::Float32;
}

// Default ceiling on one volume's voxel buffer; readers refuse larger headers before
// allocating. Configurable per read (io::ReadOptions::maxBytes, `--max-memory`).
inline constexpr std::uint64_t kDefaultMaxVolumeBytes = 8ull << 30;

// Geometry as DESIGN.md defines it: originMm is the world position of the centre of voxel
// (0,0,0); the columns of `direction` are the LPS unit directions of the i, j, k axes.
// worldFromIndex(p) = originMm + direction * diag(spacingMm) * p.
struct VolumeGeometry {
    Vec3i dims{0, 0, 0};
    Vec3d spacingMm{1, 1, 1};
    Vec3d originMm{0, 0, 0};
    Mat3 direction = Mat3::identity();

    std::int64_t voxelCount() const { return dims.x * dims.y * dims.z; }
    Affine3 worldFromIndex() const;
    Affine3 indexFromWorld() const;
    // World-space bounding box of the voxel centres' hull grown by half a voxel on each side.
    Box3 worldBounds() const;
    // Three letters naming the patient direction each axis points to most, e.g. "LPS", "RAS".
    std::string orientationCode() const;
    // Dims positive, spacing positive and finite, origin finite, direction finite and
    // non-singular. The message names the first problem found.
    Result<void> validate() const;
};

// Refuses sizes that overflow, exceed maxBytes or exceed the memory available now
// (availableMemoryBytes: "does not fit in the N MiB of memory available"), before anything
// is allocated, so that a volume too large for the machine fails in one line, not in an
// allocation or the out-of-memory killer.
Result<void> checkVolumeSize(const Vec3i& dims, VoxelType type, std::uint64_t maxBytes);

// The memory a process can still allocate without swapping others out: MemAvailable plus
// SwapFree from /proc/meminfo (the maximum std::uint64_t where unknown).
// LUCENT_AVAILABLE_MEMORY_MB in the environment overrides it, for tests.
std::uint64_t availableMemoryBytes();

struct ValueRange {
    double min = 0;
    double max = 0;
};

struct Histogram {
    double min = 0;  // lower edge of bin 0
    double max = 0;  // upper edge of the last bin
    std::vector<std::uint64_t> counts;
    double binWidth() const { return counts.empty() ? 0 : (max - min) / double(counts.size()); }
};

// What a reader learned about the data besides geometry. Never patient-identifying fields.
struct VolumeInfo {
    std::string modality;  // DICOM modality code ("CT", "MR", "US", ...) or "" if unknown
    std::string seriesDescription;
    std::string seriesInstanceUid;
    std::string
        sourceFormat;  // "dicom", "nifti", "nrrd", "metaimage", "image-stack", "raw", "phantom"
    // Facts a user should know about how the volume was built (e.g. "gantry tilt 18.5 deg
    // corrected by resampling"); `lucent info` prints them.
    std::vector<std::string> notes;
    // DICOM PhotometricInterpretation of the images ("MONOCHROME1", "MONOCHROME2", "RGB", ...);
    // "" for other formats.
    std::string photometric;
    // Display only: the lowest value is shown white (DICOM MONOCHROME1). The voxel values are
    // the physical ones either way; grey-ramp views (slice PNGs, the viewer's slices) invert.
    bool displayInverted = false;
    // Patient-identifying fields as (keyword, value) pairs; empty unless the reader was asked
    // for them (io::ReadOptions::readPatientFields, `lucent info --show-phi`).
    std::vector<std::pair<std::string, std::string>> patientFields;
};

class Volume {
public:
    Volume() = default;

    // Allocates a zero-filled volume; fails (without allocating) if the geometry is invalid
    // or the buffer would exceed maxBytes.
    static Result<Volume> create(const VolumeGeometry& geometry,
                                 VoxelType type,
                                 std::uint64_t maxBytes = kDefaultMaxVolumeBytes);
    // The same checks, but the voxels are left uninitialised, for a reader that writes every
    // one of them: zero-filling a 2 GiB buffer first costs as much as reading the file.
    // `leadingBytes` of scratch precede the voxels (leadAndBytes()), so that a file's header
    // and voxels can be inflated in one piece with the voxels landing in place.
    static Result<Volume> createForOverwrite(const VolumeGeometry& geometry,
                                             VoxelType type,
                                             std::uint64_t maxBytes = kDefaultMaxVolumeBytes,
                                             std::size_t leadingBytes = 0);

    const VolumeGeometry& geometry() const { return geometry_; }
    // Changes spacing, origin or direction (a spacing override, a new placement). The
    // dimensions must stay the same (the same count in another shape would re-index the
    // voxels) and the geometry must pass validate(); otherwise InvalidArgument, unchanged.
    Result<void> setGeometry(const VolumeGeometry& geometry);
    const Vec3i& dims() const { return geometry_.dims; }
    const Vec3d& spacingMm() const { return geometry_.spacingMm; }
    const Vec3d& originMm() const { return geometry_.originMm; }
    const Mat3& direction() const { return geometry_.direction; }
    Affine3 worldFromIndex() const { return geometry_.worldFromIndex(); }
    Affine3 indexFromWorld() const { return geometry_.indexFromWorld(); }

    VoxelType type() const { return type_; }
    const VolumeInfo& info() const { return info_; }
    VolumeInfo& info() { return info_; }

    std::int64_t voxelCount() const { return geometry_.voxelCount(); }
    std::int64_t linearIndex(std::int64_t i, std::int64_t j, std::int64_t k) const {
        return i + geometry_.dims.x * (j + geometry_.dims.y * k);
    }

    // The lead is clamped so that a moved-from volume (empty storage, lead kept) has no bytes.
    std::span<std::byte> bytes() {
        return std::span<std::byte>(bytes_).subspan(std::min(lead_, bytes_.size()));
    }
    std::span<const std::byte> bytes() const {
        return std::span<const std::byte>(bytes_).subspan(std::min(lead_, bytes_.size()));
    }
    // The scratch bytes of createForOverwrite followed by the voxels.
    std::span<std::byte> leadAndBytes() { return bytes_; }

    // Typed view of the voxels (i fastest, then j, then k). T must match type().
    template <class T>
    std::span<T> voxels() {
        LUCENT_CHECK(voxelTypeOf<T>() == type_);
        return {reinterpret_cast<T*>(bytes().data()), static_cast<std::size_t>(voxelCount())};
    }
    template <class T>
    std::span<const T> voxels() const {
        LUCENT_CHECK(voxelTypeOf<T>() == type_);
        return {reinterpret_cast<const T*>(bytes().data()), static_cast<std::size_t>(voxelCount())};
    }

    // Physical value (HU for CT) of one voxel; indices must be inside dims. setValue truncates
    // toward zero for integer types and saturates at the type's limits (NaN stores 0).
    double value(std::int64_t i, std::int64_t j, std::int64_t k) const;
    void setValue(std::int64_t i, std::int64_t j, std::int64_t k, double v);

    // Minimum and maximum physical value over the finite voxels (NaN and +-inf ignored; {0, 0}
    // when there are none).
    ValueRange range() const;
    // Histogram of physical values over [range().min, range().max] in nBins bins.
    Histogram histogram(int nBins) const;

private:
    // Leaves new elements uninitialised (resize() does not zero-fill); create() fills.
    template <class T>
    struct DefaultInitAllocator : std::allocator<T> {
        template <class U>
        struct rebind {
            using other = DefaultInitAllocator<U>;
        };
        DefaultInitAllocator() = default;
        template <class U>
        DefaultInitAllocator(const DefaultInitAllocator<U>&) noexcept {}
        T* allocate(std::size_t n) {
            T* p = std::allocator<T>::allocate(n);
            adviseLargeBuffer(p, n * sizeof(T));
            return p;
        }
        template <class U>
        void construct(U* p) noexcept {
            ::new (static_cast<void*>(p)) U;
        }
        template <class U, class... Args>
        void construct(U* p, Args&&... args) {
            ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
        }
    };

    // Asks for transparent huge pages on a large buffer: a 2 GiB volume then takes 1024
    // page faults instead of half a million as it is first written.
    static void adviseLargeBuffer(void* p, std::size_t bytes);

    VolumeGeometry geometry_;
    VoxelType type_ = VoxelType::UInt8;
    std::vector<std::byte, DefaultInitAllocator<std::byte>> bytes_;
    std::size_t lead_ = 0;  // scratch bytes before the voxels (createForOverwrite)
    VolumeInfo info_;
};

// v stored as voxel type T: rounded to the nearest integer and saturated at T's limits for
// integer types, as is for float (filters and reconstructions that compute in floating point).
template <class T>
T roundToVoxel(double v) {
    if constexpr (std::is_floating_point_v<T>) {
        return T(v);
    } else {
        return T(std::clamp(std::round(v), double(std::numeric_limits<T>::lowest()),
                            double(std::numeric_limits<T>::max())));
    }
}

// Calls f(span<const T>) with the voxel span in its native type.
template <class F>
decltype(auto) visitVoxels(const Volume& volume, F&& f) {
    switch (volume.type()) {
        case VoxelType::UInt8:
            return f(volume.voxels<std::uint8_t>());
        case VoxelType::Int16:
            return f(volume.voxels<std::int16_t>());
        case VoxelType::UInt16:
            return f(volume.voxels<std::uint16_t>());
        case VoxelType::Float32:
            break;
    }
    return f(volume.voxels<float>());
}
template <class F>
decltype(auto) visitVoxels(Volume& volume, F&& f) {
    switch (volume.type()) {
        case VoxelType::UInt8:
            return f(volume.voxels<std::uint8_t>());
        case VoxelType::Int16:
            return f(volume.voxels<std::int16_t>());
        case VoxelType::UInt16:
            return f(volume.voxels<std::uint16_t>());
        case VoxelType::Float32:
            break;
    }
    return f(volume.voxels<float>());
}

}  // namespace lucent
