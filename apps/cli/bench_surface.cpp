// `lucent bench surface INPUT --iso HU [surface options] [--repeat N] [--json]`: times
// isosurface extraction plus the requested post-processing (the volume is loaded once).
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>

#include "bench_common.h"
#include "surface_common.h"

namespace lucent::cli {

namespace {

struct BenchSurfaceOptions {
    SurfaceOptions surface;
    int repeat = 5;
    bool json = false;
};

int runBenchSurface(const BenchSurfaceOptions& o) {
    if (auto ok = validateSurfaceOptions(o.surface); !ok)
        return reportError(ok.error());
    auto volume = loadInput(o.surface.input);
    if (!volume)
        return reportError(volume.error());
    std::vector<double> times;
    std::size_t triangles = 0, vertices = 0;
    double peakMb = 0;
    resetPeakRss();
    const double baselineMb = peakRssMb();
    for (int r = 0; r < o.repeat; ++r) {
        Stopwatch watch;
        auto mesh = buildSurface(*volume, o.surface, nullptr);
        const double ms = watch.elapsedMs();
        if (!mesh)
            return reportError(mesh.error());
        times.push_back(ms);
        triangles = mesh->triangleCount();
        vertices = mesh->vertexCount();
        peakMb = std::max(peakMb, peakRssMb());
    }
    const TimingStats s = summarize(times);
    const int threads =
        o.surface.input.threads == 0 ? defaultThreadCount() : o.surface.input.threads;
    const double voxels = double(volume->voxelCount());
    nlohmann::json j = {
        {"benchmark", "surface"},
        {"input", o.surface.input.input},
        {"iso", o.surface.iso.value_or(0)},
        {"smooth", smoothIterations(o.surface)},
        {"decimate", o.surface.decimate},
        {"largest", o.surface.largest},
        {"threads", threads},
        {"repeat", o.repeat},
        {"median_ms", s.medianMs},
        {"min_ms", s.minMs},
        {"max_ms", s.maxMs},
        {"mean_ms", s.meanMs},
        {"samples_per_second", s.medianMs > 0 ? voxels / (s.medianMs / 1000.0) : 0.0},
        {"triangles", triangles},
        {"vertices", vertices},
        {"peak_rss_mb", peakMb},
        {"baseline_rss_mb", baselineMb}};
    if (o.json) {
        std::printf("%s\n", j.dump(2).c_str());
    } else {
        std::printf(
            "surface %s iso %g: median %.1f ms (min %.1f, max %.1f) over %d, %zu triangles, peak "
            "RSS %.0f MiB\n",
            o.surface.input.input.c_str(), o.surface.iso.value_or(0), s.medianMs, s.minMs, s.maxMs,
            o.repeat, triangles, peakMb);
    }
    return 0;
}

}  // namespace

void registerBenchSurface(CLI::App& bench) {
    auto o = std::make_shared<BenchSurfaceOptions>();
    auto* cmd = bench.add_subcommand(
        "surface", "Time isosurface extraction (+ smoothing/decimation) of INPUT");
    addSurfaceOptions(*cmd, o->surface);
    cmd->add_option("--repeat", o->repeat, "Number of timed runs")
        ->default_val(5)
        ->check(CLI::Range(1, 1000));
    cmd->add_flag("--json", o->json, "Print one JSON object");
    cmd->callback([o] { exitCode() = runBenchSurface(*o); });
}

}  // namespace lucent::cli
