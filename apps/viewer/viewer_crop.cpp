// ViewerWindow's crop box in the views (crop_overlay.h): the overlay reads the appearance
// panel's crop, its drags write it back there (so the 3D render, the sliders, the labels, scene
// files and undo all see the one crop), and the panel's "Box in views" shows it.
#include <QCheckBox>
#include <QStatusBar>

#include "viewer_window.h"

namespace lucent::viewer {

void ViewerWindow::buildCropBox() {
    cropOverlay_ = new CropOverlay(
        render_, {axial_, coronal_, sagittal_}, [this] { return panel_->crop(); }, this);
    cropOverlay_->onCropChanged = [this](const std::optional<render::CropBox>& crop, bool final) {
        panel_->setCrop(crop, final);
    };
    QObject::connect(panel_->cropBoxShown(), &QCheckBox::toggled, this, [this](bool on) {
        cropOverlay_->setVisible(on);
        noteCropOnTiltedSlices();
    });
    // Every panel change may move the box (the sliders, Reset crop): the slices redraw it.
    auto changed = panel_->onChanged;
    panel_->onChanged = [this, changed](bool full) {
        if (changed)
            changed(full);
        cropOverlay_->repaint();
        if (full)
            scheduleUndoRecord();
    };
}

void ViewerWindow::noteCropOnTiltedSlices() {
    if (!cropOverlay_ || !cropOverlay_->visible())
        return;
    for (const SliceView* v : {axial_, coronal_, sagittal_}) {
        if (CropOverlay::tilted(v)) {
            statusBar()->showMessage(
                "the crop box is not drawn on tilted (oblique) slices: "
                "View > Reset slice rotation to edit it there",
                8000);
            return;
        }
    }
}

}  // namespace lucent::viewer
