// `lucent render INPUT -o OUT.png`: DESIGN.md's render contract. This file only maps flags to
// a scene file (render_cli.h) and writes PNGs; the library builds the scene and renders.
#include <lucent/cinematic/cinematic.h>
#include <lucent/io/atomic_folder.h>
#include <lucent/io/file_util.h>
#include <lucent/io/gif_writer.h>
#include <lucent/io/ome_zarr.h>
#include <lucent/io/png_writer.h>
#include <lucent/render/render_options.h>
#include <lucent/render/renderer.h>
#include <lucent/scene/scene_file.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>

#include "render_cli.h"
#include "render_ome_zarr.h"

namespace lucent::cli {

bool isFrameName(const std::string& name) {
    return name.size() >= 13 && name.compare(0, 6, "frame_") == 0 &&
           name.compare(name.size() - 4, 4, ".png") == 0 &&
           name.find_first_not_of("0123456789", 6) == name.size() - 4;
}

namespace {

// --turntable, --gif and the outputs, before anything is loaded.
Result<void> checkRenderOutputs(const CLI::App* cmd, const RenderCli& c) {
    // Given at all, --turntable means a folder of frames: 0 used to write one PNG at its path.
    if (cmd->count("--turntable") > 0 && (c.turntable < 1 || c.turntable > 3600))
        return makeError(ErrorCode::InvalidArgument, "--turntable must be 1..3600 frames");
    const bool frames = c.turntable > 0 || c.endoscopy.flying;
    if (!c.gif.empty() && !frames) {
        return makeError(ErrorCode::InvalidArgument,
                         "--gif needs --turntable N or --fly PATH.json (the frames to animate)");
    }
    std::vector<std::string> inputs{c.input.input, c.overlay.file, c.cinematic.environment};
    std::vector<std::string> textFiles{c.tf, c.scene, c.endoscopy.fly};
    c.segments.files.appendFiles(inputs, textFiles);
    LUCENT_TRY(checkOutputs(inputs, {{c.output, frames}, {c.saveScene}, {c.gif}}, textFiles));
    if (!frames)
        LUCENT_TRY(io::checkOutputExtension(c.output, {".png"}, "PNG"));
    if (!c.gif.empty())
        LUCENT_TRY(io::checkOutputExtension(c.gif, {".gif"}, "GIF"));
    return {};
}

// One PNG at -o, or a turntable of frames into the folder -o (and the --gif animation).
// With `cinematic`, each frame is path traced (and its sample count and time reported).
Result<void> renderFrames(const RenderCli& c,
                          const Volume& volume,
                          const render::RenderOptions& options,
                          const render::SceneSetup& setup,
                          const std::optional<cinematic::CinematicSettings>& cinematic) {
    render::Renderer renderer;
    const bool fly = c.endoscopy.flying;
    const bool folderOutput = c.turntable > 0 || fly;
    const int frames = fly ? int(c.endoscopy.cameras.size()) : std::max(c.turntable, 1);
    // The frames go into a temporary folder renamed onto -o at the end: an interrupted or
    // failed turntable leaves nothing, and only an earlier turntable is ever replaced.
    std::optional<io::AtomicFolder> folder;
    if (folderOutput) {
        LUCENT_ASSIGN_OR_RETURN(auto created, io::AtomicFolder::create(c.output, isFrameName));
        folder.emplace(std::move(created));
    }
    std::optional<io::GifAnimation> gif;
    if (!c.gif.empty())
        gif.emplace(setup.params.width, setup.params.height, 10);
    auto bar = std::make_optional<ProgressBar>(fly ? "fly-through" : "rendering");
    cinematic::CinematicStats traced{};
    for (int f = 0; f < frames; ++f) {
        render::Scene scene = setup.scene;
        render::RenderParams params = setup.params;
        if (folderOutput) {
            scene.camera = fly ? c.endoscopy.cameras[std::size_t(f)]
                               : render::cameraFor(volume, options, 360.0 * f / frames);
            params.frameIndex = static_cast<std::uint32_t>(f);
        }
        auto progress = [&](double fraction) {
            bar->update((f + fraction) / frames);
            return true;
        };
        render::Image img;
        if (cinematic) {
            LUCENT_ASSIGN_OR_RETURN(
                auto result, cinematic::renderCinematic(scene, params, *cinematic, progress));
            traced = result.stats;
            img = std::move(result.image);
        } else {
            // One frame: the one-shot path, which skips the caches only later frames would use.
            LUCENT_ASSIGN_OR_RETURN(auto result, frames == 1
                                                     ? render::renderImage(scene, params, progress)
                                                     : renderer.render(scene, params, progress));
            img = std::move(result.image);
        }
        std::filesystem::path path = c.output;
        if (folder) {
            char name[32];
            std::snprintf(name, sizeof name, "frame_%03d.png", f);
            path = folder->path() / name;
        }
        LUCENT_TRY(io::writePng(path, img.width, img.height, 4, img.rgba));
        if (gif)
            LUCENT_TRY(gif->addFrame(img.rgba));
    }
    bar.reset();
    if (cinematic) {
        std::fprintf(stderr,
                     "cinematic: %d samples per pixel, %d bounces, %.2f s, %.1f M collisions "
                     "(last frame)\n",
                     traced.samplesPerPixel, cinematic->bounces, traced.milliseconds / 1000,
                     double(traced.collisions) / 1e6);
    }
    if (gif)
        LUCENT_TRY(gif->write(c.gif));
    if (folder)
        LUCENT_TRY(folder->commit());
    return {};
}

// --mode cinematic (or a path-traced scene): its settings, read before the volume, and the
// layers it cannot draw yet.
Result<std::optional<cinematic::CinematicSettings>> cinematicFor(const scene::SceneFile& file) {
    if (!file.cinematic)
        return std::optional<cinematic::CinematicSettings>();
    if (file.overlay || !file.segmentations.empty() || file.render.planes) {
        return makeError(ErrorCode::InvalidArgument,
                         "--mode cinematic does not draw overlays, segmentations or --planes yet");
    }
    if (std::int64_t(file.render.width) * file.render.height > cinematic::kMaxPixels) {
        return makeError(ErrorCode::InvalidArgument,
                         "--size: a cinematic image has at most 4096x4096 pixels (16.7 million)");
    }
    LUCENT_ASSIGN_OR_RETURN(auto settings, cinematicSettings(*file.cinematic));
    return std::optional<cinematic::CinematicSettings>(std::move(settings));
}

Result<void> run(const CLI::App* cmd, RenderCli& c) {
    LUCENT_ASSIGN_OR_RETURN(scene::SceneFile file, toSceneFile(cmd, c));
    LUCENT_TRY(checkRenderOutputs(cmd, c));
    LUCENT_ASSIGN_OR_RETURN(const auto cinematic, cinematicFor(file));
    if (io::looksLikeOmeZarr(c.input.input)) {
        LUCENT_ASSIGN_OR_RETURN(const auto choice, chooseOmeZarrLevel(c));
        if (choice.outOfCore && cinematic) {
            return makeError(ErrorCode::InvalidArgument,
                             "--mode cinematic renders in memory: leave out --full-resolution to "
                             "path trace the finest level that fits --max-memory");
        }
        if (choice.outOfCore)
            return renderOmeZarrOutOfCore(cmd, c, file);
        c.omeZarrLevel = choice.level;
    }
    LUCENT_ASSIGN_OR_RETURN(const auto volume, loadSceneInput(c, file));
    LUCENT_ASSIGN_OR_RETURN(auto setup, render::buildScene(volume, file.render));
    LUCENT_TRY(addSegmentsToScene(c.segments, c.input, *volume, file, setup.scene));
    LUCENT_TRY(attachOverlay(c, file, *volume, setup));
    warnAboutEyes(c.endoscopy, *volume, setup.scene.appearance);
    if (!c.saveScene.empty())
        LUCENT_TRY(scene::saveSceneFile(c.saveScene, file, setup));
    return renderFrames(c, *volume, file.render, setup, cinematic);
}

}  // namespace

void registerRender(CLI::App& app) {
    auto c = std::make_shared<RenderCli>();
    auto* cmd = app.add_subcommand(
        "render",
        "Render a volume to a PNG (composite, MIP, MinIP, average, isosurface, cinematic)");
    addRenderFlags(*cmd, *c, true);
    cmd->callback([cmd, c] {
        const auto done = run(cmd, *c);
        exitCode() = done ? 0 : reportError(done.error());
    });
}

}  // namespace lucent::cli
