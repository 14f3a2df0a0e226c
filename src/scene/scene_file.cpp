// The scene file JSON: the one reader and writer (CLI and viewer).
#include <lucent/core/text_file.h>
#include <lucent/endoscopy/fly_through.h>
#include <lucent/io/file_util.h>
#include <lucent/overlay/colormap.h>
#include <lucent/scene/scene_file.h>
#include <lucent/volume/denoise.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <optional>

#include "cinematic_json.h"
#include "json_reader.h"

namespace lucent::scene {

using nlohmann::json;
using render::RenderOptions;

namespace {

json vec(const Vec3d& v) {
    return json::array({v.x, v.y, v.z});
}

// A relative input path is relative to the scene file's folder; a scene of an older version
// (relative to the working directory it was saved in) still loads when only that path exists.
std::string resolveInputPath(const std::string& input, const std::filesystem::path& scene) {
    if (input.empty() || std::filesystem::path(input).is_absolute() || scene.empty())
        return input;
    const std::filesystem::path besideScene = (scene.parent_path() / input).lexically_normal();
    std::error_code ec;
    if (!std::filesystem::exists(besideScene, ec) && std::filesystem::exists(input, ec))
        return input;
    return besideScene.string();
}

// ---- writing -------------------------------------------------------------------------------

json inputJson(const SceneFile& file) {
    json input;
    // Absolute, so the scene renders from any working directory.
    input["path"] = file.inputPath.empty()
                        ? std::string()
                        : std::filesystem::absolute(file.inputPath).lexically_normal().string();
    input["options"] = io::readOptionsToMap(file.readOptions);
    return input;
}

std::string absolutePath(const std::string& path) {
    return path.empty() ? path : std::filesystem::absolute(path).lexically_normal().string();
}

void writeLayers(const SceneFile& file, json& j) {
    if (!file.segmentations.empty()) {
        json all = json::array();
        for (const SegmentationLayer& s : file.segmentations) {
            json seg;
            seg["path"] = absolutePath(s.path);
            if (!s.colors.empty())
                seg["colors"] = absolutePath(s.colors);
            seg["opacity"] = s.opacity;
            seg["outline"] = s.outline;
            seg["surfaceOpacity"] = s.surfaceOpacity;
            seg["anatomyOpacity"] = s.anatomyOpacity;
            seg["hidden"] = s.hidden;
            all.push_back(seg);
        }
        j["segmentations"] = all;
    }
    if (const auto& o = file.overlay) {
        json ov;
        ov["path"] = absolutePath(o->path);
        if (!o->colormap.empty())
            ov["colormap"] = o->colormap;
        if (o->range)
            ov["range"] = {o->range->first, o->range->second};
        ov["opacity"] = o->opacity;
        j["overlay"] = ov;
    }
}

void writeEndoscopy(const SceneFile& file, json& j) {
    const auto& fly = file.endoscopyFly;
    if (!fly)
        return;
    json points = json::array();
    for (const Vec3d& p : fly->points) points.push_back(vec(p));
    json f = {{"points", points}, {"frames", fly->frames}, {"lookAheadMm", fly->lookAheadMm}};
    if (fly->up)
        f["up"] = vec(*fly->up);
    j["endoscopy"] = {{"fly", f}};
}

void writeMeasurements(const SceneFile& file, json& j) {
    if (file.measurements.empty())
        return;
    json all = json::array();
    for (const Measurement& m : file.measurements) {
        json points = json::array();
        for (const Vec3d& p : m.pointsMm) points.push_back(vec(p));
        all.push_back({{"kind", m.kind}, {"view", m.view}, {"points", points}});
    }
    j["measurements"] = all;
}

json cameraJson(const render::Camera& c) {
    return {{"position", vec(c.position)}, {"focalPoint", vec(c.focalPoint)},
            {"viewUp", vec(c.viewUp)},     {"viewAngle", c.viewAngleDeg},
            {"parallel", c.parallel},      {"parallelScale", c.parallelScale}};
}

json qualityJson(const render::Scene& s, const render::RenderParams& params) {
    return {{"sampleDistanceMm", s.quality.sampleDistanceMm},
            {"interpolation",
             s.quality.interpolation == Interpolation::Nearest ? "nearest" : "trilinear"},
            {"jitter", s.quality.jitter},
            {"earlyTermination", s.quality.earlyTerminationOpacity},
            {"reference", params.reference}};
}

// Crop, clip planes, background and the planes in 3D.
void writeGeometry(const render::Scene& s, json& j) {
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
}

// ---- reading -------------------------------------------------------------------------------

void readInput(const json& j, Reader& r, SceneFile& file) {
    if (!j.contains("input") || !j["input"].is_object())
        return;
    const json& input = j["input"];
    r.string(input, "path", file.inputPath);
    file.inputPath = resolveInputPath(file.inputPath, r.source);
    if (!input.contains("options") || !input["options"].is_object())
        return;
    std::map<std::string, std::string> options;
    for (auto it = input["options"].begin(); it != input["options"].end(); ++it) {
        if (it.value().is_string())
            options[it.key()] = it.value().get<std::string>();
    }
    if (auto ok = io::applyReadOptionsMap(options, file.readOptions); !ok)
        r.fail(ok.error().message);
}

bool readOpacity(const json& j, Reader& r, float& out, const std::string& key = "opacity") {
    double v = out;
    if (!r.num(j, key.c_str(), v))
        return true;
    if (!(v >= 0 && v <= 1)) {
        r.fail("\"" + key + "\" must be 0 to 1");
        return false;
    }
    out = static_cast<float>(v);
    return true;
}

// One element of "segmentations" (or the single "segmentation" of older scenes).
bool readSegmentationLayer(const json& s, Reader& r, SegmentationLayer& layer) {
    if (!s.is_object() || !s.contains("path") || !s["path"].is_string()) {
        r.fail("each segmentation must be an object with a \"path\"");
        return false;
    }
    r.string(s, "path", layer.path);
    layer.path = resolveInputPath(layer.path, r.source);
    r.string(s, "colors", layer.colors);
    layer.colors = resolveInputPath(layer.colors, r.source);
    readOpacity(s, r, layer.opacity);
    readOpacity(s, r, layer.surfaceOpacity, "surfaceOpacity");
    readOpacity(s, r, layer.anatomyOpacity, "anatomyOpacity");
    r.boolean(s, "outline", layer.outline);
    if (!s.contains("hidden"))
        return true;
    const json& h = s["hidden"];
    if (!h.is_array()) {
        r.fail("\"hidden\" must be a list of labels");
        return false;
    }
    for (const json& label : h) {
        if (!label.is_number_integer() || label.get<std::int64_t>() < 1 ||
            label.get<std::int64_t>() > 65535) {
            r.fail("\"hidden\" must be a list of labels 1 to 65535");
            return false;
        }
        layer.hidden.push_back(label.get<int>());
    }
    return true;
}

void readSegmentations(const json& j, Reader& r, SceneFile& file) {
    std::vector<json> items;
    if (j.contains("segmentation"))
        items.push_back(j["segmentation"]);
    if (j.contains("segmentations")) {
        const json& all = j["segmentations"];
        if (!all.is_array())
            return r.fail("\"segmentations\" must be a list");
        items.insert(items.end(), all.begin(), all.end());
    }
    if (items.size() > kMaxSegmentations) {
        return r.fail("holds " + std::to_string(items.size()) + " segmentations; at most " +
                      std::to_string(kMaxSegmentations) + " are drawn");
    }
    for (const json& item : items) {
        SegmentationLayer layer;
        if (!readSegmentationLayer(item, r, layer))
            return;
        file.segmentations.push_back(std::move(layer));
    }
}

void readOverlay(const json& j, Reader& r, SceneFile& file) {
    if (!j.contains("overlay"))
        return;
    const json& o = j["overlay"];
    if (!o.is_object() || !o.contains("path") || !o["path"].is_string())
        return r.fail("\"overlay\" must be an object with a \"path\"");
    OverlayLayer layer;
    r.string(o, "path", layer.path);
    layer.path = resolveInputPath(layer.path, r.source);
    r.string(o, "colormap", layer.colormap);
    if (!layer.colormap.empty() && !overlay::colormapFromString(layer.colormap))
        return r.fail("unknown overlay \"colormap\" '" + layer.colormap + "'");
    if (o.contains("range")) {
        const json& range = o["range"];
        if (!range.is_array() || range.size() != 2 || !range[0].is_number() ||
            !range[1].is_number())
            return r.fail("\"range\" must be a list of two numbers");
        layer.range = std::pair{range[0].get<double>(), range[1].get<double>()};
    }
    readOpacity(o, r, layer.opacity);
    file.overlay = std::move(layer);
}

void readDenoise(const json& j, Reader& r, SceneFile& file) {
    if (!j.contains("denoise"))
        return;
    const json& d = j["denoise"];
    if (!d.is_object() || !d.contains("method") || !d["method"].is_string())
        return r.fail("\"denoise\" must be an object with a \"method\"");
    Denoising denoising;
    r.string(d, "method", denoising.method);
    if (!denoiseMethodFromString(denoising.method))
        return r.fail("unknown \"denoise\" \"method\" '" + denoising.method +
                      "' (median, bilateral or diffusion)");
    if (r.num(d, "strength", denoising.strength) &&
        !(denoising.strength >= 0.1 && denoising.strength <= 10))
        return r.fail("\"denoise\" \"strength\" must be 0.1 to 10");
    file.denoise = denoising;
}

bool finite(const Vec3d& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

// "endoscopy" {"fly" {...}}: checked here so a bad value names its key, not the render.
void readEndoscopy(const json& j, Reader& r, SceneFile& file) {
    if (!j.contains("endoscopy"))
        return;
    const json& e = j["endoscopy"];
    if (!e.is_object())
        return r.fail("\"endoscopy\" must be an object");
    if (!e.contains("fly"))
        return;
    const json& f = e["fly"];
    if (!f.is_object())
        return r.fail("\"endoscopy\" \"fly\" must be an object");
    EndoscopyFly fly;
    const json* points = f.contains("points") ? &f["points"] : nullptr;
    if (!points || !points->is_array() || points->size() < 2)
        return r.fail("\"endoscopy\" \"fly\" \"points\" must be a list of at least two [x, y, z]");
    for (const json& p : *points) {
        if (!p.is_array() || p.size() != 3 || !p[0].is_number() || !p[1].is_number() ||
            !p[2].is_number())
            return r.fail("\"endoscopy\" \"fly\" \"points\" must be a list of [x, y, z]");
        const Vec3d v{p[0].get<double>(), p[1].get<double>(), p[2].get<double>()};
        if (!finite(v))
            return r.fail("\"endoscopy\" \"fly\" \"points\" must be finite numbers");
        fly.points.push_back(v);
    }
    if (!f.contains("frames") || !f["frames"].is_number_integer() ||
        f["frames"].get<std::int64_t>() < 1 ||
        f["frames"].get<std::int64_t>() > endoscopy::kMaxFlyFrames)
        return r.fail("\"endoscopy\" \"fly\" \"frames\" must be a whole number 1..3600");
    fly.frames = f["frames"].get<int>();
    if (r.num(f, "lookAheadMm", fly.lookAheadMm) &&
        !(fly.lookAheadMm > 0 && fly.lookAheadMm <= 1e6))
        return r.fail(
            "\"endoscopy\" \"fly\" \"lookAheadMm\" must be a positive number of mm "
            "(at most 1e6)");
    Vec3d up;
    if (r.vec3(f, "up", up)) {
        if (!finite(up) || !(length(up) > 0))
            return r.fail("\"endoscopy\" \"fly\" \"up\" must be a finite non-zero direction");
        fly.up = up;
    }
    // The rest (distinct points, an up along the path) as the render would find it.
    endoscopy::FlyOptions options;
    options.frames = fly.frames;
    options.lookAheadMm = fly.lookAheadMm;
    options.up = fly.up;
    if (auto placed = endoscopy::flyThrough(fly.points, options); !placed)
        return r.fail("\"endoscopy\" \"fly\": " + placed.error().message);
    file.endoscopyFly = std::move(fly);
}

bool readMeasurement(const json& item, Reader& r, Measurement& m) {
    if (!item.is_object()) {
        r.fail("each measurement must be an object with \"kind\", \"view\" and \"points\"");
        return false;
    }
    r.string(item, "kind", m.kind);
    r.string(item, "view", m.view);
    const int n = measurementPointCount(m.kind);
    if (n == 0) {
        r.fail("unknown measurement \"kind\" '" + m.kind +
               "' (ruler, angle, rectangle or ellipse)");
        return false;
    }
    if (m.view != "axial" && m.view != "coronal" && m.view != "sagittal") {
        r.fail("measurement \"view\" must be axial, coronal or sagittal, got '" + m.view + "'");
        return false;
    }
    const json* points = item.contains("points") ? &item["points"] : nullptr;
    if (!points || !points->is_array() || points->size() != std::size_t(n)) {
        r.fail("a " + m.kind + " measurement's \"points\" must be a list of " + std::to_string(n) +
               " [x, y, z]");
        return false;
    }
    for (const json& p : *points) {
        if (!p.is_array() || p.size() != 3 || !p[0].is_number() || !p[1].is_number() ||
            !p[2].is_number()) {
            r.fail("measurement \"points\" must be a list of [x, y, z]");
            return false;
        }
        const Vec3d v{p[0].get<double>(), p[1].get<double>(), p[2].get<double>()};
        if (!finite(v)) {
            r.fail("measurement \"points\" must be finite numbers");
            return false;
        }
        m.pointsMm.push_back(v);
    }
    return true;
}

void readMeasurements(const json& j, Reader& r, SceneFile& file) {
    if (!j.contains("measurements"))
        return;
    const json& all = j["measurements"];
    if (!all.is_array())
        return r.fail("\"measurements\" must be a list");
    if (all.size() > kMaxMeasurements) {
        return r.fail("holds " + std::to_string(all.size()) + " measurements; at most " +
                      std::to_string(kMaxMeasurements) + " are read");
    }
    for (const json& item : all) {
        Measurement m;
        if (!readMeasurement(item, r, m))
            return;
        file.measurements.push_back(std::move(m));
    }
}

void readSliceRotation(const json& j, Reader& r, SceneFile& file) {
    if (!j.contains("sliceRotation"))
        return;
    const json& rows = j["sliceRotation"];
    const char* shape = "\"sliceRotation\" must be a list of three rows of three numbers";
    if (!rows.is_array() || rows.size() != 3)
        return r.fail(shape);
    Mat3 m;
    for (int i = 0; i < 3; ++i) {
        const json& row = rows[std::size_t(i)];
        if (!row.is_array() || row.size() != 3)
            return r.fail(shape);
        for (int c = 0; c < 3; ++c) {
            if (!row[std::size_t(c)].is_number())
                return r.fail(shape);
            m.m[i][c] = row[std::size_t(c)].get<double>();
        }
    }
    // A rotation: orthonormal rows (to JSON's printed precision) and no mirror.
    constexpr double kTolerance = 1e-6;
    for (int a = 0; a < 3; ++a) {
        for (int b = 0; b < 3; ++b) {
            const double d = dot(m.row(a), m.row(b)) - (a == b ? 1.0 : 0.0);
            if (!(std::abs(d) <= kTolerance))
                return r.fail("\"sliceRotation\" must be a rotation (orthonormal rows)");
        }
    }
    if (!(dot(cross(m.row(0), m.row(1)), m.row(2)) > 0))
        return r.fail("\"sliceRotation\" must be a rotation, not a mirror");
    file.sliceRotation = m;
}

void readModeAndSize(const json& j, Reader& r, RenderOptions& o) {
    r.string(j, "preset", o.preset);
    std::string mode;
    r.string(j, "mode", mode);
    if (!mode.empty()) {
        o.mode = render::renderModeFromString(mode);
        if (!o.mode)
            r.fail("\"mode\" must be one of " + render::renderModeNames() + ", got '" + mode + "'");
    }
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
        if (!j["iso"].is_array())
            return r.fail("\"iso\" must be a list of numbers");
        for (const auto& v : j["iso"]) {
            if (!v.is_number())
                return r.fail("\"iso\" must be a list of numbers");
            o.isoValues.push_back(v.get<double>());
        }
    }
}

void readCamera(const json& j, Reader& r, RenderOptions& o) {
    if (!j.contains("camera") || !j["camera"].is_object())
        return;
    const json& c = j["camera"];
    render::Camera cam;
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

void readQuality(const json& j, Reader& r, RenderOptions& o) {
    if (!j.contains("quality") || !j["quality"].is_object())
        return;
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

void readCrop(const json& j, Reader& r, RenderOptions& o) {
    if (!j.contains("crop"))
        return;
    const json& c = j["crop"];
    if (!c.is_array() || c.size() != 6)
        return r.fail("\"crop\" must be [x0, x1, y0, y1, z0, z1]");
    render::CropBox box;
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

void readClipAndBackground(const json& j, Reader& r, RenderOptions& o) {
    if (j.contains("clipPlanes") && j["clipPlanes"].is_array()) {
        for (const auto& p : j["clipPlanes"]) {
            render::ClipPlane plane;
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
}

void readPlanes(const json& j, Reader& r, RenderOptions& o) {
    if (!j.contains("planes"))
        return;
    const auto& p = j["planes"];
    Vec3d point;
    if (!p.is_object() || !r.vec3(p, "point", point) || !p.contains("window") ||
        !p["window"].is_array() || p["window"].size() != 2 || !p["window"][0].is_number() ||
        !p["window"][1].is_number()) {
        return r.fail("\"planes\" needs \"point\" [x,y,z] and \"window\" [lower, upper]");
    }
    o.planes = true;
    o.planesPointMm = point;
    o.planesWindow =
        transfer::ValueInterval{p["window"][0].get<double>(), p["window"][1].get<double>()};
    o.planesOnly = p.contains("volume") && p["volume"].is_boolean() && !p["volume"].get<bool>();
}

}  // namespace

std::string sceneToJson(const SceneFile& file, const render::SceneSetup& setup) {
    const render::Scene& s = setup.scene;
    json j;
    j["lucentScene"] = 1;
    j["input"] = inputJson(file);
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
    j["camera"] = cameraJson(s.camera);
    j["quality"] = qualityJson(s, setup.params);
    writeGeometry(s, j);
    writeLayers(file, j);
    writeEndoscopy(file, j);
    writeMeasurements(file, j);
    if (file.denoise)
        j["denoise"] = {{"method", file.denoise->method}, {"strength", file.denoise->strength}};
    if (file.cinematic)
        j["cinematic"] = cinematicToJson(*file.cinematic);
    if (file.sliceRotation) {
        json rows = json::array();
        for (const auto& row : file.sliceRotation->m) rows.push_back(row);
        j["sliceRotation"] = rows;
    }
    return j.dump(2) + "\n";
}

Result<SceneFile> sceneFromJson(std::string_view text, const std::filesystem::path& source) {
    LUCENT_TRY(checkJsonText(text, source));
    const json j = json::parse(text.begin(), text.end(), nullptr, false);
    if (j.is_discarded() || !j.is_object())
        return makeError(ErrorCode::InvalidFormat, "not a JSON object", source);
    if (!j.contains("lucentScene"))
        return makeError(ErrorCode::InvalidFormat, "not a Lucent scene file (no \"lucentScene\")",
                         source);
    Reader r{source, {}};
    SceneFile file;
    RenderOptions& o = file.render;
    readInput(j, r, file);
    readModeAndSize(j, r, o);
    if (j.contains("appearance")) {
        LUCENT_ASSIGN_OR_RETURN(o.appearance,
                                transfer::appearanceFromJson(j["appearance"].dump(), source));
    }
    readCamera(j, r, o);
    readQuality(j, r, o);
    readCrop(j, r, o);
    readClipAndBackground(j, r, o);
    readPlanes(j, r, o);
    readSegmentations(j, r, file);
    readOverlay(j, r, file);
    readEndoscopy(j, r, file);
    readDenoise(j, r, file);
    readMeasurements(j, r, file);
    readCinematic(j, r, file);
    readSliceRotation(j, r, file);
    if (r.error)
        return *r.error;
    return file;
}

Result<SceneFile> loadSceneFile(const std::filesystem::path& path) {
    LUCENT_ASSIGN_OR_RETURN(const std::string text, readTextFile(path, "scene file"));
    return sceneFromJson(text, path);
}

Result<void> saveSceneFile(const std::filesystem::path& path,
                           const SceneFile& file,
                           const render::SceneSetup& setup) {
    const std::string text = sceneToJson(file, setup);
    return io::writeFileAtomically(path, std::as_bytes(std::span(text.data(), text.size())));
}

int measurementPointCount(std::string_view kind) {
    if (kind == "angle")
        return 3;
    if (kind == "ruler" || kind == "rectangle" || kind == "ellipse")
        return 2;
    return 0;
}

bool sameRecordedReadOptions(const io::ReadOptions& a, const io::ReadOptions& b) {
    return io::readOptionsToMap(a) == io::readOptionsToMap(b);
}

void applyRecordedReadOptions(const io::ReadOptions& from, io::ReadOptions& into) {
    // The map holds only valid values, written by readOptionsToMap: applying it cannot fail.
    (void)io::applyReadOptionsMap(io::readOptionsToMap(from), into);
}

}  // namespace lucent::scene
