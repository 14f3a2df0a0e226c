#include "cinematic_json.h"

#include <cmath>
#include <limits>
#include <string>
#include <type_traits>

namespace lucent::scene {

using nlohmann::json;

namespace {

json triple(const std::array<double, 3>& v) {
    return json::array({v[0], v[1], v[2]});
}

// Reads the keys present into their values, keeping the first error (it names the key).
struct Fields {
    const std::filesystem::path& source;
    std::optional<Error> error;

    void fail(const std::string& m) {
        if (!error)
            error = makeError(ErrorCode::InvalidFormat, "\"cinematic\": " + m, source);
    }
    template <class T>
    void number(const json& j, const char* key, T& out) {
        if (!j.contains(key))
            return;
        if (!j[key].is_number())
            return fail(std::string("\"") + key + "\" must be a number");
        const double v = j[key].get<double>();
        if constexpr (std::is_integral_v<T>) {
            const double lo = double(std::numeric_limits<T>::min()),
                         hi = double(std::numeric_limits<T>::max());
            if (!(v >= lo && v <= hi) || v != std::floor(v))
                return fail(std::string("\"") + key + "\" must be a whole number from " +
                            std::to_string(static_cast<long long>(lo)) + " to " +
                            std::to_string(static_cast<long long>(hi)));
        }
        out = static_cast<T>(v);
    }
    void triple(const json& j, const char* key, std::array<double, 3>& out) {
        if (!j.contains(key))
            return;
        const json& v = j[key];
        if (!v.is_array() || v.size() != 3 || !v[0].is_number() || !v[1].is_number() ||
            !v[2].is_number())
            return fail(std::string("\"") + key + "\" must be a list of three numbers");
        out = {v[0].get<double>(), v[1].get<double>(), v[2].get<double>()};
    }
    void boolean(const json& j, const char* key, bool& out) {
        if (!j.contains(key))
            return;
        if (!j[key].is_boolean())
            return fail(std::string("\"") + key + "\" must be true or false");
        out = j[key].get<bool>();
    }
    void object(const json& j, const char* key, const json*& out) {
        out = nullptr;
        if (!j.contains(key))
            return;
        if (!j[key].is_object())
            return fail(std::string("\"") + key + "\" must be an object");
        out = &j[key];
    }
};

void readLights(const json& j, Fields& f, cinematic::CinematicSettings& s) {
    if (!j.contains("keyLights"))
        return;
    const json& list = j["keyLights"];
    if (!list.is_array() || list.size() > cinematic::kMaxKeyLights)
        return f.fail("\"keyLights\" must be a list of at most 8 lights");
    s.keyLights.clear();
    for (const json& l : list) {
        if (!l.is_object())
            return f.fail("each of \"keyLights\" must be an object");
        cinematic::KeyLight light;
        std::array<double, 3> d{light.directionCamera.x, light.directionCamera.y,
                                light.directionCamera.z};
        f.triple(l, "direction", d);
        light.directionCamera = {d[0], d[1], d[2]};
        f.triple(l, "color", light.color);
        f.number(l, "intensity", light.intensity);
        f.number(l, "radiusDeg", light.angularRadiusDeg);
        s.keyLights.push_back(light);
    }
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

Result<CinematicLayer> cinematicFromJson(const json& j, const std::filesystem::path& source) {
    Fields f{source, std::nullopt};
    if (!j.is_object())
        return makeError(ErrorCode::InvalidFormat, "\"cinematic\" must be an object", source);
    CinematicLayer layer;
    auto& s = layer.settings;
    f.number(j, "spp", s.samplesPerPixel);
    f.number(j, "bounces", s.bounces);
    f.number(j, "seed", s.seed);
    f.number(j, "timeBudget", s.timeBudgetSeconds);
    f.number(j, "exposure", s.exposure);
    f.number(j, "anisotropy", s.anisotropy);
    f.number(j, "densityScale", s.densityScale);
    f.number(j, "surfaceGradient", s.surfaceGradient);
    f.boolean(j, "showEnvironment", s.showEnvironment);
    f.boolean(j, "filterNoise", s.filterNoise);
    readLights(j, f, s);
    const json* env = nullptr;
    f.object(j, "environment", env);
    if (env) {
        f.triple(*env, "sky", s.environment.sky);
        f.triple(*env, "horizon", s.environment.horizon);
        f.triple(*env, "ground", s.environment.ground);
        f.number(*env, "intensity", s.environment.intensity);
        if (env->contains("file")) {
            if (!(*env)["file"].is_string())
                f.fail("\"environment\" \"file\" must be a path");
            else
                layer.environmentFile = (*env)["file"].get<std::string>();
        }
    }
    if (f.error)
        return *f.error;
    if (const auto valid = cinematic::validate(s); !valid)
        return makeError(ErrorCode::InvalidFormat, "\"cinematic\": " + valid.error().message,
                         source);
    return layer;
}

}  // namespace lucent::scene
