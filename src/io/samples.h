// Raw samples of the readers (NRRD, MetaImage, raw, OME-Zarr, NIfTI) into Lucent volumes: element
// types, the size checks before allocating, and the conversion to Lucent storage types.
#pragma once

#include <lucent/core/math.h>
#include <lucent/core/result.h>
#include <lucent/volume/volume.h>

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <functional>
#include <limits>
#include <span>

namespace lucent::io::detail {

enum class ElementType {
    Int8,
    UInt8,
    Int16,
    UInt16,
    Int32,
    UInt32,
    Int64,
    UInt64,
    Float32,
    Float64
};
std::size_t elementSize(ElementType type);
const char* toString(ElementType type);

// One sample of type Src at p, byte-swapped when `swap`.
template <class Src>
Src loadSample(const std::byte* p, bool swap) {
    std::array<std::byte, sizeof(Src)> raw;
    std::memcpy(raw.data(), p, sizeof(Src));
    if (swap)
        std::reverse(raw.begin(), raw.end());
    Src v;
    std::memcpy(&v, raw.data(), sizeof(Src));
    return v;
}

// Calls f(i, value) with each of n samples of `type` as a double, the i-th at
// src + i * stride (stride: the bytes from one voxel's sample to the next).
template <class F>
void forEachSampleValue(
    ElementType type, const std::byte* src, std::size_t n, std::size_t stride, bool swap, F&& f) {
    auto each = [&]<class Src>(Src) {
        for (std::size_t i = 0; i < n; ++i)
            f(i, static_cast<double>(loadSample<Src>(src + i * stride, swap)));
    };
    switch (type) {
        case ElementType::Int8:
            return each(std::int8_t{});
        case ElementType::UInt8:
            return each(std::uint8_t{});
        case ElementType::Int16:
            return each(std::int16_t{});
        case ElementType::UInt16:
            return each(std::uint16_t{});
        case ElementType::Int32:
            return each(std::int32_t{});
        case ElementType::UInt32:
            return each(std::uint32_t{});
        case ElementType::Int64:
            return each(std::int64_t{});
        case ElementType::UInt64:
            return each(std::uint64_t{});
        case ElementType::Float32:
            return each(float{});
        case ElementType::Float64:
            return each(double{});
    }
}

// A double as float without the undefined behaviour of an out-of-range conversion: values
// beyond float's range become infinities.
inline float toFloat(double v) {
    constexpr double kMax = std::numeric_limits<float>::max();
    if (v > kMax)
        return std::numeric_limits<float>::infinity();
    if (v < -kMax)
        return -std::numeric_limits<float>::infinity();
    return static_cast<float>(v);
}

// Bytes of `components` samples per voxel of `type` over dims, refused (TooLarge) beyond
// maxBytes, and also refused when the Lucent volume built from them would exceed maxBytes.
// Nothing is allocated.
Result<std::uint64_t> sampleBytes(const Vec3i& dims,
                                  std::uint64_t components,
                                  ElementType type,
                                  std::uint64_t maxBytes,
                                  const std::filesystem::path& path);

// Linear map from stored sample values to physical ones (NIfTI scl_slope/scl_inter).
struct SampleScaling {
    bool active = false;
    double slope = 1;
    double inter = 0;
};

// How volumeFromSamples picks the Lucent type. Widening: by the sample type (below), with a
// note for each conversion. Physical (NIfTI): the physical values (scaled when `scaling` is
// active) are stored in the sample type when Lucent has it and they fit, else in the
// smallest integer type holding every value exactly (uint8 first for 1-byte samples, then
// int16, uint16), else float32; the chosen type is the format's rule, so no note.
enum class TypeChoice { Widening, Physical };
struct SampleConversion {
    TypeChoice choice = TypeChoice::Widening;
    SampleScaling scaling;  // Physical only
};

// Builds a Volume from raw samples (i fastest; `components` interleaved samples per voxel of
// which the first is kept). Types Lucent stores natively are copied; int8 becomes int16;
// wider integers become the narrowest exact Lucent type their range fits (int16, uint16) or
// float32; float64 becomes float32. A conversion is recorded in info().notes.
// `samples` must hold exactly voxelCount * components * elementSize(type) bytes.
Result<Volume> volumeFromSamples(const VolumeGeometry& geometry,
                                 ElementType type,
                                 bool bigEndian,
                                 std::span<const std::byte> samples,
                                 std::size_t components,
                                 std::uint64_t maxBytes,
                                 const std::filesystem::path& path,
                                 const SampleConversion& conversion = {});

// Hands the samples, in order and in chunks of whole voxels, to a sink; a source may be run
// more than once (TypeChoice::Physical runs it twice: for the range, then for the values).
using SampleSink = std::function<void(std::span<const std::byte>)>;
using SampleSource = std::function<Result<void>(const SampleSink&)>;

// volumeFromSamples for samples read in passes instead of held whole, so that a large file
// is converted through a small buffer (NIfTI). Physical converts chunk by chunk; Widening
// gathers the samples first. Errors of `source` are returned as they are.
Result<Volume> volumeFromSampleSource(const VolumeGeometry& geometry,
                                      ElementType type,
                                      bool bigEndian,
                                      std::size_t components,
                                      std::uint64_t maxBytes,
                                      const std::filesystem::path& path,
                                      const SampleConversion& conversion,
                                      const SampleSource& source);

// Allocates the destination of the samples (not zero-filled), lets `fill` write every one of
// the voxelCount * components * elementSize(type) bytes into it, and returns the Volume. When
// Lucent stores the type natively (one component) `fill` writes straight into the voxel
// buffer; otherwise into a temporary buffer that volumeFromSamples converts. Sizes are
// checked against maxBytes before anything is allocated.
// `heldBytes` are what the caller keeps in memory meanwhile (the file's content): the
// peak - held bytes, the voxel buffer and any temporary sample buffer - must fit maxBytes.
Result<Volume> buildVolume(const VolumeGeometry& geometry,
                           ElementType type,
                           std::size_t components,
                           bool bigEndian,
                           std::uint64_t maxBytes,
                           std::uint64_t heldBytes,
                           const std::filesystem::path& path,
                           const std::function<Result<void>(std::span<std::byte>)>& fill);

}  // namespace lucent::io::detail
