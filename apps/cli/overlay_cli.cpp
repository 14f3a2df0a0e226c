#include "overlay_cli.h"

#include <lucent/overlay/default_style.h>
#include <lucent/segment/label_map.h>

#include <algorithm>
#include <cmath>

#include "companion_input.h"

namespace lucent::cli {

namespace {

// "a,b" -> two finite numbers.
Result<std::pair<double, double>> parsePair(const std::string& text, const std::string& option) {
    const auto comma = text.find(',');
    char* end1 = nullptr;
    char* end2 = nullptr;
    const std::string first = text.substr(0, comma);
    const std::string second = comma == std::string::npos ? "" : text.substr(comma + 1);
    const double a = std::strtod(first.c_str(), &end1);
    const double b = std::strtod(second.c_str(), &end2);
    if (first.empty() || second.empty() || *end1 || *end2 || !std::isfinite(a) ||
        !std::isfinite(b)) {
        return makeError(ErrorCode::InvalidArgument,
                         option + " takes two numbers separated by a comma, got '" + text + "'");
    }
    return std::pair{a, b};
}

// The layer's style over the overlay's defaults (overlay::defaultStyleFor).
Result<overlay::OverlayStyle> resolveStyle(const scene::OverlayLayer& layer, const Volume& volume) {
    overlay::OverlayStyle style = overlay::defaultStyleFor(volume);
    if (!layer.colormap.empty()) {
        const auto map = overlay::colormapFromString(layer.colormap);
        if (!map)
            return makeError(ErrorCode::InvalidArgument,
                             "unknown overlay colour map '" + layer.colormap + "'");
        style.colormap = *map;
    }
    if (layer.range) {
        style.low = layer.range->first;
        style.high = layer.range->second;
    }
    style.opacity = layer.opacity;
    if (auto ok = overlay::validate(style); !ok) {
        return makeError(ErrorCode::InvalidArgument, "--overlay: " + ok.error().message);
    }
    return style;
}

}  // namespace

void addOverlayOptions(CLI::App& command, OverlayOptions& o) {
    command.add_option("--overlay", o.file,
                       "A second volume fused over INPUT (PET, a statistical map, another "
                       "series), in any grid: resampled linearly in world space");
    command.add_option("--overlay-range", o.range,
                       "LO,HI: values below LO are transparent, LO..HI span the colour map "
                       "(two-sided: magnitudes); default 40 % to 100 % of the 99.5th percentile of "
                       "the non-zero magnitudes");
    command.add_option("--overlay-window", o.window, "W,L: the same range as width and level");
    std::string names;
    for (const auto m : overlay::allColormaps())
        names += (names.empty() ? "" : "|") + std::string(toString(m));
    command.add_option("--overlay-colormap", o.colormap,
                       names + " (default hot, or two-sided when the overlay has both signs)");
    command.add_option("--overlay-opacity", o.opacity, "Overlay opacity, 0..1")
        ->default_val(0.5)
        ->check(CLI::Range(0.0, 1.0));
}

Result<scene::OverlayLayer> toOverlayLayer(const OverlayOptions& o) {
    scene::OverlayLayer layer;
    layer.path = o.file;
    if (!o.colormap.empty()) {
        if (!overlay::colormapFromString(o.colormap)) {
            std::string names;
            for (const auto m : overlay::allColormaps()) names += std::string(" ") + toString(m);
            return makeError(ErrorCode::InvalidArgument, "--overlay-colormap must be one of" +
                                                             names + ", got '" + o.colormap + "'");
        }
        layer.colormap = o.colormap;
    }
    if (!o.range.empty() && !o.window.empty()) {
        return makeError(ErrorCode::InvalidArgument,
                         "give --overlay-range or --overlay-window, not both");
    }
    if (!o.range.empty()) {
        LUCENT_ASSIGN_OR_RETURN(layer.range, parsePair(o.range, "--overlay-range"));
    } else if (!o.window.empty()) {
        LUCENT_ASSIGN_OR_RETURN(const auto wl, parsePair(o.window, "--overlay-window"));
        layer.range = std::pair{wl.second - wl.first / 2, wl.second + wl.first / 2};
    }
    layer.opacity = o.opacity;
    // What can be checked without the overlay's values: the range and opacity.
    overlay::OverlayStyle style;
    if (layer.range) {
        style.low = layer.range->first;
        style.high = layer.range->second;
    }
    if (!layer.colormap.empty())
        style.colormap = *overlay::colormapFromString(layer.colormap);
    style.opacity = layer.opacity;
    if (auto ok = overlay::validate(style); !ok) {
        return makeError(ErrorCode::InvalidArgument, "--overlay: " + ok.error().message);
    }
    return layer;
}

Result<Overlay> loadOverlayLayer(const scene::OverlayLayer& layer,
                                 const InputOptions& input,
                                 const Volume& anatomy) {
    Overlay o;
    LUCENT_ASSIGN_OR_RETURN(o.volume, loadCompanion(layer.path, input));
    LUCENT_ASSIGN_OR_RETURN(o.style, resolveStyle(layer, o.volume));
    o.overlaps = segment::overlaps(anatomy.geometry(), o.volume.geometry());
    if (!o.overlaps) {
        warn(layer.path + ": does not overlap " + input.input +
             " in patient space (check both files' origin and direction)");
    }
    return o;
}

Result<Overlay> loadOverlay(const OverlayOptions& options,
                            const InputOptions& input,
                            const Volume& anatomy) {
    LUCENT_ASSIGN_OR_RETURN(const scene::OverlayLayer layer, toOverlayLayer(options));
    return loadOverlayLayer(layer, input, anatomy);
}

}  // namespace lucent::cli
