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

}  // namespace

void addRenderSegmentFlags(CLI::App& cmd, RenderSegmentsCli& s) {
    addSegmentationOptions(cmd, s.files, false);
    cmd.add_option("--segment-opacity", s.opacity,
                   "Opacity of the label surfaces in 3D, 0..1 (times each label's own)")
        ->default_val(1.0);
    cmd.add_option("--show-segments", s.shown,
                   "Only these labels, e.g. 1,4,7 (default: every label the colour table does "
                   "not hide)");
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
    if (given(cmd, "--segmentation")) {
        file.segmentation = scene::SegmentationLayer{};
        file.segmentation->path = s.files.segmentation;
    } else if (any && !file.segmentation) {
        return makeError(ErrorCode::InvalidArgument,
                         "--segment-colors, --segment-opacity, --show-segments and "
                         "--anatomy-opacity need --segmentation FILE");
    }
    LUCENT_TRY(checkUnit(s.opacity, "--segment-opacity"));
    LUCENT_TRY(checkUnit(s.anatomyOpacity, "--anatomy-opacity"));
    if (given(cmd, "--show-segments")) {
        LUCENT_ASSIGN_OR_RETURN(s.shownLabels, parseLabelList(s.shown));
    }
    if (!file.segmentation)
        return {};
    auto& layer = *file.segmentation;
    const bool fresh = given(cmd, "--segmentation");
    if (fresh || given(cmd, "--segment-colors"))
        layer.colors = s.files.colors;
    if (fresh || given(cmd, "--segment-opacity"))
        layer.surfaceOpacity = static_cast<float>(s.opacity);
    if (fresh || given(cmd, "--anatomy-opacity"))
        layer.anatomyOpacity = static_cast<float>(s.anatomyOpacity);
    return {};
}

Result<void> addSegmentsToScene(RenderSegmentsCli& s,
                                const InputOptions& input,
                                const Volume& anatomy,
                                scene::SceneFile& file,
                                render::Scene& scene) {
    if (!file.segmentation)
        return {};
    auto& layer = *file.segmentation;
    std::sort(layer.hidden.begin(), layer.hidden.end());
    if (scene.mode != render::RenderMode::Composite &&
        scene.mode != render::RenderMode::Isosurface) {
        return makeError(ErrorCode::InvalidArgument,
                         "--segmentation draws in the composite and isosurface modes, not " +
                             std::string(render::toString(scene.mode)) + " (--mode)");
    }
    const SegmentationOptions files{layer.path, layer.colors};
    LUCENT_ASSIGN_OR_RETURN(Segmentation seg, loadSegmentation(files, input, anatomy));
    if (!segment::overlaps(anatomy.geometry(), seg.labels.geometry()))
        return {};  // warned by loadSegmentation: the anatomy alone
    const auto& present = seg.labels.labels();
    if (s.shownLabels) {
        layer.hidden.clear();
        for (const int label : present) {
            if (std::find(s.shownLabels->begin(), s.shownLabels->end(), label) ==
                s.shownLabels->end())
                layer.hidden.push_back(label);
        }
    }
    auto out = std::make_shared<render::SegmentLayer>();
    out->labels = std::make_shared<const Volume>(seg.labels.volume());
    out->anatomyOpacity = layer.anatomyOpacity;
    for (const int label : present) {
        const segment::SegmentStyle style = seg.colors.styleOf(label);
        if (!style.visible || std::binary_search(layer.hidden.begin(), layer.hidden.end(), label))
            continue;
        out->shown.push_back({label,
                              {double(style.color.x), double(style.color.y), double(style.color.z)},
                              double(style.opacity) * double(layer.surfaceOpacity)});
    }
    if (s.shownLabels) {
        for (const int label : *s.shownLabels) {
            if (!std::binary_search(present.begin(), present.end(), label))
                warn(layer.path + ": --show-segments names label " + std::to_string(label) +
                     ", which it does not hold");
        }
    }
    scene.segments = std::move(out);
    return {};
}

}  // namespace lucent::cli
