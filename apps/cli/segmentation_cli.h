// `--segmentation FILE` and `--segment-colors FILE`, shared by the subcommands that take them.
#pragma once

#include <lucent/segment/color_table.h>
#include <lucent/segment/label_map.h>

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "cli_common.h"

namespace lucent::cli {

struct SegmentationOptions {
    std::string segmentation;  // label map file
    std::string colors;        // colour table file ("" = names from the file or defaults)
};

// The options of a segmentation drawn over an image (slice, render, view).
struct SegmentDrawOptions {
    SegmentationOptions files;
    float opacity = 0.5f;  // --segment-opacity
    bool outline = false;  // --segment-outline
    std::string shown;     // --show-segments "1,4,7"
    bool given() const { return !files.segmentation.empty(); }
};

struct Segmentation {
    segment::LabelMap labels;
    segment::ColorTable colors;
};

// "1,4,7" (--show-segments): the labels to show; empty text = all.
Result<std::vector<int>> parseLabelList(const std::string& text);

// Adds --segmentation (required when `required`) and --segment-colors.
void addSegmentationOptions(CLI::App& command, SegmentationOptions& options, bool required);

// Adds --segmentation, --segment-colors, --segment-opacity, --segment-outline, --show-segments.
void addSegmentDrawOptions(CLI::App& command, SegmentDrawOptions& options);

// Reads the label map (with the memory and thread limits of `input`, not its geometry
// overrides, which describe the anatomy) and its colour table. Warns when the label map does
// not overlap `anatomy`, and when the table names labels the map does not hold (ignored).
Result<Segmentation> loadSegmentation(const SegmentationOptions& options,
                                      const InputOptions& input,
                                      const Volume& anatomy);

}  // namespace lucent::cli
