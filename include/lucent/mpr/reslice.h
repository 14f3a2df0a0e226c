// Reslicing: sampling a Volume on a Plane (planar MPR), thick slabs (MIP, MinIP, mean) and
// straightened curved planar reformation (CPR).
//
// Interpolation: nearest, trilinear, or cubic = separable Catmull-Rom (interpolating, so it
// reproduces voxel values at voxel centres and linear fields exactly; it can overshoot at edges).
// Points inside the voxel box (index -0.5 .. n-0.5 on every axis) are sampled with the edge
// voxels clamped; points outside get `background` and mask 0.
//
// Output is deterministic: rows are computed independently (lucent::parallelFor), so the bytes
// do not depend on the thread count.
#pragma once

#include <lucent/core/math.h>
#include <lucent/core/parallel.h>
#include <lucent/core/result.h>
#include <lucent/mpr/plane.h>
#include <lucent/volume/volume.h>

#include <cstdint>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

namespace lucent::mpr {

enum class SliceInterpolation { Nearest, Linear, Cubic };
enum class SlabMode { Mip, MinIp, Mean };

const char* toString(SliceInterpolation interpolation);
std::optional<SliceInterpolation> sliceInterpolationFromString(std::string_view name);
const char* toString(SlabMode mode);
std::optional<SlabMode> slabModeFromString(std::string_view name);

// Largest image side and pixel count a reslice will allocate.
inline constexpr int kMaxSliceSide = 16384;
inline constexpr std::int64_t kMaxSlicePixels = std::int64_t(1) << 26;
// Largest number of samples (pixels x samples along the normal) a thick slab may take.
inline constexpr std::int64_t kMaxSlabSamples = std::int64_t(1) << 32;

// Where the image lies in world space: pixel (x, y) has its centre at
// originMm + x * pixelSpacingMm * u + y * pixelSpacingMm * v. For a CPR image u, v, normal
// are the frame of the first row only (the image is not planar).
struct SliceGeometry {
    Vec3d originMm{0, 0, 0};  // centre of pixel (0, 0)
    Vec3d u{1, 0, 0};
    Vec3d v{0, 1, 0};
    Vec3d normal{0, 0, 1};
    double pixelSpacingMm = 1;
    bool planar = true;
};

// A resliced image of physical values (HU for CT), rows top to bottom.
struct SliceImage {
    int width = 0;
    int height = 0;
    std::vector<float> values;       // width * height
    std::vector<std::uint8_t> mask;  // 1 where the pixel has data, 0 where it is outside
    SliceGeometry geometry;
    float background = 0;  // the value of pixels with mask 0

    float at(int x, int y) const {
        return values[std::size_t(y) * std::size_t(width) + std::size_t(x)];
    }
    bool inside(int x, int y) const {
        return mask[std::size_t(y) * std::size_t(width) + std::size_t(x)] != 0;
    }
};

struct ResliceOptions {
    SliceInterpolation interpolation = SliceInterpolation::Linear;
    // Pixel spacing in mm; 0 = the smallest voxel spacing among the two volume axes closest to
    // the plane (the in-plane spacing).
    double pixelSpacingMm = 0;
    // Image size; 0 = cover the plane's intersection with the volume. When given, the image is
    // centred on the plane's origin.
    int width = 0;
    int height = 0;
    // Thick slab: total thickness in mm centred on the plane (0 = a thin slice). Samples along
    // the normal are at most half the smallest voxel spacing apart, at offsets that are whole
    // multiples of the step from the plane, the step dividing the voxel spacing along the
    // normal (so an axis-aligned slab samples every voxel centre it spans). The slab is
    // clipped to the volume, so a slab thicker than the volume covers all of it.
    double slabThicknessMm = 0;
    SlabMode slabMode = SlabMode::Mip;
    // Value of pixels outside the volume; nullopt = the volume's minimum.
    std::optional<double> background;
    int threads = 0;  // 0 = default thread count; 1 = serial (debugging path)
};

// Samples the volume on the plane. Fails with InvalidArgument when the plane misses the
// volume, the options are out of range, or the image would exceed kMaxSliceSide /
// kMaxSlicePixels (or a slab kMaxSlabSamples).
Result<SliceImage> reslice(const Volume& volume,
                           const Plane& plane,
                           const ResliceOptions& options = {});

// Straightened curved planar reformation along a polyline of world points (LPS mm). Row y is
// the point at arc length y * pixelSpacing from the first point (top) along the path; column x
// is offset (x - (width-1)/2) * pixelSpacing along the cross direction. The cross direction
// starts as the component of +x (patient left; +y if the path starts nearly along x)
// perpendicular to the first segment, and is carried along the path by rotation-minimising
// frames (double reflection, Wang et al. 2008), so it does not twist. The image covers
// widthMm across the curve. Fails when there are fewer than two distinct points, a point is
// not finite or lies outside the volume's bounds, or widthMm is not positive.
struct CurvedOptions {
    SliceInterpolation interpolation = SliceInterpolation::Linear;
    double pixelSpacingMm = 0;  // 0 = the smallest voxel spacing
    double widthMm = 0;         // 0 = 60 mm
    std::optional<double> background;
    int threads = 0;
};
Result<SliceImage> curvedReformat(const Volume& volume,
                                  std::span<const Vec3d> pathMm,
                                  const CurvedOptions& options = {});

// The smallest voxel spacing among the two volume axes least aligned with `normal`.
double inPlaneSpacingMm(const VolumeGeometry& geometry, const Vec3d& normal);

}  // namespace lucent::mpr
