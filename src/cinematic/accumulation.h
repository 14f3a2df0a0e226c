// Private to the cinematic module: what the passes add up per pixel, and the image made from
// it (tone mapping, compositing over the background, the optional noise filter).
#pragma once

#include <lucent/cinematic/cinematic.h>

#include <array>
#include <vector>

namespace lucent::cinematic {

using Rgb = std::array<double, 3>;

inline Rgb operator*(const Rgb& a, const Rgb& b) {
    return {a[0] * b[0], a[1] * b[1], a[2] * b[2]};
}
inline Rgb operator*(const Rgb& a, double s) {
    return {a[0] * s, a[1] * s, a[2] * s};
}
inline Rgb& operator+=(Rgb& a, const Rgb& b) {
    for (std::size_t c = 0; c < 3; ++c) a[c] += b[c];
    return a;
}

// Per-pixel sums over the samples: radiance, paths that met the volume, the squared
// luminance (for the variance the noise filter needs), and the first hit's distance and
// normal (the filter's edge guides; only hits add to them).
struct Accumulation {
    explicit Accumulation(std::size_t pixels)
        : radiance(3 * pixels, 0.0),
          hits(pixels, 0.0),
          luminanceSquared(pixels, 0.0),
          depth(pixels, 0.0),
          normal(3 * pixels, 0.0) {}

    void add(std::size_t pixel, const Rgb& l, bool hit, double hitDepth, const Vec3d& hitNormal) {
        for (std::size_t c = 0; c < 3; ++c) radiance[3 * pixel + c] += l[c];
        const double y = 0.2126 * l[0] + 0.7152 * l[1] + 0.0722 * l[2];
        luminanceSquared[pixel] += y * y;
        if (!hit)
            return;
        hits[pixel] += 1;
        depth[pixel] += hitDepth;
        for (int c = 0; c < 3; ++c) normal[3 * pixel + std::size_t(c)] += hitNormal[c];
    }

    std::vector<double> radiance, hits, luminanceSquared, depth, normal;
};

// result.radiance, result.coverage and result.image from `samples` passes.
void finishImage(const render::Scene& scene,
                 const render::RenderParams& params,
                 const CinematicSettings& settings,
                 int samples,
                 const Accumulation& sums,
                 CinematicResult& result);

// The edge-aware noise filter (an a-trous wavelet over five scales): each pixel's hit colour
// averaged with its neighbours' where their first hits lie at a similar depth with a similar
// normal and their colours differ by no more than the noise explains. colour: RGB per pixel
// (the mean over the paths that met the volume), replaced by the filtered colour.
void filterNoise(
    int width, int height, const Accumulation& sums, int samples, std::vector<Rgb>& colour);

}  // namespace lucent::cinematic
