// The renderer: a frame's validation and preparation (transforms, skipping grid, the cached
// appearance tables), the tile loop over the pixels (ray_caster.h traces each), and encoding.
#include <lucent/render/memory.h>
#include <lucent/render/renderer.h>
#include <lucent/transfer/lookup_table.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <mutex>
#include <string_view>

#include "render/appearance_tables.h"
#include "render/block_pass.h"
#include "render/bricked_voxels.h"
#include "render/kernels.h"
#include "render/overlay_layer.h"
#include "render/segment_field.h"
#include "render/smoothed_volume.h"
#include "transfer/srgb_encoder.h"

namespace lucent::render {

// The brick edges of the empty-space-skipping grid (voxels): 8 along the axes of the finest
// spacing, fewer (powers of two, at least 2) along coarser ones, so that bricks are about as
// long in mm on every axis. Anisotropic CT (0.45 x 0.45 x 1 mm) then gets 8 x 8 x 4 bricks
// of 3.6 x 3.6 x 4 mm, which hold fewer invisible samples than 8 mm tall ones.
static Vec3i renderBrickSize(const Volume& volume) {
    const Vec3d s = volume.spacingMm();
    const double finest = std::min({s.x, s.y, s.z});
    auto edge = [&](double spacing) {
        const double ideal = 8.0 * finest / spacing;
        return ideal >= 5.66 ? 8 : ideal >= 2.83 ? 4 : 2;  // the nearest power of two in log scale
    };
    return {edge(s.x), edge(s.y), edge(s.z)};
}

const char* toString(RenderMode mode) {
    switch (mode) {
        case RenderMode::Composite:
            return "composite";
        case RenderMode::Mip:
            return "mip";
        case RenderMode::MinIp:
            return "minip";
        case RenderMode::Average:
            return "average";
        case RenderMode::Isosurface:
            return "isosurface";
    }
    return "composite";
}

std::optional<RenderMode> renderModeFromString(std::string_view name) {
    for (auto m : kRenderModes) {
        if (name == toString(m))
            return m;
    }
    return std::nullopt;
}

double effectiveSampleDistanceMm(const Scene& scene, const RenderParams& params) {
    double step = scene.quality.sampleDistanceMm;
    if (!(step > 0) && scene.volume) {
        const Vec3d s = scene.volume->spacingMm();
        step = 0.5 * std::min({s.x, s.y, s.z});
    }
    if (!(step > 0))
        step = 0.5;
    step *= params.stepScale > 0 ? params.stepScale : 1.0;
    if (params.reference)
        step /= 8.0;
    return step;
}

namespace {

Result<void> validate(const Scene& scene, const RenderParams& params) {
    auto bad = [](const std::string& m) { return makeError(ErrorCode::InvalidArgument, m); };
    if (!scene.volume)
        return bad("the scene has no volume");
    if (params.width < 1 || params.height < 1 || params.width > 16384 || params.height > 16384) {
        return bad("image size " + std::to_string(params.width) + "x" +
                   std::to_string(params.height) + " must be 1..16384 on each side");
    }
    if (params.downscale < 1 || params.downscale > 64)
        return bad("downscale must be 1..64");
    if (!(params.stepScale > 0) || !std::isfinite(params.stepScale))
        return bad("step scale must be positive");
    if (params.tileSize < 1)
        return bad("tile size must be positive");
    if (scene.quality.sampleDistanceMm < 0 || !std::isfinite(scene.quality.sampleDistanceMm)) {
        return bad("sample distance must be positive (or 0 for the default)");
    }
    // A step far below the volume's size is hours of work per image (1e-9 mm: 30 hours).
    const double diagonalMm = length(scene.volume->geometry().worldBounds().extent());
    const double samples = diagonalMm / effectiveSampleDistanceMm(scene, params);
    if (!(samples <= double(kMaxSamplesPerRay))) {
        char msg[240];
        std::snprintf(
            msg, sizeof msg,
            "a sample distance of %g mm takes %.3g samples per ray across the volume's %.4g mm "
            "diagonal; the limit is %lld (use a larger sample distance)",
            effectiveSampleDistanceMm(scene, params), samples, diagonalMm,
            (long long)kMaxSamplesPerRay);
        return bad(msg);
    }
    const double sigma = scene.appearance.gradientSmoothingMm;
    if (!(sigma >= 0 && sigma <= transfer::kMaxGradientSmoothingMm)) {
        return bad("gradient smoothing must be from 0 to " +
                   std::to_string(int(transfer::kMaxGradientSmoothingMm)) + " mm");
    }
    const double t = scene.quality.earlyTerminationOpacity;
    if (!(t > 0 && t <= 1))
        return bad("early termination opacity must be in (0, 1]");
    if (scene.clipPlanes.size() > 6)
        return bad("at most six clipping planes, got " + std::to_string(scene.clipPlanes.size()));
    for (const auto& p : scene.clipPlanes) {
        if (!(length(p.normal) > 0))
            return bad("a clipping plane has a zero normal");
    }
    if (scene.crop) {
        const Vec3i d = scene.volume->dims();
        for (int a = 0; a < 3; ++a) {
            if (scene.crop->lower[a] > scene.crop->upper[a] || scene.crop->upper[a] < 0 ||
                scene.crop->lower[a] >= d[a]) {
                return bad("crop box is empty or outside the volume's " + std::to_string(d.x) +
                           "x" + std::to_string(d.y) + "x" + std::to_string(d.z) + " voxels");
            }
        }
    }
    if (scene.mode == RenderMode::Isosurface && scene.isosurfaces.empty() &&
        scene.appearance.isosurfaces.empty()) {
        return bad("isosurface mode needs at least one iso value");
    }
    const std::size_t isoCount =
        scene.isosurfaces.empty() ? scene.appearance.isosurfaces.size() : scene.isosurfaces.size();
    if (isoCount > std::size_t(kMaxIsoSurfaces)) {
        return bad(std::to_string(isoCount) + " iso values; the limit is " +
                   std::to_string(kMaxIsoSurfaces));
    }
    if (!scene.segments.empty()) {
        if (scene.mode != RenderMode::Composite && scene.mode != RenderMode::Isosurface)
            return bad("segments render in the composite and isosurface modes only");
        if (scene.segments.size() > std::size_t(kMaxSegmentLayers)) {
            return bad(std::to_string(scene.segments.size()) + " segment layers; the limit is " +
                       std::to_string(kMaxSegmentLayers));
        }
        for (const auto& layer : scene.segments) {
            if (!layer)
                return bad("a segment layer is missing");
            LUCENT_TRY(validateSegmentLayer(*layer));
        }
    }
    if (scene.overlay) {
        if (!scene.overlay->volume)
            return bad("the overlay has no volume");
        if (scene.mode != RenderMode::Composite) {
            return bad(std::string("an overlay is fused in composite mode only, not ") +
                       toString(scene.mode));
        }
        if (auto ok = overlay::validate(scene.overlay->style); !ok)
            return bad(ok.error().message);
    }
    if (scene.appearance.relativeToRange) {
        return bad(
            "the appearance is in fractions of the value range: call resolvedFor(volume range) "
            "first");
    }
    return {};
}

inline std::uint8_t toByte(double c) {
    return static_cast<std::uint8_t>(std::lround(std::clamp(c, 0.0, 1.0) * 255.0));
}

// Deterministic per-pixel ray offset in [0, 1) (a 32-bit integer hash, murmur3 finaliser).
inline double jitterOffset(std::int64_t x, std::int64_t y, std::uint32_t frame) {
    std::uint32_t h = static_cast<std::uint32_t>(x) * 0x9E3779B1u ^
                      static_cast<std::uint32_t>(y) * 0x85EBCA77u ^ (frame + 1u) * 0xC2B2AE3Du;
    h ^= h >> 16;
    h *= 0x85EBCA6Bu;
    h ^= h >> 13;
    h *= 0xC2B2AE35u;
    h ^= h >> 16;
    return double(h >> 8) * (1.0 / 16777216.0);
}

// Encodes a buffer pixel as the output image's bytes (sRGB, straight alpha) and the value
// image's entry (projected value, or opacity).
class PixelEncoder {
public:
    PixelEncoder(const Prepared& prep, const Scene& scene)
        : transparent_(scene.transparentBackground),
          projection_(prep.mode == RenderMode::Mip || prep.mode == RenderMode::MinIp ||
                      prep.mode == RenderMode::Average),
          winLo_(prep.window.lower),
          winSpan_(prep.window.upper - prep.window.lower) {
        for (int c = 0; c < 3; ++c) {
            bg_[c] = transfer::srgbToLinear(scene.background[c]);
            bgByte_[c] = toByte(scene.background[c]);
        }
    }

