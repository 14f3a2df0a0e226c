// Private to the render module: what a frame prepares once for all its rays (Prepared), and
// what a ray gives back (PixelOut).
#pragma once

#include <lucent/render/scene.h>
#include <lucent/transfer/appearance.h>
#include <lucent/volume/min_max_grid.h>
#include <lucent/volume/sampling.h>

#include <array>
#include <optional>
#include <vector>

namespace lucent::render {

struct AppearanceTables;
class BrickedVoxels;
struct SegmentFrames;
struct OverlayPrepared;
struct BlockPass;

// Everything a ray needs, prepared once per frame.
struct Prepared {
    const transfer::Appearance* appearance = nullptr;
    RenderMode mode = RenderMode::Composite;
    Vec3i dims;
    Affine3 indexFromWorld;
    Mat3 gradientWorldFromIndex;  // A^{-T}, A = linear part of worldFromIndex
    double stepMm = 0.5;
    bool parallel = false;
    Interpolation interpolation = Interpolation::Trilinear;
    double termination = 0.99;
    bool reference = false;
    int bisectIterations = 8;
    Vec3d boxLower, boxUpper;       // index space, crop applied
    std::vector<ClipPlane> planes;  // unit normals
    std::optional<OrthogonalPlanes> slicePlanes;

    bool shading = true;
    double ambient = 0.15, diffuse = 0.75, specular = 0.25, specularPower = 20;
    double fullShadingGradient = 1;  // |grad| (value/mm) at which shading is at full strength
    bool gradientOpacity = false;
    // The Gaussian-smoothed copy the gradient is taken from (Appearance::gradientSmoothingMm),
    // dims voxels; null: the volume's own gradient.
    const float* smoothed = nullptr;
    double opacityExponent = 1;  // step / referenceStep
    transfer::ValueInterval window{0, 1};
    // Depth cueing (Appearance::depthCueMm; composite, perspective only): 0 = off. Distances
    // count from depthCueNearMm along the ray, the eye's distance to the volume's box.
    double depthCueMm = 0;
    double depthCueNearMm = 0;
    std::vector<transfer::IsoSurfaceStyle> isos;  // sorted by value, at most kMaxIsoSurfaces
    std::vector<std::array<double, 3>> isoLinear;

    const AppearanceTables* tables = nullptr;
    bool simd = true;  // the SIMD kernels (16-bit voxels, float renders)

    // The voxels in bricks for the SIMD kernels (null: they read the volume's own layout).
    const BrickedVoxels* bricks = nullptr;

    const MinMaxGrid* grid = nullptr;          // null: no skipping
    const OverlayPrepared* overlay = nullptr;  // the fused overlay (composite), if any
    // MIP / MinIP: how far below (above) the neighbouring pixel's extreme a ray first looks.
    double guessMargin = 0;

    // Segments drawn inside the rendering (composite, isosurface); null: none.
    const SegmentFrames* segments = nullptr;
    // Out-of-core renders (block_pass.h): the block this frame renders; null: the whole volume.
    const BlockPass* block = nullptr;
};

// One buffer pixel: premultiplied linear RGB + alpha (composite, isosurface) or the projected
// value (MIP, MinIP, average).
struct PixelOut {
    double r = 0, g = 0, b = 0, a = 0;
    double value = 0;
    bool hit = false;
};

}  // namespace lucent::render
