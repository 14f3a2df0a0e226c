// SceneFile: one study as a file records it, everything needed to reproduce an image: where
// the volume comes from (the input path and the reader settings, io::ReadOptions), how it is
// rendered (render::RenderOptions), and, as later features add them, segmentations, overlays
// and measurements (new members here, new keys in the JSON). `lucent render --scene` /
// `--save-scene` and the viewer's File > Load / Save scene all go through this type, and its
// JSON is read and written only here (docs/architecture.md, "Scene layer").
//
// JSON (version "lucentScene": 1): "input" {"path", "options" {reader settings as strings}},
// "preset", "size", "mode", "iso", "appearance", "camera", "quality", "crop", "clipPlanes",
// "background", "transparent", "planes". Unknown keys are ignored (newer files load).
#pragma once

#include <lucent/core/result.h>
#include <lucent/io/read_options.h>
#include <lucent/render/render_options.h>

#include <filesystem>
#include <string>
#include <string_view>

namespace lucent::scene {

struct SceneFile {
    std::string inputPath;  // "" = none recorded
    // The reader settings a scene records (series, single file, spacing, stack orientation
    // and file order, raw dimensions, type, byte order and header); the callbacks, memory
    // bound and threads are the caller's and are neither written nor read.
    io::ReadOptions readOptions;
    render::RenderOptions render;
};

// The scene as rendered: the resolved appearance and the explicit camera of `setup` (what
// buildScene made of file.render), the input path made absolute, the reader settings.
std::string sceneToJson(const SceneFile& file, const render::SceneSetup& setup);
// Errors (InvalidFormat, naming `source`): not JSON, not a scene, a value of the wrong type
// or out of range (an unknown mode or reader setting included). A relative input path is
// taken relative to the scene file's folder.
Result<SceneFile> sceneFromJson(std::string_view text, const std::filesystem::path& source = {});
Result<SceneFile> loadSceneFile(const std::filesystem::path& path);
// Writes sceneToJson(file, setup) atomically (a temporary file, then a rename).
Result<void> saveSceneFile(const std::filesystem::path& path,
                           const SceneFile& file,
                           const render::SceneSetup& setup);

// Whether two reader settings read the same volume as far as a scene records them.
bool sameRecordedReadOptions(const io::ReadOptions& a, const io::ReadOptions& b);
// Sets the recorded reader settings of `from` that differ from the defaults in `into`
// (a scene's input settings over the command line's).
void applyRecordedReadOptions(const io::ReadOptions& from, io::ReadOptions& into);

}  // namespace lucent::scene
