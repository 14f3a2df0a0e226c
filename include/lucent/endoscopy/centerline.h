// A path through a lumen (airway, sinus, colon) for virtual endoscopy: the minimal-cost path
// between two points through the region below a threshold, where the cost of a step grows
// as it nears the wall (1 / distance^2 on the region's exact distance map), so the path keeps
// to the middle of the lumen. Then smoothed and resampled at an even spacing.
#pragma once

#include <lucent/core/math.h>
#include <lucent/core/parallel.h>
#include <lucent/core/result.h>
#include <lucent/volume/volume.h>

#include <cstdint>
#include <vector>

namespace lucent::endoscopy {

struct CenterlineOptions {
    double threshold = -400;  // values below it are lumen (HU for CT: air)
    double snapMm =
        5;  // an end point outside the lumen moves to the nearest lumen voxel this close
    double spacingMm = 1;        // spacing of the output points
    double smoothingMm = 4;      // width of the moving average that smooths the voxel path
    std::uint64_t maxBytes = 0;  // working memory bound (distance map, path search); 0 = none
    int threads = 0;
    ProgressFn progress;
};

// World (LPS mm) points from `from` to `to`. InvalidArgument when a point is outside the
// volume or farther than snapMm from the lumen, or when no lumen path joins them; TooLarge
// over maxBytes; Cancelled through `progress`.
Result<std::vector<Vec3d>> findCenterline(const Volume& volume,
                                          const Vec3d& fromMm,
                                          const Vec3d& toMm,
                                          const CenterlineOptions& options = {});

// Resamples a polyline at `spacingMm` after a moving average `smoothingMm` wide (the end
// points stay). Used for centre lines and fly-through paths.
std::vector<Vec3d> smoothPath(const std::vector<Vec3d>& points,
                              double spacingMm,
                              double smoothingMm);

}  // namespace lucent::endoscopy
