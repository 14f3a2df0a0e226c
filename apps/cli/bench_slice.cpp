// `lucent bench slice INPUT [slice options] [--repeat N] [--json]`: times mpr::reslice (or the
// curved reformat) with the same options as `lucent slice`, after one untimed warm-up run.
// Window/level and file output are not timed.
#include <time.h>

#include <cstdio>
#include <nlohmann/json.hpp>

#include "bench_common.h"
#include "slice_options.h"

namespace lucent::cli {

namespace {

// CPU time of the whole process (all threads) in ms: robust against other load on the machine.
struct BenchSliceOptions {
    SliceCliOptions slice;
    int repeat = 20;
    bool json = false;
};

int runBenchSlice(const BenchSliceOptions& o) {
    auto volume = loadInput(o.slice.input);
    if (!volume)
        return reportError(volume.error());
    const ValueRange range = volume->range();
    auto request = resolveSlice(o.slice, *volume, range);
    if (!request)
        return reportError(request.error());
    auto warm = runSlice(*request, *volume);
    if (!warm)
        return reportError(warm.error());
    resetPeakRss();
    std::vector<double> times, cpuTimes;
    for (int r = 0; r < o.repeat; ++r) {
        const double cpu0 = processCpuMs();
        Stopwatch watch;
        auto image = runSlice(*request, *volume);
        times.push_back(watch.elapsedMs());
        cpuTimes.push_back(processCpuMs() - cpu0);
        if (!image)
            return reportError(image.error());
    }
    const TimingStats s = summarize(times);
    const TimingStats cpu = summarize(cpuTimes);
    const double pixels = double(warm->width) * double(warm->height);
    double sum =
        0;  // mean over the image (background included), to check a peer samples the same plane
    for (float value : warm->values) sum += double(value);
    nlohmann::json j = {
        {"benchmark", "slice"},
        {"input", o.slice.input.input},
        {"plane", request->description},
        {"interpolation", o.slice.interp},
        {"width", warm->width},
        {"height", warm->height},
        {"pixel_spacing_mm", warm->geometry.pixelSpacingMm},
        {"slab_mm", o.slice.slabMm},
        {"threads", o.slice.input.threads == 0 ? defaultThreadCount() : o.slice.input.threads},
        {"repeat", o.repeat},
        {"median_ms", s.medianMs},
        {"min_ms", s.minMs},
        {"max_ms", s.maxMs},
        {"mean_ms", s.meanMs},
        {"cpu_median_ms", cpu.medianMs},
        {"cpu_min_ms", cpu.minMs},
        {"samples_per_second", s.medianMs > 0 ? pixels / (s.medianMs / 1000.0) : 0.0},
        {"output_mean", sum / pixels},
        {"peak_rss_mb", peakRssMb()}};
    if (o.json) {
        std::printf("%s\n", j.dump(2).c_str());
    } else {
        std::printf(
            "slice %s: %s %dx%d: median %.2f ms (min %.2f, max %.2f) over %d, peak RSS %.0f MiB\n",
            o.slice.input.input.c_str(), request->description.c_str(), warm->width, warm->height,
            s.medianMs, s.minMs, s.maxMs, o.repeat, peakRssMb());
    }
    return 0;
}

}  // namespace

void registerBenchSlice(CLI::App& bench) {
    auto o = std::make_shared<BenchSliceOptions>();
    auto* cmd =
        bench.add_subcommand("slice", "Time a reslice of INPUT (same options as `lucent slice`)");
    addInputOptions(*cmd, o->slice.input);
    addSliceOptions(*cmd, o->slice);
    cmd->add_option("--repeat", o->repeat, "Number of timed reslices")
        ->default_val(20)
        ->check(CLI::Range(1, 100000));
    cmd->add_flag("--json", o->json, "Print one JSON object");
    cmd->callback([o] { exitCode() = runBenchSlice(*o); });
}

}  // namespace lucent::cli