    void operator()(const PixelOut& p, std::uint8_t* px, float* value) const {
        std::uint8_t r = 0, g = 0, b = 0, a = 0;
        if (!p.hit && !transparent_) {
            r = bgByte_[0];
            g = bgByte_[1];
            b = bgByte_[2];
            a = 255;
        } else if (p.hit && projection_) {
            // The grey window maps values to display intensity directly (as window/level).
            r = g = b = toByte(std::clamp((p.value - winLo_) / winSpan_, 0.0, 1.0));
            a = 255;
            *value = float(p.value);
        } else {
            if (p.hit)
                *value = float(p.a);
            if (transparent_) {
                a = toByte(p.a);
                if (p.a > 0) {
                    r = srgb_(p.r / p.a);
                    g = srgb_(p.g / p.a);
                    b = srgb_(p.b / p.a);
                }
            } else {
                r = srgb_(p.r + (1 - p.a) * bg_[0]);
                g = srgb_(p.g + (1 - p.a) * bg_[1]);
                b = srgb_(p.b + (1 - p.a) * bg_[2]);
                a = 255;
            }
        }
        px[0] = r;
        px[1] = g;
        px[2] = b;
        px[3] = a;
    }

private:
    const transfer::SrgbByteEncoder& srgb_ = transfer::SrgbByteEncoder::instance();  // inline
    bool transparent_, projection_;
    double winLo_, winSpan_;
    std::array<double, 3> bg_{};
    std::array<std::uint8_t, 3> bgByte_{};
};

// The traced pixels, encoded as they are done: at the output size, or at the coarse pass's
// size (downscale) for upscaling afterwards. NaN values mark pixels without a hit.
struct Frame {
    int width = 0, height = 0;
    std::uint8_t* rgba = nullptr;
    float* values = nullptr;
};

// The pixels whose rays may meet the volume's (cropped) box: the bounding rectangle of its
// projected corners, a pixel wider on every side against rounding. A box is convex, so rays of
// pixels outside the rectangle miss it; with the camera inside or beside the box (a corner
// behind it) every pixel is traced.
struct ImageRect {
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // [x0, x1) x [y0, y1)
    bool contains(int x, int y) const { return x >= x0 && x < x1 && y >= y0 && y < y1; }
};

ImageRect boxOnScreen(const Prepared& prep,
                      const Scene& scene,
                      const RayGenerator& rays,
                      const Frame& frame) {
    const ImageRect all{0, 0, frame.width, frame.height};
    const Affine3 worldFromIndex = scene.volume->worldFromIndex();
    double uMin = std::numeric_limits<double>::infinity(), uMax = -uMin, vMin = uMin, vMax = -uMin;
    for (int corner = 0; corner < 8; ++corner) {
        const Vec3d pI{(corner & 1) ? prep.boxUpper.x : prep.boxLower.x,
                       (corner & 2) ? prep.boxUpper.y : prep.boxLower.y,
                       (corner & 4) ? prep.boxUpper.z : prep.boxLower.z};
        double u = 0, v = 0;
        if (!rays.project(worldFromIndex.apply(pI), u, v) || !std::isfinite(u) || !std::isfinite(v))
            return all;
        uMin = std::min(uMin, u);
        uMax = std::max(uMax, u);
        vMin = std::min(vMin, v);
        vMax = std::max(vMax, v);
    }
    // Pixel x's centre is at u = 2 (x + 0.5) / width - 1; v runs downwards.
    auto column = [&](double u) { return (u + 1.0) * 0.5 * frame.width - 0.5; };
    auto row = [&](double v) { return (1.0 - v) * 0.5 * frame.height - 0.5; };
    auto clampTo = [](double x, int hi) { return int(std::clamp(x, 0.0, double(hi))); };
    return {clampTo(std::floor(column(uMin)) - 1, frame.width),
            clampTo(std::floor(row(vMax)) - 1, frame.height),
            clampTo(std::ceil(column(uMax)) + 2, frame.width),
            clampTo(std::ceil(row(vMin)) + 2, frame.height)};
}

void renderTiles(const Prepared& prep,
                 const Scene& scene,
                 const RenderParams& params,
                 const PixelTracer& caster,
                 const Frame& frame,
                 std::vector<std::int64_t>& tileSamples,
                 const ProgressFn& progress,
                 std::atomic<bool>& cancelled) {
    const PixelEncoder encode(prep, scene);
    const int ts = params.tileSize;
    const int tilesX = (frame.width + ts - 1) / ts, tilesY = (frame.height + ts - 1) / ts;
    const std::int64_t nTiles = std::int64_t(tilesX) * tilesY;
    tileSamples.assign(static_cast<std::size_t>(nTiles), 0);
    const double aspect = double(params.width) / double(params.height);
    const RayGenerator rays(scene.camera, aspect);
    const ImageRect onScreen = boxOnScreen(prep, scene, rays, frame);
    const bool jitter = scene.quality.jitter && !params.reference;
    std::mutex progressMutex;
    std::int64_t tilesDone = 0;
    parallelFor(
        nTiles,
        [&](std::int64_t tile) {
            if (cancelled.load(std::memory_order_relaxed))
                return;
            const int tx = int(tile % tilesX), ty = int(tile / tilesX);
            std::int64_t samples = 0;
            for (int y = ty * ts; y < std::min(frame.height, (ty + 1) * ts); ++y) {
                // MIP / MinIP: each pixel starts from its left neighbour's value as a guess.
                float hint = std::numeric_limits<float>::quiet_NaN();
                for (int x = tx * ts; x < std::min(frame.width, (tx + 1) * ts); ++x) {
                    const std::size_t o =
                        std::size_t(y) * std::size_t(frame.width) + std::size_t(x);
                    // An out-of-core block continues the pixel's state (block_pass.h).
                    PixelOut* state = prep.block ? &(*prep.block->state)[o] : nullptr;
                    if (!onScreen.contains(x, y)) {
                        encode(state ? *state : PixelOut{}, frame.rgba + 4 * o, frame.values + o);
                        continue;
                    }
                    const double u = 2.0 * (x + 0.5) / frame.width - 1.0;
                    const double v = 1.0 - 2.0 * (y + 0.5) / frame.height;
                    const Ray ray = rays.generate(u, v);
                    const double offset = jitter ? jitterOffset(x, y, params.frameIndex) : 0.5;
                    if (state) {
                        *state = caster.trace(ray, offset, samples, &hint, state);
                        encode(*state, frame.rgba + 4 * o, frame.values + o);
                        continue;
                    }
                    encode(caster.trace(ray, offset, samples, &hint), frame.rgba + 4 * o,
                           frame.values + o);
                }
            }
            tileSamples[static_cast<std::size_t>(tile)] = samples;
            if (progress) {
                std::lock_guard<std::mutex> lock(progressMutex);
                ++tilesDone;
                if (!progress(double(tilesDone) / double(nTiles)))
                    cancelled = true;
            }
        },
        params.threads);
}

// A coarse pass's pixels copied up to the output size.
void upscale(const RenderParams& params,
             int width,
             int height,
             const std::vector<std::uint8_t>& rgba,
             const std::vector<float>& values,
             RenderResult& out) {
    const int d = params.downscale;
    parallelFor(
        params.height,
        [&](std::int64_t yRow) {
            const int y = int(yRow);
            const std::size_t by = std::size_t(std::min(height - 1, y / d));
            for (int x = 0; x < params.width; ++x) {
                const std::size_t b =
                    by * std::size_t(width) + std::size_t(std::min(width - 1, x / d));
                const std::size_t o = std::size_t(y) * std::size_t(params.width) + std::size_t(x);
                std::copy_n(&rgba[4 * b], 4, &out.image.rgba[4 * o]);
                out.values[o] = values[b];
            }
        },
        params.threads);
}

// LUCENT_SIMD=0 in the environment turns the SIMD kernels off (RenderParams::simd = false),
// to compare the portable kernels with the SIMD ones on one machine.
RenderParams withKernelOverride(RenderParams params) {
    static const bool off = [] {
        const char* e = std::getenv("LUCENT_SIMD");
        return e && std::string_view(e) == "0";
    }();
    if (off)
        params.simd = false;
    return params;
}

// The layers' fields: a cached one for each layer it was built for (same label volume, shown
// labels and smoothing), a new one otherwise; the cache (may be null) then holds these.
Result<std::vector<std::shared_ptr<const SegmentField>>> segmentFields(
    const std::vector<std::shared_ptr<const SegmentLayer>>& layers,
    int threads,
    std::vector<std::shared_ptr<const SegmentField>>* cache) {
    std::vector<std::shared_ptr<const SegmentField>> fields;
    for (const auto& layer : layers) {
        std::shared_ptr<const SegmentField> field;
        if (cache) {
            const auto built = std::find_if(cache->begin(), cache->end(),
                                            [&](const auto& f) { return f->builtFor(*layer); });
            if (built != cache->end())
                field = *built;
        }
        if (!field) {
            LUCENT_ASSIGN_OR_RETURN(field, SegmentField::build(*layer, threads));
        }
        fields.push_back(std::move(field));
    }
    if (cache)
        *cache = fields;
    return fields;
}

// cache (may be null): the tables of an earlier frame of the same volume, used when built from
// the same inputs and replaced otherwise.
Result<RenderResult> renderWithGrid(const Scene& scene,
                                    const RenderParams& params,
                                    const ProgressFn& progress,
                                    const MinMaxGrid* grid,
                                    const BrickedVoxels* bricks,
                                    std::shared_ptr<const AppearanceTables>* cache,
                                    std::vector<std::shared_ptr<const SegmentField>>* segmentCache,
                                    std::shared_ptr<const OverlayPrepared>* overlayCache,
                                    std::shared_ptr<const SmoothedVolume>* smoothCache,
                                    const BlockPass* block = nullptr) {
    LUCENT_TRY(validate(scene, params));
    const auto start = std::chrono::steady_clock::now();
    const Volume& volume = *scene.volume;

    Prepared prep;
    prep.appearance = &scene.appearance;
    prep.mode = scene.mode;
    prep.dims = volume.dims();
    prep.indexFromWorld = volume.indexFromWorld();
    prep.gradientWorldFromIndex = volume.worldFromIndex().linear.inverse().transposed();
    prep.stepMm = effectiveSampleDistanceMm(scene, params);
    prep.parallel = scene.camera.parallel;
    prep.interpolation = scene.quality.interpolation;
    prep.termination = scene.quality.earlyTerminationOpacity;
    prep.reference = params.reference;
    prep.bisectIterations = params.reference ? 24 : 8;
    prep.boxLower = {-0.5, -0.5, -0.5};
    prep.boxUpper = toDouble(prep.dims) - Vec3d{0.5, 0.5, 0.5};
    if (scene.crop) {
        for (int a = 0; a < 3; ++a) {
            prep.boxLower[a] = std::max(prep.boxLower[a], double(scene.crop->lower[a]) - 0.5);
            prep.boxUpper[a] = std::min(prep.boxUpper[a], double(scene.crop->upper[a]) + 0.5);
        }
    }
    for (const auto& p : scene.clipPlanes) prep.planes.push_back({p.pointMm, normalize(p.normal)});
    prep.slicePlanes = scene.planes;
    prep.block = block;

    const auto& app = scene.appearance;
    prep.shading = app.shading.enabled;
    prep.ambient = app.shading.ambient;
    prep.diffuse = app.shading.diffuse;
    prep.specular = app.shading.specular;
    prep.specularPower = app.shading.specularPower;
    prep.gradientOpacity = !app.gradientOpacity.empty();
    prep.opacityExponent = prep.stepMm / app.referenceStepMm;
    // The smoothed copy for the gradient, where a gradient is taken: the cached one while the
    // volume and sigma stay the same.
    std::shared_ptr<const SmoothedVolume> smoothed;
    const bool gradientMode =
        prep.mode == RenderMode::Composite || prep.mode == RenderMode::Isosurface;
    if (app.gradientSmoothingMm > 0 && gradientMode && (prep.shading || prep.gradientOpacity)) {
        if (smoothCache && *smoothCache &&
            (*smoothCache)->builtFor(volume, app.gradientSmoothingMm)) {
            smoothed = *smoothCache;
        } else {
            LUCENT_ASSIGN_OR_RETURN(
                smoothed, SmoothedVolume::build(volume, app.gradientSmoothingMm, params.threads));
            if (smoothCache)
                *smoothCache = smoothed;
        }
        prep.smoothed = smoothed->data();
    }
    prep.window = app.projectionWindow();
    if (app.depthCueMm > 0 && !prep.parallel && prep.mode == RenderMode::Composite) {
        prep.depthCueMm = app.depthCueMm;
        // The eye's index position clamped to the volume's box (not the crop's, so cropping
        // leaves what remains as bright as it was): a point of the box's front, the eye itself
        // when inside, so an outside view starts undimmed where the volume begins.
        // (An out-of-core block: the whole volume's box.)
        const Affine3 indexFromWorld = block ? block->indexFromWorld : prep.indexFromWorld;
        const Vec3i dims = block ? block->dims : prep.dims;
        const Vec3d eyeI = indexFromWorld.apply(scene.camera.position);
        Vec3d nearI;
        for (int a = 0; a < 3; ++a) nearI[a] = std::clamp(eyeI[a], -0.5, double(dims[a]) - 0.5);
        const Affine3 worldFromIndex = block ? block->worldFromIndex : volume.worldFromIndex();
        prep.depthCueNearMm = length(worldFromIndex.apply(nearI) - scene.camera.position);
    }
    prep.isos = scene.isosurfaces.empty() ? app.isosurfaces : scene.isosurfaces;
    std::sort(prep.isos.begin(), prep.isos.end(),
              [](const auto& a, const auto& b) { return a.value < b.value; });
    for (const auto& iso : prep.isos) {
        prep.isoLinear.push_back({transfer::srgbToLinear(iso.rgb[0]),
                                  transfer::srgbToLinear(iso.rgb[1]),
                                  transfer::srgbToLinear(iso.rgb[2])});
    }

    // Empty-space skipping: the brick grid and this frame's mask.
    MinMaxGrid localGrid;
    const bool skipping = scene.quality.emptySpaceSkipping && prep.mode != RenderMode::Average;
    if (skipping && !grid) {
        localGrid = MinMaxGrid::build(volume, renderBrickSize(volume), params.threads);
        grid = &localGrid;
    }
    const AppearanceTables::Inputs inputs{
        skipping ? grid : nullptr, app,        prep.mode, prep.isos, prep.stepMm,
        params.reference,          params.simd};
    std::shared_ptr<const AppearanceTables> local;
    const auto* tables = cache && *cache && (*cache)->inputs == inputs ? cache->get() : nullptr;
    if (!tables) {
        local = buildTables(prep, volume, inputs);
        tables = local.get();
        if (cache)
            *cache = local;
    }
    prep.tables = tables;
    // Shading fades in with the gradient magnitude: full at 2% of the value range per voxel
    // (smallest spacing), so noise in homogeneous regions does not speckle the image.
    const Vec3d sp = volume.spacingMm();
    prep.fullShadingGradient =
        0.02 * (block ? block->valueSpan : tables->valueSpan) / std::min({sp.x, sp.y, sp.z});
    prep.simd = params.simd;
    if (bricks && bricks->source() == volume.bytes().data() && bricks->dims() == prep.dims)
        prep.bricks = bricks;
    if (skipping) {
        prep.grid = grid;
        // The guess is the left neighbour's extreme less this margin. A failed guess costs a
        // second walk but no samples (the full search skips what the guess pass sampled), so
        // a small margin pays: 0.6% of the value range for MIP, 0.1% for MinIP, whose bricks
        // of air all reach near the minimum (measured on the CT, docs/PERFORMANCE.md "Issue 16").
        prep.guessMargin = (prep.mode == RenderMode::MinIp ? 0.001 : 0.006) * tables->valueSpan;
    }

    std::vector<std::shared_ptr<const SegmentField>> fields;
    LUCENT_ASSIGN_OR_RETURN(fields, segmentFields(scene.segments, params.threads, segmentCache));
    SegmentFrames segmentFrames;
    segmentFrames.anatomyOpacity = 1;
    for (std::size_t i = 0; i < fields.size(); ++i) {
        if (fields[i]->empty())
            continue;
        segmentFrames.layers.push_back(SegmentFrame::make(*scene.segments[i], *fields[i]));
        segmentFrames.anatomyOpacity =
            std::min(segmentFrames.anatomyOpacity, scene.segments[i]->anatomyOpacity);
    }
    if (!segmentFrames.layers.empty())
        prep.segments = &segmentFrames;
    // The fused overlay (null when it is nowhere visible: the plain frame).
    const auto overlayPrep = prepareOverlay(scene, prep, prep.grid, params.threads,
                                            cache ? *cache : nullptr, overlayCache);
    prep.overlay = overlayPrep.get();

    RenderResult out;
    out.image.width = params.width;
    out.image.height = params.height;
    out.image.rgba.assign(std::size_t(params.width) * std::size_t(params.height) * 4, 0);
    out.values.assign(std::size_t(params.width) * std::size_t(params.height),
                      std::numeric_limits<float>::quiet_NaN());
    Frame frame;
    frame.width = (params.width + params.downscale - 1) / params.downscale;
    frame.height = (params.height + params.downscale - 1) / params.downscale;
    const bool direct = frame.width == params.width && frame.height == params.height;
    std::vector<std::uint8_t> coarseRgba;
    std::vector<float> coarseValues;
    if (direct) {
        frame.rgba = out.image.rgba.data();
        frame.values = out.values.data();
    } else {
        coarseRgba.assign(std::size_t(frame.width) * std::size_t(frame.height) * 4, 0);
        coarseValues.assign(std::size_t(frame.width) * std::size_t(frame.height),
                            std::numeric_limits<float>::quiet_NaN());
        frame.rgba = coarseRgba.data();
        frame.values = coarseValues.data();
    }
    std::vector<std::int64_t> tileSamples;
    std::atomic<bool> cancelled{false};
    if (params.reference) {
        const ExactClassifier cls{&app, prep.gradientOpacity ? 1.0 : prep.opacityExponent};
        // The reference is always the portable kernels' (double precision, no SIMD).
        renderTiles(prep, scene, params, *makeTracer(prep, volume, cls, false), frame, tileSamples,
                    progress, cancelled);
    } else {
        const LutClassifier cls(tables->lut);
        renderTiles(prep, scene, params, *makeTracer(prep, volume, cls, params.simd), frame,
                    tileSamples, progress, cancelled);
    }
    if (!direct)
        upscale(params, frame.width, frame.height, coarseRgba, coarseValues, out);

    out.cancelled = cancelled.load();
    for (auto s : tileSamples) out.stats.samples += s;
    out.stats.rays = std::int64_t(frame.width) * frame.height;
    out.stats.milliseconds =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    return out;
}

}  // namespace

RenderMemory renderMemory(const Volume& volume,
                          double gradientSmoothingMm,
                          std::uint64_t availableBytes) {
    // Room left for everything else a process holds (tables, images, the viewer's buffers).
    constexpr std::uint64_t kHeadroom = 512ull << 20;
    RenderMemory m;
    const Vec3i d = volume.dims();
    m.volumeBytes = volume.bytes().size();
    const Vec3i b = renderBrickSize(volume);
    auto count = [](std::int64_t n, std::int64_t size) {
        return std::uint64_t((n + size - 1) / size);
    };
    m.gridBytes = count(d.x, b.x) * count(d.y, b.y) * count(d.z, b.z) * 2 * sizeof(float);
    if (gradientSmoothingMm > 0)
        m.smoothedBytes =
            std::uint64_t(d.x) * std::uint64_t(d.y) * std::uint64_t(d.z) * sizeof(float);
    const bool sixteenBit = volume.type() == VoxelType::Int16 || volume.type() == VoxelType::UInt16;
    const std::uint64_t copy = BrickedVoxels::bytes(d);
    if (!sixteenBit) {
        m.noBricksReason = "only 16-bit volumes are bricked";
    } else if (copy == 0) {
        m.noBricksReason =
            d.x < 2 || d.y < 2 || d.z < 2
                ? "fewer than 2 voxels along an axis"
                : "more than 2^32 voxels in bricks, beyond the SIMD kernels' indices";
    } else if (copy + m.gridBytes + m.smoothedBytes + kHeadroom > availableBytes) {
        m.noBricksReason = "not enough memory available for it";
    } else {
        m.bricked = true;
        m.bricksBytes = copy;
    }
    return m;
}

Result<RenderResult> renderImage(const Scene& scene,
                                 const RenderParams& paramsIn,
                                 const ProgressFn& progress) {
    const RenderParams params = withKernelOverride(paramsIn);
    return renderWithGrid(scene, params, progress, nullptr, nullptr, nullptr, nullptr, nullptr,
                          nullptr);
}

Result<RenderResult> renderBlock(const Scene& scene,
                                 const RenderParams& paramsIn,
                                 const BlockPass& block,
                                 const ProgressFn& progress) {
    const RenderParams params = withKernelOverride(paramsIn);
    const std::size_t pixels = std::size_t(params.width) * std::size_t(params.height);
    if (params.downscale != 1 || !block.state || block.state->size() != pixels)
        return makeError(ErrorCode::InvalidArgument,
                         "an out-of-core block needs one state per pixel");
    return renderWithGrid(scene, params, progress, nullptr, nullptr, nullptr, nullptr, nullptr,
                          nullptr, &block);
}

Result<RenderResult> Renderer::render(const Scene& scene,
                                      const RenderParams& paramsIn,
                                      const ProgressFn& progress) {
    const RenderParams params = withKernelOverride(paramsIn);
    // Everything kept belongs to one volume: another volume starts afresh. Holding the volume
    // also keeps its voxels' address from naming another volume meanwhile.
    if (scene.volume != volume_) {
        volume_ = scene.volume;
        grid_.reset();
        bricks_.reset();
        tables_.reset();
        overlay_.reset();
        smoothed_.reset();
    }
    const Volume* v = volume_.get();
    if (v && scene.quality.emptySpaceSkipping && !grid_) {
        grid_ = std::make_shared<MinMaxGrid>(
            MinMaxGrid::build(*v, renderBrickSize(*v), params.threads));
    }
    // The bricked copy for the SIMD kernels: 16-bit volumes, when memory allows it (else they
    // read the volume's own layout, at ~0.6x the rate on 1024^3, docs/PERFORMANCE.md "No size
    // cliff").
    const bool sixteenBit = v && (v->type() == VoxelType::Int16 || v->type() == VoxelType::UInt16);
    if (sixteenBit && !params.reference && params.simd && !bricks_ &&
        renderMemory(*v, scene.appearance.gradientSmoothingMm, availableMemoryBytes()).bricked) {
        bricks_ = BrickedVoxels::build(reinterpret_cast<const std::uint16_t*>(v->bytes().data()),
                                       v->dims(), params.threads);
    }
    return renderWithGrid(scene, params, progress,
                          scene.quality.emptySpaceSkipping ? grid_.get() : nullptr, bricks_.get(),
                          &tables_, &segments_, &overlay_, &smoothed_);
}

}  // namespace lucent::render
