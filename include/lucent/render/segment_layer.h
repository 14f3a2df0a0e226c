// Segmentations in 3D: a label map (integer volume in its own grid, which may be rotated and
// scaled against the anatomy's) drawn inside the volume rendering as shaded, smooth surfaces,
// one colour per label, over the anatomy rendered at a reduced opacity.
//
// The surface is the 0.5 level of the visible labels' indicator (1 on a shown label, 0
// elsewhere) blurred by a Gaussian of smoothingVoxels (label-map voxels), found by bisection
// between ray samples, lit from the field's gradient; its colour is the nearest shown label's.
// render::Renderer keeps the blurred field across frames and rebuilds it only when the label
// volume, the shown labels or the smoothing change (colours and opacities are free to change).
#pragma once

#include <lucent/volume/volume.h>

#include <array>
#include <memory>
#include <vector>

namespace lucent::render {

struct SegmentLabel {
    int label = 1;                       // 1..65535
    std::array<double, 3> rgb{1, 1, 1};  // sRGB 0..1, as on the slices
    double opacity = 1;                  // 0..1; below 1 the anatomy and labels behind show
    bool operator==(const SegmentLabel&) const = default;
};

// Layers one scene draws at most (render::Scene::segments).
inline constexpr int kMaxSegmentLayers = 32;

struct SegmentLayer {
    std::shared_ptr<const Volume> labels;  // integer values 0..65535, 0 = background
    std::vector<SegmentLabel> shown;       // the labels drawn (others are hidden)
    // The anatomy's rendering is weighted by this where segments are shown (1 = unchanged,
    // 0 = segments only, which skips the anatomy's rays altogether); with several layers, by
    // the lowest of theirs.
    double anatomyOpacity = 0.5;
    // Gaussian sigma, 0.25..4 label-map voxels: 1.2 hides the voxels of a 1 mm atlas and keeps
    // structures two voxels thick.
    double smoothingVoxels = 1.2;
    // Blinn-Phong with a headlight; ambient + diffuse = 1 keeps a surface facing the viewer at
    // its table colour (plus the highlight).
    double ambient = 0.3, diffuse = 0.7, specular = 0.25, specularPower = 30;
};

}  // namespace lucent::render
