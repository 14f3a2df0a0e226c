// The path tracer: camera paths with delta-tracked collisions, next-event estimation towards
// the key lights and the environment, and progressive passes of one sample per pixel.
#include <lucent/cinematic/cinematic.h>
#include <lucent/render/renderer.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>

#include "accumulation.h"
#include "environment.h"
#include "medium.h"
#include "random.h"
#include "scattering.h"
#include "tracking.h"

namespace lucent::cinematic {

namespace {

Rgb toRgb(const std::array<float, 3>& a) {
    return {double(a[0]), double(a[1]), double(a[2])};
}

struct WorldLight {
    Vec3d direction;  // towards the light
    double cosMax;
    Rgb irradiance;
};

// What every path of a frame shares: geometry, lights, lobes.
struct Frame {
    Affine3 indexFromWorld;
    Vec3d boxLower, boxUpper;  // index space, crop applied, half-voxel border included
    std::vector<render::ClipPlane> clipPlanes;
    Vec3d right, up, back;  // the camera's frame
    std::vector<WorldLight> lights;
    const Environment* environment;
    SurfaceLobe lobe;
    double surfaceGradient = 1;
    double anisotropy = 0;
    int bounces = 0;

    Vec3d toCamera(const Vec3d& d) const { return {dot(d, right), dot(d, up), dot(d, back)}; }
    Rgb environmentLe(const Vec3d& d) const {
        return environmentRadiance(*environment, toCamera(d));
    }

    // The part [sa, sb] of the ray (world distance, from sMin on) inside the box and the clip
    // planes, and the ray in index space; false when nothing is left.
    bool clip(
        const Vec3d& o, const Vec3d& d, double sMin, IndexRay& ir, double& sa, double& sb) const {
        ir = {indexFromWorld.apply(o), indexFromWorld.applyToVector(d)};
        sa = sMin;
        sb = std::numeric_limits<double>::infinity();
        for (int a = 0; a < 3; ++a) {
            const double p = ir.origin[a], v = ir.direction[a];
            if (v == 0) {
                if (p < boxLower[a] || p > boxUpper[a])
                    return false;
                continue;
            }
            double t0 = (boxLower[a] - p) / v, t1 = (boxUpper[a] - p) / v;
            if (t0 > t1)
                std::swap(t0, t1);
            sa = std::max(sa, t0);
            sb = std::min(sb, t1);
        }
        for (const auto& plane : clipPlanes) {
            const double side = dot(o - plane.pointMm, plane.normal), rate = dot(d, plane.normal);
            if (rate == 0) {
                if (side < 0)
                    return false;
                continue;
            }
            const double t = -side / rate;
            if (rate > 0)
                sa = std::max(sa, t);
            else
                sb = std::min(sb, t);
        }
        return sa < sb;
    }
};

struct PathSample {
    Rgb radiance{};
    bool hit = false;
    double depth = 0;  // the first collision's distance from the ray's origin (mm)
    Vec3d normal;      // and the unit gradient direction there, facing the ray (or -ray)
};

template <class T>
class PathTracer {
public:
    PathTracer(const Frame& frame, const Medium<T>& medium) : f_(frame), medium_(medium) {}

    PathSample trace(Vec3d origin, Vec3d dir, PathRandom& rng, std::int64_t& collisions) const {
        PathSample out;
        Rgb beta{1, 1, 1};
        for (int depth = 0;; ++depth) {
            IndexRay ir;
            double sa = 0, sb = 0, sHit = 0;
            float value = 0;
            if (!f_.clip(origin, dir, 0, ir, sa, sb) ||
                !deltaTrack(medium_, ir, sa, sb, rng, sHit, value, collisions)) {
                // Escaped: the environment, weighted against its next-event estimate at the
                // vertex before (both sample the same directions: one half each).
                if (depth > 0)
                    out.radiance += beta * f_.environmentLe(dir) * 0.5;
                return out;
            }
            Vertex v{origin + dir * sHit, -dir, {}, toRgb(medium_.albedo(value)), false};
            const Vec3d g = medium_.gradientWorld(ir.at(sHit));
            const double gm = length(g);
            if (depth == 0) {
                out.hit = true;
                out.depth = sHit;
                out.normal = gm > 0 ? g * (dot(g, v.wo) < 0 ? -1 / gm : 1 / gm) : v.wo;
            }
            if (rng.uniform() < 1 - std::exp(-gm / f_.surfaceGradient)) {
                v.surface = true;
                v.normal = g * (-1 / gm);
                if (dot(v.normal, v.wo) < 0)
                    v.normal = -v.normal;
            }
            const bool last = depth >= f_.bounces;
            out.radiance += beta * nextEvent(v, last, rng, collisions);
            if (last)
                return out;
            Rgb weight;
            dir = sampleDirection(v, rng, weight);
            beta = beta * weight;
            origin = v.position;
            // Russian roulette once the path has bounced twice: unbiased, bounded work.
            if (depth >= 1) {
                const double keep = std::min(1.0, std::max({beta[0], beta[1], beta[2]}));
                if (!(rng.uniform() < keep))
                    return out;
                beta = beta * (1 / keep);
            }
        }
    }

private:
    struct Vertex {
        Vec3d position, wo, normal;
        Rgb albedo;
        bool surface;
    };

