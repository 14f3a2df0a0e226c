// Speckle reduction before classification (ultrasound, noisy CT/MR): a 3D median, a bilateral
// filter and Perona-Malik anisotropic diffusion. Each returns a new volume of the same type and
// geometry; every output voxel depends only on the input, so any thread count gives the same
// result.
#pragma once

#include <lucent/core/parallel.h>
#include <lucent/core/result.h>
#include <lucent/volume/volume.h>

#include <optional>
#include <string>
#include <string_view>

namespace lucent {

enum class DenoiseMethod { Median, Bilateral, Diffusion };

const char* toString(DenoiseMethod method);  // "median", "bilateral", "diffusion"
std::optional<DenoiseMethod> denoiseMethodFromString(std::string_view name);

// strength (0.1 .. 10, default 1) scales each method in voxel units:
// - median: a cube of radius round(strength), at least 1 (3x3x3 at 1);
// - bilateral: spatial sigma 1.2 * strength voxels, range sigma 2.5 * noise * strength (edges
//   stronger than that are kept);
// - diffusion: round(6 * strength) explicit steps of Perona-Malik diffusion (6 neighbours,
//   time step 1/7), edge-stopping conductance 2 * noise * strength.
// The noise level is estimated from the volume (the median absolute difference of neighbours).
struct DenoiseOptions {
    DenoiseMethod method = DenoiseMethod::Median;
    double strength = 1;
    std::uint64_t maxBytes = kDefaultMaxVolumeBytes;  // the copy and working buffers
    int threads = 0;
    ProgressFn progress;
};

// InvalidArgument for a strength outside 0.1..10; TooLarge over maxBytes; Cancelled.
Result<Volume> denoise(const Volume& volume, const DenoiseOptions& options);

}  // namespace lucent
