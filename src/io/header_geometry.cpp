#include "header_geometry.h"

#include <cmath>

#include "header_tokens.h"
#include "reader_limits.h"

namespace lucent::io::detail {

namespace fs = std::filesystem;

Result<void> geometryFromAxes(const Vec3d axes[3], VolumeGeometry& geometry, const fs::path& path) {
    Vec3d columns[3];
    for (int a = 0; a < 3; ++a) {
        const double norm = length(axes[a]);
        if (!std::isfinite(norm) || !(norm > 0)) {
            return makeError(ErrorCode::InvalidFormat,
                             "axis " + std::to_string(a) + " direction (" +
                                 formatDouble(axes[a].x) + "," + formatDouble(axes[a].y) + "," +
                                 formatDouble(axes[a].z) + ") must be finite and non-zero",
                             path);
        }
        LUCENT_TRY(limits::checkSpacing(norm, "spacing of axis " + std::to_string(a), path));
        geometry.spacingMm[a] = norm;
        columns[a] = axes[a] / norm;
    }
    geometry.direction = Mat3::fromColumns(columns[0], columns[1], columns[2]);
    if (!(std::abs(geometry.direction.determinant()) > 1e-6)) {
        return makeError(ErrorCode::InvalidFormat, "axis directions are parallel (singular matrix)",
                         path);
    }
    return {};
}

}  // namespace lucent::io::detail
