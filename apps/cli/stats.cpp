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

nlohmann::ordered_json statsJson(const std::vector<segment::SegmentStatistics>& all) {
    nlohmann::ordered_json segments = nlohmann::ordered_json::array();
    for (const auto& s : all) {
        segments.push_back({{"label", s.label},
                            {"name", s.name},
                            {"voxels", s.voxels},
                            {"volume_ml", s.volumeMl},
                            {"anatomy_voxels", s.anatomyVoxels},
                            {"mean", number(s.mean)},
                            {"min", number(s.min)},
                            {"max", number(s.max)},
                            {"std", number(s.stdDev)}});
    }
    return {{"segments", segments}};
}

void printTable(const std::vector<segment::SegmentStatistics>& all) {
    std::printf("%6s  %-24s %10s %11s %10s %10s %10s %10s\n", "label", "name", "voxels",
                "volume_ml", "mean", "min", "max", "std");
    for (const auto& s : all) {
        std::printf("%6d  %-24s %10lld %11.4f %10.4g %10.4g %10.4g %10.4g\n", s.label,
                    s.name.c_str(), static_cast<long long>(s.voxels), s.volumeMl, s.mean, s.min,
                    s.max, s.stdDev);
    }
}

int runStats(const StatsOptions& o) {
    // No outputs, but the same refusals of folders and devices as text inputs elsewhere.
    std::vector<std::string> textFiles;
    if (!o.segmentation.colors.empty())
        textFiles.push_back(o.segmentation.colors);
    if (auto checked = checkOutputs({o.input.input, o.segmentation.segmentation}, {}, textFiles);
        !checked) {
        return reportError(checked.error());
    }
    auto anatomy = loadInput(o.input);
    if (!anatomy)
        return reportError(anatomy.error());
    auto segmentation = loadSegmentation(o.segmentation, o.input, *anatomy);
    if (!segmentation)
        return reportError(segmentation.error());
    ProgressBar bar("measuring");
    auto stats = segment::computeStatistics(*anatomy, segmentation->labels, segmentation->colors,
                                            bar.callback(), o.input.threads);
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
                  "Print {\"segments\": [{\"label\", \"name\", \"voxels\", \"volume_ml\", "
                  "\"anatomy_voxels\", \"mean\", \"min\", \"max\", \"std\"}]} (null where a label "
                  "covers no INPUT voxel)");
    cmd->callback([options] { exitCode() = runStats(*options); });
}

}  // namespace lucent::cli
