#include "undo_stack.h"

#include <utility>

namespace lucent::viewer {

namespace {
bool sameCamera(const render::Camera& a, const render::Camera& b) {
    return a.position == b.position && a.focalPoint == b.focalPoint && a.viewUp == b.viewUp &&
           a.viewAngleDeg == b.viewAngleDeg && a.parallel == b.parallel &&
           a.parallelScale == b.parallelScale;
}

bool sameCrop(const std::optional<render::CropBox>& a, const std::optional<render::CropBox>& b) {
    if (!a || !b)
        return !a && !b;
    return a->lower == b->lower && a->upper == b->upper;
}

bool sameClipPlanes(const std::vector<render::ClipPlane>& a,
                    const std::vector<render::ClipPlane>& b) {
    if (a.size() != b.size())
        return false;
    for (std::size_t i = 0; i < a.size(); ++i) {
        if (!(a[i].pointMm == b[i].pointMm) || !(a[i].normal == b[i].normal))
            return false;
    }
    return true;
}
}  // namespace

bool sameViewState(const ViewState& x, const ViewState& y) {
    const render::RenderOptions& a = x.options;
    const render::RenderOptions& b = y.options;
    const bool cameras = a.camera.has_value() == b.camera.has_value() &&
                         (!a.camera || sameCamera(*a.camera, *b.camera));
    return x.pose == y.pose && cameras && x.windowLevel.window == y.windowLevel.window &&
           x.windowLevel.level == y.windowLevel.level && x.windowEntry == y.windowEntry &&
           a.preset == b.preset && a.tfPath == b.tfPath && a.appearance == b.appearance &&
           a.mode == b.mode && a.isoValues == b.isoValues && a.view == b.view &&
           a.azimuthDeg == b.azimuthDeg && a.elevationDeg == b.elevationDeg &&
           a.rollDeg == b.rollDeg && a.zoom == b.zoom && a.dolly == b.dolly &&
           a.parallel == b.parallel && a.viewAngleDeg == b.viewAngleDeg &&
           a.fitForTurntable == b.fitForTurntable && a.sampleDistanceMm == b.sampleDistanceMm &&
           a.interpolation == b.interpolation && a.jitter == b.jitter &&
           a.earlyTerminationOpacity == b.earlyTerminationOpacity && a.reference == b.reference &&
           a.noShade == b.noShade && a.ambient == b.ambient && a.diffuse == b.diffuse &&
           a.specular == b.specular && a.specularPower == b.specularPower &&
           a.gradientSmoothingMm == b.gradientSmoothingMm && a.shiftHu == b.shiftHu &&
           sameCrop(a.crop, b.crop) && sameClipPlanes(a.clipPlanes, b.clipPlanes) &&
           a.planes == b.planes && a.planesWindow == b.planesWindow &&
           a.planesOnly == b.planesOnly && a.background == b.background &&
           a.transparent == b.transparent;
}

void UndoStack::reset(ViewState current) {
    clear();
    current_ = std::move(current);
}

void UndoStack::clear() {
    current_.reset();
    undo_.clear();
    redo_.clear();
}

bool UndoStack::record(ViewState now) {
    if (!current_) {
        current_ = std::move(now);
        return false;
    }
    if (sameViewState(*current_, now))
        return false;
    undo_.push_back(std::move(*current_));
    if (undo_.size() > kMaxSteps)
        undo_.pop_front();
    current_ = std::move(now);
    redo_.clear();
    return true;
}

std::optional<ViewState> UndoStack::undo() {
    if (undo_.empty() || !current_)
        return std::nullopt;
    redo_.push_back(std::move(*current_));
    current_ = std::move(undo_.back());
    undo_.pop_back();
    return current_;
}

std::optional<ViewState> UndoStack::redo() {
    if (redo_.empty() || !current_)
        return std::nullopt;
    undo_.push_back(std::move(*current_));
    current_ = std::move(redo_.back());
    redo_.pop_back();
    return current_;
}

}  // namespace lucent::viewer
