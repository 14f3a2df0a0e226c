// The path files of `slice --curve` and `render --endoscopy --fly` (and what `lucent centerline`
// writes): {"points": [[x, y, z], ...]} or a bare [[x, y, z], ...], LPS millimetres.
#pragma once

#include <lucent/core/math.h>
#include <lucent/core/result.h>

#include <string>
#include <vector>

namespace lucent::cli {

// `what` names the file in messages ("curve file", "fly-through path").
Result<std::vector<Vec3d>> readCurve(const std::string& path,
                                     const std::string& what = "curve file");

}  // namespace lucent::cli
