// Cinematic rendering: progressive Monte-Carlo path tracing of a volume on the CPU (issue 19).
//
//   auto setup = render::buildScene(volume, options);             // as for the ray caster
//   auto result = cinematic::renderCinematic(setup->scene, setup->params, settings, progress);
//
// The transfer function's opacity becomes an extinction coefficient: an opacity a per
// Appearance::referenceStepMm d is sigma = -ln(1 - a) / d per mm (a clamped to kMaxOpacity), so
// a ray marcher compositing that opacity at step d and the path tracer see the same medium
// (Beer-Lambert). Free paths are sampled by delta (Woodcock) tracking against a majorant that is
// constant over each brick of the volume's min/max grid; shadow rays estimate transmittance by
// ratio tracking. At a collision the medium scatters with probability albedo (the transfer
// function's colour, linear): like a surface (Lambert + normalised Blinn-Phong on the gradient's
// normal, weighted by the appearance's diffuse and specular) with a probability that grows with
// the gradient magnitude, otherwise by the Henyey-Greenstein phase function. Light comes from a
// studio environment (a vertical gradient in the camera's frame, or an equirectangular PFM) and
// directional key lights, both by next-event estimation with multiple importance sampling.
//
// Deterministic: every random number is a hash of (seed, pixel, sample, dimension), so the
// image for a seed and a sample count is the same for any number of threads.
#pragma once

#include <lucent/core/parallel.h>
#include <lucent/core/result.h>
#include <lucent/render/scene.h>

#include <array>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <vector>

namespace lucent::cinematic {

// Opacity is clamped below 1 so that extinction stays finite.
inline constexpr double kMaxOpacity = 0.999;
inline constexpr int kMaxSamplesPerPixel = 1 << 16;
inline constexpr int kMaxBounces = 64;
inline constexpr std::size_t kMaxKeyLights = 8;
inline constexpr std::int64_t kMaxPixels = 4096 * 4096;

// A directional light, given in the camera's frame so it follows the view (x right, y up,
// z towards the viewer): {-1, 1, 1} lights from the upper left, in front.
struct KeyLight {
    Vec3d directionCamera{-0.5, 0.6, 1.0};        // towards the light; normalised when used
    std::array<double, 3> color{1.0, 0.96, 0.9};  // linear RGB
    double intensity = 2.5;                       // radiance scale (irradiance at normal incidence)
    double angularRadiusDeg = 4;  // the light's disc as seen from the volume: soft shadows
};

// Radiance from every direction not blocked by the volume: an equirectangular HDR image when
// given, else a studio gradient from `ground` below the horizon to `sky` overhead (camera
// frame, so the volume looks the same lit from any view).
struct Environment {
    std::array<double, 3> sky{0.85, 0.9, 1.0};
    std::array<double, 3> horizon{0.55, 0.55, 0.55};
    std::array<double, 3> ground{0.12, 0.11, 0.1};
    double intensity = 0.6;
    // Linear RGB, rows top (up) to bottom, longitude 0 at the image's left edge; width, height
    // and pixels set together (loadEnvironmentPfm).
    int width = 0, height = 0;
    std::vector<float> rgb;
};

struct CinematicSettings {
    int samplesPerPixel = 16;
    int bounces = 3;  // scattering events after the first one (0 = single scattering)
    std::uint32_t seed = 0;
    double timeBudgetSeconds = 0;  // > 0: stop after the pass that crosses it (with >= 1 spp)
    // Linear radiance scale before tone mapping; 1.5 gives the shared CT (ct-bone) and MRI
    // (mr-t1-brain) the mean colour of their composite renders within 3% (docs/PERFORMANCE.md).
    double exposure = 1.5;
    double anisotropy = 0.0;    // Henyey-Greenstein g in (-1, 1)
    double densityScale = 1.0;  // multiplies the extinction
    // Gradient magnitude (value units per mm) at which a collision scatters like a surface
    // with probability 1 - e^-1; 0: a quarter of the visible value span per mm.
    double surfaceGradient = 0;
    std::vector<KeyLight> keyLights{KeyLight{}};
    Environment environment;
    // Primary rays that leave the volume show the environment instead of the background.
    bool showEnvironment = false;
    // An edge-aware filter over the finished image (guided by the first hits' depth and
    // normal and by each pixel's noise), for previews; off for reference images.
    bool filterNoise = false;
};

struct CinematicStats {
    int samplesPerPixel = 0;      // passes completed
    std::int64_t collisions = 0;  // tentative collisions evaluated (real and null)
    double milliseconds = 0;
};

struct CinematicResult {
    render::Image image;  // RGBA8, tone-mapped sRGB, straight alpha
    // Mean linear radiance per pixel before exposure and tone mapping (RGB, rows top to
    // bottom) and the fraction of paths that met the volume: what tests and PSNR curves use.
    std::vector<float> radiance;
    std::vector<float> coverage;
    CinematicStats stats;
    bool cancelled = false;
};

// InvalidArgument for settings out of range: spp 1..kMaxSamplesPerPixel, bounces
// 0..kMaxBounces, |anisotropy| < 1, positive finite exposure and density scale, a surface
// gradient and time budget >= 0, at most kMaxKeyLights lights with a non-zero direction,
// intensity >= 0 and a radius of 0..90 degrees, environment colours >= 0.
Result<void> validate(const CinematicSettings& settings);

// Fails (InvalidArgument) for settings validate() refuses or an image of more than
// kMaxPixels. progress(fraction) after each pass; false cancels.
Result<CinematicResult> renderCinematic(const render::Scene& scene,
                                        const render::RenderParams& params,
                                        const CinematicSettings& settings,
                                        const ProgressFn& progress = {});

// Reads a little-endian or big-endian colour PFM ("PF"); at most 16384 a side. Errors name the
// file (NotFound, InvalidFormat, Truncated).
Result<Environment> loadEnvironmentPfm(const std::filesystem::path& path);

// Exposure, then a filmic curve (an ACES fit: toe and shoulder, white near 11), then sRGB.
std::array<std::uint8_t, 3> toneMap(const std::array<float, 3>& radiance, double exposure);

}  // namespace lucent::cinematic
