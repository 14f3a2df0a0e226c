// `lucent bench reconstruct SEQ [reconstruct options] [--repeat N] [--json]`: times reading the
// sequence and placing its frames once, then the reconstruction (paste + hole filling) N times.
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>

#include "bench_common.h"
#include "reconstruct_flags.h"

namespace lucent::cli {

namespace {

struct BenchReconstructOptions {
    ReconstructFlags flags;
    int repeat = 5;
    bool json = false;
};

Result<void> runBenchReconstruct(const BenchReconstructOptions& o) {
    Stopwatch loadWatch;
    LUCENT_ASSIGN_OR_RETURN(ReconstructJob job, prepareReconstruction(o.flags, {}));
    const double loadMs = loadWatch.elapsedMs();
    std::vector<double> times;
    Vec3i dims;
    for (int r = 0; r < o.repeat; ++r) {
        Stopwatch watch;
        LUCENT_ASSIGN_OR_RETURN(
            ultrasound::Reconstruction rec,
            ultrasound::reconstructVolume(*job.sequence.images, job.placement.frames, job.settings,
                                          job.options));
        times.push_back(watch.elapsedMs());
        dims = rec.volume.dims();
    }
    const TimingStats s = summarize(times);
    const int threads = o.flags.input.threads == 0 ? defaultThreadCount() : o.flags.input.threads;
    const nlohmann::json j = {{"benchmark", "reconstruct"},
                              {"input", o.flags.input.input},
                              {"frames", job.placement.frames.size()},
                              {"output_dims", {dims.x, dims.y, dims.z}},
                              {"interpolation", toString(job.settings.interpolation)},
                              {"compounding", toString(job.settings.compounding)},
                              {"fill_holes", job.settings.fillHoles},
                              {"threads", threads},
                              {"repeat", o.repeat},
                              {"load_ms", loadMs},
                              {"median_ms", s.medianMs},
                              {"min_ms", s.minMs},
                              {"max_ms", s.maxMs},
                              {"peak_rss_mb", peakRssMb()}};
    if (o.json) {
        std::printf("%s\n", j.dump(2).c_str());
    } else {
        std::printf(
            "reconstruct %s: %zu frames into %lldx%lldx%lld (%s, %s%s): load %.0f ms, "
            "reconstruction median %.1f ms (min %.1f, max %.1f) over %d\n",
            o.flags.input.input.c_str(), job.placement.frames.size(), (long long)dims.x,
            (long long)dims.y, (long long)dims.z, toString(job.settings.interpolation),
            toString(job.settings.compounding), job.settings.fillHoles ? ", holes" : "", loadMs,
            s.medianMs, s.minMs, s.maxMs, o.repeat);
    }
    return {};
}

}  // namespace

void registerBenchReconstruct(CLI::App& bench) {
    auto o = std::make_shared<BenchReconstructOptions>();
    auto* cmd = bench.add_subcommand(
        "reconstruct", "Time freehand ultrasound reconstruction of a tracked sequence");
    addReconstructFlags(*cmd, o->flags);
    cmd->add_option("--repeat", o->repeat, "Number of timed runs")
        ->default_val(5)
        ->check(CLI::Range(1, 1000));
    cmd->add_flag("--json", o->json, "Print one JSON object");
    cmd->callback([o] {
        auto done = runBenchReconstruct(*o);
        exitCode() = done ? 0 : reportError(done.error());
    });
}

}  // namespace lucent::cli
