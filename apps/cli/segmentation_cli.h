// `--segmentation FILE` and `--segment-colors FILE`, shared by the subcommands that take them.
#pragma once

#include <lucent/segment/color_table.h>
#include <lucent/segment/label_map.h>

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "cli_common.h"

namespace lucent::cli {

// `--segmentation` is repeatable (layers drawn in order, later over earlier); so is
// `--segment-colors`: the k-th table goes with the k-th label map (fewer tables: the rest
// have none).
struct SegmentationOptions {
    std::vector<std::string> segmentations;  // label map files
    std::vector<std::string> colors;         // colour table files
    bool given() const { return !segmentations.empty(); }
    // The colour table of the i-th label map ("" = names from the file or defaults).
    std::string colorsOf(std::size_t i) const;
    // Appends the label maps to `inputs` and the colour tables to `textFiles` (checkOutputs).
    void appendFiles(std::vector<std::string>& inputs, std::vector<std::string>& textFiles) const;
};

// The options of a segmentation drawn over an image (slice, render, view).
struct SegmentDrawOptions {
    SegmentationOptions files;
    float opacity = 0.5f;            // --segment-opacity
    bool outline = false;            // --segment-outline
    std::vector<std::string> shown;  // --show-segments "1,4,7", the k-th for the k-th layer
    bool given() const { return files.given(); }
};

struct Segmentation {
    std::string path;
    segment::LabelMap labels;
    segment::ColorTable colors;
};

// "1,4,7" (--show-segments): the labels to show; empty text = all.
Result<std::vector<int>> parseLabelList(const std::string& text);
// Repeated --show-segments: the k-th list goes with the k-th of `layers` label maps; the
// layers after the last list show every label (an empty list). More lists than layers is an
// InvalidArgument.
Result<std::vector<std::vector<int>>> parseLabelLists(const std::vector<std::string>& texts,
                                                      std::size_t layers);

// Adds --segmentation (required when `required`) and --segment-colors.
void addSegmentationOptions(CLI::App& command, SegmentationOptions& options, bool required);
// InvalidArgument for more than kMaxSegmentations label maps or more tables than maps.
Result<void> checkSegmentationCounts(const SegmentationOptions& options);

// Adds --segmentation, --segment-colors, --segment-opacity, --segment-outline, --show-segments.
void addSegmentDrawOptions(CLI::App& command, SegmentDrawOptions& options);

// Reads a label map (with the memory and thread limits of `input`, not its geometry
// overrides, which describe the anatomy) and its colour table ("" = none). Warns when the label
// map does not overlap `anatomy`, and when the table names labels the map does not hold
// (ignored).
Result<Segmentation> loadSegmentation(const std::string& path,
                                      const std::string& colors,
                                      const InputOptions& input,
                                      const Volume& anatomy);
// Every layer of `options`, in order. With more than one, the labels no table names are named
// after their file in colours that differ between layers (segment::nameAfterFile).
Result<std::vector<Segmentation>> loadSegmentations(const SegmentationOptions& options,
                                                    const InputOptions& input,
                                                    const Volume& anatomy);
// The --max-memory the next label map may use: the label maps share it, so 32 of them cannot
// take 32 times the limit.
InputOptions budgetLeft(const InputOptions& input, const std::vector<Segmentation>& loaded);
// With several layers: the labels of each named after its file (segment::nameAfterFile).
void distinguishLayers(std::vector<Segmentation>& layers);

}  // namespace lucent::cli
