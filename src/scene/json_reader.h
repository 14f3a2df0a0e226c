// Private to the scene module: typed reads of a scene file's JSON values.
#pragma once

#include <lucent/core/math.h>
#include <lucent/core/result.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

namespace lucent::scene {

using nlohmann::json;

// Reads typed values, keeping the first error (each names its key).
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

}  // namespace lucent::scene
