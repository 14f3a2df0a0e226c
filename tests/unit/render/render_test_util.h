// Helpers shared by the render tests: volumes built from functions, scenes, image metrics.
#pragma once

#include <lucent/render/renderer.h>

#include <cmath>
#include <functional>
#include <limits>
#include <memory>

namespace lucent::render::testutil {

// A float32 volume whose voxel (i, j, k) holds f(world position of that voxel).
inline std::shared_ptr<const Volume> makeVolume(const VolumeGeometry& g,
                                                const std::function<double(const Vec3d&)>& f) {
    auto v = Volume::create(g, VoxelType::Float32).value();
    const Affine3 w = g.worldFromIndex();
    for (std::int64_t k = 0; k < g.dims.z; ++k) {
        for (std::int64_t j = 0; j < g.dims.y; ++j) {
            for (std::int64_t i = 0; i < g.dims.x; ++i)
                v.setValue(i, j, k, f(w.apply(toDouble(Vec3i{i, j, k}))));
        }
    }
    return std::make_shared<const Volume>(std::move(v));
}

// A parallel camera looking along +z whose pixel centres fall on the voxel centres of a
// unit-spaced volume of nx x ny columns (image nx x ny; +x right, +y down).
inline Camera axisCamera(const Volume& v) {
    Camera c;
    const Box3 b = v.geometry().worldBounds();
    c.parallel = true;
    c.focalPoint = b.center();
    c.position = c.focalPoint - Vec3d{0, 0, 1000};
    c.viewUp = {0, -1, 0};
    c.parallelScale = 0.5 * double(v.dims().y) * v.spacingMm().y;
    return c;
}

inline double psnr(const Image& a, const Image& b) {
    double se = 0;
    std::size_t n = 0;
    for (std::size_t i = 0; i < a.rgba.size(); ++i) {
        if (i % 4 == 3)
            continue;
        const double d = double(a.rgba[i]) - double(b.rgba[i]);
        se += d * d;
        ++n;
    }
    if (se == 0)
        return std::numeric_limits<double>::infinity();
    return 10 * std::log10(255.0 * 255.0 / (se / double(n)));
}

}  // namespace lucent::render::testutil