    // The scattering function times the cosine for a surface vertex, the phase function for
    // a volume one (per steradian), with the albedo.
    Rgb scattering(const Vertex& v, const Vec3d& wi) const {
        if (!v.surface)
            return v.albedo * henyeyGreenstein(dot(v.wo, wi), f_.anisotropy);
        double fd = 0, fs = 0;
        f_.lobe.evaluate(v.normal, v.wo, wi, fd, fs);
        const double c = dot(v.normal, wi);
        Rgb out = v.albedo * (fd * c);
        out += Rgb{fs * c, fs * c, fs * c};
        return out;
    }

    // A direction from the vertex's own distribution and the weight scattering / pdf.
    Vec3d sampleDirection(const Vertex& v, PathRandom& rng, Rgb& weight) const {
        if (!v.surface) {
            weight = v.albedo;
            return sampleHenyeyGreenstein(v.wo, f_.anisotropy, rng);
        }
        const Vec3d wi = cosineHemisphere(v.normal, rng);
        const double c = dot(v.normal, wi);
        const Rgb s = scattering(v, wi);
        weight = c > 1e-9 ? s * (kPi / c) : Rgb{};
        return wi;
    }

    double transmittance(const Vec3d& x,
                         const Vec3d& wi,
                         PathRandom& rng,
                         std::int64_t& collisions) const {
        IndexRay ir;
        double sa = 0, sb = 0;
        if (!f_.clip(x, wi, 0, ir, sa, sb))
            return 1;
        return ratioTrack(medium_, ir, sa, sb, rng, collisions);
    }

    // Light arriving at the vertex directly: each key light (sampled over its disc) and the
    // environment (sampled as the path's next direction would be; the last vertex has no next
    // direction, so its estimate takes the whole weight).
    Rgb nextEvent(const Vertex& v, bool last, PathRandom& rng, std::int64_t& collisions) const {
        Rgb out{};
        for (const auto& light : f_.lights) {
            const Vec3d wi = uniformCone(light.direction, light.cosMax, rng);
            const Rgb s = scattering(v, wi);
            if (s[0] + s[1] + s[2] > 0)
                out += s * light.irradiance * transmittance(v.position, wi, rng, collisions);
        }
        Rgb weight;
        const Vec3d wi = sampleDirection(v, rng, weight);
        if (weight[0] + weight[1] + weight[2] > 0) {
            out += weight * f_.environmentLe(wi) *
                   (transmittance(v.position, wi, rng, collisions) * (last ? 1.0 : 0.5));
        }
        return out;
    }

