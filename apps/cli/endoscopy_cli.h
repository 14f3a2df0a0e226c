// `lucent render --endoscopy`: virtual endoscopy flags (the eye, the look-at point, a
// fly-through path) mapped onto render::RenderOptions (the ct-endoscopy preset, an explicit
// camera), and the warnings that need the loaded volume (an eye or a path in tissue or
// outside the volume). Shared with `lucent bench render`.
#pragma once

#include <lucent/render/camera.h>
#include <lucent/render/render_options.h>
#include <lucent/scene/scene_file.h>
#include <lucent/volume/volume.h>

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

namespace lucent::cli {

inline constexpr const char* kEndoscopyPreset = "ct-endoscopy";

struct EndoscopyCli {
    bool enabled = false;
    std::string eye, lookAt, up, fly;
    int frames = 0;  // --frames (render); bench render passes its own
    double lookAheadMm = 10;
    bool ownFrames = false;  // --frames is this command's fly-through flag (render, not bench)
    bool flying = false;     // set by applyEndoscopyFlags: --fly, or the --scene file's fly-through
    // Filled by applyEndoscopyFlags: one camera per frame (--fly), or the one camera.
    std::vector<render::Camera> cameras;
};

// --endoscopy, --eye, --look-at, --up, --fly, --look-ahead; withFrames adds --frames.
void addEndoscopyFlags(CLI::App& cmd, EndoscopyCli& e, bool withFrames);

// With --endoscopy: the preset (ct-endoscopy unless --preset, --tf or the scene's appearance
// says otherwise), the view angle (90 unless --view-angle), and the camera of --eye/--look-at
// or of every --fly frame (o.camera becomes the first). `frames` is the fly-through's frame
// count. Refuses the endoscopy flags without --endoscopy, and bad combinations or values,
// each naming its flag. A --scene file's fly-through (file.endoscopyFly) flies again, the flags
// given overriding its values; a camera, --eye/--look-at or --turntable replaces it. Then
// file.endoscopyFly records the fly-through flown (what --save-scene writes), or none.
Result<void> applyEndoscopyFlags(const CLI::App* cmd,
                                 EndoscopyCli& e,
                                 int frames,
                                 scene::SceneFile& file);

// Warnings on stderr: the eye (or the first fly-through eye) outside the volume (then an
// ordinary perspective view), or inside what the appearance draws opaque.
void warnAboutEyes(const EndoscopyCli& e,
                   const Volume& volume,
                   const transfer::Appearance& appearance);

}  // namespace lucent::cli
