#include "cinematic_json.h"

#include <cmath>
#include <limits>
#include <string>
#include <type_traits>

namespace lucent::scene {

namespace {

json triple(const std::array<double, 3>& v) {
    return json::array({v[0], v[1], v[2]});
}

// A whole number within T's range, from j[key] when present.
template <class T>
void readInteger(const json& j, const char* key, Reader& r, T& out) {
    double v = 0;
    if (!r.num(j, key, v))
        return;
    const double lo = double(std::numeric_limits<T>::min()),
                 hi = double(std::numeric_limits<T>::max());
    if (!(v >= lo && v <= hi) || v != std::floor(v))
        return r.fail(std::string("\"cinematic\" \"") + key + "\" must be a whole number from " +
                      std::to_string(static_cast<long long>(lo)) + " to " +
                      std::to_string(static_cast<long long>(hi)));
    out = static_cast<T>(v);
}

void readColour(const json& j, const char* key, Reader& r, std::array<double, 3>& out) {
    Vec3d v{out[0], out[1], out[2]};
    r.vec3(j, key, v);
    out = {v.x, v.y, v.z};
}

void readLights(const json& j, Reader& r, cinematic::CinematicSettings& s) {
    if (!j.contains("keyLights"))
        return;
    const json& list = j["keyLights"];
    if (!list.is_array() || list.size() > cinematic::kMaxKeyLights)
        return r.fail("\"keyLights\" must be a list of at most 8 lights");
    s.keyLights.clear();
    for (const json& l : list) {
        if (!l.is_object())
            return r.fail("each of \"keyLights\" must be an object");
        cinematic::KeyLight light;
        r.vec3(l, "direction", light.directionCamera);
        readColour(l, "color", r, light.color);
        r.num(l, "intensity", light.intensity);
        r.num(l, "radiusDeg", light.angularRadiusDeg);
        s.keyLights.push_back(light);
    }
}

void readEnvironment(const json& j, Reader& r, CinematicLayer& layer) {
    if (!j.contains("environment"))
        return;
    const json& e = j["environment"];
    if (!e.is_object())
        return r.fail("\"environment\" must be an object");
    auto& env = layer.settings.environment;
    readColour(e, "sky", r, env.sky);
    readColour(e, "horizon", r, env.horizon);
    readColour(e, "ground", r, env.ground);
    r.num(e, "intensity", env.intensity);
    r.string(e, "file", layer.environmentFile);
}

}  // namespace

json cinematicToJson(const CinematicLayer& layer) {
    const auto& s = layer.settings;
    json lights = json::array();
    for (const auto& l : s.keyLights) {
        const Vec3d d = l.directionCamera;
        lights.push_back({{"direction", json::array({d.x, d.y, d.z})},
                          {"color", triple(l.color)},
                          {"intensity", l.intensity},
                          {"radiusDeg", l.angularRadiusDeg}});
    }
    json environment = {{"sky", triple(s.environment.sky)},
                        {"horizon", triple(s.environment.horizon)},
                        {"ground", triple(s.environment.ground)},
                        {"intensity", s.environment.intensity}};
    if (!layer.environmentFile.empty())
        environment["file"] = layer.environmentFile;
    return {{"spp", s.samplesPerPixel},
            {"bounces", s.bounces},
            {"seed", s.seed},
            {"timeBudget", s.timeBudgetSeconds},
            {"exposure", s.exposure},
            {"anisotropy", s.anisotropy},
            {"densityScale", s.densityScale},
            {"surfaceGradient", s.surfaceGradient},
            {"showEnvironment", s.showEnvironment},
            {"filterNoise", s.filterNoise},
            {"keyLights", lights},
            {"environment", environment}};
}

void readCinematic(const json& root, Reader& r, SceneFile& file) {
    if (!root.contains("cinematic"))
        return;
    const json& j = root["cinematic"];
    if (!j.is_object())
        return r.fail("\"cinematic\" must be an object");
    CinematicLayer layer;
    auto& s = layer.settings;
    readInteger(j, "spp", r, s.samplesPerPixel);
    readInteger(j, "bounces", r, s.bounces);
    readInteger(j, "seed", r, s.seed);
    r.num(j, "timeBudget", s.timeBudgetSeconds);
    r.num(j, "exposure", s.exposure);
    r.num(j, "anisotropy", s.anisotropy);
    r.num(j, "densityScale", s.densityScale);
    r.num(j, "surfaceGradient", s.surfaceGradient);
    r.boolean(j, "showEnvironment", s.showEnvironment);
    r.boolean(j, "filterNoise", s.filterNoise);
    readLights(j, r, s);
    readEnvironment(j, r, layer);
    if (r.error)
        return;
    if (const auto valid = cinematic::validate(s); !valid)
        return r.fail("\"cinematic\": " + valid.error().message);
    auto& name = layer.environmentFile;
    if (!name.empty() && std::filesystem::path(name).is_relative() && !r.source.empty())
        name = (r.source.parent_path() / name).lexically_normal().string();
    file.cinematic = std::move(layer);
}

}  // namespace lucent::scene
