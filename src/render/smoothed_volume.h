// Private to the render module: the volume smoothed by a separable Gaussian, as floats, for
// the gradient of shading and gradient opacity (Appearance::gradientSmoothingMm): speckle in
// ultrasound makes central differences of the volume itself point anywhere, while the
// classified values stay the volume's own.
#pragma once

#include <lucent/core/math.h>
#include <lucent/core/result.h>
#include <lucent/volume/volume.h>

#include <cstdint>
#include <memory>
#include <vector>

namespace lucent::render {

class SmoothedVolume {
public:
    // The copy's ceiling (4 bytes a voxel, built in place).
    static constexpr std::int64_t kMaxBytes = std::int64_t(2) << 30;
    // The widest Gaussian along an axis, in voxels (its kernel spans +-3 sigma): a wider sigma
    // is narrowed to this, so that a preset's default costs little on a fine grid.
    static constexpr double kMaxSigmaVoxels = 12;

    // InvalidArgument for a sigma out of 0 < sigma <= kMaxGradientSmoothingMm; TooLarge when
    // the copy would exceed maxBytes or cannot be had.
    static Result<std::shared_ptr<const SmoothedVolume>> build(const Volume& volume,
                                                               double sigmaMm,
                                                               int threads,
                                                               std::int64_t maxBytes = kMaxBytes);

    bool builtFor(const Volume& volume, double sigmaMm) const {
        return source_ == volume.bytes().data() && dims_ == volume.dims() && sigmaMm_ == sigmaMm;
    }
    const float* data() const { return data_.data(); }

private:
    const void* source_ = nullptr;
    Vec3i dims_{0, 0, 0};
    double sigmaMm_ = 0;
    std::vector<float> data_;
};

}  // namespace lucent::render
