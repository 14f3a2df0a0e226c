// `lucent render INPUT -o OUT.png`: DESIGN.md's render contract. This file only maps flags to
// render::RenderOptions and writes PNGs; the library builds the scene and renders.
#include <lucent/io/atomic_folder.h>
#include <lucent/io/file_util.h>
#include <lucent/io/gif_writer.h>
#include <lucent/io/png_writer.h>
#include <lucent/render/render_options.h>
#include <lucent/render/renderer.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>

#include "render_cli.h"

namespace lucent::cli {

namespace {

// "frame_000.png" (three or more digits): the files a turntable writes.
bool isFrameName(const std::string& name) {
    return name.size() >= 13 && name.compare(0, 6, "frame_") == 0 &&
           name.compare(name.size() - 4, 4, ".png") == 0 &&
           name.find_first_not_of("0123456789", 6) == name.size() - 4;
}

int run(const CLI::App* cmd, RenderCli& c) {
    auto options = toOptions(cmd, c);
    if (!options)
        return reportError(options.error());
    // Given at all, --turntable means a folder of frames: 0 used to write one PNG at its path.
    if (cmd->count("--turntable") > 0 && (c.turntable < 1 || c.turntable > 3600)) {
        return reportError(
            makeError(ErrorCode::InvalidArgument, "--turntable must be 1..3600 frames"));
    }
    if (!c.gif.empty() && c.turntable == 0) {
        return reportError(makeError(ErrorCode::InvalidArgument,
                                     "--gif needs --turntable N (the frames to animate)"));
    }
    if (auto ok =
            checkOutputs({c.input.input}, {{c.output, c.turntable > 0}, {c.saveScene}, {c.gif}},
                         {c.tf, c.scene});
        !ok) {
        return reportError(ok.error());
    }
    if (c.turntable == 0) {
        if (auto ok = io::checkOutputExtension(c.output, {".png"}, "PNG"); !ok)
            return reportError(ok.error());
    }
    if (!c.gif.empty()) {
        if (auto ok = io::checkOutputExtension(c.gif, {".gif"}, "GIF"); !ok)
            return reportError(ok.error());
    }
    auto loaded = loadInput(c.input);
    if (!loaded)
        return reportError(loaded.error());
    auto volume = std::make_shared<const Volume>(std::move(loaded).value());
    auto setup = render::buildScene(volume, *options);
    if (!setup)
        return reportError(setup.error());

    if (!c.saveScene.empty()) {
        const std::string json = render::sceneToJson(*options, *setup);
        auto saved = io::writeFileAtomically(c.saveScene,
                                             std::as_bytes(std::span(json.data(), json.size())));
        if (!saved)
            return reportError(saved.error());
    }

    render::Renderer renderer;
    const int frames = c.turntable > 0 ? c.turntable : 1;
    // The frames go into a temporary folder renamed onto -o at the end: an interrupted or
    // failed turntable leaves nothing, and only an earlier turntable is ever replaced.
    std::optional<io::AtomicFolder> folder;
    if (c.turntable > 0) {
        auto created = io::AtomicFolder::create(c.output, isFrameName);
        if (!created)
            return reportError(created.error());
        folder.emplace(std::move(created).value());
    }
    std::optional<io::GifAnimation> gif;
    if (!c.gif.empty())
        gif.emplace(setup->params.width, setup->params.height, 10);
    ProgressBar bar("rendering");
    for (int f = 0; f < frames; ++f) {
        render::Scene scene = setup->scene;
        render::RenderParams params = setup->params;
        if (c.turntable > 0) {
            scene.camera = render::cameraFor(*volume, *options, 360.0 * f / frames);
            params.frameIndex = static_cast<std::uint32_t>(f);
        }
        auto progress = [&](double fraction) {
            bar.update((f + fraction) / frames);
            return true;
        };
        // One frame: the one-shot path, which skips the caches only later frames would use.
        auto result = frames == 1 ? render::renderImage(scene, params, progress)
                                  : renderer.render(scene, params, progress);
        if (!result)
            return reportError(result.error());
        std::filesystem::path path = c.output;
        if (folder) {
            char name[32];
            std::snprintf(name, sizeof name, "frame_%03d.png", f);
            path = folder->path() / name;
        }
        const auto& img = result->image;
        auto written = io::writePng(path, img.width, img.height, 4, img.rgba);
        if (!written)
            return reportError(written.error());
        if (gif) {
            if (auto added = gif->addFrame(img.rgba); !added)
                return reportError(added.error());
        }
    }
    if (gif) {
        if (auto written = gif->write(c.gif); !written)
            return reportError(written.error());
    }
    if (folder) {
        if (auto committed = folder->commit(); !committed)
            return reportError(committed.error());
    }
    return 0;
}

}  // namespace

void registerRender(CLI::App& app) {
    auto c = std::make_shared<RenderCli>();
    auto* cmd = app.add_subcommand(
        "render", "Render a volume to a PNG (composite, MIP, MinIP, average, isosurface)");
    addRenderFlags(*cmd, *c, true);
    cmd->callback([cmd, c] { exitCode() = run(cmd, *c); });
}

}  // namespace lucent::cli
