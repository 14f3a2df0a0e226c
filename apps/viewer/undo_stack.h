// UndoStack: the viewer's undo/redo history of how the study looks, as snapshots. A step is the
// 3D view's options (preset, mode, the transfer-function curves, isosurfaces, shading, quality,
// crop, planes, the camera given) together with its interactive orbit, zoom and pan and the slices'
// window/level. The window records the state after each finished change (a released drag, a slider
// step, a chosen preset, a wheel burst), so a drag is one step however many frames it drew; a
// record equal to the current state adds nothing. New changes after an undo drop the redo steps;
// the history is bounded (kMaxSteps, oldest dropped) and starts afresh with each volume.
#pragma once

#include <lucent/mpr/window_level.h>
#include <lucent/render/render_options.h>

#include <cstddef>
#include <deque>
#include <optional>
#include <string>
#include <vector>

#include "render_view.h"

namespace lucent::viewer {

struct ViewState {
    render::RenderOptions options;  // the 3D view's base options (the panel's choices applied)
    RenderView::Pose pose;
    // The slice views' window/level and the W/L box's entry ("" default, a preset, "custom").
    mpr::WindowLevel windowLevel;
    std::string windowEntry;
};

// The same look and view: every option an undo step restores. The output size, threads and
// the planes' point (it follows the crosshair, which is not undone) are not compared.
bool sameViewState(const ViewState& a, const ViewState& b);

class UndoStack {
public:
    static constexpr std::size_t kMaxSteps = 200;

    // Forgets the history; `current` is the state now.
    void reset(ViewState current);
    void clear();
    // The state after a change: the previous one becomes an undo step unless they are the
    // same (true: a step was added; the redo steps are dropped).
    bool record(ViewState now);
    // The state to show (it becomes the current one), or nullopt when there is none.
    std::optional<ViewState> undo();
    std::optional<ViewState> redo();
    // Replaces the current state without a step (the state as shown after a restore).
    void setCurrent(ViewState current) { current_ = std::move(current); }

    bool canUndo() const { return !undo_.empty(); }
    bool canRedo() const { return !redo_.empty(); }
    std::size_t undoCount() const { return undo_.size(); }
    std::size_t redoCount() const { return redo_.size(); }
    const std::optional<ViewState>& current() const { return current_; }

private:
    std::optional<ViewState> current_;
    std::deque<ViewState> undo_;
    std::vector<ViewState> redo_;
};

}  // namespace lucent::viewer
