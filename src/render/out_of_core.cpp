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
#include <vector>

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

namespace {

// Frames drawn from the same slabs in the same order (a turntable's neighbouring views).
bool sameSlabs(const OutOfCorePlan& a, const OutOfCorePlan& b) {
    return a.axis == b.axis && a.overlap == b.overlap && a.readLower == b.readLower &&
           a.readUpper == b.readUpper && a.slabs == b.slabs;
}

// One frame of a batch: its pixels' state through the slabs and its block pass.
struct FrameState {
    std::vector<PixelOut> state;
    BlockPass pass;
    RenderResult out;
    double milliseconds = 0;
    std::int64_t samples = 0;
};

}  // namespace

Result<void> renderOutOfCoreFrames(
    const BlockSource& source,
    const std::vector<Scene>& scenes,
    const std::vector<RenderParams>& params,
    std::uint64_t budgetBytes,
    const std::function<Result<void>(int, RenderResult&&)>& frameDone,
    const std::function<bool(const OutOfCoreProgress&)>& progress) {
    if (scenes.size() != params.size() || scenes.empty())
        return makeError(ErrorCode::InvalidArgument, "one set of params per frame");
    const VolumeGeometry& g = source.geometry;
    const int frames = int(scenes.size());
    for (int f = 0; f < frames;) {
        // The frames held together: as many as a quarter of the budget holds the states of,
        // planned with the room for all but one of them taken off the budget.
        const auto& p0 = params[std::size_t(f)];
        const std::uint64_t stateBytes =
            std::uint64_t(p0.width) * std::uint64_t(p0.height) * (sizeof(PixelOut) + 8);
        int most =
            int(std::clamp<std::uint64_t>(budgetBytes / 4 / std::max<std::uint64_t>(stateBytes, 1),
                                          1, std::uint64_t(frames - f)));
        std::uint64_t planBudget = budgetBytes - std::uint64_t(most - 1) * stateBytes;
        auto planned = planOutOfCore(source, scenes[std::size_t(f)], p0, planBudget);
        if (!planned && most > 1) {
            most = 1;  // the budget holds one frame's slabs only
            planBudget = budgetBytes;
            planned = planOutOfCore(source, scenes[std::size_t(f)], p0, planBudget);
        }
        LUCENT_ASSIGN_OR_RETURN(const OutOfCorePlan plan, std::move(planned));
        int last = f + 1;
        while (last < f + most) {
            const auto& p = params[std::size_t(last)];
            if (p.width != p0.width || p.height != p0.height)
                break;
            auto next = planOutOfCore(source, scenes[std::size_t(last)], p, planBudget);
            if (!next || !sameSlabs(*next, plan))
                break;
            ++last;
        }
        std::vector<FrameState> batch(std::size_t(last - f));
        for (int i = 0; i < last - f; ++i) {
            const Scene& scene = scenes[std::size_t(f + i)];
            FrameState& fs = batch[std::size_t(i)];
            fs.state.resize(std::size_t(p0.width) * std::size_t(p0.height));
            BlockPass& pass = fs.pass;
            pass.indexFromWorld = g.indexFromWorld();
            pass.worldFromIndex = g.worldFromIndex();
            pass.dims = g.dims;
            wholeBox(scene, g.dims, pass.boxLower, pass.boxUpper);
            pass.axis = plan.axis;
            pass.state = &fs.state;
            pass.valueSpan = 1;
            if (source.valueRange && source.valueRange->max > source.valueRange->min)
                pass.valueSpan = source.valueRange->max - source.valueRange->min;
        }
        const int blocks = int(plan.slabs.size());
        for (int b = 0; b < blocks; ++b) {
            const auto& slab = plan.slabs[std::size_t(b)];
            if (progress && !progress({b, blocks, false}))
                return makeError(ErrorCode::Cancelled, "cancelled");
            Vec3i lo = plan.readLower, hi = plan.readUpper;
            lo[plan.axis] = std::max<std::int64_t>(0, slab[0] - plan.overlap);
            hi[plan.axis] = std::min<std::int64_t>(g.dims[plan.axis], slab[1] + plan.overlap);
            LUCENT_ASSIGN_OR_RETURN(
                Volume part, source.read(lo, hi, plan.blockBytes + source.readOverheadBytes));
            if (part.dims() != hi - lo || part.type() != source.type)
                return makeError(ErrorCode::Internal, "a block read gave another size or type");
            if (progress && !progress({b, blocks, true}))
                return makeError(ErrorCode::Cancelled, "cancelled");
            const auto volume = std::make_shared<const Volume>(std::move(part));
            double firstSpan = 0;
            if (!source.valueRange && b == 0) {
                // Unknown range: the first slab's stands in (noted in docs/formats.md).
                const ValueRange r = volume->range();
                firstSpan = r.max > r.min ? r.max - r.min : 1.0;
            }
            const double inf = std::numeric_limits<double>::infinity();
            for (int i = 0; i < last - f; ++i) {
                FrameState& fs = batch[std::size_t(i)];
                BlockPass& pass = fs.pass;
                pass.shift = toDouble(lo);
                pass.ownedLower =
                    slab[0] == plan.ownLower[plan.axis] ? -inf : double(slab[0]) - 0.5;
                pass.ownedUpper = slab[1] == plan.ownUpper[plan.axis] ? inf : double(slab[1]) - 0.5;
                if (firstSpan > 0)
                    pass.valueSpan = firstSpan;
                Scene blockScene = scenes[std::size_t(f + i)];
                blockScene.volume = volume;
                blockScene.crop.reset();  // the whole volume's crop is in pass.box
                LUCENT_ASSIGN_OR_RETURN(fs.out,
                                        renderBlock(blockScene, params[std::size_t(f + i)], pass));
                fs.milliseconds += fs.out.stats.milliseconds;
                fs.samples += fs.out.stats.samples;
            }
        }
        for (int i = 0; i < last - f; ++i) {
            FrameState& fs = batch[std::size_t(i)];
            fs.out.stats.milliseconds = fs.milliseconds;
            fs.out.stats.samples = fs.samples;
            LUCENT_TRY(frameDone(f + i, std::move(fs.out)));
        }
        f = last;
    }
    return {};
}

Result<RenderResult> renderOutOfCore(
    const BlockSource& source,
    const Scene& scene,
    const RenderParams& params,
    std::uint64_t budgetBytes,
    const std::function<bool(const OutOfCoreProgress&)>& progress) {
    RenderResult out;
    LUCENT_TRY(renderOutOfCoreFrames(
        source, {scene}, {params}, budgetBytes,
        [&](int, RenderResult&& r) -> Result<void> {
            out = std::move(r);
            return {};
        },
        progress));
    return out;
}

}  // namespace lucent::render
