// `lucent render INPUT -o OUT.png`: DESIGN.md's render contract. This file only maps flags to
// render::RenderOptions and writes PNGs; the library builds the scene and renders.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <lucent/io/file_util.h>
#include <lucent/io/gif_writer.h>
#include <lucent/io/png_writer.h>
#include <lucent/render/render_options.h>
#include <lucent/render/renderer.h>

#include "render_cli.h"

namespace lucent::cli {

namespace {

int run(const CLI::App* cmd, RenderCli& c) {
    auto options = toOptions(cmd, c);
    if (!options) return reportError(options.error());
    // Given at all, --turntable means a folder of frames: 0 used to write one PNG at its path.
    if (cmd->count("--turntable") > 0 && (c.turntable < 1 || c.turntable > 3600)) {
        return reportError(makeError(ErrorCode::InvalidArgument, "--turntable must be 1..3600 frames"));
    }
    if (!c.gif.empty() && c.turntable == 0) {
        return reportError(makeError(ErrorCode::InvalidArgument, "--gif needs --turntable N (the frames to animate)"));
    }
    auto loaded = loadInput(c.input);
    if (!loaded) return reportError(loaded.error());
    auto volume = std::make_shared<const Volume>(std::move(loaded).value());
    auto setup = render::buildScene(volume, *options);
    if (!setup) return reportError(setup.error());

    if (!c.saveScene.empty()) {
        const std::string json = render::sceneToJson(*options, *setup);
        auto saved = io::writeFileAtomically(c.saveScene, std::as_bytes(std::span(json.data(), json.size())));
        if (!saved) return reportError(saved.error());
    }

    render::Renderer renderer;
    const int frames = c.turntable > 0 ? c.turntable : 1;
    if (c.turntable > 0) {
        std::error_code ec;
        std::filesystem::create_directories(c.output, ec);
        if (ec || !std::filesystem::is_directory(c.output)) {
            return reportError(makeError(ErrorCode::Io, "cannot create the turntable output folder", c.output));
        }
    }
    std::optional<io::GifAnimation> gif;
    if (!c.gif.empty()) gif.emplace(setup->params.width, setup->params.height, 10);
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
        auto result = frames == 1 ? render::renderImage(scene, params, progress) : renderer.render(scene, params, progress);
        if (!result) return reportError(result.error());
        std::filesystem::path path = c.output;
        if (c.turntable > 0) {
            char name[32];
            std::snprintf(name, sizeof name, "frame_%03d.png", f);
            path /= name;
        }
        const auto& img = result->image;
        auto written = io::writePng(path, img.width, img.height, 4, img.rgba);
        if (!written) return reportError(written.error());
        if (gif) {
            if (auto added = gif->addFrame(img.rgba); !added) return reportError(added.error());
        }
    }
    if (gif) {
        if (auto written = gif->write(c.gif); !written) return reportError(written.error());
    }
    return 0;
}

}  // namespace

void registerRender(CLI::App& app) {
    auto c = std::make_shared<RenderCli>();
    auto* cmd = app.add_subcommand("render", "Render a volume to a PNG (composite, MIP, MinIP, average, isosurface)");
    addRenderFlags(*cmd, *c, true);
    cmd->callback([cmd, c] { exitCode() = run(cmd, *c); });
}

}  // namespace lucent::cli
