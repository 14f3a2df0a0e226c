#include "overlay_cli.h"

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

Result<overlay::OverlayStyle> resolveStyle(const OverlayOptions& o, const Volume& volume) {
    overlay::OverlayStyle style;
    const ValueRange r = volume.range();
    const bool signedValues = r.min < 0 && r.max > 0;
    if (o.colormap.empty()) {
        style.colormap = signedValues ? overlay::Colormap::TwoSided : overlay::Colormap::Hot;
    } else {
        const auto map = overlay::colormapFromString(o.colormap);
        if (!map) {
            std::string names;
            for (const auto m : overlay::allColormaps()) names += std::string(" ") + toString(m);
            return makeError(ErrorCode::InvalidArgument, "--overlay-colormap must be one of" +
                                                             names + ", got '" + o.colormap + "'");
        }
        style.colormap = *map;
    }
    if (!o.range.empty() && !o.window.empty()) {
        return makeError(ErrorCode::InvalidArgument,
                         "give --overlay-range or --overlay-window, not both");
    }
    if (!o.range.empty()) {
        LUCENT_ASSIGN_OR_RETURN(const auto lohi, parsePair(o.range, "--overlay-range"));
        style.low = lohi.first;
        style.high = lohi.second;
    } else if (!o.window.empty()) {
        LUCENT_ASSIGN_OR_RETURN(const auto wl, parsePair(o.window, "--overlay-window"));
        style.low = wl.second - wl.first / 2;
        style.high = wl.second + wl.first / 2;
    } else {
        const double top = std::max(std::fabs(r.min), std::fabs(r.max));
        style.low = 0.25 * top;
        style.high = top > 0 ? top : 1;
    }
    style.opacity = o.opacity;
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
                       "(two-sided: magnitudes); default 25 % to 100 % of the largest magnitude");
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

Result<Overlay> loadOverlay(const OverlayOptions& options,
                            const InputOptions& input,
                            const Volume& anatomy) {
    Overlay o;
    LUCENT_ASSIGN_OR_RETURN(o.volume, loadCompanion(options.file, input));
    LUCENT_ASSIGN_OR_RETURN(o.style, resolveStyle(options, o.volume));
    if (!segment::overlaps(anatomy.geometry(), o.volume.geometry())) {
        warn(options.file + ": does not overlap " + input.input +
             " in patient space (check both files' origin and direction)");
    }
    return o;
}

}  // namespace lucent::cli
