// What to render (Scene) and how (RenderParams), and what comes out (Image, RenderResult).
// A Scene is data: a volume, its appearance, a camera, a mode and quality settings. It is
// cheap to copy (the volume is shared).
#pragma once

#include <lucent/core/math.h>
#include <lucent/overlay/colormap.h>
#include <lucent/render/camera.h>
#include <lucent/transfer/appearance.h>
#include <lucent/volume/sampling.h>
#include <lucent/volume/volume.h>

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace lucent::render {

enum class RenderMode {
    Composite,   // front-to-back emission-absorption with shading
    Mip,         // maximum intensity projection
    MinIp,       // minimum intensity projection
    Average,     // mean value along the ray (X-ray-like)
    Isosurface,  // shaded surfaces at iso values, composited with their opacities
};
// Every mode, in the order front ends list them (the viewer's mode box, `--mode`'s help).
inline constexpr RenderMode kRenderModes[] = {RenderMode::Composite, RenderMode::Mip,
                                              RenderMode::MinIp, RenderMode::Average,
                                              RenderMode::Isosurface};
const char* toString(RenderMode mode);  // "composite", "mip", "minip", "average", "isosurface"
std::optional<RenderMode> renderModeFromString(std::string_view name);
// "composite, mip, minip, average, isosurface": the names for messages.
std::string renderModeNames(std::string_view separator = ", ");

// Keeps the half-space where dot(p - pointMm, normal) >= 0.
struct ClipPlane {
    Vec3d pointMm;
    Vec3d normal{0, 0, 1};
};

// Voxel index ranges kept, inclusive: voxels lower..upper along i, j, k.
struct CropBox {
    Vec3i lower{0, 0, 0};
    Vec3i upper{0, 0, 0};
};

// The axial, coronal and sagittal planes through a point, drawn as opaque grey planes inside
// the 3D view (`lucent render --planes`): the view clinicians use to relate slices to anatomy.
// Each plane is the part of the world plane x, y or z = pointMm inside the volume box; its
// grey is the trilinear value there mapped through the window (lower black, upper white).
struct OrthogonalPlanes {
    Vec3d pointMm;
    transfer::ValueInterval window{0, 1};
    bool volume = true;  // also render the volume in front of the planes (composite, isosurface)
};

struct SegmentLayer;  // lucent/render/segment_layer.h
// A second scalar volume fused with the first in 3D (PET on CT, a statistical map on an MRI),
// in its own grid: sampled trilinearly in world space at each composite sample of the volume
// (inside the volume's cropped, clipped box), classified by its own style (colour map over
// low..high; transparent below low, for two-sided maps inside -low..low; the opacity rising
// from 0 at low to style.opacity a quarter of the way up the range, per the appearance's
// reference step), and combined with the volume's sample at the same point (opacities
// 1 - (1 - a1)(1 - a2), colours weighted by opacity). Composite mode only.
struct OverlayVolume {
    std::shared_ptr<const Volume> volume;
    overlay::OverlayStyle style;
};

struct Quality {
    double sampleDistanceMm = 0;  // 0: half the smallest voxel spacing
    Interpolation interpolation = Interpolation::Trilinear;
    bool jitter = true;  // per-pixel hashed ray start offset (deterministic)
    double earlyTerminationOpacity = 0.99;
    bool emptySpaceSkipping = true;
};

struct Scene {
    std::shared_ptr<const Volume> volume;
    // In physical units (Appearance::resolvedFor already applied for fraction presets).
    transfer::Appearance appearance;
    Camera camera;
    RenderMode mode = RenderMode::Composite;
    // Surfaces of the isosurface mode; empty means appearance.isosurfaces.
    std::vector<transfer::IsoSurfaceStyle> isosurfaces;
    Quality quality;
    std::optional<CropBox> crop;
    std::vector<ClipPlane> clipPlanes;          // at most six
    std::array<double, 3> background{0, 0, 0};  // sRGB 0..1
    bool transparentBackground = false;
    std::optional<OrthogonalPlanes> planes;
    // Segmentations drawn as smooth shaded surfaces inside the rendering (composite and
    // isosurface modes), shared between frames; at most kMaxSegmentLayers. A ray meets the
    // nearest surface of any layer (a tumour inside a translucent organ of another file shows).
    std::vector<std::shared_ptr<const SegmentLayer>> segments;
    std::optional<OverlayVolume> overlay;
};

struct RenderParams {
    int width = 512;
    int height = 512;
    int threads = 0;  // 0 = all cores
    // Progressive rendering: a coarse pass renders at 1/downscale resolution (upscaled to
    // width x height) and/or with stepScale times the sample distance.
    int downscale = 1;
    double stepScale = 1;
    // Reference quality: double precision, exact transfer functions (no lookup table),
    // 1/8 of the sample distance, no jitter.
    bool reference = false;
    std::uint32_t frameIndex = 0;  // feeds the jitter hash (animations)
    // SIMD kernels (where the voxel type has them); false runs the scalar kernels only, the
    // oracle the SIMD ones are tested against (per sample, and whole images within float
    // rounding: at most 2 levels in composite, 1 in MIP/MinIP).
    bool simd = true;
    int tileSize = 16;
};

// RGBA8, rows top to bottom, straight (not premultiplied) alpha, sRGB-encoded colour.
struct Image {
    int width = 0;
    int height = 0;
    std::vector<std::uint8_t> rgba;
    std::array<std::uint8_t, 4> pixel(int x, int y) const {
        const auto i = 4 * (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
                            static_cast<std::size_t>(x));
        return {rgba[i], rgba[i + 1], rgba[i + 2], rgba[i + 3]};
    }
};

struct RenderStats {
    std::int64_t samples = 0;  // volume samples taken (skipped ones not counted)
    std::int64_t rays = 0;
    double milliseconds = 0;
};

struct RenderResult {
    Image image;
    // One float per pixel (at width x height): the projected value for MIP/MinIP/average, the
    // accumulated opacity for composite and isosurface; NaN where the ray missed the volume.
    std::vector<float> values;
    bool cancelled = false;
    RenderStats stats;
};

}  // namespace lucent::render
