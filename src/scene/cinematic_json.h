// Private to the scene module: the "cinematic" object of a scene file (scene_file.h).
#pragma once

#include <lucent/scene/scene_file.h>

#include "json_reader.h"

namespace lucent::scene {

json cinematicToJson(const CinematicLayer& layer);
// file.cinematic from j["cinematic"] when present; errors (through r) name the key. A
// relative environment image is taken relative to the scene file's folder, as the input is.
void readCinematic(const json& j, Reader& r, SceneFile& file);

}  // namespace lucent::scene
