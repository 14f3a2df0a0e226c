// Colour maps for fused overlays (PET on CT, a statistical map on an MRI), and how an overlay's
// values become colour and opacity.
#pragma once

#include <lucent/core/math.h>
#include <lucent/core/result.h>

#include <optional>
#include <span>
#include <string_view>

namespace lucent::overlay {

enum class Colormap {
    Gray,
    Hot,      // black - red - yellow - white
    Jet,      // blue - cyan - yellow - red
    Turbo,    // a perceptually smoother rainbow: dark blue - cyan - green - yellow - dark red
    Viridis,  // perceptually uniform: dark purple - teal - yellow
    TwoSided  // signed values: positive hot (red - yellow), negative cool (blue - cyan)
};

const char* toString(Colormap map);
std::optional<Colormap> colormapFromString(std::string_view name);
std::span<const Colormap> allColormaps();

// Colour at t in [0, 1] (clamped). For TwoSided, t in [-1, 1]: negative is the cool side.
Vec3f colorAt(Colormap map, float t);

// How values are shown: below `low` (in magnitude, for TwoSided) a pixel is transparent, as
// niivue's cal_min and Slicer's threshold do; low..high spans the map; above high the map's end.
struct OverlayStyle {
    Colormap colormap = Colormap::Hot;
    double low = 0;
    double high = 1;
    float opacity = 0.5f;
};
Result<void> validate(const OverlayStyle& style);

// Colour and opacity of one value (NaN: outside the overlay, transparent).
struct Rgba {
    Vec3f color;
    float alpha = 0;
};
Rgba classify(const OverlayStyle& style, double value);

}  // namespace lucent::overlay
