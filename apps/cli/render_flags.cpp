#include "render_flags.h"

#include <lucent/render/renderer.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>

namespace lucent::cli {

namespace {
Error usage(std::string message) {
    return makeError(ErrorCode::InvalidArgument, std::move(message));
}

Result<void> checkNonNegative(const std::optional<double>& v, const char* flag) {
    if (v && (!(*v >= 0) || !std::isfinite(*v)))
        return usage(std::string(flag) + " must be a non-negative number");
    return {};
}
}  // namespace

Result<std::vector<double>> parseNumberList(std::string_view text, std::string_view option) {
    std::vector<double> out;
    std::size_t pos = 0;
    while (pos <= text.size()) {
        const std::size_t comma = std::min(text.find(',', pos), text.size());
        std::string item(text.substr(pos, comma - pos));
        item.erase(0, item.find_first_not_of(' '));
        item.erase(item.find_last_not_of(' ') + 1);
        double v = 0;
        const auto res = std::from_chars(item.data(), item.data() + item.size(), v);
        if (item.empty() || res.ec != std::errc() || res.ptr != item.data() + item.size() ||
            !std::isfinite(v)) {
            return usage(std::string(option) + " expects comma-separated numbers, got '" +
                         std::string(text) + "'");
        }
        out.push_back(v);
        pos = comma + 1;
    }
    return out;
}

Result<std::pair<int, int>> parseSize(std::string_view text) {
    const std::size_t x = text.find_first_of("xX");
    auto bad = [&] {
        return usage("--size expects WxH with 1..16384 pixels per side, got '" + std::string(text) +
                     "'");
    };
    if (x == std::string_view::npos)
        return bad();
    int w = 0, h = 0;
    const auto a = std::from_chars(text.data(), text.data() + x, w);
    const auto b = std::from_chars(text.data() + x + 1, text.data() + text.size(), h);
    if (a.ec != std::errc() || a.ptr != text.data() + x || b.ec != std::errc() ||
        b.ptr != text.data() + text.size())
        return bad();
    if (w < 1 || h < 1 || w > 16384 || h > 16384)
        return bad();
    return std::pair<int, int>{w, h};
}

Result<std::array<double, 3>> parseBackground(std::string_view text) {
    LUCENT_ASSIGN_OR_RETURN(const auto list, parseNumberList(text, "--background"));
    if (list.size() != 3)
        return usage("--background expects R,G,B, got '" + std::string(text) + "'");
    const bool bytes = std::any_of(list.begin(), list.end(), [](double v) { return v > 1; });
    std::array<double, 3> c{};
    for (std::size_t i = 0; i < 3; ++i) {
        if (list[i] < 0 || list[i] > 255)
            return usage("--background components must be in 0..1 or 0..255");
        c[i] = bytes ? list[i] / 255.0 : list[i];
    }
    return c;
}

Result<render::CropBox> parseCrop(std::string_view text) {
    LUCENT_ASSIGN_OR_RETURN(const auto list, parseNumberList(text, "--crop"));
    if (list.size() != 6)
        return usage("--crop expects x0,x1,y0,y1,z0,z1 voxel indices, got '" + std::string(text) +
                     "'");
    render::CropBox box;
    for (int a = 0; a < 3; ++a) {
        const double lo = list[std::size_t(2 * a)], hi = list[std::size_t(2 * a + 1)];
        // Below 2^31 so the conversion to an index is defined (1e30 was undefined behaviour).
        if (lo != std::floor(lo) || hi != std::floor(hi) || lo < 0 || hi < lo ||
            hi > 2147483647.0) {
            return usage("--crop ranges must be whole voxel indices with lower <= upper, got '" +
                         std::string(text) + "'");
        }
        box.lower[a] = std::int64_t(lo);
        box.upper[a] = std::int64_t(hi);
    }
    return box;
}

Result<render::ClipPlane> parseClipPlane(std::string_view text) {
    LUCENT_ASSIGN_OR_RETURN(const auto v, parseNumberList(text, "--clip"));
    if (v.size() != 6)
        return usage("--clip expects px,py,pz,nx,ny,nz, got '" + std::string(text) + "'");
    render::ClipPlane p{{v[0], v[1], v[2]}, {v[3], v[4], v[5]}};
    if (!(length(p.normal) > 0))
        return usage("--clip normal must not be zero");
    return p;
}

Result<render::RenderMode> parseMode(std::string_view text) {
    if (const auto mode = render::renderModeFromString(text))
        return *mode;
    return usage("--mode must be one of " + render::renderModeNames() + ", got '" +
                 std::string(text) + "'");
}

Result<render::StandardView> parseView(std::string_view text) {
    if (const auto view = render::standardViewFromString(text))
        return *view;
    return usage("--view must be anterior, posterior, left, right, superior or inferior, got '" +
                 std::string(text) + "'");
}

Result<void> checkRenderFlags(const render::RenderOptions& o) {
    if (!(o.zoom > 0) || !std::isfinite(o.zoom))
        return usage("--zoom must be a positive number");
    if (!(o.dolly > 0) || !std::isfinite(o.dolly))
        return usage("--dolly must be a positive number");
    if (!(o.viewAngleDeg > 0 && o.viewAngleDeg < 180))
        return usage("the view angle must be in (0, 180) degrees");
    for (double a : {o.azimuthDeg, o.elevationDeg, o.rollDeg, o.shiftHu}) {
        if (!std::isfinite(a))
            return usage("angles and --shift must be finite numbers");
    }
    if (o.sampleDistanceMm < 0 || !std::isfinite(o.sampleDistanceMm))
        return usage("--sample-distance must be a positive number of mm");
    LUCENT_TRY(checkNonNegative(o.ambient, "--ambient"));
    LUCENT_TRY(checkNonNegative(o.diffuse, "--diffuse"));
    LUCENT_TRY(checkNonNegative(o.specular, "--specular"));
    LUCENT_TRY(checkNonNegative(o.specularPower, "--specular-power"));
    if (o.gradientSmoothingMm && !(*o.gradientSmoothingMm >= 0 &&
                                   *o.gradientSmoothingMm <= transfer::kMaxGradientSmoothingMm))
        return usage("--gradient-smoothing must be a number of mm from 0 to 20");
    // The library refuses a preset's default mode here too, without naming the flags.
    if (o.planes && o.mode && !render::modeDrawsPlanes(*o.mode))
        return usage("--planes works with the composite and isosurface modes");
    return {};
}

Result<void> checkSampleDistance(const Volume& volume, const render::RenderOptions& o) {
    const double stepMm = render::sampleDistanceMm(volume, o);
    const double diagonalMm = length(volume.geometry().worldBounds().extent());
    if (!(diagonalMm / stepMm <= double(render::kMaxSamplesPerRay))) {
        char msg[300];
        std::snprintf(
            msg, sizeof msg,
            "--sample-distance %g mm%s would take %.3g samples per ray across the volume's %.4g mm "
            "diagonal; the limit is %lld (use at least %.3g mm)",
            stepMm, o.reference ? " (1/8 of the step, --reference)" : "", diagonalMm / stepMm,
            diagonalMm, (long long)render::kMaxSamplesPerRay,
            diagonalMm / double(render::kMaxSamplesPerRay) * (o.reference ? 8 : 1));
        return usage(msg);
    }
    // A step longer than the whole volume samples it at most once per ray: not an image.
    if (stepMm > diagonalMm) {
        char msg[200];
        std::snprintf(
            msg, sizeof msg,
            "--sample-distance %g mm is longer than the volume's %.4g mm diagonal; use a step "
            "below it",
            stepMm, diagonalMm);
        return usage(msg);
    }
    return {};
}

}  // namespace lucent::cli
