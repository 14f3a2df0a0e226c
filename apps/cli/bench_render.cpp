// `lucent bench render INPUT [render options] [--frames N] [--coarse] --json`: median/min/max ms
// per frame over a turntable of views (36 at 512x512 by default), or over the frames of an
// endoscopy fly-through (`--endoscopy --fly PATH.json`), samples per second and peak memory.
// Takes the same appearance, camera and quality flags as `lucent render`. With --overlay or
// --segmentation it also renders each view without the overlay or with the segments, in turn,
// and reports both medians and their ratio.
#include <lucent/render/renderer.h>

#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>

#include "bench_common.h"
#include "render_cli.h"

namespace lucent::cli {

namespace {

struct BenchRenderCli {
    RenderCli render;
    int frames = 36;
    int downscale = 1;
    double stepScale = 1;
    bool json = false;
};

// What one `bench render` run measured.
struct RenderTimings {
    TimingStats stats;
    TimingStats cpu;  // process CPU time per frame (all threads): steadier on a loaded machine
    std::int64_t samples = 0;
    double totalMs = 0;
};

void printRenderReport(const BenchRenderCli& b,
                       const Volume& volume,
                       const render::RenderOptions& options,
                       const render::SceneSetup& setup,
                       const render::RenderParams& params,
                       const RenderTimings& timings,
                       const std::optional<RenderTimings>& plain,
                       const std::optional<RenderTimings>& segmented) {
    const std::int64_t samples = timings.samples;
    const double totalMs = timings.totalMs;
    const TimingStats& s = timings.stats;
    const Vec3i d = volume.dims();
    // The first view's camera, so that a comparison (bench/vtk_render --camera) renders the same.
    const render::Camera first = render::cameraFor(volume, options, 0.0);
    auto triple = [](const Vec3d& v) { return nlohmann::json{v.x, v.y, v.z}; };
    const nlohmann::json camera = {{"position", triple(first.position)},
                                   {"focal_point", triple(first.focalPoint)},
                                   {"view_up", triple(first.viewUp)},
                                   {"view_angle_deg", first.viewAngleDeg},
                                   {"parallel", first.parallel}};
    nlohmann::json j = {
        {"benchmark", "render"},
        {"input", b.render.input.input},
        {"dims", {d.x, d.y, d.z}},
        {"preset", setup.presetName},
        {"mode", options.mode ? render::toString(*options.mode) : "default"},
        {"width", options.width},
        {"height", options.height},
        {"frames", b.frames},
        {"endoscopy", b.render.endoscopy.enabled},
        {"fly", b.render.endoscopy.fly},
        {"downscale", b.downscale},
        {"step_scale", b.stepScale},
        {"sample_distance_mm", render::effectiveSampleDistanceMm(setup.scene, params)},
        {"threads", options.threads == 0 ? defaultThreadCount() : options.threads},
        {"median_ms", s.medianMs},
        {"min_ms", s.minMs},
        {"max_ms", s.maxMs},
        {"mean_ms", s.meanMs},
        {"cpu_median_ms", timings.cpu.medianMs},
        {"samples_per_frame", b.frames ? samples / b.frames : 0},
        {"samples_per_second", totalMs > 0 ? double(samples) / (totalMs / 1000.0) : 0.0},
        {"peak_rss_mb", peakRssMb()},
        {"camera", camera}};
    if (plain) {  // timings are the fused frames
        j["overlay"] = b.render.overlay.file.empty() ? "(scene)" : b.render.overlay.file;
        j["plain_median_ms"] = plain->stats.medianMs;
        j["plain_min_ms"] = plain->stats.minMs;
        j["plain_max_ms"] = plain->stats.maxMs;
        j["plain_samples_per_frame"] = b.frames ? plain->samples / b.frames : 0;
        j["overlay_ratio"] = plain->stats.medianMs > 0 ? s.medianMs / plain->stats.medianMs : 0.0;
    }
    if (segmented) {
        j["segmented_median_ms"] = segmented->stats.medianMs;
        j["segmented_ratio"] = s.medianMs > 0 ? segmented->stats.medianMs / s.medianMs : 0.0;
    }
    if (b.json) {
        std::printf("%s\n", j.dump(2).c_str());
    } else {
        std::printf(
            "render %s: median %.1f ms (min %.1f, max %.1f) over %d views at %dx%d, %.0f M "
            "samples/s, "
            "peak RSS %.0f MiB\n",
            b.render.input.input.c_str(), s.medianMs, s.minMs, s.maxMs, b.frames, options.width,
            options.height, j["samples_per_second"].get<double>() / 1e6, peakRssMb());
        if (plain) {
            std::printf(
                "  with the overlay; without it: median %.1f ms (min %.1f, max %.1f): %.2fx\n",
                plain->stats.medianMs, plain->stats.minMs, plain->stats.maxMs,
                j["overlay_ratio"].get<double>());
        }
        if (segmented) {
            std::printf("  with --segmentation: median %.1f ms, %.2fx the plain render\n",
                        segmented->stats.medianMs, j["segmented_ratio"].get<double>());
        }
    }
}

// The timed views (a turntable, or the fly-through's cameras): one warm-up frame per scene (it
// builds what the renderer keeps across frames, as in the viewer), then each view rendered
// with every scene in turn, so that both see the same load on a shared machine. One
// RenderTimings per scene.
Result<std::vector<RenderTimings>> timeTurntable(const BenchRenderCli& b,
                                                 const Volume& volume,
                                                 const render::RenderOptions& options,
                                                 const std::vector<render::Scene>& scenes,
                                                 render::RenderParams params) {
    std::vector<render::Renderer> renderers(scenes.size());
    for (std::size_t s = 0; s < scenes.size(); ++s)
        LUCENT_TRY(renderers[s].render(scenes[s], params));
    std::vector<std::vector<double>> times(scenes.size()), cpuTimes(scenes.size());
    std::vector<RenderTimings> t(scenes.size());
    const std::vector<render::Camera>& flyCameras = b.render.endoscopy.cameras;
    ProgressBar bar("benchmarking");
    for (int f = 0; f < b.frames; ++f) {
        params.frameIndex = static_cast<std::uint32_t>(f);
        for (std::size_t s = 0; s < scenes.size(); ++s) {
            render::Scene scene = scenes[s];
            scene.camera = b.render.endoscopy.enabled
                               ? flyCameras[std::size_t(f) % flyCameras.size()]
                               : render::cameraFor(volume, options, 360.0 * f / b.frames);
            Stopwatch watch;
            const double cpuStart = processCpuMs();
            LUCENT_ASSIGN_OR_RETURN(const auto result, renderers[s].render(scene, params));
            const double ms = watch.elapsedMs();
            cpuTimes[s].push_back(processCpuMs() - cpuStart);
            times[s].push_back(ms);
            t[s].totalMs += ms;
            t[s].samples += result.stats.samples;
        }
        bar.update(double(f + 1) / b.frames);
    }
    for (std::size_t s = 0; s < scenes.size(); ++s) {
        t[s].stats = summarize(times[s]);
        t[s].cpu = summarize(cpuTimes[s]);
    }
    return t;
}

int runBenchRender(const CLI::App* cmd, BenchRenderCli& b) {
    b.render.endoscopy.frames = b.frames;  // --endoscopy --fly: the frames along the path
    auto file = toSceneFile(cmd, b.render);
    if (!file)
        return reportError(file.error());
    if (file->cinematic) {
        return reportError(makeError(ErrorCode::InvalidArgument,
                                     "bench render times the ray caster; for --mode cinematic use "
                                     "bench/cinematic_convergence.sh (time and PSNR per spp)"));
    }
    render::RenderOptions& options = file->render;
    options.fitForTurntable = true;  // the same framing for every view of the turntable
    auto loaded = loadSceneInput(b.render, *file);
    if (!loaded)
        return reportError(loaded.error());
    const std::shared_ptr<const Volume> volume = *loaded;
    auto setup = render::buildScene(volume, options);
    if (!setup)
        return reportError(setup.error());

    if (auto attached = attachOverlay(b.render, *file, *volume, *setup); !attached)
        return reportError(attached.error());
    render::RenderParams params = setup->params;
    params.downscale = b.downscale;
    params.stepScale = b.stepScale;
    resetPeakRss();
    // Timed in the same run, view by view in turn: with an overlay, the frame without it first;
    // with --segmentation, the frame with the segments after.
    std::vector<render::Scene> scenes{setup->scene};
    const bool fused = setup->scene.overlay.has_value();
    if (fused) {
        scenes.insert(scenes.begin(), setup->scene);
        scenes.front().overlay.reset();
    }
    if (!file->segmentations.empty()) {
        scenes.push_back(setup->scene);
        if (auto ok = addSegmentsToScene(b.render.segments, b.render.input, *volume, *file,
                                         scenes.back());
            !ok)
            return reportError(ok.error());
    }
    auto timed = timeTurntable(b, *volume, options, scenes, params);
    if (!timed)
        return reportError(timed.error());
    std::optional<RenderTimings> plain, segmented;
    if (fused)
        plain = (*timed)[0];
    if (!file->segmentations.empty())
        segmented = timed->back();
    printRenderReport(b, *volume, options, *setup, params, (*timed)[fused ? 1 : 0], plain,
                      segmented);
    return 0;
}

}  // namespace

void registerBenchRender(CLI::App& bench) {
    auto b = std::make_shared<BenchRenderCli>();
    auto* cmd = bench.add_subcommand("render",
                                     "Time a turntable of renders (same flags as `lucent render`)");
    addRenderFlags(*cmd, b->render, false);
    cmd->add_option(
           "--frames", b->frames,
           "Views around the vertical axis (with --endoscopy --fly: frames along the path)")
        ->default_val(36)
        ->check(CLI::Range(1, 3600));
    cmd->add_option("--downscale", b->downscale,
                    "Coarse pass: render at 1/N resolution (the viewer's interactive frames)")
        ->default_val(1)
        ->check(CLI::Range(1, 16));
    cmd->add_option("--step-scale", b->stepScale,
                    "Coarse pass: multiply the sample distance by this")
        ->default_val(1)
        ->check(CLI::Range(1.0, 16.0));
    cmd->add_flag("--json", b->json, "Print one JSON object");
    cmd->callback([cmd, b] { exitCode() = runBenchRender(cmd, *b); });
}

}  // namespace lucent::cli
