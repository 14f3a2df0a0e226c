#include "render_segments.h"

#include <lucent/render/segment_layer.h>

#include <algorithm>
#include <cmath>
#include <memory>

#include "companion_input.h"

namespace lucent::cli {

namespace {

bool given(const CLI::App* cmd, const char* name) {
    return cmd->count(name) > 0;
}

Result<void> checkUnit(double value, const char* flag) {
    if (!(value >= 0 && value <= 1))
        return makeError(ErrorCode::InvalidArgument, std::string(flag) + " must be 0 to 1");
    return {};
}

// --show-segments: the labels of `present` it does not list are hidden; a listed label the
// label map at `path` does not hold is warned about.
void hideUnlisted(const std::vector<int>& shown,
                  const std::vector<int>& present,
                  std::vector<int>& hidden,
                  const std::string& path) {
    hidden.clear();
    for (const int label : present) {
        if (std::find(shown.begin(), shown.end(), label) == shown.end())
            hidden.push_back(label);
    }
    for (const int label : shown) {
        if (!std::binary_search(present.begin(), present.end(), label))
            warn(path + ": --show-segments names label " + std::to_string(label) +
                 ", which it does not hold");
    }
}

std::shared_ptr<const render::SegmentLayer> renderLayer(const Segmentation& seg,
                                                        const scene::SegmentationLayer& layer) {
    auto out = std::make_shared<render::SegmentLayer>();
    out->labels = std::make_shared<const Volume>(seg.labels.volume());
    out->anatomyOpacity = layer.anatomyOpacity;
    for (const int label : seg.labels.labels()) {
        const segment::SegmentStyle style = seg.colors.styleOf(label);
        if (!style.visible || std::binary_search(layer.hidden.begin(), layer.hidden.end(), label))
            continue;
        out->shown.push_back({label,
                              {double(style.color.x), double(style.color.y), double(style.color.z)},
                              double(style.opacity) * double(layer.surfaceOpacity)});
    }
    return out;
}

}  // namespace

void addRenderSegmentFlags(CLI::App& cmd, RenderSegmentsCli& s) {
    addSegmentationOptions(cmd, s.files, false);
    cmd.add_option("--segment-opacity", s.opacity,
                   "Opacity of the label surfaces in 3D, 0..1 (times each label's own)")
        ->default_val(1.0);
    cmd.add_option("--show-segments", s.shown,
                   "Only these labels, e.g. 1,4,7 (default: every label the colour table does "
                   "not hide). Repeatable: the k-th list goes with the k-th --segmentation")
        ->allow_extra_args(false);
    cmd.add_option("--anatomy-opacity", s.anatomyOpacity,
                   "With --segmentation: weight of the anatomy's rendering over the label "
                   "surfaces, 0..1 (0 = segments only)")
        ->default_val(0.5);
}

Result<void> applyRenderSegmentFlags(const CLI::App* cmd,
                                     RenderSegmentsCli& s,
                                     scene::SceneFile& file) {
    const bool any = given(cmd, "--segment-colors") || given(cmd, "--segment-opacity") ||
                     given(cmd, "--show-segments") || given(cmd, "--anatomy-opacity");
    const bool fresh = given(cmd, "--segmentation");
    if (fresh) {
        LUCENT_TRY(checkSegmentationCounts(s.files));
        file.segmentations.assign(s.files.segmentations.size(), scene::SegmentationLayer{});
        for (std::size_t i = 0; i < file.segmentations.size(); ++i)
            file.segmentations[i].path = s.files.segmentations[i];
    } else if (any && file.segmentations.empty()) {
        return makeError(ErrorCode::InvalidArgument,
                         "--segment-colors, --segment-opacity, --show-segments and "
                         "--anatomy-opacity need --segmentation FILE");
    }
    LUCENT_TRY(checkUnit(s.opacity, "--segment-opacity"));
    LUCENT_TRY(checkUnit(s.anatomyOpacity, "--anatomy-opacity"));
    if (given(cmd, "--show-segments")) {
        LUCENT_ASSIGN_OR_RETURN(s.shownLabels, parseLabelLists(s.shown, file.segmentations.size()));
        s.shownLabels->resize(s.shown.size());  // the layers after them keep their hidden labels
    }
    // Over a scene's layers, the k-th --segment-colors replaces the k-th layer's table.
    const std::size_t tables = s.files.colors.size();
    if (!fresh && tables > file.segmentations.size()) {
        return makeError(ErrorCode::InvalidArgument,
                         "--segment-colors is given " + std::to_string(tables) +
                             " times for the scene's " + std::to_string(file.segmentations.size()) +
                             " segmentations");
    }
    for (std::size_t i = 0; i < file.segmentations.size(); ++i) {
        auto& layer = file.segmentations[i];
        if (fresh || i < tables)
            layer.colors = s.files.colorsOf(i);
        if (fresh || given(cmd, "--segment-opacity"))
            layer.surfaceOpacity = static_cast<float>(s.opacity);
        if (fresh || given(cmd, "--anatomy-opacity"))
            layer.anatomyOpacity = static_cast<float>(s.anatomyOpacity);
    }
    return {};
}

Result<void> addSegmentsToScene(RenderSegmentsCli& s,
                                const InputOptions& input,
                                const Volume& anatomy,
                                scene::SceneFile& file,
                                render::Scene& scene) {
    if (file.segmentations.empty())
        return {};
    if (scene.mode != render::RenderMode::Composite &&
        scene.mode != render::RenderMode::Isosurface) {
        return makeError(ErrorCode::InvalidArgument,
                         "--segmentation draws in the composite and isosurface modes, not " +
                             std::string(render::toString(scene.mode)) + " (--mode)");
    }
    std::vector<Segmentation> loaded;
    for (const auto& layer : file.segmentations) {
        LUCENT_ASSIGN_OR_RETURN(
            Segmentation seg,
            loadSegmentation(layer.path, layer.colors, budgetLeft(input, loaded), anatomy));
        loaded.push_back(std::move(seg));
    }
    distinguishLayers(loaded);
    scene.segments.clear();
    for (std::size_t i = 0; i < loaded.size(); ++i) {
        auto& layer = file.segmentations[i];
        const auto& present = loaded[i].labels.labels();
        std::sort(layer.hidden.begin(), layer.hidden.end());
        if (s.shownLabels && i < s.shownLabels->size())
            hideUnlisted((*s.shownLabels)[i], present, layer.hidden, layer.path);
        // A label map that does not overlap was warned about: the anatomy renders without it.
        if (segment::overlaps(anatomy.geometry(), loaded[i].labels.geometry()))
            scene.segments.push_back(renderLayer(loaded[i], layer));
    }
    return {};
}

}  // namespace lucent::cli
