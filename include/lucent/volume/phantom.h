// A deterministic CT-like head phantom in Hounsfield units, with asymmetric markers on the
// patient's left, anterior and superior sides: the built-in default volume and the
// orientation test fixture. Geometry: LPS axes (identity direction), centred on the origin.
#pragma once

#include <lucent/core/math.h>
#include <lucent/core/result.h>
#include <lucent/volume/volume.h>

#include <array>
#include <optional>

namespace lucent {

struct HeadPhantomOptions {
    Vec3i dims{160, 192, 160};
    Vec3d spacingMm{1.2, 1.2, 1.2};
};

// Marker values are unique in the phantom, so a marker is found by its exact value.
inline constexpr double kPhantomLeftMarkerHu = 2000;      // bead beside the left ear
inline constexpr double kPhantomAnteriorMarkerHu = 1600;  // bead on the tip of the nose
inline constexpr double kPhantomSuperiorMarkerHu = 1200;  // block on the crown

struct PhantomMarkers {
    Vec3d leftMm, anteriorMm, superiorMm;  // LPS world centres
};

Result<Volume> makeHeadPhantom(const HeadPhantomOptions& options = {});
// Where the markers' centres are by construction (world LPS mm), for tests.
PhantomMarkers headPhantomMarkers(const HeadPhantomOptions& options = {});

// World-space centroid of the voxels whose value equals `value`; nullopt if there are none.
std::optional<Vec3d> centroidOfValue(const Volume& volume, double value);

}  // namespace lucent
