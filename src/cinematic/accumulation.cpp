#include "accumulation.h"

#include <lucent/transfer/appearance.h>

#include <algorithm>
#include <cmath>

#include "environment.h"

namespace lucent::cinematic {

namespace {

double luminance(const Rgb& c) {
    return 0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2];
}

// Guides per pixel for the filter: mean first-hit depth and unit normal, the hit share and the
// variance of the mean luminance.
struct Guides {
    std::vector<double> depth, cover, variance;
    std::vector<Vec3d> normal;
};

Guides guidesOf(const Accumulation& sums, int samples, std::size_t n) {
    Guides g{std::vector<double>(n), std::vector<double>(n), std::vector<double>(n),
             std::vector<Vec3d>(n)};
    for (std::size_t i = 0; i < n; ++i) {
        const double hits = sums.hits[i];
        g.cover[i] = hits / samples;
        if (hits > 0) {
            g.depth[i] = sums.depth[i] / hits;
            g.normal[i] = normalize(
                Vec3d{sums.normal[3 * i], sums.normal[3 * i + 1], sums.normal[3 * i + 2]});
        }
        const Rgb mean{sums.radiance[3 * i] / samples, sums.radiance[3 * i + 1] / samples,
                       sums.radiance[3 * i + 2] / samples};
        const double y = luminance(mean);
        g.variance[i] = std::max(0.0, sums.luminanceSquared[i] / samples - y * y) / samples;
    }
    return g;
}

}  // namespace

void filterNoise(
    int width, int height, const Accumulation& sums, int samples, std::vector<Rgb>& colour) {
    const auto n = std::size_t(width) * std::size_t(height);
    const Guides g = guidesOf(sums, samples, n);
    // B3-spline taps; the step doubles each scale (1, 2, 4, 8, 16 pixels).
    constexpr double kTaps[5] = {1.0 / 16, 1.0 / 4, 3.0 / 8, 1.0 / 4, 1.0 / 16};
    std::vector<Rgb> next(n);
    for (int scale = 0; scale < 5; ++scale) {
        const int step = 1 << scale;
        for (int y = 0; y < height; ++y) {
            for (int x = 0; x < width; ++x) {
                const std::size_t p = std::size_t(y) * std::size_t(width) + std::size_t(x);
                if (!(g.cover[p] > 0)) {
                    next[p] = colour[p];
                    continue;
                }
                const double yp = luminance(colour[p]);
                // Colours within a few deviations of both pixels' noise count (a pixel whose few
                // samples all came out dark has no variance of its own); the depth tolerance
                // grows with the distance in pixels.
                const double sigmaDepth = 0.02 * g.depth[p] + 0.5;
                Rgb sum{};
                double weightSum = 0;
                for (int dy = -2; dy <= 2; ++dy) {
                    const int qy = y + dy * step;
                    if (qy < 0 || qy >= height)
                        continue;
                    for (int dx = -2; dx <= 2; ++dx) {
                        const int qx = x + dx * step;
                        if (qx < 0 || qx >= width)
                            continue;
                        const std::size_t q =
                            std::size_t(qy) * std::size_t(width) + std::size_t(qx);
                        if (!(g.cover[q] > 0))
                            continue;
                        const double wn =
                            std::pow(std::max(0.0, dot(g.normal[p], g.normal[q])), 32);
                        const double wd = std::exp(
                            -std::abs(g.depth[p] - g.depth[q]) /
                            (sigmaDepth * std::max(1, std::abs(dx) + std::abs(dy)) * step));
                        const double sigmaY =
                            4 * std::sqrt(g.variance[p] / (g.cover[p] * g.cover[p]) +
                                          g.variance[q] / (g.cover[q] * g.cover[q])) +
                            1e-4;
                        const double wc = std::exp(-std::abs(yp - luminance(colour[q])) / sigmaY);
                        const double w = kTaps[dx + 2] * kTaps[dy + 2] * wn * wd * wc;
                        for (std::size_t c = 0; c < 3; ++c) sum[c] += w * colour[q][c];
                        weightSum += w;
                    }
                }
                for (std::size_t c = 0; c < 3; ++c)
                    next[p][c] = weightSum > 0 ? sum[c] / weightSum : colour[p][c];
            }
        }
        colour.swap(next);
    }
}

void finishImage(const render::Scene& scene,
                 const render::RenderParams& params,
                 const CinematicSettings& s,
                 int samples,
                 const Accumulation& sums,
                 CinematicResult& result) {
    const auto n = std::size_t(params.width) * std::size_t(params.height);
    const double inv = 1.0 / std::max(1, samples);
    result.radiance.resize(3 * n);
    result.coverage.resize(n);
    // The colour of the paths that met the volume (or the environment, when shown).
    std::vector<Rgb> colour(n);
    for (std::size_t i = 0; i < n; ++i) {
        const double cover = s.showEnvironment ? 1.0 : sums.hits[i] * inv;
        result.coverage[i] = float(cover);
        for (std::size_t c = 0; c < 3; ++c) {
            const double mean = sums.radiance[3 * i + c] * inv;
            result.radiance[3 * i + c] = float(mean);
            colour[i][c] = cover > 0 ? mean / cover : 0;
        }
    }
    if (s.filterNoise)
        filterNoise(params.width, params.height, sums, std::max(1, samples), colour);
    Rgb background;
    for (std::size_t c = 0; c < 3; ++c)
        background[c] = transfer::srgbToLinear(std::clamp(scene.background[c], 0.0, 1.0));
    auto& img = result.image;
    img.width = params.width;
    img.height = params.height;
    img.rgba.assign(4 * n, 0);
    for (std::size_t i = 0; i < n; ++i) {
        const double cover = result.coverage[i];
        const Rgb shown = cover > 0 ? filmic(colour[i] * s.exposure) : Rgb{};
        for (std::size_t c = 0; c < 3; ++c) {
            const double v = scene.transparentBackground
                                 ? shown[c]
                                 : shown[c] * cover + background[c] * (1 - cover);
            img.rgba[4 * i + c] = transfer::linearToSrgbByte(v);
        }
        img.rgba[4 * i + 3] = scene.transparentBackground
                                  ? std::uint8_t(std::lround(std::clamp(cover, 0.0, 1.0) * 255))
                                  : 255;
    }
}

}  // namespace lucent::cinematic
