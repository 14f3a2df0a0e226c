// The `lucent render` flags, shared with `lucent bench render` so both take the same
// appearance and camera options. Flags map to a scene::SceneFile (input, reader settings,
// render::RenderOptions); the library does the rest.
#pragma once

#include <lucent/render/render_options.h>
#include <lucent/scene/scene_file.h>

#include <CLI/CLI.hpp>
#include <memory>
#include <string>
#include <vector>

#include "cinematic_cli.h"
#include "cli_common.h"
#include "endoscopy_cli.h"
#include "overlay_cli.h"
#include "render_segments.h"

namespace lucent::cli {

struct RenderCli {
    InputOptions input;
    OverlayOptions overlay;  // --overlay and its style flags (overlay_cli.h)
    std::string output, preset, tf, mode, iso,
        size = "512x512", view = "anterior", crop, background, scene, saveScene,
        interpolation = "trilinear", planesPoint, planesWindow, gif, denoise;
    std::vector<std::string> clip;
    double azimuth = 0, elevation = 0, roll = 0, zoom = 1, dolly = 1, viewAngle = 30,
           sampleDistance = 0, shift = 0, ambient = 0, diffuse = 0, specular = 0, specularPower = 0,
           earlyTermination = 0.99, denoiseStrength = 1, gradientSmoothing = 0;
    bool parallel = false, noShade = false, transparent = false, reference = false,
         noJitter = false, planesOnly = false;
    int turntable = 0;
    EndoscopyCli endoscopy;       // --endoscopy, --eye, --look-at, --up, --fly, --frames
    bool inputFromScene = false;  // INPUT not given: the --scene file's input and its settings
    // OME-Zarr inputs larger than --max-memory (render_ome_zarr.h): level 0 out of core, or
    // the level chosen to load instead.
    bool fullResolution = false;
    int omeZarrLevel = 0;
    RenderSegmentsCli segments;  // --segmentation and its flags (render_segments.h)
    CinematicCli cinematic;      // --mode cinematic's flags (cinematic_cli.h)
    bool isCinematic() const { return mode == kCinematicMode; }
};

// Adds INPUT, the reader options and every render flag (appearance, camera, quality) to cmd.
// withOutput: also -o/--output, --save-scene, --turntable and --gif (render, not bench).
void addRenderFlags(CLI::App& cmd, RenderCli& c, bool withOutput);

// Maps the parsed flags (over a --scene file, which they override) to a scene file; fills
// c.input.input from the scene when INPUT was not given.
Result<scene::SceneFile> toSceneFile(const CLI::App* cmd, RenderCli& c);

// Loads the scene's input with the reader flags (and, when INPUT came from the scene, its
// recorded reader settings over them), with a progress bar; file.readOptions becomes what was
// read (what --save-scene records). Then applies --denoise and checks --sample-distance
// against the volume.
Result<std::shared_ptr<const Volume>> loadSceneInput(RenderCli& c, scene::SceneFile& file);

// The scene's overlay layer (--overlay, or the --scene file's) read and fused in 3D:
// setup.scene.overlay. Refused (InvalidArgument) in modes other than composite; an overlay
// that does not overlap the volume is warned about and left out (the volume alone).
Result<void> attachOverlay(const RenderCli& c,
                           const scene::SceneFile& file,
                           const Volume& anatomy,
                           render::SceneSetup& setup);

// "frame_000.png" (three or more digits): the files a turntable writes (render.cpp).
bool isFrameName(const std::string& name);

}  // namespace lucent::cli
