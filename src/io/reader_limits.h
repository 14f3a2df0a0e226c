// Private to the readers: the bounds every reader applies to geometry read from a file, so
// that a corrupt or hostile header is refused with a line naming the field instead of turning
// into a degenerate volume (or an integer overflow further on).
#pragma once

#include <lucent/core/result.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

namespace lucent::io::limits {

// Voxel spacing a scanner can produce, with a wide margin: 1 nm to 1 km.
inline constexpr double kMinSpacingMm = 1e-6;
inline constexpr double kMaxSpacingMm = 1e6;
// Positions (origins, DICOM ImagePositionPatient): within 1000 km of the scanner's origin.
inline constexpr double kMaxPositionMm = 1e9;

inline std::string number(double v) {
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.6g", v);
    return buf;
}

// InvalidFormat naming `field` unless v is a spacing in [kMinSpacingMm, kMaxSpacingMm].
inline Result<void> checkSpacing(double v,
                                 const std::string& field,
                                 const std::filesystem::path& path) {
    if (!(v >= kMinSpacingMm && v <= kMaxSpacingMm)) {
        return makeError(ErrorCode::InvalidFormat,
                         field + " = " + number(v) + " is not a voxel spacing (expected " +
                             number(kMinSpacingMm) + " to " + number(kMaxSpacingMm) + " mm)",
                         path);
    }
    return {};
}

// InvalidFormat naming `field` unless |v| <= kMaxPositionMm.
inline Result<void> checkPosition(double v,
                                  const std::string& field,
                                  const std::filesystem::path& path) {
    if (!(std::abs(v) <= kMaxPositionMm)) {
        return makeError(ErrorCode::InvalidFormat,
                         field + " = " + number(v) + " is not a position (expected at most " +
                             number(kMaxPositionMm) + " mm from the origin)",
                         path);
    }
    return {};
}

}  // namespace lucent::io::limits
