#include <lucent/core/text_file.h>
#include <lucent/render/render_options.h>
#include <lucent/render/renderer.h>
#include <lucent/transfer/presets.h>
#include <lucent/volume/modality_guess.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

namespace lucent::render {

using nlohmann::json;

namespace {
Error usage(std::string message) {
    return makeError(ErrorCode::InvalidArgument, std::move(message));
}

std::string joinModes() {
    return "composite, mip, minip, average, isosurface";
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
    auto list = parseNumberList(text, "--background");
    if (!list)
        return std::move(list).error();
    if (list->size() != 3)
        return usage("--background expects R,G,B, got '" + std::string(text) + "'");
    const bool bytes = std::any_of(list->begin(), list->end(), [](double v) { return v > 1; });
    std::array<double, 3> c{};
    for (int i = 0; i < 3; ++i) {
        const double v = (*list)[std::size_t(i)];
        if (v < 0 || v > 255)
            return usage("--background components must be in 0..1 or 0..255");
        c[std::size_t(i)] = bytes ? v / 255.0 : v;
    }
    return c;
}

Result<CropBox> parseCrop(std::string_view text) {
    auto list = parseNumberList(text, "--crop");
    if (!list)
        return std::move(list).error();
    if (list->size() != 6)
        return usage("--crop expects x0,x1,y0,y1,z0,z1 voxel indices, got '" + std::string(text) +
                     "'");
    CropBox box;
    for (int a = 0; a < 3; ++a) {
        const double lo = (*list)[std::size_t(2 * a)], hi = (*list)[std::size_t(2 * a + 1)];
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

Result<ClipPlane> parseClipPlane(std::string_view text) {
    auto list = parseNumberList(text, "--clip");
    if (!list)
        return std::move(list).error();
    if (list->size() != 6)
        return usage("--clip expects px,py,pz,nx,ny,nz, got '" + std::string(text) + "'");
    const auto& v = *list;
    ClipPlane p{{v[0], v[1], v[2]}, {v[3], v[4], v[5]}};
    if (!(length(p.normal) > 0))
        return usage("--clip normal must not be zero");
    return p;
}

namespace {

Result<transfer::Appearance> chooseAppearance(const Volume& volume,
                                              const ValueRange& range,
                                              const RenderOptions& o,
                                              std::string& presetName) {
    if (o.appearance)
        return *o.appearance;
    if (!o.tfPath.empty())
        return transfer::loadAppearanceFile(o.tfPath);
    presetName = o.preset.empty() ? transfer::autoPresetName(volume, range) : o.preset;
    return transfer::loadPreset(presetName);
}

Result<void> checkPositive(const std::optional<double>& v, const char* name) {
    if (v && (!(*v >= 0) || !std::isfinite(*v)))
        return usage(std::string(name) + " must be a non-negative number");
    return {};
}

}  // namespace

Camera cameraFor(const Volume& volume, const RenderOptions& o, double extraAzimuthDeg) {
    const double aspect = double(o.width) / double(o.height);
    if (o.camera) {
        Camera cam = *o.camera;
        cam.azimuth(extraAzimuthDeg);
        return cam;
    }
    CameraSpec spec;
    spec.view = standardViewFromString(o.view).value_or(StandardView::Anterior);
    spec.azimuthDeg = o.azimuthDeg + extraAzimuthDeg;
    spec.elevationDeg = o.elevationDeg;
    spec.rollDeg = o.rollDeg;
    spec.zoom = o.zoom;
    spec.dolly = o.dolly;
    spec.parallel = o.parallel;
    spec.viewAngleDeg = o.viewAngleDeg;
    spec.fitForTurntable = o.fitForTurntable;
    return makeCamera(volume.geometry().worldBounds(), spec, aspect);
}

Result<SceneSetup> buildScene(std::shared_ptr<const Volume> volume, const RenderOptions& o) {
    if (!volume)
        return usage("no volume to render");
    if (o.width < 1 || o.height < 1 || o.width > 16384 || o.height > 16384) {
        return usage("image size must be 1..16384 pixels per side");
    }
    if (!standardViewFromString(o.view)) {
        return usage(
            "--view must be anterior, posterior, left, right, superior or inferior, got '" +
            o.view + "'");
    }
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
    if (o.sampleDistanceMm < 0 || !std::isfinite(o.sampleDistanceMm)) {
        return usage("--sample-distance must be a positive number of mm");
    }
    LUCENT_TRY(checkPositive(o.ambient, "--ambient"));
    LUCENT_TRY(checkPositive(o.diffuse, "--diffuse"));
    LUCENT_TRY(checkPositive(o.specular, "--specular"));
    LUCENT_TRY(checkPositive(o.specularPower, "--specular-power"));

    SceneSetup setup;
    // One pass over the voxels serves the preset pick, fractions of the range and the planes.
    const ValueRange range = volume->range();
    auto appearance = chooseAppearance(*volume, range, o, setup.presetName);
    if (!appearance)
        return std::move(appearance).error();
    transfer::Appearance app = appearance->resolvedFor(range);
    app.shift(o.shiftHu);
    if (o.noShade)
        app.shading.enabled = false;
    if (o.ambient)
        app.shading.ambient = *o.ambient;
    if (o.diffuse)
        app.shading.diffuse = *o.diffuse;
    if (o.specular)
        app.shading.specular = *o.specular;
    if (o.specularPower)
        app.shading.specularPower = *o.specularPower;

    Scene& s = setup.scene;
    const std::string modeName =
        !o.mode.empty() ? o.mode : (!app.defaultMode.empty() ? app.defaultMode : "composite");
    const auto mode = renderModeFromString(modeName);
    if (!mode)
        return usage("--mode must be one of " + joinModes() + ", got '" + modeName + "'");
    s.mode = *mode;
    for (std::size_t i = 0; i < o.isoValues.size(); ++i) {
        transfer::IsoSurfaceStyle iso;
        iso.value = o.isoValues[i];
        iso.rgb = app.color.evaluate(iso.value);
        s.isosurfaces.push_back(iso);
    }
    std::sort(s.isosurfaces.begin(), s.isosurfaces.end(),
              [](auto& a, auto& b) { return a.value < b.value; });
    for (std::size_t i = 0; i + 1 < s.isosurfaces.size(); ++i) s.isosurfaces[i].opacity = 0.5;
    if (s.mode == RenderMode::Isosurface && s.isosurfaces.empty() && app.isosurfaces.empty()) {
        return usage("isosurface mode needs --iso VALUE (this appearance defines no isosurfaces)");
    }
    s.appearance = std::move(app);
    s.volume = std::move(volume);
    s.camera = cameraFor(*s.volume, o);
    s.quality.sampleDistanceMm = o.sampleDistanceMm;
    s.quality.interpolation = o.interpolation;
    s.quality.jitter = o.jitter;
    s.quality.earlyTerminationOpacity = o.earlyTerminationOpacity;
    s.crop = o.crop;
    s.clipPlanes = o.clipPlanes;
    s.background = o.background;
    s.transparentBackground = o.transparent;
    if (o.planes) {
        if (s.mode != RenderMode::Composite && s.mode != RenderMode::Isosurface) {
            return usage("--planes works with the composite and isosurface modes");
        }
        OrthogonalPlanes planes;
        planes.pointMm = o.planesPointMm.value_or(s.volume->geometry().worldBounds().center());
        if (o.planesWindow) {
            planes.window = *o.planesWindow;
        } else {
            const bool ct = guessModality(*s.volume, range).modality == "CT";
            planes.window = ct ? transfer::ValueInterval{40 - 200, 40 + 200}
                               : transfer::ValueInterval{range.min, range.max};
        }
        planes.volume = !o.planesOnly;
        s.planes = planes;
    }

    setup.params.width = o.width;
    setup.params.height = o.height;
    setup.params.threads = o.threads;
    setup.params.reference = o.reference;
    // The renderer refuses this too; here the message can name the option.
    const double stepMm = effectiveSampleDistanceMm(s, setup.params);
    const double diagonalMm = length(s.volume->geometry().worldBounds().extent());
    if (!(diagonalMm / stepMm <= double(kMaxSamplesPerRay))) {
        char msg[300];
        std::snprintf(
            msg, sizeof msg,
            "--sample-distance %g mm%s would take %.3g samples per ray across the volume's %.4g mm "
            "diagonal; the limit is %lld (use at least %.3g mm)",
            stepMm, o.reference ? " (1/8 of the step, --reference)" : "", diagonalMm / stepMm,
            diagonalMm, (long long)kMaxSamplesPerRay,
            diagonalMm / double(kMaxSamplesPerRay) * (o.reference ? 8 : 1));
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
    return setup;
}

// ---- scene files -------------------------------------------------------------------------

namespace {
json vec(const Vec3d& v) {
    return json::array({v.x, v.y, v.z});
}

struct Reader {
    std::filesystem::path source;
    std::optional<Error> error;
    void fail(const std::string& m) {
        if (!error)
            error = makeError(ErrorCode::InvalidFormat, m, source);
    }
    bool num(const json& j, const char* key, double& out) {
        if (!j.contains(key))
            return false;
        if (!j[key].is_number()) {
            fail(std::string("\"") + key + "\" must be a number");
            return false;
        }
        out = j[key].get<double>();
        return true;
    }
    bool vec3(const json& j, const char* key, Vec3d& out) {
        if (!j.contains(key))
            return false;
        const json& v = j[key];
        if (!v.is_array() || v.size() != 3 || !v[0].is_number() || !v[1].is_number() ||
            !v[2].is_number()) {
            fail(std::string("\"") + key + "\" must be a list of three numbers");
            return false;
        }
        out = {v[0].get<double>(), v[1].get<double>(), v[2].get<double>()};
        return true;
    }
    void boolean(const json& j, const char* key, bool& out) {
        if (!j.contains(key))
            return;
        if (!j[key].is_boolean())
            return fail(std::string("\"") + key + "\" must be true or false");
        out = j[key].get<bool>();
    }
    void string(const json& j, const char* key, std::string& out) {
        if (!j.contains(key))
            return;
        if (!j[key].is_string())
            return fail(std::string("\"") + key + "\" must be a string");
        out = j[key].get<std::string>();
    }
};
}  // namespace

// A relative input path is relative to the scene file's folder; a scene of an older version
// (relative to the working directory it was saved in) still loads when only that path exists.
static std::string resolveInputPath(const std::string& input, const std::filesystem::path& scene) {
    if (input.empty() || std::filesystem::path(input).is_absolute() || scene.empty())
        return input;
    const std::filesystem::path besideScene = (scene.parent_path() / input).lexically_normal();
    std::error_code ec;
    if (!std::filesystem::exists(besideScene, ec) && std::filesystem::exists(input, ec))
        return input;
    return besideScene.string();
}

std::string sceneToJson(const RenderOptions& o, const SceneSetup& setup) {
    const Scene& s = setup.scene;
    json j;
    j["lucentScene"] = 1;
    json input;
    // Absolute, so the scene renders from any working directory.
    input["path"] = o.inputPath.empty()
                        ? std::string()
                        : std::filesystem::absolute(o.inputPath).lexically_normal().string();
    input["options"] = o.readerOptions;
    j["input"] = input;
    if (!setup.presetName.empty())
        j["preset"] = setup.presetName;
    j["size"] = {setup.params.width, setup.params.height};
    j["mode"] = toString(s.mode);
    if (!s.isosurfaces.empty()) {
        json isos = json::array();
        for (const auto& iso : s.isosurfaces) isos.push_back(iso.value);
        j["iso"] = isos;
    }
    j["appearance"] = json::parse(transfer::appearanceToJson(s.appearance));
    const Camera& c = s.camera;
    j["camera"] = {{"position", vec(c.position)}, {"focalPoint", vec(c.focalPoint)},
                   {"viewUp", vec(c.viewUp)},     {"viewAngle", c.viewAngleDeg},
                   {"parallel", c.parallel},      {"parallelScale", c.parallelScale}};
    j["quality"] = {{"sampleDistanceMm", s.quality.sampleDistanceMm},
                    {"interpolation",
                     s.quality.interpolation == Interpolation::Nearest ? "nearest" : "trilinear"},
                    {"jitter", s.quality.jitter},
                    {"earlyTermination", s.quality.earlyTerminationOpacity},
                    {"reference", setup.params.reference}};
    if (s.crop) {
        j["crop"] = {s.crop->lower.x, s.crop->upper.x, s.crop->lower.y,
                     s.crop->upper.y, s.crop->lower.z, s.crop->upper.z};
    }
    if (!s.clipPlanes.empty()) {
        json planes = json::array();
        for (const auto& p : s.clipPlanes)
            planes.push_back({{"point", vec(p.pointMm)}, {"normal", vec(p.normal)}});
        j["clipPlanes"] = planes;
    }
    j["background"] = {s.background[0], s.background[1], s.background[2]};
    j["transparent"] = s.transparentBackground;
    if (s.planes) {
        j["planes"] = {{"point", vec(s.planes->pointMm)},
                       {"window", {s.planes->window.lower, s.planes->window.upper}},
                       {"volume", s.planes->volume}};
    }
    return j.dump(2) + "\n";
}

Result<RenderOptions> sceneFromJson(std::string_view text, const std::filesystem::path& source) {
    LUCENT_TRY(checkJsonText(text, source));
    const json j = json::parse(text.begin(), text.end(), nullptr, false);
    if (j.is_discarded() || !j.is_object())
        return makeError(ErrorCode::InvalidFormat, "not a JSON object", source);
    if (!j.contains("lucentScene"))
        return makeError(ErrorCode::InvalidFormat, "not a Lucent scene file (no \"lucentScene\")",
                         source);
    Reader r{source, {}};
    RenderOptions o;
    if (j.contains("input") && j["input"].is_object()) {
        r.string(j["input"], "path", o.inputPath);
        o.inputPath = resolveInputPath(o.inputPath, source);
        if (j["input"].contains("options") && j["input"]["options"].is_object()) {
            for (auto it = j["input"]["options"].begin(); it != j["input"]["options"].end(); ++it) {
                if (it.value().is_string())
                    o.readerOptions[it.key()] = it.value().get<std::string>();
            }
        }
    }
    r.string(j, "preset", o.preset);
    r.string(j, "mode", o.mode);
    if (j.contains("size")) {
        const json& s = j["size"];
        if (!s.is_array() || s.size() != 2 || !s[0].is_number_integer() ||
            !s[1].is_number_integer() || s[0].get<std::int64_t>() < 1 ||
            s[0].get<std::int64_t>() > 16384 || s[1].get<std::int64_t>() < 1 ||
            s[1].get<std::int64_t>() > 16384) {
            r.fail("\"size\" must be [width, height] with 1..16384 pixels per side");
        } else {
            o.width = s[0].get<int>();
            o.height = s[1].get<int>();
        }
    }
    if (j.contains("iso")) {
        if (!j["iso"].is_array()) {
            r.fail("\"iso\" must be a list of numbers");
        } else {
            for (const auto& v : j["iso"]) {
                if (!v.is_number()) {
                    r.fail("\"iso\" must be a list of numbers");
                    break;
                }
                o.isoValues.push_back(v.get<double>());
            }
        }
    }
    if (j.contains("appearance")) {
        auto a = transfer::appearanceFromJson(j["appearance"].dump(), source);
        if (!a)
            return std::move(a).error();
        o.appearance = *a;
    }
    if (j.contains("camera") && j["camera"].is_object()) {
        const json& c = j["camera"];
        Camera cam;
        r.vec3(c, "position", cam.position);
        r.vec3(c, "focalPoint", cam.focalPoint);
        r.vec3(c, "viewUp", cam.viewUp);
        r.num(c, "viewAngle", cam.viewAngleDeg);
        r.boolean(c, "parallel", cam.parallel);
        r.num(c, "parallelScale", cam.parallelScale);
        if (!(length(cam.focalPoint - cam.position) > 0) ||
            !(length(cross(cam.focalPoint - cam.position, cam.viewUp)) > 0)) {
            r.fail("\"camera\" position, focal point and view-up are degenerate");
        }
        o.camera = cam;
    }
    if (j.contains("quality") && j["quality"].is_object()) {
        const json& q = j["quality"];
        r.num(q, "sampleDistanceMm", o.sampleDistanceMm);
        std::string interp = "trilinear";
        r.string(q, "interpolation", interp);
        if (interp != "trilinear" && interp != "nearest")
            r.fail("\"interpolation\" must be trilinear or nearest");
        o.interpolation = interp == "nearest" ? Interpolation::Nearest : Interpolation::Trilinear;
        r.boolean(q, "jitter", o.jitter);
        r.num(q, "earlyTermination", o.earlyTerminationOpacity);
        r.boolean(q, "reference", o.reference);
    }
    if (j.contains("crop")) {
        const json& c = j["crop"];
        if (!c.is_array() || c.size() != 6) {
            r.fail("\"crop\" must be [x0, x1, y0, y1, z0, z1]");
        } else {
            CropBox box;
            for (int a = 0; a < 3; ++a) {
                if (!c[std::size_t(2 * a)].is_number_integer() ||
                    !c[std::size_t(2 * a + 1)].is_number_integer()) {
                    r.fail("\"crop\" must hold whole voxel indices");
                    break;
                }
                box.lower[a] = c[std::size_t(2 * a)].get<std::int64_t>();
                box.upper[a] = c[std::size_t(2 * a + 1)].get<std::int64_t>();
            }
            o.crop = box;
        }
    }
    if (j.contains("clipPlanes") && j["clipPlanes"].is_array()) {
        for (const auto& p : j["clipPlanes"]) {
            ClipPlane plane;
            if (!p.is_object() || !r.vec3(p, "point", plane.pointMm) ||
                !r.vec3(p, "normal", plane.normal)) {
                r.fail("each clip plane needs \"point\" and \"normal\"");
                break;
            }
            o.clipPlanes.push_back(plane);
        }
    }
    if (j.contains("background")) {
        Vec3d bg;
        if (r.vec3(j, "background", bg))
            o.background = {bg.x, bg.y, bg.z};
    }
    r.boolean(j, "transparent", o.transparent);
    if (j.contains("planes")) {
        const auto& p = j["planes"];
        Vec3d point;
        if (!p.is_object() || !r.vec3(p, "point", point) || !p.contains("window") ||
            !p["window"].is_array() || p["window"].size() != 2 || !p["window"][0].is_number() ||
            !p["window"][1].is_number()) {
            r.fail("\"planes\" needs \"point\" [x,y,z] and \"window\" [lower, upper]");
        } else {
            o.planes = true;
            o.planesPointMm = point;
            o.planesWindow =
                transfer::ValueInterval{p["window"][0].get<double>(), p["window"][1].get<double>()};
            o.planesOnly =
                p.contains("volume") && p["volume"].is_boolean() && !p["volume"].get<bool>();
        }
    }
    if (r.error)
        return *r.error;
    return o;
}

Result<RenderOptions> loadSceneFile(const std::filesystem::path& path) {
    auto text = readTextFile(path, "scene file");
    if (!text)
        return std::move(text).error();
    return sceneFromJson(*text, path);
}

}  // namespace lucent::render
