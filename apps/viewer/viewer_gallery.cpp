// ViewerWindow's preset gallery (View > Preset gallery): thumbnails of the shown volume under
// each preset of its modality, from the 3D view's camera; a click sets the panel's preset.
#include <lucent/transfer/presets.h>

#include <QMenu>

#include "preset_gallery.h"
#include "viewer_window.h"

namespace lucent::viewer {

PresetGallery* ViewerWindow::presetGallery() {
    if (!presetGallery_) {
        presetGallery_ = new PresetGallery(this);
        presetGallery_->onPresetChosen = [this](const std::string& name) {
            const int index = presetBox_->findData(QString::fromStdString(name));
            if (index >= 0)
                presetBox_->setCurrentIndex(index);  // the panel applies it, as a user's pick
        };
    }
    return presetGallery_;
}

void ViewerWindow::showPresetGallery() {
    PresetGallery* gallery = presetGallery();
    gallery->show();
    gallery->raise();
    refreshPresetGallery(true);
}

void ViewerWindow::refreshPresetGallery(bool viewCamera) {
    if (!presetGallery_ || !presetGallery_->isVisible())
        return;  // rendered when shown
    std::optional<render::Camera> camera;
    if (viewCamera && render_->fullFramesShown() > 0)
        camera = render_->lastCamera();  // as the user turned it; else the default view
    const std::string& modality = panel_->modalityGuess().modality;
    std::string current = presetBox_->currentData().toString().toStdString();
    if (current.empty())
        current = transfer::presetForModality(modality);  // "automatic"
    presetGallery_->setVolume(shownVolume(), modality, camera, current);
}

void ViewerWindow::buildPresetGallery(QMenu* view) {
    view->addAction("Preset &gallery...", this, [this] { showPresetGallery(); });
}

}  // namespace lucent::viewer
