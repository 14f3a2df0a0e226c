// The style an overlay gets when its user names no range or colour map: the one default of
// `lucent slice/render --overlay` and the viewer's Layers group.
#pragma once

#include <lucent/overlay/colormap.h>
#include <lucent/volume/volume.h>

namespace lucent::overlay {

// The colour map: two-sided when the overlay holds both signs (a t- or z-statistic), else
// hot. The range, robust to a few outlying voxels: high is the 99.5th percentile of the
// magnitudes of the finite non-zero voxels (the largest magnitude when it is 0), low 40 % of
// it. Opacity stays OverlayStyle's default. Always passes validate().
OverlayStyle defaultStyleFor(const Volume& volume);

}  // namespace lucent::overlay
