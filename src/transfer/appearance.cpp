#include <lucent/core/text_file.h>
#include <lucent/transfer/appearance.h>
#include <lucent/transfer/lookup_table.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "transfer/srgb_encoder.h"

namespace lucent::transfer {

using nlohmann::json;

double srgbToLinear(double c) {
    c = std::clamp(c, 0.0, 1.0);
    return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}

double linearToSrgb(double c) {
    c = std::clamp(c, 0.0, 1.0);
    return c <= 0.0031308 ? c * 12.92 : 1.055 * std::pow(c, 1.0 / 2.4) - 0.055;
}

SrgbByteEncoder::SrgbByteEncoder() {
    for (int k = 1; k <= 255; ++k) {
        // The exact midpoint rounds up (lround), so the threshold is where the encoded
        // value reaches it: bisection on linearToSrgb itself down to adjacent doubles.
        double lo = 0, hi = 1;
        while (std::nextafter(lo, hi) < hi) {
            const double mid = lo + 0.5 * (hi - lo);
            if (std::clamp(linearToSrgb(mid), 0.0, 1.0) * 255.0 >= k - 0.5) {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        thresholds_[std::size_t(k - 1)] = hi;
    }
    thresholds_[255] = std::numeric_limits<double>::infinity();  // ends every scan below 1
    for (int b = 0; b < kBuckets; ++b) {
        const double lower = double(b) / kBuckets;
        start_[std::size_t(b)] = static_cast<std::uint8_t>(
            std::upper_bound(thresholds_.begin(), thresholds_.begin() + 255, lower) -
            thresholds_.begin());
    }
}

const SrgbByteEncoder& SrgbByteEncoder::instance() {
    static const SrgbByteEncoder encoder;
    return encoder;
}

std::uint8_t linearToSrgbByte(double c) {
    return SrgbByteEncoder::instance()(c);
}

void Appearance::shift(double dx) {
    scalarOpacity.shift(dx);
    color.shift(dx);
    if (window) {
        window->lower += dx;
        window->upper += dx;
    }
    for (auto& iso : isosurfaces) iso.value += dx;
}

Appearance Appearance::resolvedFor(const ValueRange& range) const {
    if (!relativeToRange)
        return *this;
    Appearance a = *this;
    a.relativeToRange = false;
    const double span = range.max > range.min ? range.max - range.min : 1.0;
    auto map = [&](double f) { return range.min + f * span; };
    std::vector<PiecewiseFunction::Point> op;
    for (auto p : scalarOpacity.points()) op.push_back({map(p.x), p.y});
    a.scalarOpacity = PiecewiseFunction(op);
    std::vector<ColorTransferFunction::Point> col;
    for (auto p : color.points()) col.push_back({map(p.x), p.rgb});
    a.color = ColorTransferFunction(col);
    // Gradient magnitudes scale with the range too (fraction of range per mm).
    std::vector<PiecewiseFunction::Point> go;
    for (auto p : gradientOpacity.points()) go.push_back({p.x * span, p.y});
    a.gradientOpacity = PiecewiseFunction(go);
    if (window)
        a.window = ValueInterval{map(window->lower), map(window->upper)};
    for (auto& iso : a.isosurfaces) iso.value = map(iso.value);
    return a;
}

std::vector<ValueInterval> Appearance::visibleValueRanges() const {
    return scalarOpacity.positiveRanges();
}

ValueInterval Appearance::projectionWindow() const {
    if (window)
        return *window;
    // From the first value with opacity > 0 to the first value reaching the maximum opacity.
    const auto& pts = scalarOpacity.points();
    if (pts.empty())
        return {0, 1};
    double maxY = 0;
    for (auto p : pts) maxY = std::max(maxY, p.y);
    double lo = pts.front().x, hi = pts.back().x;
    for (std::size_t i = 0; i < pts.size(); ++i) {
        if (pts[i].y > 0) {
            lo = i > 0 ? pts[i - 1].x : pts[i].x;
            break;
        }
    }
    for (auto p : pts) {
        if (p.y >= maxY) {
            hi = p.x;
            break;
        }
    }
    if (!(hi > lo))
        hi = lo + 1;
    return {lo, hi};
}

// ---- JSON ------------------------------------------------------------------------------

namespace {

struct Parser {
    std::filesystem::path source;
    std::optional<Error> error;

    bool fail(const std::string& message) {
        if (!error)
            error = makeError(ErrorCode::InvalidFormat, message, source);
        return false;
    }
    bool number(const json& j, const std::string& what, double& out) {
        if (!j.is_number())
            return fail(what + " must be a number");
        out = j.get<double>();
        if (!std::isfinite(out))
            return fail(what + " must be finite");
        return true;
    }
    bool numberArray(const json& j, std::size_t n, const std::string& what, double* out) {
        if (!j.is_array() || j.size() != n)
            return fail(what + " must be a list of " + std::to_string(n) + " numbers");
        for (std::size_t i = 0; i < n; ++i) {
            if (!number(j[i], what, out[i]))
                return false;
        }
        return true;
    }
    bool unitColour(const std::array<double, 3>& rgb, const std::string& what) {
        for (double c : rgb) {
            if (c < 0 || c > 1)
                return fail(what + " components must be in 0..1");
        }
        return true;
    }
    // Points go in increasing order of value: the function would otherwise sort them and drop
    // repeated values without a word, which is not what the file says.
    bool increasing(const std::string& what, std::size_t index, double x, double previous) {
        if (index == 0 || x > previous)
            return true;
        char at[160];
        std::snprintf(at, sizeof at, " point %zu has value %g, not above the previous point's %g",
                      index + 1, x, previous);
        return fail(what + at + " (points must be in increasing order of value)");
    }
    bool piecewise(const json& j, const std::string& what, PiecewiseFunction& out, bool unitY) {
        if (!j.is_array())
            return fail(what + " must be a list of [x, y] points");
        std::vector<PiecewiseFunction::Point> pts;
        for (const auto& p : j) {
            double xy[2];
            if (!numberArray(p, 2, what + " point", xy))
                return false;
            if (unitY && (xy[1] < 0 || xy[1] > 1))
                return fail(what + " values must be in 0..1");
            if (!pts.empty() && !increasing(what, pts.size(), xy[0], pts.back().x))
                return false;
            pts.push_back({xy[0], xy[1]});
        }
        out = PiecewiseFunction(pts);
        return true;
    }
    bool colour(const json& j, ColorTransferFunction& out) {
        if (!j.is_array())
            return fail("\"color\" must be a list of [x, r, g, b] points");
        std::vector<ColorTransferFunction::Point> pts;
        for (const auto& p : j) {
            double v[4];
            if (!numberArray(p, 4, "\"color\" point", v))
                return false;
            ColorTransferFunction::Point cp{v[0], {v[1], v[2], v[3]}};
            if (!unitColour(cp.rgb, "\"color\""))
                return false;
            if (!pts.empty() && !increasing("\"color\"", pts.size(), cp.x, pts.back().x))
                return false;
            pts.push_back(cp);
        }
        out = ColorTransferFunction(pts);
        return true;
    }
};

const char* const kModes[] = {"", "composite", "mip", "minip", "average", "isosurface"};

}  // namespace

Result<Appearance> appearanceFromJson(std::string_view text, const std::filesystem::path& source) {
    LUCENT_TRY(checkJsonText(text, source));
    const json j = json::parse(text.begin(), text.end(), nullptr, false);
    if (j.is_discarded())
        return makeError(ErrorCode::InvalidFormat, "not valid JSON", source);
    if (!j.is_object())
        return makeError(ErrorCode::InvalidFormat, "a transfer function must be a JSON object",
                         source);
    Parser p{source, {}};
    Appearance a;
    for (auto it = j.begin(); it != j.end(); ++it) {
        const std::string& key = it.key();
        const json& v = it.value();
        if (key == "name" || key == "description" || key == "mode") {
            if (!v.is_string()) {
                p.fail("\"" + key + "\" must be a string");
                break;
            }
            if (key == "name")
                a.name = v.get<std::string>();
            if (key == "description")
                a.description = v.get<std::string>();
            if (key == "mode") {
                a.defaultMode = v.get<std::string>();
                if (std::find(std::begin(kModes), std::end(kModes), a.defaultMode) ==
                    std::end(kModes)) {
                    p.fail("\"mode\" must be composite, mip, minip, average or isosurface, got '" +
                           a.defaultMode + "'");
                }
            }
        } else if (key == "units") {
            if (!v.is_string() || (v != "value" && v != "fraction")) {
                p.fail("\"units\" must be \"value\" or \"fraction\"");
            } else {
                a.relativeToRange = v == "fraction";
            }
        } else if (key == "scalarOpacity") {
            p.piecewise(v, "\"scalarOpacity\"", a.scalarOpacity, true);
        } else if (key == "color") {
            p.colour(v, a.color);
        } else if (key == "gradientOpacity") {
            p.piecewise(v, "\"gradientOpacity\"", a.gradientOpacity, true);
        } else if (key == "referenceStepMm") {
            if (p.number(v, "\"referenceStepMm\"", a.referenceStepMm) && !(a.referenceStepMm > 0)) {
                p.fail("\"referenceStepMm\" must be positive");
            }
        } else if (key == "depthCueMm") {
            if (p.number(v, "\"depthCueMm\"", a.depthCueMm) && !(a.depthCueMm >= 0)) {
                p.fail("\"depthCueMm\" must not be negative");
            }
        } else if (key == "gradientSmoothingMm") {
            if (p.number(v, "\"gradientSmoothingMm\"", a.gradientSmoothingMm) &&
                !(a.gradientSmoothingMm >= 0 && a.gradientSmoothingMm <= kMaxGradientSmoothingMm)) {
                p.fail("\"gradientSmoothingMm\" must be from 0 to 20 (mm)");
            }
        } else if (key == "window") {
            double w[2];
            if (p.numberArray(v, 2, "\"window\"", w)) {
                if (!(w[1] > w[0])) {
                    p.fail("\"window\" must be [lower, upper] with upper > lower");
                } else {
                    a.window = ValueInterval{w[0], w[1]};
                }
            }
        } else if (key == "shading") {
            if (!v.is_object()) {
                p.fail("\"shading\" must be an object");
                break;
            }
            for (auto s = v.begin(); s != v.end(); ++s) {
                if (s.key() == "enabled") {
                    if (!s.value().is_boolean()) {
                        p.fail("\"shading.enabled\" must be true or false");
                    } else {
                        a.shading.enabled = s.value().get<bool>();
                    }
                    continue;
                }
                double* target = s.key() == "ambient"         ? &a.shading.ambient
                                 : s.key() == "diffuse"       ? &a.shading.diffuse
                                 : s.key() == "specular"      ? &a.shading.specular
                                 : s.key() == "specularPower" ? &a.shading.specularPower
                                                              : nullptr;
                if (!target) {
                    p.fail("unknown key \"shading." + s.key() + "\"");
                } else if (p.number(s.value(), "\"shading." + s.key() + "\"", *target) &&
                           *target < 0) {
                    p.fail("\"shading." + s.key() + "\" must not be negative");
                }
            }
        } else if (key == "isosurfaces") {
            if (!v.is_array()) {
                p.fail("\"isosurfaces\" must be a list of objects");
                break;
            }
            for (const auto& s : v) {
                IsoSurfaceStyle iso;
                if (!s.is_object() || !s.contains("value")) {
                    p.fail("each isosurface needs a \"value\"");
                    break;
                }
                p.number(s["value"], "isosurface \"value\"", iso.value);
                if (s.contains("color") &&
                    p.numberArray(s["color"], 3, "isosurface \"color\"", iso.rgb.data())) {
                    p.unitColour(iso.rgb, "isosurface \"color\"");
                }
                if (s.contains("opacity") &&
                    p.number(s["opacity"], "isosurface \"opacity\"", iso.opacity) &&
                    (iso.opacity < 0 || iso.opacity > 1)) {
                    p.fail("isosurface \"opacity\" must be in 0..1");
                }
                a.isosurfaces.push_back(iso);
            }
        } else {
            p.fail("unknown key \"" + key + "\"");
        }
        if (p.error)
            break;
    }
    if (!p.error && a.scalarOpacity.empty())
        p.fail("\"scalarOpacity\" is required and must have points");
    if (p.error)
        return *p.error;
    return a;
}

Result<Appearance> loadAppearanceFile(const std::filesystem::path& path) {
    LUCENT_ASSIGN_OR_RETURN(const std::string text, readTextFile(path, "transfer function file"));
    return appearanceFromJson(text, path);
}

std::string appearanceToJson(const Appearance& a) {
    json j = json::object();
    if (!a.name.empty())
        j["name"] = a.name;
    if (!a.description.empty())
        j["description"] = a.description;
    if (!a.defaultMode.empty())
        j["mode"] = a.defaultMode;
    j["units"] = a.relativeToRange ? "fraction" : "value";
    j["referenceStepMm"] = a.referenceStepMm;
    json op = json::array();
    for (auto p : a.scalarOpacity.points()) op.push_back({p.x, p.y});
    j["scalarOpacity"] = op;
    json col = json::array();
    for (auto p : a.color.points()) col.push_back({p.x, p.rgb[0], p.rgb[1], p.rgb[2]});
    j["color"] = col;
    if (!a.gradientOpacity.empty()) {
        json go = json::array();
        for (auto p : a.gradientOpacity.points()) go.push_back({p.x, p.y});
        j["gradientOpacity"] = go;
    }
    j["shading"] = {{"enabled", a.shading.enabled},
                    {"ambient", a.shading.ambient},
                    {"diffuse", a.shading.diffuse},
                    {"specular", a.shading.specular},
                    {"specularPower", a.shading.specularPower}};
    if (a.window)
        j["window"] = {a.window->lower, a.window->upper};
    if (a.depthCueMm > 0)
        j["depthCueMm"] = a.depthCueMm;
    if (a.gradientSmoothingMm > 0)
        j["gradientSmoothingMm"] = a.gradientSmoothingMm;
    if (!a.isosurfaces.empty()) {
        json isos = json::array();
        for (const auto& iso : a.isosurfaces) {
            isos.push_back({{"value", iso.value}, {"color", iso.rgb}, {"opacity", iso.opacity}});
        }
        j["isosurfaces"] = isos;
    }
    // A name set in code may hold bytes that are not UTF-8, which dump() would throw on; they
    // are written as U+FFFD instead.
    return j.dump(2, ' ', false, json::error_handler_t::replace);
}

// ---- Baked lookup table ----------------------------------------------------------------

BakedLookupTable BakedLookupTable::bake(const Appearance& a, double stepMm, int size) {
    LUCENT_CHECK(size >= 2);
    BakedLookupTable t;
    double lo = a.scalarOpacity.minX(), hi = a.scalarOpacity.maxX();
    if (!a.color.empty()) {
        lo = std::min(lo, a.color.minX());
        hi = std::max(hi, a.color.maxX());
    }
    if (!(hi > lo))
        hi = lo + 1;
    t.lower_ = lo;
    t.upper_ = hi;
    t.invBin_ = float((size - 1) / (hi - lo));
    t.rgba_.resize(static_cast<std::size_t>(size));
    for (int i = 0; i < size; ++i) {
        const double v = lo + (hi - lo) * i / (size - 1);
        const auto c = a.color.evaluate(v);
        const double alpha = correctOpacity(a.scalarOpacity.evaluate(v), stepMm, a.referenceStepMm);
        t.rgba_[static_cast<std::size_t>(i)] = {float(srgbToLinear(c[0])),
                                                float(srgbToLinear(c[1])),
                                                float(srgbToLinear(c[2])), float(alpha)};
    }
    return t;
}

}  // namespace lucent::transfer
