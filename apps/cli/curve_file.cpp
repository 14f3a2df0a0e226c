#include "curve_file.h"

#include <lucent/core/text_file.h>

#include <nlohmann/json.hpp>

namespace lucent::cli {

Result<std::vector<Vec3d>> readCurve(const std::string& path, const std::string& what) {
    LUCENT_ASSIGN_OR_RETURN(const std::string text, readJsonFile(path, what));
    const nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
    if (j.is_discarded())
        return makeError(ErrorCode::InvalidFormat, "the " + what + " is not valid JSON", path);
    const nlohmann::json* points = &j;
    if (j.is_object()) {
        if (!j.contains("points"))
            return makeError(ErrorCode::InvalidFormat, "the " + what + " has no \"points\" array",
                             path);
        points = &j["points"];
    }
    if (!points->is_array()) {
        return makeError(ErrorCode::InvalidFormat,
                         "\"points\" must be an array of [x, y, z] in LPS mm", path);
    }
    std::vector<Vec3d> out;
    for (std::size_t i = 0; i < points->size(); ++i) {
        const nlohmann::json& p = (*points)[i];
        if (!p.is_array() || p.size() != 3 || !p[0].is_number() || !p[1].is_number() ||
            !p[2].is_number()) {
            return makeError(
                ErrorCode::InvalidFormat,
                "curve point " + std::to_string(i) + " is not an [x, y, z] array of numbers", path);
        }
        out.push_back({p[0].get<double>(), p[1].get<double>(), p[2].get<double>()});
    }
    return out;
}

}  // namespace lucent::cli
