// Out-of-core rendering in slabs (out_of_core.h): the plan (axis, slab thickness within the
// budget, near-to-far order) and the loop that reads one slab at a time and renders it as a
// BlockPass (block_pass.h), each pixel continuing from the slabs in front.
#include <lucent/render/out_of_core.h>
#include <lucent/render/renderer.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <string>

#include "render/block_pass.h"
#include "render/prepared.h"

namespace lucent::render {

namespace {

constexpr std::uint64_t kMiB = 1ull << 20;
// Tables, brick grid, images and the like each block builds besides its voxels.
constexpr std::uint64_t kFixedBytes = 16 * kMiB;

std::string mib(std::uint64_t bytes) {
    return std::to_string((bytes + kMiB - 1) / kMiB) + " MiB";
}

// The whole volume's (cropped) box in index space, as the renderer computes it.
void wholeBox(const Scene& scene, const Vec3i& dims, Vec3d& lower, Vec3d& upper) {
    lower = {-0.5, -0.5, -0.5};
    upper = toDouble(dims) - Vec3d{0.5, 0.5, 0.5};
    if (scene.crop) {
        for (int a = 0; a < 3; ++a) {
            lower[a] = std::max(lower[a], double(scene.crop->lower[a]) - 0.5);
            upper[a] = std::min(upper[a], double(scene.crop->upper[a]) + 0.5);
        }
    }
}

bool gradientSmoothed(const Scene& scene) {
    const auto& app = scene.appearance;
    const bool gradientMode =
        scene.mode == RenderMode::Composite || scene.mode == RenderMode::Isosurface;
    return app.gradientSmoothingMm > 0 && gradientMode &&
           (app.shading.enabled || !app.gradientOpacity.empty());
}

}  // namespace

Result<OutOfCorePlan> planOutOfCore(const BlockSource& source,
                                    const Scene& scene,
                                    const RenderParams& params,
                                    std::uint64_t budgetBytes) {
    const auto unsupported = [](const std::string& what) {
        return makeError(ErrorCode::Unsupported,
                         what + " cannot be drawn out of core; render a level that fits in memory");
    };
    if (scene.mode == RenderMode::Average)
        return unsupported("the average mode");
    if (scene.planes)
        return unsupported("orthogonal planes (--planes)");
    if (!scene.segments.empty())
        return unsupported("segments");
    if (scene.overlay)
        return unsupported("an overlay");
    if (params.downscale != 1)
        return makeError(ErrorCode::InvalidArgument, "out-of-core renders have no coarse pass");
    if (!source.read)
        return makeError(ErrorCode::InvalidArgument, "no block source");
    LUCENT_TRY(source.geometry.validate());
    const Vec3i dims = source.geometry.dims;
    const Affine3 indexFromWorld = source.geometry.indexFromWorld();
    Vec3d lower, upper;
    wholeBox(scene, dims, lower, upper);

    OutOfCorePlan plan;
    // The axis: one the eye lies outside of (perspective), or the direction's largest
    // component (parallel); among those the one the view runs along most.
    const Vec3d dirI = indexFromWorld.applyToVector(scene.camera.forward());
    const Vec3d eyeI = indexFromWorld.apply(scene.camera.position);
    int best = -1;
    bool increasing = true;
    for (int a = 0; a < 3; ++a) {
        const bool outside = eyeI[a] < lower[a] || eyeI[a] > upper[a];
        if (!scene.camera.parallel && !outside)
            continue;
        if (best < 0 || std::abs(dirI[a]) * source.geometry.spacingMm[a] >
                            std::abs(dirI[best]) * source.geometry.spacingMm[best]) {
            best = a;
            increasing = scene.camera.parallel ? dirI[a] >= 0 : eyeI[a] < lower[a];
        }
    }
    if (best < 0) {
        return makeError(ErrorCode::InvalidArgument,
                         "the camera is inside the volume; out-of-core renders need it outside "
                         "(dolly out, or render a level that fits in memory)");
    }
    plan.axis = best;
    const int a = best;

    // Overlap: trilinear and gradient neighbours (2), the step back to the sample before a
    // slab's first (isosurfaces, pre-integration), and the smoothing kernel's radius.
    // The step of the whole volume (the scene's volume may be a stand-in of other spacing).
    double stepMm = scene.quality.sampleDistanceMm > 0
                        ? scene.quality.sampleDistanceMm
                        : 0.5 * std::min({source.geometry.spacingMm.x, source.geometry.spacingMm.y,
                                          source.geometry.spacingMm.z});
    stepMm *= params.stepScale > 0 ? params.stepScale : 1.0;
    const double spacing = source.geometry.spacingMm[a];
    int overlap = 3 + int(std::ceil(stepMm / spacing));
    // Each voxel, and its share of the brick grid and skipping masks (a few bytes a brick).
    std::uint64_t perVoxel = bytesPerVoxel(source.type);
    if (gradientSmoothed(scene)) {
        overlap += int(std::ceil(3 * scene.appearance.gradientSmoothingMm / spacing)) + 1;
        perVoxel += sizeof(float);
    }
    plan.overlap = overlap;

    const std::uint64_t pixels = std::uint64_t(params.width) * std::uint64_t(params.height);
    const std::uint64_t fixed =
        kFixedBytes + pixels * (sizeof(PixelOut) + 8) + source.readOverheadBytes;
    // Only the voxels of the (cropped) box are read, with the overlap around them.
    for (int b = 0; b < 3; ++b) {
        const std::int64_t c0 = scene.crop ? std::max<std::int64_t>(0, scene.crop->lower[b]) : 0;
        const std::int64_t c1 =
            scene.crop ? std::min<std::int64_t>(dims[b], scene.crop->upper[b] + 1) : dims[b];
        if (c1 <= c0)
            return makeError(ErrorCode::InvalidArgument, "the crop box is empty");
        plan.ownLower[b] = c0;
        plan.ownUpper[b] = c1;
        plan.readLower[b] = std::max<std::int64_t>(0, c0 - overlap);
        plan.readUpper[b] = std::min<std::int64_t>(dims[b], c1 + overlap);
    }
    std::uint64_t layer = perVoxel;
    for (int b = 0; b < 3; ++b) {
        if (b != a)
            layer *= std::uint64_t(plan.readUpper[b] - plan.readLower[b]);
    }
    layer += layer / 32;
    const std::int64_t extent = plan.ownUpper[a] - plan.ownLower[a];
    const std::int64_t needLayers = 1 + 2 * std::int64_t(overlap);
    if (budgetBytes < fixed || (budgetBytes - fixed) / layer < std::uint64_t(needLayers)) {
        return makeError(ErrorCode::InvalidArgument,
                         "a memory budget of " + std::to_string(budgetBytes / kMiB) +
                             " MiB is less than the smallest slab needs (" +
                             mib(fixed + layer * std::uint64_t(needLayers)) + ": " +
                             std::to_string(needLayers) + " layers of " + mib(layer) +
                             " plus buffers)");
    }
    std::int64_t thickness =
        std::int64_t((budgetBytes - fixed) / layer) - 2 * std::int64_t(overlap);
    thickness = std::min(thickness, extent);
    // Slab faces on chunk boundaries where the thickness allows (fewer chunks read twice).
    const std::int64_t align = std::max<std::int64_t>(1, source.alignment[a]);
    const std::int64_t end = plan.ownUpper[a];
    for (std::int64_t v0 = plan.ownLower[a]; v0 < end;) {
        std::int64_t v1 = std::min(end, v0 + thickness);
        if (v1 < end && v1 - v1 % align > v0)
            v1 -= v1 % align;
        plan.slabs.push_back({v0, v1});
        v0 = v1;
    }
    if (!increasing)
        std::reverse(plan.slabs.begin(), plan.slabs.end());
    std::int64_t most = 0;
    for (const auto& s : plan.slabs) {
        const std::int64_t lo = std::max<std::int64_t>(0, s[0] - overlap);
        const std::int64_t hi = std::min<std::int64_t>(dims[a], s[1] + overlap);
        most = std::max(most, hi - lo);
    }
    plan.blockBytes = layer * std::uint64_t(most);
    plan.peakBytes = plan.blockBytes + fixed;
    return plan;
}

Result<RenderResult> renderOutOfCore(
    const BlockSource& source,
    const Scene& scene,
    const RenderParams& params,
    std::uint64_t budgetBytes,
    const std::function<bool(const OutOfCoreProgress&)>& progress) {
    LUCENT_ASSIGN_OR_RETURN(const OutOfCorePlan plan,
                            planOutOfCore(source, scene, params, budgetBytes));
    const VolumeGeometry& g = source.geometry;
    std::vector<PixelOut> state(std::size_t(params.width) * std::size_t(params.height));
    BlockPass pass;
    pass.indexFromWorld = g.indexFromWorld();
    pass.worldFromIndex = g.worldFromIndex();
    pass.dims = g.dims;
    wholeBox(scene, g.dims, pass.boxLower, pass.boxUpper);
    pass.axis = plan.axis;
    pass.state = &state;
    pass.valueSpan = 1;
    if (source.valueRange && source.valueRange->max > source.valueRange->min)
        pass.valueSpan = source.valueRange->max - source.valueRange->min;
    const int blocks = int(plan.slabs.size());
    RenderResult out;
    double milliseconds = 0;
    std::int64_t samples = 0;
    for (int b = 0; b < blocks; ++b) {
        const auto& slab = plan.slabs[std::size_t(b)];
        if (progress && !progress({b, blocks, false}))
            return makeError(ErrorCode::Cancelled, "cancelled");
        Vec3i lo = plan.readLower, hi = plan.readUpper;
        lo[plan.axis] = std::max<std::int64_t>(0, slab[0] - plan.overlap);
        hi[plan.axis] = std::min<std::int64_t>(g.dims[plan.axis], slab[1] + plan.overlap);
        LUCENT_ASSIGN_OR_RETURN(Volume part,
                                source.read(lo, hi, plan.blockBytes + source.readOverheadBytes));
        if (part.dims() != hi - lo || part.type() != source.type)
            return makeError(ErrorCode::Internal, "a block read gave another size or type");
        if (progress && !progress({b, blocks, true}))
            return makeError(ErrorCode::Cancelled, "cancelled");
        pass.shift = toDouble(lo);
        const double inf = std::numeric_limits<double>::infinity();
        pass.ownedLower = slab[0] == plan.ownLower[plan.axis] ? -inf : double(slab[0]) - 0.5;
        pass.ownedUpper = slab[1] == plan.ownUpper[plan.axis] ? inf : double(slab[1]) - 0.5;
        Scene blockScene = scene;
        blockScene.volume = std::make_shared<const Volume>(std::move(part));
        blockScene.crop.reset();  // the whole volume's crop is in pass.box
        if (!source.valueRange) {
            // Unknown range: the first slab's stands in (noted in docs/formats.md).
            if (b == 0) {
                const ValueRange r = blockScene.volume->range();
                pass.valueSpan = r.max > r.min ? r.max - r.min : 1.0;
            }
        }
        LUCENT_ASSIGN_OR_RETURN(out, renderBlock(blockScene, params, pass));
        milliseconds += out.stats.milliseconds;
        samples += out.stats.samples;
    }
    out.stats.milliseconds = milliseconds;
    out.stats.samples = samples;
    return out;
}

}  // namespace lucent::render
