// Private to the NIfTI reader and writer: header field offsets (NIfTI-1 nifti1.h, NIfTI-2
// nifti2.h, both public standards from the NIfTI DFWG), datatype codes and the affine helpers
// both sides share.
#pragma once

#include <lucent/core/result.h>
#include <lucent/volume/volume.h>

#include <array>
#include <cstddef>
#include <cstdint>

namespace lucent::io::nifti {

inline constexpr std::int32_t kNifti1HeaderBytes = 348;
inline constexpr std::int32_t kNifti2HeaderBytes = 540;

// NIfTI-1 byte offsets (nifti1.h, struct nifti_1_header).
namespace n1 {
inline constexpr std::size_t kSizeofHdr = 0;    // int32
inline constexpr std::size_t kDim = 40;         // int16[8]
inline constexpr std::size_t kDatatype = 70;    // int16
inline constexpr std::size_t kBitpix = 72;      // int16
inline constexpr std::size_t kPixdim = 76;      // float32[8]
inline constexpr std::size_t kVoxOffset = 108;  // float32
inline constexpr std::size_t kSclSlope = 112;   // float32
inline constexpr std::size_t kSclInter = 116;   // float32
inline constexpr std::size_t kXyztUnits = 123;  // char
inline constexpr std::size_t kDescrip = 148;    // char[80]
inline constexpr std::size_t kQformCode = 252;  // int16
inline constexpr std::size_t kSformCode = 254;  // int16
inline constexpr std::size_t kQuaternB = 256;   // float32 b, c, d, qoffset x, y, z
inline constexpr std::size_t kSrowX = 280;      // float32[4] x, y, z rows follow
inline constexpr std::size_t kMagic = 344;      // char[4] "n+1\0" or "ni1\0"
}  // namespace n1

// NIfTI-2 byte offsets (nifti2.h, struct nifti_2_header).
namespace n2 {
inline constexpr std::size_t kSizeofHdr = 0;    // int32
inline constexpr std::size_t kMagic = 4;        // char[8] "n+2\0\r\n\032\n"
inline constexpr std::size_t kDatatype = 12;    // int16
inline constexpr std::size_t kBitpix = 14;      // int16
inline constexpr std::size_t kDim = 16;         // int64[8]
inline constexpr std::size_t kPixdim = 104;     // float64[8]
inline constexpr std::size_t kVoxOffset = 168;  // int64
inline constexpr std::size_t kSclSlope = 176;   // float64
inline constexpr std::size_t kSclInter = 184;   // float64
inline constexpr std::size_t kDescrip = 240;    // char[80]
inline constexpr std::size_t kQformCode = 344;  // int32
inline constexpr std::size_t kSformCode = 348;  // int32
inline constexpr std::size_t kQuaternB = 352;   // float64 b, c, d, qoffset x, y, z
inline constexpr std::size_t kSrowX = 400;      // float64[4] x, y, z rows follow
inline constexpr std::size_t kXyztUnits = 500;  // int32
}  // namespace n2

// Datatype codes (nifti1.h NIFTI_TYPE_*).
enum Datatype : int {
    kUInt8 = 2,
    kInt16 = 4,
    kInt32 = 8,
    kFloat32 = 16,
    kComplex64 = 32,
    kFloat64 = 64,
    kRgb24 = 128,
    kInt8 = 256,
    kUInt16 = 512,
    kUInt32 = 768,
    kInt64 = 1024,
    kUInt64 = 1280,
    kFloat128 = 1536,
    kComplex128 = 1792,
    kComplex256 = 2048,
    kRgba32 = 2304,
};

// Rows of the 3x4 matrix mapping (i, j, k, 1) to RAS millimetres (the sform layout).
using RasAffine = std::array<std::array<double, 4>, 3>;

// Lucent geometry (LPS) from a RAS affine: x and y rows negated, spacing = column norms,
// direction = normalised columns (need not be orthogonal). Fails on non-finite entries or a
// zero column; the message has no path.
Result<VolumeGeometry> geometryFromRasAffine(const RasAffine& rasFromIndex, const Vec3i& dims);

// The inverse: the RAS affine of a Lucent geometry.
RasAffine rasAffineFromGeometry(const VolumeGeometry& geometry);

}  // namespace lucent::io::nifti
