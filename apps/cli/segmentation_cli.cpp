#include "segmentation_cli.h"

#include <lucent/scene/scene_file.h>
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

std::string SegmentationOptions::colorsOf(std::size_t i) const {
    return i < colors.size() ? colors[i] : std::string();
}

void SegmentationOptions::appendFiles(std::vector<std::string>& inputs,
                                      std::vector<std::string>& textFiles) const {
    inputs.insert(inputs.end(), segmentations.begin(), segmentations.end());
    textFiles.insert(textFiles.end(), colors.begin(), colors.end());
}

Result<std::vector<std::vector<int>>> parseLabelLists(const std::vector<std::string>& texts,
                                                      std::size_t layers) {
    if (texts.size() > layers) {
        return makeError(ErrorCode::InvalidArgument,
                         "--show-segments is given " + std::to_string(texts.size()) +
                             " times for " + std::to_string(layers) +
                             " --segmentation (the k-th list goes with the k-th label map)");
    }
    std::vector<std::vector<int>> lists(layers);
    for (std::size_t i = 0; i < texts.size(); ++i) {
        LUCENT_ASSIGN_OR_RETURN(lists[i], parseLabelList(texts[i]));
    }
    return lists;
}

void addSegmentationOptions(CLI::App& command, SegmentationOptions& options, bool required) {
    auto* seg = command
                    .add_option("--segmentation", options.segmentations,
                                "Label map (NIfTI, NRRD, MetaImage, Slicer .seg.nrrd; integer "
                                "labels, 0 = none) in any grid: looked up by world position. "
                                "Repeatable: the layers are drawn in order, later over earlier, "
                                "and share --max-memory")
                    ->allow_extra_args(false);
    if (required)
        seg->required();
    command
        .add_option("--segment-colors", options.colors,
                    "Names and colours of the labels: Lucent JSON {\"7\": {\"name\": ..., "
                    "\"color\": [r, g, b], \"opacity\": a}}, niivue's R/G/B/labels JSON, or an "
                    "ITK-SNAP label description file. Repeatable: the k-th goes with the k-th "
                    "--segmentation")
        ->allow_extra_args(false);
}

Result<void> checkSegmentationCounts(const SegmentationOptions& options) {
    const std::size_t layers = options.segmentations.size();
    if (layers > scene::kMaxSegmentations) {
        return makeError(ErrorCode::InvalidArgument,
                         "--segmentation is given " + std::to_string(layers) + " times; at most " +
                             std::to_string(scene::kMaxSegmentations));
    }
    const std::size_t tables = options.colors.size();
    if (tables > layers) {
        return makeError(ErrorCode::InvalidArgument,
                         "--segment-colors is given " + std::to_string(tables) + " times for " +
                             std::to_string(layers) +
                             " --segmentation (the k-th table goes with the k-th label map)");
    }
    return {};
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
    command
        .add_option("--show-segments", options.shown,
                    "Only these labels, e.g. 1,4,7 (default: every label the colour table does "
                    "not hide). Repeatable: the k-th list goes with the k-th --segmentation")
        ->allow_extra_args(false);
}

Result<Segmentation> loadSegmentation(const std::string& path,
                                      const std::string& colors,
                                      const InputOptions& input,
                                      const Volume& anatomy) {
    LUCENT_ASSIGN_OR_RETURN(Volume volume, loadCompanion(path, input));
    Segmentation s;
    s.path = path;
    LUCENT_ASSIGN_OR_RETURN(s.labels, segment::LabelMap::fromVolume(std::move(volume), path));
    // A Slicer segmentation names its segments; a --segment-colors table overrides them.
    if (segment::isSlicerSegmentation(path)) {
        LUCENT_ASSIGN_OR_RETURN(s.colors, segment::readSlicerSegmentTable(path));
    }
    if (!colors.empty()) {
        LUCENT_ASSIGN_OR_RETURN(const auto table, segment::readColorTable(colors));
        s.colors.override(table);
        warnAboutAbsentLabels(s, colors);
    }
    if (!segment::overlaps(anatomy.geometry(), s.labels.geometry())) {
        warn(path + ": does not overlap " + input.input +
             " in patient space (check both files' origin and direction)");
    }
    if (s.labels.labels().empty())
        warn(path + ": holds no label (all voxels 0)");
    return s;
}

Result<std::vector<Segmentation>> loadSegmentations(const SegmentationOptions& options,
                                                    const InputOptions& input,
                                                    const Volume& anatomy) {
    LUCENT_TRY(checkSegmentationCounts(options));
    std::vector<Segmentation> layers;
    for (std::size_t i = 0; i < options.segmentations.size(); ++i) {
        LUCENT_ASSIGN_OR_RETURN(Segmentation s,
                                loadSegmentation(options.segmentations[i], options.colorsOf(i),
                                                 budgetLeft(input, layers), anatomy));
        layers.push_back(std::move(s));
    }
    distinguishLayers(layers);
    return layers;
}

InputOptions budgetLeft(const InputOptions& input, const std::vector<Segmentation>& loaded) {
    double usedMb = 0;
    for (const Segmentation& s : loaded)
        usedMb += double(s.labels.volume().bytes().size()) / (1024.0 * 1024.0);
    InputOptions left = input;
    left.maxMemoryMb = std::max(input.maxMemoryMb - usedMb, 1.0 / 1024);  // above 0: valid
    return left;
}

void distinguishLayers(std::vector<Segmentation>& layers) {
    if (layers.size() < 2)
        return;
    int offset = 0;
    for (Segmentation& s : layers) {
        const auto& present = s.labels.labels();
        segment::nameAfterFile(s.colors, present, s.path, offset);
        if (!present.empty())
            offset += present.back();
    }
}

}  // namespace lucent::cli
