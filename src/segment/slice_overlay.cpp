#include <lucent/segment/slice_overlay.h>

#include <algorithm>
#include <cmath>
#include <unordered_map>

namespace lucent::segment {

namespace {

struct LabelPaint {
    bool shown = false;
    Vec3f color;
    float opacity = 0;
};

// An outline pixel has a label and a 4-neighbour (or the image edge) with another one.
bool onBoundary(std::span<const std::uint16_t> labels, int width, int height, int x, int y) {
    const std::uint16_t l = labels[std::size_t(y) * std::size_t(width) + std::size_t(x)];
    const int dx[] = {1, -1, 0, 0};
    const int dy[] = {0, 0, 1, -1};
    for (int n = 0; n < 4; ++n) {
        const int nx = x + dx[n], ny = y + dy[n];
        if (nx < 0 || ny < 0 || nx >= width || ny >= height)
            return true;
        if (labels[std::size_t(ny) * std::size_t(width) + std::size_t(nx)] != l)
            return true;
    }
    return false;
}

std::uint8_t mix(std::uint8_t base, float color, float alpha) {
    const float v = float(base) * (1 - alpha) + 255.0f * color * alpha;
    return static_cast<std::uint8_t>(std::lround(std::clamp(v, 0.0f, 255.0f)));
}

}  // namespace

std::vector<std::uint16_t> sliceLabels(
    const LabelMap& labels, const mpr::SliceGeometry& g, int width, int height, int threads) {
    std::vector<std::uint16_t> out(std::size_t(width) * std::size_t(height), 0);
    parallelFor(
        height,
        [&](std::int64_t y) {
            for (int x = 0; x < width; ++x) {
                const Vec3d p = g.originMm + g.u * (double(x) * g.pixelSpacingMm) +
                                g.v * (double(y) * g.pixelSpacingMm);
                out[std::size_t(y) * std::size_t(width) + std::size_t(x)] =
                    static_cast<std::uint16_t>(labels.labelAt(p));
            }
        },
        threads);
    return out;
}

std::vector<std::uint8_t> grayToRgb(std::span<const std::uint8_t> gray) {
    std::vector<std::uint8_t> rgb(gray.size() * 3);
    for (std::size_t n = 0; n < gray.size(); ++n) {
        rgb[3 * n] = rgb[3 * n + 1] = rgb[3 * n + 2] = gray[n];
    }
    return rgb;
}

void drawLabels(std::span<std::uint8_t> rgb,
                int width,
                int height,
                std::span<const std::uint16_t> labels,
                const ColorTable& table,
                const SliceOverlayOptions& options) {
    std::unordered_map<std::uint16_t, LabelPaint> paints;
    auto paintOf = [&](std::uint16_t label) -> const LabelPaint& {
        auto [it, inserted] = paints.try_emplace(label);
        if (inserted) {
            const SegmentStyle style = table.styleOf(label);
            it->second.shown = options.shown.empty()
                                   ? style.visible
                                   : std::find(options.shown.begin(), options.shown.end(),
                                               int(label)) != options.shown.end();
            it->second.color = style.color;
            it->second.opacity = std::clamp(options.opacity, 0.0f, 1.0f) * style.opacity;
        }
        return it->second;
    };
    for (int y = 0; y < height; ++y) {
        for (int x = 0; x < width; ++x) {
            const std::size_t n = std::size_t(y) * std::size_t(width) + std::size_t(x);
            if (labels[n] == 0)
                continue;
            const LabelPaint& paint = paintOf(labels[n]);
            if (!paint.shown)
                continue;
            const bool edge = options.outline && onBoundary(labels, width, height, x, y);
            const float alpha = edge ? 1.0f : paint.opacity;
            for (int c = 0; c < 3; ++c) {
                std::uint8_t& channel = rgb[3 * n + std::size_t(c)];
                channel = mix(channel, paint.color[c], alpha);
            }
        }
    }
}

}  // namespace lucent::segment
