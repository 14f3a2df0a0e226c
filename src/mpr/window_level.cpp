#include <lucent/core/parallel.h>
#include <lucent/mpr/window_level.h>

#include <algorithm>
#include <array>
#include <cmath>

namespace lucent::mpr {

namespace {

// Typical CT display windows (HU), as in common radiology references (e.g. Radiopaedia's
// "windowing (CT)"): width first, then level.
constexpr std::array<WindowPreset, 8> kPresets{{
    {"brain", {80, 40}, "brain parenchyma (W80 L40)"},
    {"subdural", {200, 75}, "subdural / extra-axial blood (W200 L75)"},
    {"stroke", {40, 40}, "early ischaemia, grey/white contrast (W40 L40)"},
    {"bone", {1800, 400}, "bone (W1800 L400)"},
    {"lung", {1500, -600}, "lung parenchyma (W1500 L-600)"},
    {"abdomen", {400, 50}, "abdominal soft tissue (W400 L50)"},
    {"liver", {150, 30}, "liver (W150 L30)"},
    {"mediastinum", {350, 50}, "mediastinum (W350 L50)"},
}};

}  // namespace

std::span<const WindowPreset> windowPresets() {
    return kPresets;
}

std::optional<WindowLevel> windowPreset(std::string_view name) {
    for (const WindowPreset& p : kPresets) {
        if (name == p.name)
            return p.windowLevel;
    }
    return std::nullopt;
}

Result<void> validate(const WindowLevel& wl) {
    if (!std::isfinite(wl.window) || !std::isfinite(wl.level)) {
        return makeError(ErrorCode::InvalidArgument, "window and level must be finite numbers");
    }
    if (!(wl.window > 0)) {
        return makeError(ErrorCode::InvalidArgument, "window width must be positive");
    }
    return {};
}

WindowLevel fullRangeWindow(const ValueRange& range) {
    const double w = range.max - range.min;
    return {w > 0 ? w : 1.0, 0.5 * (range.max + range.min)};
}

WindowLevel defaultWindowLevel(const ModalityGuess& modality, const ValueRange& range) {
    return modality.modality == "CT" ? WindowLevel{400, 40} : fullRangeWindow(range);
}

std::uint8_t applyWindow(double x, const WindowLevel& wl) {
    if (std::isnan(x))
        return 0;  // no value: black, like the background outside the volume
    const double c = wl.level, w = wl.window;
    double y = 0;
    if (w >= 1) {
        // DICOM PS3.3 C.11.2.1.2.1 (LINEAR).
        if (x <= c - 0.5 - (w - 1) / 2) {
            y = 0;
        } else if (x > c - 0.5 + (w - 1) / 2) {
            y = 255;
        } else if (w == 1) {
            y = 255;  // the interval above is empty for w = 1
        } else {
            y = ((x - (c - 0.5)) / (w - 1) + 0.5) * 255.0;
        }
    } else {
        // DICOM PS3.3 C.11.2.1.3.2 (LINEAR_EXACT), for windows narrower than 1 unit.
        if (x <= c - w / 2) {
            y = 0;
        } else if (x > c + w / 2) {
            y = 255;
        } else {
            y = ((x - c) / w + 0.5) * 255.0;
        }
    }
    if (!(y >= 0))
        y = 0;  // also NaN
    return std::uint8_t(std::min(255.0, std::floor(y + 0.5)));
}

std::vector<std::uint8_t> windowImage(const SliceImage& image, const WindowLevel& wl) {
    std::vector<std::uint8_t> gray(std::size_t(image.width) * std::size_t(image.height), 0);
    parallelFor(image.height, [&](std::int64_t y) {
        const std::size_t row = std::size_t(y) * std::size_t(image.width);
        for (std::size_t x = 0; x < std::size_t(image.width); ++x) {
            if (image.mask[row + x])
                gray[row + x] = applyWindow(double(image.values[row + x]), wl);
        }
    });
    return gray;
}

}  // namespace lucent::mpr
