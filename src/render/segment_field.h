// Private to the render module: the segment layer prepared for ray casting (SegmentField: the
// shown labels' blurred indicator on the sub-grid of the label map around them, with a brick
// maximum grid for empty-space skipping), and what a frame adds to it (SegmentFrame: colours,
// opacities, shading). Compiled once for the baseline ISA (segment_field.cpp): both kernel
// builds call the same code, so SIMD on or off draws the segments alike.
#pragma once

#include <lucent/core/result.h>
#include <lucent/render/camera.h>
#include <lucent/render/segment_layer.h>

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

namespace lucent::render {

struct SegmentHit {
    double t = 0;   // world mm along the ray
    Vec3d normal;   // outward unit normal, world
    int label = 0;  // the nearest shown label
};

class SegmentField {
public:
    // Refuses (InvalidArgument) a layer without labels, out-of-range parameters, or labels
    // that are not 1..65535.
    static Result<std::shared_ptr<const SegmentField>> build(const SegmentLayer& layer,
                                                             int threads);
    // Whether this field was built from the same label volume, shown labels and smoothing.
    bool builtFor(const SegmentLayer& layer) const;
    // No shown label occurs in the map: nothing to draw.
    bool empty() const { return data_.empty(); }

    // The first entry into a shown label on the ray over [tFrom, tTo] (world mm), sampled at
    // tFrom + (i + offset) * step and refined by bisection.
    std::optional<SegmentHit> nextHit(const Ray& ray,
                                      double tFrom,
                                      double tTo,
                                      double offset) const;
    // Where the ray leaves the labels it is inside at tIn (at most tTo): past a translucent
    // label, the search for the next one starts there.
    double exitAfter(const Ray& ray, double tIn, double tTo) const;

    double stepMm() const { return stepMm_; }

private:
    struct Key {
        const Volume* labels = nullptr;
        std::vector<int> shown;  // ascending
        double smoothingVoxels = 0;
        bool operator==(const Key&) const = default;
    };
    static Key keyOf(const SegmentLayer& layer);

    float valueAt(const Vec3d& q) const;  // trilinear, q in sub-grid index space, clamped
    Vec3d normalAt(const Vec3d& q, const Vec3d& dirWorld) const;
    int labelNear(const Vec3d& q) const;
    std::int64_t brickOf(const Vec3d& q) const;
    double brickExit(const Vec3d& o, const Vec3d& d, std::int64_t brick, double tMax) const;
    bool clipToBox(const Vec3d& o, const Vec3d& d, double& t0, double& t1) const;
    SegmentHit hitAt(const Vec3d& o, const Vec3d& d, const Ray& ray, double t) const;

    Key key_;
    std::shared_ptr<const Volume> keep_;  // holds the label volume the key points to
    Affine3 qFromWorld_;                  // sub-grid index from world
    Mat3 gradientWorldFromQ_;             // A^{-T}
    Vec3i dims_;                          // sub-grid size
    std::vector<float> data_;             // blurred indicator, x fastest
    std::vector<std::uint16_t> label_;    // shown label per sub-grid voxel, 0 = none or hidden
    Vec3d spacingMm_;
    static constexpr int kBrick = 8;
    Vec3i bricks_;
    std::vector<float> brickMax_;
    double stepMm_ = 0.5;
};

// One frame's segment drawing: the field, and per shown label its linear colour and opacity.
struct SegmentFrame {
    struct Look {
        int label = 0;
        std::array<double, 3> linear{1, 1, 1};
        double opacity = 1;
    };
    const SegmentField* field = nullptr;
    std::vector<Look> looks;  // ascending by label
    double anatomyOpacity = 0.5;
    double ambient = 0.3, diffuse = 0.7, specular = 0.25, specularPower = 30;

    static SegmentFrame make(const SegmentLayer& layer, const SegmentField& field);
    // Premultiplied linear RGB and alpha of a hit, lit by a headlight along `dirWorld`.
    std::array<double, 4> shade(const SegmentHit& hit, const Vec3d& dirWorld) const;
};

// One frame's segment layers (render::Scene::segments that have something to draw): a ray
// meets the nearest surface of any of them.
struct SegmentFrames {
    std::vector<SegmentFrame> layers;  // not empty
    double anatomyOpacity = 0.5;       // the lowest of the layers'
};

// Checks the layer's parameters (InvalidArgument naming the value).
Result<void> validateSegmentLayer(const SegmentLayer& layer);

}  // namespace lucent::render
