#include <lucent/mpr/plane.h>
#include <lucent/overlay/slice_fusion.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace lucent::overlay {

Result<std::vector<float>> resampleOnSlice(
    const Volume& overlay, const mpr::SliceGeometry& g, int width, int height, int threads) {
    if (!g.planar) {
        return makeError(ErrorCode::Unsupported,
                         "overlays on a curved reformation are not supported yet");
    }
    std::vector<float> values(std::size_t(width) * std::size_t(height),
                              std::numeric_limits<float>::quiet_NaN());
    // The plane through the slice's centre: reslice centres an image of a given size on it, so
    // its pixels fall on the slice's pixel centres.
    mpr::Plane plane;
    plane.u = g.u;
    plane.v = g.v;
    plane.normal = g.normal;
    plane.originMm = g.originMm + g.u * (0.5 * (width - 1) * g.pixelSpacingMm) +
                     g.v * (0.5 * (height - 1) * g.pixelSpacingMm);
    if (!mpr::planeExtent(plane, overlay.geometry()))
        return values;  // misses the overlay
    mpr::ResliceOptions options;
    options.interpolation = mpr::SliceInterpolation::Linear;
    options.pixelSpacingMm = g.pixelSpacingMm;
    options.width = width;
    options.height = height;
    options.threads = threads;
    LUCENT_ASSIGN_OR_RETURN(const mpr::SliceImage image, mpr::reslice(overlay, plane, options));
    for (std::size_t n = 0; n < values.size(); ++n) {
        if (image.mask[n])
            values[n] = image.values[n];
    }
    return values;
}

void blendOverSlice(std::span<std::uint8_t> rgb,
                    std::span<const float> values,
                    const OverlayStyle& style) {
    for (std::size_t n = 0; n < values.size(); ++n) {
        const Rgba c = classify(style, values[n]);
        if (c.alpha <= 0)
            continue;
        for (std::size_t ch = 0; ch < 3; ++ch) {
            const float v =
                float(rgb[3 * n + ch]) * (1 - c.alpha) + 255.0f * c.color[int(ch)] * c.alpha;
            rgb[3 * n + ch] = static_cast<std::uint8_t>(std::lround(std::clamp(v, 0.0f, 255.0f)));
        }
    }
}

}  // namespace lucent::overlay
