// Planes for multiplanar reformatting, in world space (LPS millimetres).
//
// A Plane is an origin point plus an orthonormal image frame: u points to the image's right,
// v points down the image, normal = u x v points away from the viewer (the view direction).
// The standard views follow radiological convention:
//
//   axial    u = +x (patient Left),      v = +y (Posterior), normal = +z: seen from the feet,
//            so patient left is on the image's right and anterior is at the top.
//   coronal  u = +x (patient Left),      v = -z (Inferior),  normal = +y: seen from the front,
//            patient left on the image's right, superior at the top.
//   sagittal u = +y (Posterior),         v = -z (Inferior),  normal = -x: seen from the
//            patient's left, anterior on the image's left, superior at the top.
//
// Index, position and fraction select where a standard plane cuts the volume:
//   - index: voxel index along the volume axis (i, j or k) whose direction is closest to the
//     plane's anatomical axis (z for axial, y for coronal, x for sagittal); the plane passes
//     through the centre of that voxel layer at the middle of the other two axes.
//   - position: the world coordinate in mm along the anatomical axis (z for axial, y for
//     coronal, x for sagittal; note the sagittal normal is -x but its position is x).
//   - fraction: 0..1 along that same volume axis, 0 = centre of the first voxel layer,
//     1 = centre of the last (a continuous index fraction * (n - 1)).
#pragma once

#include <lucent/core/math.h>
#include <lucent/core/result.h>
#include <lucent/volume/volume.h>

#include <optional>
#include <string>
#include <string_view>

namespace lucent::mpr {

enum class Orientation { Axial, Coronal, Sagittal, Oblique };

const char* toString(Orientation orientation);
std::optional<Orientation> orientationFromString(std::string_view name);

struct Plane {
    Vec3d originMm{0, 0, 0};  // a point on the plane (world LPS mm)
    Vec3d u{1, 0, 0};         // image right, unit
    Vec3d v{0, 1, 0};         // image down, unit
    Vec3d normal{0, 0, 1};    // u x v, unit

    // Signed distance of a world point from the plane along the normal (mm).
    double distanceMm(const Vec3d& pMm) const { return dot(pMm - originMm, normal); }

    // The frame of a standard view through a point (see the table above).
    static Plane standard(Orientation orientation, const Vec3d& pointMm);
    // A plane through pointMm with the given normal. The normal's sign is flipped if needed so
    // that it agrees with the standard view it is closest to (so an oblique plane close to
    // axial looks like an axial image whichever sign was given), and u is that view's u
    // projected onto the plane; v = normal x u. Fails on a zero, tiny or non-finite normal or
    // a non-finite point.
    static Result<Plane> oblique(const Vec3d& normal, const Vec3d& pointMm);
};

// The volume axis (0 = i, 1 = j, 2 = k) whose direction is closest to the anatomical axis
// of a standard view (z for axial, y for coronal, x for sagittal).
int volumeAxisFor(Orientation orientation, const VolumeGeometry& geometry);

// Standard planes by index, position or fraction (see the header comment). They fail with
// InvalidArgument when the index is outside [0, n-1], the fraction outside [0, 1], the
// position outside the volume, or the orientation is Oblique.
Result<Plane> planeAtIndex(Orientation orientation, const VolumeGeometry& geometry, double index);
Result<Plane> planeAtPosition(Orientation orientation,
                              const VolumeGeometry& geometry,
                              double positionMm);
Result<Plane> planeAtFraction(Orientation orientation,
                              const VolumeGeometry& geometry,
                              double fraction);

// The rectangle [uMin, uMax] x [vMin, vMax] (mm, relative to plane.originMm along u and v)
// that bounds the plane's intersection with the volume's voxel box (the index box
// [-0.5, n-0.5]^3 mapped to world); nullopt when the plane misses the volume.
struct PlaneExtent {
    double uMin = 0, uMax = 0, vMin = 0, vMax = 0;
};
std::optional<PlaneExtent> planeExtent(const Plane& plane, const VolumeGeometry& geometry);

// The volume's extent along a direction: [min, max] of dot(corner - pointMm, dir) over the
// corners of the voxel box.
struct Interval {
    double lower = 0, upper = 0;
};
Interval volumeSpanAlong(const VolumeGeometry& geometry, const Vec3d& pointMm, const Vec3d& dir);

// The patient-direction letter a world direction points to most: L/R (x), P/A (y), S/I (z).
char patientLetter(const Vec3d& dir);

}  // namespace lucent::mpr