    const Frame& f_;
    const Medium<T>& medium_;
};

// occupiedLower/Upper: the index box of the bricks with any extinction (Medium).
Frame makeFrame(const render::Scene& scene,
                const CinematicSettings& s,
                double visibleSpan,
                const Vec3d& occupiedLower,
                const Vec3d& occupiedUpper) {
    const Volume& volume = *scene.volume;
    Frame f;
    f.indexFromWorld = volume.indexFromWorld();
    const Vec3i d = volume.dims();
    Vec3i lo{0, 0, 0}, hi{d.x - 1, d.y - 1, d.z - 1};
    if (scene.crop) {
        for (int a = 0; a < 3; ++a) {
            lo[a] = std::clamp(scene.crop->lower[a], std::int64_t(0), hi[a]);
            hi[a] = std::clamp(scene.crop->upper[a], lo[a], hi[a]);
        }
    }
    f.boxLower = toDouble(lo) - Vec3d{0.5, 0.5, 0.5};
    f.boxUpper = toDouble(hi) + Vec3d{0.5, 0.5, 0.5};
    for (int a = 0; a < 3; ++a) {
        f.boxLower[a] = std::max(f.boxLower[a], occupiedLower[a]);
        f.boxUpper[a] = std::min(f.boxUpper[a], occupiedUpper[a]);
    }
    f.clipPlanes = scene.clipPlanes;
    for (auto& p : f.clipPlanes) p.normal = normalize(p.normal);
    f.right = scene.camera.right();
    f.up = scene.camera.up();
    f.back = -scene.camera.forward();
    for (const auto& l : s.keyLights) {
        const Vec3d c = normalize(l.directionCamera);
        f.lights.push_back({normalize(f.right * c.x + f.up * c.y + f.back * c.z),
                            std::cos(l.angularRadiusDeg * kPi / 180),
                            Rgb{l.color[0], l.color[1], l.color[2]} * l.intensity});
    }
    f.environment = &s.environment;
    const auto& shading = scene.appearance.shading;
    const double total = shading.diffuse + shading.specular;
    const double norm = total > 1 ? 1 / total : 1;  // reflect at most what arrives
    f.lobe = {shading.diffuse * norm, shading.specular * norm, shading.specularPower};
    f.surfaceGradient = s.surfaceGradient > 0 ? s.surfaceGradient : 0.25 * visibleSpan;
    f.anisotropy = s.anisotropy;
    f.bounces = s.bounces;
    return f;
}

// Runs the passes over the image (one sample per pixel each, rows spread over the threads)
// into `sums`; returns the passes done.
template <class T>
int runPasses(const render::Scene& scene,
              const render::RenderParams& params,
              const CinematicSettings& s,
              const Frame& frame,
              const Medium<T>& medium,
              const ProgressFn& progress,
              CinematicResult& result,
              Accumulation& sums) {
    const int w = params.width, h = params.height;
    const render::RayGenerator rays(scene.camera, double(w) / double(h));
    const PathTracer<T> tracer(frame, medium);
    const auto start = std::chrono::steady_clock::now();
    std::vector<std::int64_t> rowCollisions(std::size_t(h), 0);
    int done = 0;
    while (done < s.samplesPerPixel) {
        const auto pass = std::uint32_t(done);
        parallelFor(
            h,
            [&](std::int64_t y) {
                std::int64_t collisions = 0;
                for (int x = 0; x < w; ++x) {
                    const std::uint64_t pixel =
                        std::uint64_t(y) * std::uint64_t(w) + std::uint64_t(x);
                    PathRandom shift(s.seed, pixel, 0xFFFFFFFFu);
                    double jx = 0, jy = 0;
                    r2Point(pass, shift.uniform(), shift.uniform(), jx, jy);
                    PathRandom rng(s.seed, pixel, pass);
                    const render::Ray ray =
                        rays.generate(2.0 * (x + jx) / w - 1.0, 1.0 - 2.0 * (double(y) + jy) / h);
                    const PathSample p = tracer.trace(ray.origin, ray.direction, rng, collisions);
                    const Rgb l = !p.hit && s.showEnvironment ? frame.environmentLe(ray.direction)
                                                              : p.radiance;
                    sums.add(pixel, l, p.hit, p.depth, p.normal);
                }
                rowCollisions[std::size_t(y)] += collisions;
            },
            params.threads);
        ++done;
        const double seconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        const bool outOfTime = s.timeBudgetSeconds > 0 && seconds >= s.timeBudgetSeconds;
        const double fraction = outOfTime ? 1.0 : double(done) / s.samplesPerPixel;
        if (progress && !progress(fraction)) {
            result.cancelled = true;
            break;
        }
        if (outOfTime)
            break;
    }
    for (auto c : rowCollisions) result.stats.collisions += c;
    return done;
}

template <class T>
Result<CinematicResult> renderTyped(const render::Scene& scene,
                                    const render::RenderParams& params,
                                    const CinematicSettings& s,
                                    const ProgressFn& progress) {
    const Volume& volume = *scene.volume;
    const MediumTables tables(scene.appearance, volume.range(), s.densityScale);
    const MinMaxGrid grid =
        MinMaxGrid::build(volume, MinMaxGrid::kDefaultBrickSize, params.threads);
    const auto* gradientOpacity =
        scene.appearance.gradientOpacity.empty() ? nullptr : &scene.appearance.gradientOpacity;
    double gradientMax = 1;
    if (gradientOpacity) {
        gradientMax = 0;
        for (const auto& p : gradientOpacity->points()) gradientMax = std::max(gradientMax, p.y);
    }
    const Medium<T> medium(volume, tables, grid, gradientMax, gradientOpacity);
    const Frame frame =
        makeFrame(scene, s, tables.visibleSpan(), medium.occupiedLower(), medium.occupiedUpper());
    CinematicResult result;
    Accumulation sums(std::size_t(params.width) * std::size_t(params.height));
    const auto start = std::chrono::steady_clock::now();
    result.stats.samplesPerPixel =
        runPasses(scene, params, s, frame, medium, progress, result, sums);
    finishImage(scene, params, s, result.stats.samplesPerPixel, sums, result);
    result.stats.milliseconds =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    return result;
}

}  // namespace

Result<void> validate(const CinematicSettings& s) {
    auto bad = [](const std::string& why) { return makeError(ErrorCode::InvalidArgument, why); };
    if (s.samplesPerPixel < 1 || s.samplesPerPixel > kMaxSamplesPerPixel)
        return bad("samples per pixel must be 1.." + std::to_string(kMaxSamplesPerPixel));
    if (s.bounces < 0 || s.bounces > kMaxBounces)
        return bad("bounces must be 0.." + std::to_string(kMaxBounces));
    if (!(std::abs(s.anisotropy) < 1))
        return bad("the anisotropy g must be in (-1, 1)");
    for (double x : {s.exposure, s.densityScale}) {
        if (!(x > 0) || !std::isfinite(x))
            return bad("exposure and density scale must be positive numbers");
    }
    if (!(s.surfaceGradient >= 0) || !std::isfinite(s.surfaceGradient))
        return bad("the surface gradient must be a number >= 0 (0 = automatic)");
    if (!(s.timeBudgetSeconds >= 0) || !std::isfinite(s.timeBudgetSeconds))
        return bad("the time budget must be a number of seconds >= 0");
    if (s.keyLights.size() > kMaxKeyLights)
        return bad("at most " + std::to_string(kMaxKeyLights) + " key lights");
    auto colour = [](const std::array<double, 3>& c) {
        return c[0] >= 0 && c[1] >= 0 && c[2] >= 0 && std::isfinite(c[0] + c[1] + c[2]);
    };
    for (const auto& l : s.keyLights) {
        const Vec3d d = l.directionCamera;
        if (!(length(d) > 0) || !std::isfinite(d.x + d.y + d.z) || !(l.intensity >= 0) ||
            !std::isfinite(l.intensity) || !(l.angularRadiusDeg >= 0 && l.angularRadiusDeg <= 90) ||
            !colour(l.color))
            return bad(
                "a key light needs a finite non-zero direction, intensity and colour >= 0 and a "
                "radius of 0..90 degrees");
    }
    const Environment& e = s.environment;
    if (!colour(e.sky) || !colour(e.horizon) || !colour(e.ground) || !(e.intensity >= 0) ||
        !std::isfinite(e.intensity))
        return bad("environment colours and intensity must be finite and >= 0");
    if (e.rgb.size() != 3 * std::size_t(std::max(e.width, 0)) * std::size_t(std::max(e.height, 0)))
        return bad("the environment image's size does not match its pixels");
    return {};
}

Result<CinematicResult> renderCinematic(const render::Scene& scene,
                                        const render::RenderParams& params,
                                        const CinematicSettings& settings,
                                        const ProgressFn& progress) {
    LUCENT_TRY(validate(settings));
    if (!scene.volume || scene.volume->voxelCount() < 1)
        return makeError(ErrorCode::InvalidArgument, "cinematic rendering needs a volume");
    // About 100 bytes of sums and results per pixel: 16.7 Mpixel take 1.6 GiB.
    if (params.width < 1 || params.height < 1 ||
        std::int64_t(params.width) * params.height > kMaxPixels)
        return makeError(ErrorCode::InvalidArgument,
                         "a cinematic image has at most 4096x4096 pixels (16.7 million)");
    switch (scene.volume->type()) {
        case VoxelType::UInt8:
            return renderTyped<std::uint8_t>(scene, params, settings, progress);
        case VoxelType::Int16:
            return renderTyped<std::int16_t>(scene, params, settings, progress);
        case VoxelType::UInt16:
            return renderTyped<std::uint16_t>(scene, params, settings, progress);
        case VoxelType::Float32:
            return renderTyped<float>(scene, params, settings, progress);
    }
    return makeError(ErrorCode::InvalidArgument, "unknown voxel type");
}

}  // namespace lucent::cinematic
