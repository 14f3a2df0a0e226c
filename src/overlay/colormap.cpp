#include <lucent/overlay/colormap.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

namespace lucent::overlay {

namespace {

// Control points of a map at evenly spaced t; linear in between.
template <std::size_t N>
Vec3f piecewise(const std::array<std::array<float, 3>, N>& stops, float t) {
    const float x = std::clamp(t, 0.0f, 1.0f) * float(N - 1);
    const std::size_t i = std::min(static_cast<std::size_t>(x), N - 2);
    const float f = x - float(i);
    const auto& a = stops[i];
    const auto& b = stops[i + 1];
    return {a[0] + (b[0] - a[0]) * f, a[1] + (b[1] - a[1]) * f, a[2] + (b[2] - a[2]) * f};
}

constexpr std::array<std::array<float, 3>, 4> kHot = {
    {{0, 0, 0}, {0.9f, 0, 0}, {1, 0.85f, 0}, {1, 1, 1}}};
constexpr std::array<std::array<float, 3>, 5> kJet = {
    {{0, 0, 0.55f}, {0, 0.5f, 1}, {0.5f, 1, 0.5f}, {1, 0.5f, 0}, {0.55f, 0, 0}}};
constexpr std::array<std::array<float, 3>, 7> kTurbo = {{{0.19f, 0.07f, 0.23f},
                                                         {0.16f, 0.47f, 0.93f},
                                                         {0.11f, 0.83f, 0.76f},
                                                         {0.55f, 0.98f, 0.31f},
                                                         {0.95f, 0.79f, 0.18f},
                                                         {0.94f, 0.37f, 0.07f},
                                                         {0.48f, 0.02f, 0.01f}}};
constexpr std::array<std::array<float, 3>, 6> kViridis = {{{0.27f, 0.00f, 0.33f},
                                                           {0.25f, 0.26f, 0.53f},
                                                           {0.16f, 0.47f, 0.56f},
                                                           {0.13f, 0.66f, 0.52f},
                                                           {0.48f, 0.82f, 0.32f},
                                                           {0.99f, 0.91f, 0.14f}}};
constexpr std::array<std::array<float, 3>, 3> kWarm = {
    {{0.75f, 0, 0}, {1, 0.45f, 0}, {1, 1, 0.3f}}};
constexpr std::array<std::array<float, 3>, 3> kCool = {{{0, 0, 0.85f}, {0, 0.5f, 1}, {0.3f, 1, 1}}};

constexpr std::array<Colormap, 6> kAll = {Colormap::Gray,  Colormap::Hot,     Colormap::Jet,
                                          Colormap::Turbo, Colormap::Viridis, Colormap::TwoSided};

}  // namespace

const char* toString(Colormap map) {
    switch (map) {
        case Colormap::Gray:
            return "gray";
        case Colormap::Hot:
            return "hot";
        case Colormap::Jet:
            return "jet";
        case Colormap::Turbo:
            return "turbo";
        case Colormap::Viridis:
            return "viridis";
        case Colormap::TwoSided:
            return "two-sided";
    }
    return "gray";
}

std::optional<Colormap> colormapFromString(std::string_view name) {
    for (const Colormap map : kAll) {
        if (name == toString(map))
            return map;
    }
    if (name == "grey")
        return Colormap::Gray;
    return std::nullopt;
}

std::span<const Colormap> allColormaps() {
    return kAll;
}

Vec3f colorAt(Colormap map, float t) {
    switch (map) {
        case Colormap::Gray: {
            const float g = std::clamp(t, 0.0f, 1.0f);
            return {g, g, g};
        }
        case Colormap::Hot:
            return piecewise(kHot, t);
        case Colormap::Jet:
            return piecewise(kJet, t);
        case Colormap::Turbo:
            return piecewise(kTurbo, t);
        case Colormap::Viridis:
            return piecewise(kViridis, t);
        case Colormap::TwoSided:
            return t >= 0 ? piecewise(kWarm, t) : piecewise(kCool, -t);
    }
    return {0, 0, 0};
}

Result<void> validate(const OverlayStyle& style) {
    if (!(std::isfinite(style.low) && std::isfinite(style.high) && style.low < style.high)) {
        return makeError(ErrorCode::InvalidArgument,
                         "overlay range must be two finite numbers, low below high");
    }
    if (style.colormap == Colormap::TwoSided && style.low < 0) {
        return makeError(ErrorCode::InvalidArgument,
                         "a two-sided overlay range is a magnitude: 0 <= low < high");
    }
    if (!(style.opacity >= 0 && style.opacity <= 1)) {
        return makeError(ErrorCode::InvalidArgument, "overlay opacity must be in 0..1");
    }
    return {};
}

Rgba classify(const OverlayStyle& style, double value) {
    if (std::isnan(value))
        return {};
    const bool twoSided = style.colormap == Colormap::TwoSided;
    const double magnitude = twoSided ? std::fabs(value) : value;
    if (magnitude < style.low)
        return {};
    float t = static_cast<float>((magnitude - style.low) / (style.high - style.low));
    t = std::min(t, 1.0f);
    if (twoSided && value < 0)
        t = -t;
    return {colorAt(style.colormap, t), style.opacity};
}

}  // namespace lucent::overlay
