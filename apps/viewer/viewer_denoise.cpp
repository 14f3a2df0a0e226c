// ViewerWindow's speckle reduction: the Speckle reduction group of the side column, the
// filter on the DenoiseWorker thread, and showing its result in the 3D view and the slices.
// The filtering itself is lucent::denoise's; this file only carries UI state.
#include <lucent/volume/denoise.h>

#include <QStatusBar>
#include <cmath>

#include "viewer_window.h"

namespace lucent::viewer {

QWidget* ViewerWindow::buildDenoisePanel(QWidget* parent) {
    denoisePanel_ = new DenoisePanel(parent);
    denoisePanel_->setEnabled(false);  // until a volume is loaded
    // The user's choice is for the volume shown, also while another loads (that one then
    // opens with it off); the panel's ranges are the valid ones.
    denoisePanel_->onChanged = [this] { applyDenoise(denoisePanel_->value()); };
    return denoisePanel_;
}

std::shared_ptr<const Volume> ViewerWindow::shownVolume() const {
    return filtered_ ? filtered_ : volume_;
}

DenoiseWorker& ViewerWindow::denoiser() {
    if (!denoiser_) {
        // Results and progress go to the UI thread; those of a superseded request are dropped
        // there by generation.
        denoiser_ = std::make_unique<DenoiseWorker>(
            [this](std::uint64_t gen, double fraction) {
                QMetaObject::invokeMethod(
                    this,
                    [this, gen, fraction] {
                        if (gen == denoiseGeneration_)
                            denoisePanel_->setProgress(fraction);
                    },
                    Qt::QueuedConnection);
            },
            [this](std::uint64_t gen, Result<Volume> filtered) {
                auto shared = std::make_shared<Result<Volume>>(std::move(filtered));
                QMetaObject::invokeMethod(
                    this, [this, gen, shared] { showDenoised(gen, std::move(*shared)); },
                    Qt::QueuedConnection);
            });
    }
    return *denoiser_;
}

Result<void> ViewerWindow::setDenoise(const std::optional<scene::Denoising>& denoising) {
    if (denoising) {
        if (!denoiseMethodFromString(denoising->method)) {
            return makeError(ErrorCode::InvalidArgument,
                             "denoise method must be median, bilateral or diffusion, got '" +
                                 denoising->method + "'");
        }
        if (!(denoising->strength >= 0.1 && denoising->strength <= 10)) {
            return makeError(ErrorCode::InvalidArgument, "denoise strength must be 0.1 to 10");
        }
    }
    if (loading_) {  // for the volume being opened: applied after its fresh start
        pendingDenoise_ = denoising;
        return {};
    }
    if (!volume_)
        return makeError(ErrorCode::InvalidArgument, "no volume is loaded: File > Open first");
    applyDenoise(denoising);
    return {};
}

void ViewerWindow::applyDenoise(const std::optional<scene::Denoising>& denoising) {
    denoise_ = denoising;
    denoisePanel_->setValue(denoising);
    if (denoiseGeneration_ != 0) {  // the filter in progress is for an older choice
        denoiser().cancel();
        denoiseGeneration_ = 0;
        denoisePanel_->setRunning(false);
    }
    if (!denoising) {
        showFiltered(nullptr, {});
        denoisePanel_->setStatus({});
        return;
    }
    if (filtered_ && filteredWith_ == *denoising) {
        // Already shown: the user went back to it before the newer one was ready.
        denoisePanel_->setStatus(QString("%1, strength %2")
                                     .arg(QString::fromStdString(denoising->method))
                                     .arg(denoising->strength));
        return;
    }
    DenoiseOptions options;
    options.method = *denoiseMethodFromString(denoising->method);
    options.strength = denoising->strength;
    denoiseGeneration_ = denoiser().request(volume_, options);
    denoiseTimer_.start();
    denoisePanel_->setRunning(true);
    // The previous image (as read, or the previous filter's) stays until this one is ready.
    denoisePanel_->setStatus(QString("filtering (%1, strength %2) ...")
                                 .arg(QString::fromStdString(denoising->method))
                                 .arg(denoising->strength));
}

void ViewerWindow::showDenoised(std::uint64_t gen, Result<Volume> filtered) {
    if (gen != denoiseGeneration_)
        return;  // superseded, cancelled, or for a previous volume
    denoiseGeneration_ = 0;
    denoisePanel_->setRunning(false);
    if (!filtered) {
        // Back to off: what the views show and what a scene records must agree.
        denoise_.reset();
        denoisePanel_->setValue(std::nullopt);
        showFiltered(nullptr, {});
        denoisePanel_->setStatus(QString::fromStdString(filtered.error().describe()));
        showError("denoise: " + filtered.error().describe());
        return;
    }
    showFiltered(std::make_shared<const Volume>(std::move(filtered).value()), *denoise_);
    const QString done = QString("%1, strength %2: filtered in %3 s")
                             .arg(QString::fromStdString(denoise_->method))
                             .arg(denoise_->strength)
                             .arg(double(denoiseTimer_.elapsed()) / 1000, 0, 'f', 1);
    denoisePanel_->setStatus(done);
    statusBar()->showMessage(done, 5000);
}

void ViewerWindow::showFiltered(std::shared_ptr<const Volume> filtered,
                                const scene::Denoising& with) {
    if (!filtered && !filtered_)
        return;  // the views already show the volume as read
    filtered_ = std::move(filtered);
    filteredWith_ = with;
    const auto shown = shownVolume();
    render_->replaceVolume(shown);
    for (auto* v : {axial_, coronal_, sagittal_}) v->replaceVolume(shown);
}

void ViewerWindow::resetDenoise() {
    if (denoiseGeneration_ != 0)
        denoiser().cancel();
    denoiseGeneration_ = 0;
    denoise_.reset();
    filtered_.reset();  // the views get the new volume from setVolume
    denoisePanel_->setValue(std::nullopt);
    denoisePanel_->setRunning(false);
    denoisePanel_->setStatus({});
    denoisePanel_->setEnabled(true);
}

}  // namespace lucent::viewer
