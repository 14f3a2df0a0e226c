// Oblique MPR: the three slice views share one rotation of their standard frames about the
// crosshair, so the planes stay orthogonal and each view's crosshair lines stay the other two
// planes' intersections. Ctrl+left-drag in a slice view turns the set about that view's normal
// (the image follows the pointer around the crosshair, as Slicer's "rotate intersecting
// slices"); View > Reset slice rotation (and a new volume) goes back to axial, coronal and
// sagittal. The reslicing itself is lucent::mpr::reslice's on the rotated planes.
#pragma once

#include <lucent/core/math.h>
#include <lucent/mpr/plane.h>

#include <QPointF>

namespace lucent::viewer {

// The rotation by angleRad about a unit axis (right-handed), with entries within 1e-12 of
// 0 or +-1 snapped there, so that quarter turns give the standard frames exactly.
Mat3 rotationAbout(const Vec3d& axis, double angleRad);
// The standard plane of an orientation through a point, its frame turned by `rotation`.
mpr::Plane rotatedPlane(mpr::Orientation orientation, const Vec3d& pointMm, const Mat3& rotation);
// The angle (radians, clockwise on screen positive: widget y points down) swept from `from` to
// `to` about `centre`; 0 when either is within a few pixels of the centre (no direction).
double sweptAngle(const QPointF& centre, const QPointF& from, const QPointF& to);
// True when the rotation is the identity (within 1e-12): the views are the standard ones.
bool isIdentity(const Mat3& rotation);

}  // namespace lucent::viewer
