// Raw samples of the text-header formats (NRRD, MetaImage) into Lucent volumes: element
// types, the size checks before allocating, and the conversion to Lucent storage types.
#pragma once

#include <lucent/core/math.h>
#include <lucent/core/result.h>
#include <lucent/volume/volume.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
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

// Bytes of `components` samples per voxel of `type` over dims, refused (TooLarge) beyond
// maxBytes, and also refused when the Lucent volume built from them would exceed maxBytes.
// Nothing is allocated.
Result<std::uint64_t> sampleBytes(const Vec3i& dims,
                                  std::uint64_t components,
                                  ElementType type,
                                  std::uint64_t maxBytes,
                                  const std::filesystem::path& path);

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
                                 const std::filesystem::path& path);

// Allocates the destination of the samples, lets `fill` write exactly
// voxelCount * components * elementSize(type) bytes into it, and returns the Volume. When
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
