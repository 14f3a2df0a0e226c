// Private to the scene module: the "cinematic" object of a scene file (scene_file.h).
#pragma once

#include <lucent/scene/scene_file.h>

#include <filesystem>
#include <nlohmann/json.hpp>

namespace lucent::scene {

nlohmann::json cinematicToJson(const CinematicLayer& layer);
// InvalidFormat naming `source` and the key for a value of the wrong type or out of range.
Result<CinematicLayer> cinematicFromJson(const nlohmann::json& j,
                                         const std::filesystem::path& source);

}  // namespace lucent::scene
