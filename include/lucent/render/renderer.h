// The ray caster. One entry point for every front end (CLI, viewer, bench, tests):
//
//   auto scene = render::buildScene(volume, options);     // render_options.h, or fill a Scene
//   auto result = render::renderImage(scene->scene, scene->params, progress);
//   io::writePng(path, result->image.width, result->image.height, 4, result->image.rgba);
//
// Rendering is deterministic: the same Scene and RenderParams give the same bytes for any
// thread count (tiles own disjoint pixels; the jitter is a hash of pixel and frame index).
// Speed comes from empty-space skipping (a min/max brick grid intersected with the
// transfer function's visible value ranges, or the running maximum for MIP), early ray
// termination, and image tiles spread over all cores.
#pragma once

#include <lucent/core/parallel.h>
#include <lucent/core/result.h>
#include <lucent/render/scene.h>
#include <lucent/volume/min_max_grid.h>

#include <memory>
#include <vector>

namespace lucent::render {

class BrickedVoxels;
struct AppearanceTables;
class SegmentField;
struct OverlayPrepared;
class SmoothedVolume;

// Renders one frame. progress(fraction) is called (never concurrently) as tiles finish;
// returning false cancels: the call then returns soon with result.cancelled set and a
// partly rendered image. Fails with InvalidArgument for an invalid scene or params.
Result<RenderResult> renderImage(const Scene& scene,
                                 const RenderParams& params,
                                 const ProgressFn& progress = {});

// The sample distance a render uses: quality.sampleDistanceMm (or half the smallest spacing)
// times params.stepScale, divided by 8 in reference mode.
double effectiveSampleDistanceMm(const Scene& scene, const RenderParams& params);

// The most samples a ray may take across the volume's bounding-box diagonal at that sample
// distance; a render asking for more is refused (InvalidArgument) before any work is done.
inline constexpr std::int64_t kMaxSamplesPerRay = 100000;

// The most iso values a scene may have (Scene::isosurfaces, or the appearance's when that is
// empty); a render with more is refused (InvalidArgument).
inline constexpr int kMaxIsoSurfaces = 64;

// A renderer that keeps the min/max brick grid of the last volume across frames (the
// viewer and turntables render many frames of one volume) and, for 16-bit volumes, a copy of
// the voxels in bricks that the SIMD kernels read faster (1.67x the voxels' memory, built on
// the first frame; images are the same as renderImage's).
class Renderer {
public:
    Result<RenderResult> render(const Scene& scene,
                                const RenderParams& params,
                                const ProgressFn& progress = {});

private:
    std::shared_ptr<const Volume> volume_;  // what the members below were built for
    std::shared_ptr<const MinMaxGrid> grid_;
    // The volume's voxels in bricks for the SIMD kernels (16-bit volumes).
    std::shared_ptr<const BrickedVoxels> bricks_;
    // What the last frame derived from the appearance (lookup table, skipping masks): reused
    // while the appearance, mode and sample distance stay the same.
    std::shared_ptr<const AppearanceTables> tables_;
    // The segment layers' blurred fields (Scene::segments): each rebuilt when its label
    // volume, shown labels or smoothing change.
    std::vector<std::shared_ptr<const SegmentField>> segments_;
    // The fused overlay as the last frame prepared it (Scene::overlay): reused with the tables.
    std::shared_ptr<const OverlayPrepared> overlay_;
    // The Gaussian-smoothed copy the gradient is taken from (Appearance::gradientSmoothingMm):
    // rebuilt when the sigma changes.
    std::shared_ptr<const SmoothedVolume> smoothed_;
};

}  // namespace lucent::render
