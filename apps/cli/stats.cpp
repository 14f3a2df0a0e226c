// `lucent stats INPUT --segmentation SEG [--segment-colors FILE] [--json]`: per label its name,
// voxel count, volume in mL, and the mean/min/max/std of INPUT's values inside it.
#include <lucent/segment/statistics.h>

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "cli_common.h"
#include "segmentation_cli.h"

namespace lucent::cli {

namespace {

struct StatsOptions {
    InputOptions input;
    SegmentationOptions segmentation;
    bool json = false;
};

// NaN (a segment with no anatomy voxel inside) is JSON null.
nlohmann::ordered_json number(double v) {
    return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(nullptr);
}

struct LayerStatistics {
    std::string path;  // the label map
    std::vector<segment::SegmentStatistics> segments;
};

nlohmann::ordered_json statsJson(const std::vector<LayerStatistics>& layers) {
    nlohmann::ordered_json segments = nlohmann::ordered_json::array();
    for (const auto& layer : layers) {
        for (const auto& s : layer.segments) {
            segments.push_back({{"label", s.label},
                                {"name", s.name},
                                {"segmentation", layer.path},
                                {"voxels", s.voxels},
                                {"volume_ml", s.volumeMl},
                                {"anatomy_voxels", s.anatomyVoxels},
                                {"mean", number(s.mean)},
                                {"min", number(s.min)},
                                {"max", number(s.max)},
                                {"std", number(s.stdDev)}});
        }
    }
    return {{"segments", segments}};
}

// One table; with several label maps, each under a line naming it.
void printTable(const std::vector<LayerStatistics>& layers) {
    std::printf("%6s  %-24s %10s %11s %10s %10s %10s %10s\n", "label", "name", "voxels",
                "volume_ml", "mean", "min", "max", "std");
    for (const auto& layer : layers) {
        if (layers.size() > 1)
            std::printf("%s\n", layer.path.c_str());
        for (const auto& s : layer.segments) {
            std::printf("%6d  %-24s %10lld %11.4f %10.4g %10.4g %10.4g %10.4g\n", s.label,
                        s.name.c_str(), static_cast<long long>(s.voxels), s.volumeMl, s.mean, s.min,
                        s.max, s.stdDev);
        }
    }
}

Result<std::vector<LayerStatistics>> measure(const StatsOptions& o) {
    // No outputs, but the same refusals of folders and devices as text inputs elsewhere.
    std::vector<std::string> inputs{o.input.input};
    std::vector<std::string> textFiles;
    o.segmentation.appendFiles(inputs, textFiles);
    LUCENT_TRY(checkOutputs(inputs, {}, textFiles));
    LUCENT_TRY(checkSegmentationCounts(o.segmentation));
    LUCENT_ASSIGN_OR_RETURN(const Volume anatomy, loadInput(o.input));
    LUCENT_ASSIGN_OR_RETURN(const auto layers, loadSegmentations(o.segmentation, o.input, anatomy));
    ProgressBar bar("measuring");
    std::vector<LayerStatistics> all;
    for (std::size_t i = 0; i < layers.size(); ++i) {
        const ProgressFn progress = [&bar, i, n = layers.size()](double f) {
            bar.update((double(i) + f) / double(n));
            return true;
        };
        LUCENT_ASSIGN_OR_RETURN(
            auto stats, segment::computeStatistics(anatomy, layers[i].labels, layers[i].colors,
                                                   progress, o.input.threads));
        all.push_back({layers[i].path, std::move(stats)});
    }
    return all;
}

int runStats(const StatsOptions& o) {
    auto stats = measure(o);
    if (!stats)
        return reportError(stats.error());
    if (o.json) {
        std::printf("%s\n", statsJson(*stats).dump(2).c_str());
    } else {
        printTable(*stats);
    }
    return 0;
}

}  // namespace

void registerStats(CLI::App& app) {
    auto options = std::make_shared<StatsOptions>();
    auto* cmd = app.add_subcommand(
        "stats",
        "Per label of a segmentation: name, voxel count and volume (mL, in the label map's "
        "grid), and the mean/min/max/std of INPUT's values at its voxels inside the label");
    addInputOptions(*cmd, options->input);
    addSegmentationOptions(*cmd, options->segmentation, true);
    cmd->add_flag("--json", options->json,
                  "Print {\"segments\": [{\"label\", \"name\", \"segmentation\" (its file), "
                  "\"voxels\", \"volume_ml\", \"anatomy_voxels\", \"mean\", \"min\", \"max\", "
                  "\"std\"}]} (null where a label covers no INPUT voxel); several "
                  "--segmentation follow one another");
    cmd->callback([options] { exitCode() = runStats(*options); });
}

}  // namespace lucent::cli
