#include "samples.h"

#include <lucent/io/file_util.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <type_traits>

#include "header_tokens.h"

namespace lucent::io::detail {

namespace fs = std::filesystem;

std::size_t elementSize(ElementType type) {
    switch (type) {
        case ElementType::Int8:
        case ElementType::UInt8:
            return 1;
        case ElementType::Int16:
        case ElementType::UInt16:
            return 2;
        case ElementType::Int32:
        case ElementType::UInt32:
        case ElementType::Float32:
            return 4;
        case ElementType::Int64:
        case ElementType::UInt64:
        case ElementType::Float64:
            return 8;
    }
    return 1;
}

const char* toString(ElementType type) {
    switch (type) {
        case ElementType::Int8:
            return "int8";
        case ElementType::UInt8:
            return "uint8";
        case ElementType::Int16:
            return "int16";
        case ElementType::UInt16:
            return "uint16";
        case ElementType::Int32:
            return "int32";
        case ElementType::UInt32:
            return "uint32";
        case ElementType::Int64:
            return "int64";
        case ElementType::UInt64:
            return "uint64";
        case ElementType::Float32:
            return "float32";
        case ElementType::Float64:
            return "float64";
    }
    return "unknown";
}

namespace {

// The largest Lucent type a sample type can turn into (for the size check before reading).
VoxelType worstCaseVoxelType(ElementType type) {
    switch (type) {
        case ElementType::UInt8:
            return VoxelType::UInt8;
        case ElementType::Int8:
        case ElementType::Int16:
            return VoxelType::Int16;
        case ElementType::UInt16:
            return VoxelType::UInt16;
        default:
            return VoxelType::Float32;
    }
}

std::optional<VoxelType> nativeVoxelType(ElementType type) {
    switch (type) {
        case ElementType::UInt8:
            return VoxelType::UInt8;
        case ElementType::Int16:
            return VoxelType::Int16;
        case ElementType::UInt16:
            return VoxelType::UInt16;
        case ElementType::Float32:
            return VoxelType::Float32;
        default:
            return std::nullopt;
    }
}

template <class Src, class Dst>
void convertSamples(std::span<const std::byte> samples,
                    std::size_t components,
                    bool swap,
                    std::span<Dst> out) {
    const std::size_t stride = components * sizeof(Src);
    for (std::size_t i = 0; i < out.size(); ++i) {
        const Src v = loadSample<Src>(samples.data() + i * stride, swap);
        if constexpr (std::is_same_v<Dst, float>) {
            out[i] = toFloat(static_cast<double>(v));
        } else {
            out[i] = static_cast<Dst>(v);
        }
    }
}

struct SampleRange {
    double min = 0;
    double max = 0;
};

template <class Src>
SampleRange scanRange(std::span<const std::byte> samples,
                      std::size_t count,
                      std::size_t components,
                      bool swap) {
    SampleRange r{std::numeric_limits<double>::infinity(),
                  -std::numeric_limits<double>::infinity()};
    const std::size_t stride = components * sizeof(Src);
    for (std::size_t i = 0; i < count; ++i) {
        const auto v = static_cast<double>(loadSample<Src>(samples.data() + i * stride, swap));
        r.min = std::min(r.min, v);
        r.max = std::max(r.max, v);
    }
    return r;
}

template <class Src>
Result<Volume> convertTyped(const VolumeGeometry& geometry,
                            ElementType type,
                            bool swap,
                            std::span<const std::byte> samples,
                            std::size_t components,
                            std::uint64_t maxBytes) {
    const auto count = static_cast<std::size_t>(geometry.voxelCount());
    VoxelType target = VoxelType::Float32;
    std::string note;
    if constexpr (std::is_integral_v<Src>) {
        if (sizeof(Src) == 1) {
            target = std::is_signed_v<Src> ? VoxelType::Int16 : VoxelType::UInt8;
        } else {
            const SampleRange r = scanRange<Src>(samples, count, components, swap);
            if (r.min >= -32768 && r.max <= 32767) {
                target = VoxelType::Int16;
            } else if (r.min >= 0 && r.max <= 65535) {
                target = VoxelType::UInt16;
            } else {
                target = VoxelType::Float32;
                if (std::max(std::abs(r.min), std::abs(r.max)) > 16777216.0) {
                    note = std::string(toString(type)) +
                           " samples stored as float32; values beyond 2^24 are rounded";
                }
            }
        }
        if (note.empty() && sizeof(Src) > 1) {
            note = std::string(toString(type)) + " samples stored exactly as " + toString(target);
        }
    } else {
        if (sizeof(Src) == 8)
            note = "float64 samples stored as float32";
    }
    LUCENT_ASSIGN_OR_RETURN(Volume volume, Volume::createForOverwrite(geometry, target, maxBytes));
    visitVoxels(volume, [&](auto span) { convertSamples<Src>(samples, components, swap, span); });
    if (!note.empty())
        volume.info().notes.push_back(note);
    return volume;
}

bool fits(VoxelType type, double lo, double hi) {
    switch (type) {
        case VoxelType::UInt8:
            return lo >= 0 && hi <= 255;
        case VoxelType::Int16:
            return lo >= -32768 && hi <= 32767;
        case VoxelType::UInt16:
            return lo >= 0 && hi <= 65535;
        case VoxelType::Float32:
            return true;
    }
    return true;
}

// The Lucent type of TypeChoice::Physical (see samples.h) for the physical values' range.
VoxelType physicalType(ElementType type, double lo, double hi, bool integral) {
    if (!integral)
        return VoxelType::Float32;
    const auto native = nativeVoxelType(type);
    if (native && *native != VoxelType::Float32 && fits(*native, lo, hi))
        return *native;
    if (elementSize(type) == 1 && fits(VoxelType::UInt8, lo, hi))
        return VoxelType::UInt8;
    for (VoxelType t : {VoxelType::Int16, VoxelType::UInt16, VoxelType::UInt8}) {
        if (fits(t, lo, hi))
            return t;
    }
    return VoxelType::Float32;
}

// TypeChoice::Physical: one pass over the source for the range of the (scaled) values, one
// to store them.
Result<Volume> convertPhysical(const VolumeGeometry& geometry,
                               ElementType type,
                               bool swap,
                               std::size_t components,
                               const SampleScaling& s,
                               std::uint64_t maxBytes,
                               const SampleSource& source) {
    const std::size_t stride = components * elementSize(type);
    // By value, so the loops keep them in registers.
    auto physical = [active = s.active, slope = s.slope, inter = s.inter](double v) {
        return active ? v * slope + inter : v;
    };
    double lo = std::numeric_limits<double>::infinity();
    double hi = -std::numeric_limits<double>::infinity();
    bool integral = true;
    std::size_t count = 0;
    LUCENT_TRY(source([&](std::span<const std::byte> chunk) {
        const std::size_t n = chunk.size() / stride;
        // Locals of the chunk, so the loop keeps them in registers.
        double chunkLo = lo, chunkHi = hi;
        bool chunkIntegral = integral;
        forEachSampleValue(type, chunk.data(), n, stride, swap, [&](std::size_t, double v) {
            v = physical(v);
            if (v != std::floor(v))
                chunkIntegral = false;  // also false for NaN and infinities
            chunkLo = std::min(chunkLo, v);
            chunkHi = std::max(chunkHi, v);
        });
        lo = chunkLo;
        hi = chunkHi;
        integral = chunkIntegral;
        count += n;
    }));
    LUCENT_CHECK(count == static_cast<std::size_t>(geometry.voxelCount()));
    LUCENT_ASSIGN_OR_RETURN(
        Volume volume, Volume::createForOverwrite(
                           geometry, physicalType(type, lo, hi, integral && count > 0), maxBytes));
    Result<void> filled;
    visitVoxels(volume, [&](auto span) {
        using T = typename decltype(span)::element_type;
        std::span<T> out(const_cast<T*>(span.data()), span.size());
        std::size_t first = 0;
        filled = source([&](std::span<const std::byte> chunk) {
            const std::size_t n = std::min(chunk.size() / stride, out.size() - first);
            T* dst = out.data() + first;
            forEachSampleValue(type, chunk.data(), n, stride, swap, [&](std::size_t i, double v) {
                v = physical(v);
                if constexpr (std::is_same_v<T, float>) {
                    dst[i] = toFloat(v);  // out-of-range doubles become infinities
                } else {
                    dst[i] = static_cast<T>(v);
                }
            });
            first += n;
        });
    });
    LUCENT_TRY(filled);
    return volume;
}

}  // namespace

Result<std::uint64_t> sampleBytes(const Vec3i& dims,
                                  std::uint64_t components,
                                  ElementType type,
                                  std::uint64_t maxBytes,
                                  const fs::path& path) {
    if (auto ok = checkVolumeSize(dims, worstCaseVoxelType(type), maxBytes); !ok) {
        return withPath(ok.error(), path);
    }
    if (components == 0)
        return makeError(ErrorCode::InvalidFormat, "zero samples per voxel", path);
    std::uint64_t bytes = elementSize(type);
    for (std::uint64_t f : {static_cast<std::uint64_t>(dims.x), static_cast<std::uint64_t>(dims.y),
                            static_cast<std::uint64_t>(dims.z), components}) {
        if (bytes > maxBytes / f) {
            return makeError(ErrorCode::TooLarge,
                             "sample data of " + std::to_string(dims.x) + "x" +
                                 std::to_string(dims.y) + "x" + std::to_string(dims.z) + "x" +
                                 std::to_string(components) + " " + toString(type) +
                                 " values exceeds the " + std::to_string(maxBytes >> 20) +
                                 " MiB memory limit (raise it with --max-memory)",
                             path);
        }
        bytes *= f;
    }
    return bytes;
}

namespace {

// The checks before anything is allocated; the bytes of the samples.
Result<std::uint64_t> checkSamples(const VolumeGeometry& geometry,
                                   ElementType type,
                                   std::size_t components,
                                   std::uint64_t maxBytes,
                                   const fs::path& path,
                                   const SampleConversion& conversion) {
    LUCENT_TRY(withPath(geometry.validate(), path));
    if (conversion.choice == TypeChoice::Physical && conversion.scaling.active) {
        // Scaled values of any sample type may need float32.
        LUCENT_TRY(withPath(checkVolumeSize(geometry.dims, VoxelType::Float32, maxBytes), path));
    }
    return sampleBytes(geometry.dims, components, type, maxBytes, path);
}

}  // namespace

Result<Volume> volumeFromSamples(const VolumeGeometry& geometry,
                                 ElementType type,
                                 bool bigEndian,
                                 std::span<const std::byte> samples,
                                 std::size_t components,
                                 std::uint64_t maxBytes,
                                 const fs::path& path,
                                 const SampleConversion& conversion) {
    const bool physical = conversion.choice == TypeChoice::Physical;
    const bool scaled = physical && conversion.scaling.active;
    LUCENT_ASSIGN_OR_RETURN(const std::uint64_t bytes,
                            checkSamples(geometry, type, components, maxBytes, path, conversion));
    LUCENT_CHECK(samples.size() == bytes);
    const bool swap = bigEndian != (std::endian::native == std::endian::big);

    Result<Volume> volume = makeError(ErrorCode::Internal, "unconverted", path);
    const auto native = nativeVoxelType(type);
    if (native && components == 1 && !scaled) {
        volume = Volume::createForOverwrite(geometry, *native, maxBytes);
        if (volume) {
            copyBytes(volume->bytes(), samples);
            if (swap)
                swapBytesInPlace(volume->bytes(), elementSize(type));
        }
    } else if (physical) {
        volume = convertPhysical(geometry, type, swap, components, conversion.scaling, maxBytes,
                                 [&](const SampleSink& sink) -> Result<void> {
                                     sink(samples);
                                     return {};
                                 });
    } else {
        switch (type) {
            case ElementType::Int8:
                volume =
                    convertTyped<std::int8_t>(geometry, type, swap, samples, components, maxBytes);
                break;
            case ElementType::UInt8:
                volume =
                    convertTyped<std::uint8_t>(geometry, type, swap, samples, components, maxBytes);
                break;
            case ElementType::Int16:
                volume =
                    convertTyped<std::int16_t>(geometry, type, swap, samples, components, maxBytes);
                break;
            case ElementType::UInt16:
                volume = convertTyped<std::uint16_t>(geometry, type, swap, samples, components,
                                                     maxBytes);
                break;
            case ElementType::Int32:
                volume =
                    convertTyped<std::int32_t>(geometry, type, swap, samples, components, maxBytes);
                break;
            case ElementType::UInt32:
                volume = convertTyped<std::uint32_t>(geometry, type, swap, samples, components,
                                                     maxBytes);
                break;
            case ElementType::Int64:
                volume =
                    convertTyped<std::int64_t>(geometry, type, swap, samples, components, maxBytes);
                break;
            case ElementType::UInt64:
                volume = convertTyped<std::uint64_t>(geometry, type, swap, samples, components,
                                                     maxBytes);
                break;
            case ElementType::Float32:
                volume = convertTyped<float>(geometry, type, swap, samples, components, maxBytes);
                break;
            case ElementType::Float64:
                volume = convertTyped<double>(geometry, type, swap, samples, components, maxBytes);
                break;
        }
    }
    LUCENT_ASSIGN_OR_RETURN(Volume converted, withPath(std::move(volume), path));
    if (components > 1) {
        converted.info().notes.push_back("kept the first of " + std::to_string(components) +
                                         " components per voxel");
    }
    return converted;
}

Result<Volume> volumeFromSampleSource(const VolumeGeometry& geometry,
                                      ElementType type,
                                      bool bigEndian,
                                      std::size_t components,
                                      std::uint64_t maxBytes,
                                      const fs::path& path,
                                      const SampleConversion& conversion,
                                      const SampleSource& source) {
    LUCENT_ASSIGN_OR_RETURN(const std::uint64_t bytes,
                            checkSamples(geometry, type, components, maxBytes, path, conversion));
    if (conversion.choice != TypeChoice::Physical) {
        // The widening conversion needs the samples whole.
        std::vector<std::byte> samples;
        samples.reserve(static_cast<std::size_t>(bytes));
        LUCENT_TRY(source([&](std::span<const std::byte> chunk) {
            samples.insert(samples.end(), chunk.begin(), chunk.end());
        }));
        if (samples.size() != bytes)
            return makeError(ErrorCode::Truncated, "fewer samples than the volume needs", path);
        return volumeFromSamples(geometry, type, bigEndian, samples, components, maxBytes, path,
                                 conversion);
    }
    const bool swap = bigEndian != (std::endian::native == std::endian::big);
    LUCENT_ASSIGN_OR_RETURN(Volume volume,
                            withPath(convertPhysical(geometry, type, swap, components,
                                                     conversion.scaling, maxBytes, source),
                                     path));
    if (components > 1) {
        volume.info().notes.push_back("kept the first of " + std::to_string(components) +
                                      " components per voxel");
    }
    return volume;
}

Result<Volume> buildVolume(const VolumeGeometry& geometry,
                           ElementType type,
                           std::size_t components,
                           bool bigEndian,
                           std::uint64_t maxBytes,
                           std::uint64_t heldBytes,
                           const fs::path& path,
                           const std::function<Result<void>(std::span<std::byte>)>& fill) {
    LUCENT_TRY(withPath(geometry.validate(), path));
    LUCENT_ASSIGN_OR_RETURN(const std::uint64_t bytes,
                            sampleBytes(geometry.dims, components, type, maxBytes, path));
    const auto native = nativeVoxelType(type);
    // The peak: what the caller holds, the voxels, and the samples when they are converted.
    const std::uint64_t voxelBytes = static_cast<std::uint64_t>(geometry.voxelCount()) *
                                     bytesPerVoxel(native ? *native : worstCaseVoxelType(type));
    const std::uint64_t temporary = native && components == 1 ? 0 : bytes;
    const std::uint64_t peak = heldBytes + voxelBytes + temporary;
    if (peak < heldBytes || peak > maxBytes) {
        return makeError(ErrorCode::TooLarge,
                         "reading it needs " + std::to_string(peak >> 20) + " MiB at its peak (" +
                             std::to_string(heldBytes >> 20) + " MiB of file data, " +
                             std::to_string(temporary >> 20) + " MiB of samples to convert, " +
                             std::to_string(voxelBytes >> 20) + " MiB of voxels), more than the " +
                             std::to_string(maxBytes >> 20) +
                             " MiB memory limit (raise it with --max-memory)",
                         path);
    }
    if (native && components == 1) {
        LUCENT_ASSIGN_OR_RETURN(
            Volume volume, withPath(Volume::createForOverwrite(geometry, *native, maxBytes), path));
        LUCENT_CHECK(volume.bytes().size() == bytes);
        LUCENT_TRY(fill(volume.bytes()));
        if (bigEndian != (std::endian::native == std::endian::big)) {
            swapBytesInPlace(volume.bytes(), elementSize(type));
        }
        return volume;
    }
    std::vector<std::byte> samples(static_cast<std::size_t>(bytes));
    LUCENT_TRY(fill(samples));
    return volumeFromSamples(geometry, type, bigEndian, samples, components, maxBytes, path);
}

}  // namespace lucent::io::detail
