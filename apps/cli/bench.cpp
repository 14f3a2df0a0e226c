// `lucent bench load|render|surface|slice INPUT [...] [--json]`: benchmarks that print one JSON
// object with median/min/max milliseconds and peak memory. Timing lives here, never in unit tests.
#include <lucent/io/open.h>

#include <cstdio>
#include <nlohmann/json.hpp>

#include "bench_common.h"
#include "cli_common.h"

namespace lucent::cli {

namespace {

struct BenchLoadOptions {
    InputOptions input;
    int repeat = 5;
    bool json = false;
};

int runBenchLoad(const BenchLoadOptions& o) {
    auto readOptions = toReadOptions(o.input);
    if (!readOptions)
        return reportError(readOptions.error());
    readOptions->warn = nullptr;  // warnings were shown by the first load, not per repetition
    std::vector<double> times;
    double volumeMb = 0;
    double peakMb = 0;
    double baselineMb = 0;
    for (int r = 0; r < o.repeat; ++r) {
        resetPeakRss();
        baselineMb = peakRssMb();
        Stopwatch watch;
        auto volume = io::open(o.input.input, *readOptions);
        const double ms = watch.elapsedMs();
        if (!volume)
            return reportError(volume.error());
        times.push_back(ms);
        volumeMb = double(volume->bytes().size()) / (1024.0 * 1024.0);
        peakMb = std::max(peakMb, peakRssMb());
    }
    const TimingStats s = summarize(times);
    const double mbPerS = volumeMb / (s.medianMs / 1000.0);
    nlohmann::json j = {
        {"benchmark", "load"},
        {"input", o.input.input},
        {"threads", o.input.threads == 0 ? defaultThreadCount() : o.input.threads},
        {"repeat", o.repeat},
        {"median_ms", s.medianMs},
        {"min_ms", s.minMs},
        {"max_ms", s.maxMs},
        {"volume_mb", volumeMb},
        {"mb_per_second", mbPerS},
        {"peak_rss_mb", peakMb},
        {"baseline_rss_mb", baselineMb},
        {"peak_over_volume", volumeMb > 0 ? (peakMb - baselineMb) / volumeMb : 0.0}};
    if (o.json) {
        std::printf("%s\n", j.dump(2).c_str());
    } else {
        std::printf(
            "load %s: median %.1f ms (min %.1f, max %.1f) over %d, %.0f MB/s, peak RSS %.0f MiB "
            "for a "
            "%.0f MiB volume\n",
            o.input.input.c_str(), s.medianMs, s.minMs, s.maxMs, o.repeat, mbPerS, peakMb,
            volumeMb);
    }
    return 0;
}

}  // namespace

void registerBenchRender(CLI::App& bench);
void registerBenchSurface(CLI::App& bench);
void registerBenchSlice(CLI::App& bench);
void registerBenchReconstruct(CLI::App& bench);

void registerBench(CLI::App& app) {
    auto* bench =
        app.add_subcommand("bench", "Benchmarks: median/min/max ms and peak memory as JSON");
    bench->require_subcommand(1);

    auto load = std::make_shared<BenchLoadOptions>();
    auto* cmd = bench->add_subcommand("load", "Time io::open (parse + decode + rescale) of INPUT");
    addInputOptions(*cmd, load->input);
    cmd->add_option("--repeat", load->repeat, "Number of timed loads")
        ->default_val(5)
        ->check(CLI::Range(1, 1000));
    cmd->add_flag("--json", load->json, "Print one JSON object");
    cmd->callback([load] { exitCode() = runBenchLoad(*load); });

    registerBenchRender(*bench);
    registerBenchSurface(*bench);
    registerBenchSlice(*bench);
    registerBenchReconstruct(*bench);
}

}  // namespace lucent::cli
