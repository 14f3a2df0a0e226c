#include "segmentation_cli.h"

#include <lucent/segment/slicer_segmentation.h>

#include <algorithm>
#include <cstdlib>

#include "companion_input.h"

namespace lucent::cli {

namespace {

std::string joinLabels(const std::vector<int>& labels) {
    std::string text;
    for (std::size_t n = 0; n < labels.size() && n < 10; ++n) {
        text += (n ? ", " : "") + std::to_string(labels[n]);
    }
    if (labels.size() > 10)
        text += ", ... (" + std::to_string(labels.size()) + " in all)";
    return text;
}

void warnAboutAbsentLabels(const Segmentation& s, const std::string& colorsPath) {
    std::vector<int> absent;
    const auto& present = s.labels.labels();
    for (const int label : s.colors.labels()) {
        if (!std::binary_search(present.begin(), present.end(), label))
            absent.push_back(label);
    }
    if (!absent.empty()) {
        warn(colorsPath +
             ": names labels the segmentation does not hold (ignored): " + joinLabels(absent));
    }
}

}  // namespace

Result<std::vector<int>> parseLabelList(const std::string& text) {
    std::vector<int> labels;
    std::size_t start = 0;
    while (start < text.size()) {
        const std::size_t end = std::min(text.find(',', start), text.size());
        const std::string item = text.substr(start, end - start);
        char* stop = nullptr;
        const long value = std::strtol(item.c_str(), &stop, 10);
        if (item.empty() || *stop != '\0' || value < 1 || value > segment::kMaxLabel) {
            return makeError(
                ErrorCode::InvalidArgument,
                "--show-segments takes labels 1 to 65535 separated by commas, got '" + text + "'");
        }
        labels.push_back(static_cast<int>(value));
        start = end + 1;
    }
    return labels;
}

void addSegmentationOptions(CLI::App& command, SegmentationOptions& options, bool required) {
    auto* seg = command.add_option("--segmentation", options.segmentation,
                                   "Label map (NIfTI, NRRD, MetaImage; integer labels, 0 = none) "
                                   "in any grid: looked up by world position");
    if (required)
        seg->required();
    command.add_option("--segment-colors", options.colors,
                       "Names and colours of the labels: Lucent JSON {\"7\": {\"name\": ..., "
                       "\"color\": [r, g, b], \"opacity\": a}}, niivue's R/G/B/labels JSON, or "
                       "an ITK-SNAP label description file");
}

void addSegmentDrawOptions(CLI::App& command, SegmentDrawOptions& options) {
    addSegmentationOptions(command, options.files, false);
    command
        .add_option("--segment-opacity", options.opacity,
                    "Fill opacity of the labels, 0..1 (times each label's own; 0 with "
                    "--segment-outline draws outlines only)")
        ->default_val(0.5)
        ->check(CLI::Range(0.0, 1.0));
    command.add_flag("--segment-outline", options.outline,
                     "Outline each label's boundary in its colour");
    command.add_option("--show-segments", options.shown,
                       "Only these labels, e.g. 1,4,7 (default: every label the colour table "
                       "does not hide)");
}

Result<Segmentation> loadSegmentation(const SegmentationOptions& options,
                                      const InputOptions& input,
                                      const Volume& anatomy) {
    LUCENT_ASSIGN_OR_RETURN(Volume volume, loadCompanion(options.segmentation, input));
    Segmentation s;
    LUCENT_ASSIGN_OR_RETURN(s.labels,
                            segment::LabelMap::fromVolume(std::move(volume), options.segmentation));
    // A Slicer segmentation names its segments; a --segment-colors table overrides them.
    if (segment::isSlicerSegmentation(options.segmentation)) {
        LUCENT_ASSIGN_OR_RETURN(s.colors, segment::readSlicerSegmentTable(options.segmentation));
    }
    if (!options.colors.empty()) {
        LUCENT_ASSIGN_OR_RETURN(const auto table, segment::readColorTable(options.colors));
        s.colors.override(table);
        warnAboutAbsentLabels(s, options.colors);
    }
    if (!segment::overlaps(anatomy.geometry(), s.labels.geometry())) {
        warn(options.segmentation + ": does not overlap " + input.input +
             " in patient space (check both files' origin and direction)");
    }
    if (s.labels.labels().empty())
        warn(options.segmentation + ": holds no label (all voxels 0)");
    return s;
}

}  // namespace lucent::cli
