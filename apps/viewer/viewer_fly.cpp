// ViewerWindow's fly mode (virtual endoscopy): entering and leaving, the keys and mouse of the
// 3D view (and the letter keys over the slice views), the eye on the slice views and the
// status line. The camera arithmetic is fly_camera.cpp's.
#include <lucent/transfer/presets.h>
#include <lucent/volume/sampling.h>

#include <QKeyEvent>
#include <QMouseEvent>
#include <QStatusBar>
#include <QWheelEvent>
#include <algorithm>
#include <cmath>
#include <string>

#include "viewer_window.h"

namespace lucent::viewer {

namespace {

bool hasPreset(const std::string& name) {
    const auto names = transfer::presetNames();
    return std::find(names.begin(), names.end(), name) != names.end();
}

bool insideVolume(const Volume& volume, const Vec3d& pointMm) {
    const Vec3d p = volume.indexFromWorld().apply(pointMm);
    const auto& d = volume.dims();
    for (int a = 0; a < 3; ++a) {
        if (!(p[a] >= 0 && p[a] <= double(d[a] - 1)))
            return false;
    }
    return true;
}

// A key's move along (forward, right, up) in steps; false for keys fly mode leaves alone.
// Arrow and page keys only in the 3D view: over a slice view they scroll it (which moves the
// eye too, through the crosshair).
bool moveForKey(int key, bool inRenderView, Vec3d& steps) {
    switch (key) {
        case Qt::Key_W:
            steps = {1, 0, 0};
            return true;
        case Qt::Key_S:
            steps = {-1, 0, 0};
            return true;
        case Qt::Key_A:
            steps = {0, -1, 0};
            return true;
        case Qt::Key_D:
            steps = {0, 1, 0};
            return true;
        case Qt::Key_Q:
            steps = {0, 0, 1};
            return true;
        case Qt::Key_E:
            steps = {0, 0, -1};
            return true;
        default:
            break;
    }
    if (!inRenderView)
        return false;
    switch (key) {
        case Qt::Key_Up:
            steps = {1, 0, 0};
            return true;
        case Qt::Key_Down:
            steps = {-1, 0, 0};
            return true;
        case Qt::Key_PageUp:
            steps = {0, 0, 1};
            return true;
        case Qt::Key_PageDown:
            steps = {0, 0, -1};
            return true;
        default:
            return false;
    }
}

}  // namespace

void ViewerWindow::buildFlyMode() {
    flyAction_ = new QAction("&Fly mode (virtual endoscopy)", this);
    flyAction_->setIconText("Fly mode (F)");
    flyAction_->setCheckable(true);
    flyAction_->setShortcut(QKeySequence(Qt::Key_F));
    flyAction_->setToolTip(
        "fly mode (F): W/S or Up/Down forward/back, A/D sideways, Q/E or PageUp/PageDown up/"
        "down (Shift: faster), drag to look around, wheel forward/back; along a scene's "
        "fly-through PageDown/PageUp next/previous frame, Home/End first/last");
    QObject::connect(flyAction_, &QAction::triggered, this, [this](bool on) { setFlyMode(on); });
    addAction(flyAction_);  // the shortcut works with the menus hidden too
    flyStatus_ = new QLabel(this);
    flyStatus_->hide();
    statusBar()->addPermanentWidget(flyStatus_);
}

void ViewerWindow::setFlyMode(bool on) {
    if (!on) {
        endFly(true);
        return;
    }
    if (fly_ || !volume_) {
        flyAction_->setChecked(fly_.has_value());
        return;
    }
    // The eye at the crosshair, looking where the 3D view looks, its up as the reference up.
    const render::Camera current = render::cameraFor(*volume_, render_->currentOptions());
    if (auto entered = enterFly(axial_->crosshair(), current.forward(), current.up()); !entered)
        showError(entered.error().describe());
}

Result<void> ViewerWindow::startFly(const Vec3d& eyeMm, const std::optional<Vec3d>& lookAtMm) {
    if (!volume_ || loading_) {
        pendingFly_ = {eyeMm, lookAtMm};  // for the volume being opened
        return {};
    }
    if (!lookAtMm) {
        if (fly_) {
            flyTo(eyeMm);
        } else {
            setCrosshair(clampToVolume(*volume_, eyeMm));
            setFlyMode(true);
        }
        return {};
    }
    // The up direction `lucent render --endoscopy` takes: superior, or anterior looking
    // vertically.
    LUCENT_ASSIGN_OR_RETURN(const render::Camera look, render::cameraLookingAt(eyeMm, *lookAtMm));
    if (!fly_)
        return enterFly(eyeMm, look.forward(), look.up());
    // Already flying: a new eye and direction, the appearance to restore kept.
    flyOnPath_ = false;
    LUCENT_ASSIGN_OR_RETURN(
        fly_, FlyCamera::start(clampToVolume(*volume_, eyeMm), look.forward(), look.up()));
    showFly(false);
    return {};
}

Result<void> ViewerWindow::enterFly(const Vec3d& eyeMm, const Vec3d& forward, const Vec3d& up) {
    LUCENT_ASSIGN_OR_RETURN(const FlyCamera camera,
                            FlyCamera::start(clampToVolume(*volume_, eyeMm), forward, up));
    flyOnPath_ = false;
    enterFly(camera);
    return {};
}

void ViewerWindow::enterFly(const FlyCamera& camera) {
    fly_ = camera;
    // A CT shows the airway and sinus walls with the endoscopy preset when the library has it
    // (the appearance from before comes back on leaving).
    const std::string preset = render_->baseOptions().preset;
    if (panel_->modalityGuess().modality == "CT" && preset != kEndoscopyPreset &&
        hasPreset(kEndoscopyPreset) && presetBox_->findData(QString(kEndoscopyPreset)) >= 0) {
        flyRestoreOptions_ = render_->baseOptions();
        render::RenderOptions o = *flyRestoreOptions_;
        o.preset = kEndoscopyPreset;
        o.appearance.reset();
        o.tfPath.clear();
        o.mode.reset();
        o.isoValues.clear();
        o.shiftHu = 0;
        panel_->setOptions(o);
        render::RenderOptions applied = render_->baseOptions();
        panel_->applyTo(applied);
        render_->setBaseOptions(applied);
        statusBar()->showMessage(
            QString("fly mode: preset %1 (leaving fly mode restores the appearance)")
                .arg(kEndoscopyPreset),
            5000);
    }
    {
        const QSignalBlocker block(flyAction_);
        flyAction_->setChecked(true);
    }
    flyStatus_->show();
    render_->setFocus();
    showFly(false);
    updateViewBox();  // "custom" while flying
}

Result<void> ViewerWindow::setFlyPath(std::optional<scene::EndoscopyFly> fly) {
    if (!volume_ || loading_) {
        pendingFlyPath_ = std::move(fly);  // for the volume being opened
        return {};
    }
    if (!fly) {
        clearFlyPath();
        return {};
    }
    // The options `lucent render --scene` flies it with (the smoothing and spacing defaults).
    endoscopy::FlyOptions options;
    options.frames = fly->frames;
    options.lookAheadMm = fly->lookAheadMm;
    options.up = fly->up;
    auto frames = endoscopy::flyThrough(fly->points, options);
    if (!frames)
        return makeError(ErrorCode::InvalidArgument,
                         "the scene's fly-through: " + frames.error().message);
    flyPath_ = std::move(fly);
    flyFrames_ = std::move(frames).value();
    // The path flown (smoothed, evenly spaced): the eye marker stays on it frame by frame.
    std::vector<Vec3d> eyes;
    eyes.reserve(flyFrames_.size());
    for (const auto& f : flyFrames_) eyes.push_back(f.eye);
    if (eyes.size() < 2)
        eyes = flyPath_->points;
    for (auto* v : {axial_, coronal_, sagittal_}) v->setFlyPath(eyes);
    return goToFlyFrame(0);
}

void ViewerWindow::clearFlyPath() {
    flyPath_.reset();
    flyFrames_.clear();
    flyFrame_ = -1;
    flyOnPath_ = false;
    for (auto* v : {axial_, coronal_, sagittal_}) v->setFlyPath({});
    if (fly_)
        showFly(false);  // the status line without the frame
}

Result<void> ViewerWindow::goToFlyFrame(int frame) {
    if (flyFrames_.empty())
        return makeError(ErrorCode::InvalidArgument, "no fly-through is loaded");
    const int n = static_cast<int>(flyFrames_.size());
    if (frame < 0 || frame >= n)
        return makeError(ErrorCode::InvalidArgument, "frame " + std::to_string(frame + 1) +
                                                         " is outside 1.." + std::to_string(n));
    // The frame's camera exactly (not clamped to the volume): what `render --scene` renders.
    const endoscopy::FlyFrame& f = flyFrames_[static_cast<std::size_t>(frame)];
    LUCENT_ASSIGN_OR_RETURN(FlyCamera camera, FlyCamera::start(f.eye, f.lookAt - f.eye, f.up));
    camera.setLookAheadMm(length(f.lookAt - f.eye));
    flyFrame_ = frame;
    flyOnPath_ = true;
    if (!fly_) {
        enterFly(camera);
        return {};
    }
    fly_ = camera;  // already flying: the appearance to restore kept
    showFly(false);
    return {};
}

void ViewerWindow::endFly(bool restoreAppearance) {
    if (!fly_)
        return;
    fly_.reset();
    flyDrag_.reset();
    for (auto* v : {axial_, coronal_, sagittal_}) v->setEyeMarker(std::nullopt);
    flyStatus_->hide();
    render_->setCameraOverride(std::nullopt, false);
    if (restoreAppearance && flyRestoreOptions_) {
        panel_->setOptions(*flyRestoreOptions_);
        render::RenderOptions o = render_->baseOptions();
        panel_->applyTo(o);
        render_->setBaseOptions(o);
    }
    flyRestoreOptions_.reset();
    updateViewBox();
    const QSignalBlocker block(flyAction_);
    flyAction_->setChecked(false);
}

void ViewerWindow::flyTo(const Vec3d& eyeMm, bool coarse) {
    if (!fly_ || !volume_ || !std::isfinite(length(eyeMm)))
        return;
    // Clamped only when outside, so that a step inside moves the eye by exactly the step.
    fly_->setEye(insideVolume(*volume_, eyeMm) ? eyeMm : clampToVolume(*volume_, eyeMm));
    flyOnPath_ = false;
    showFly(coarse);
}

void ViewerWindow::flyTurn(double dYawDeg, double dPitchDeg, bool coarse) {
    if (!fly_)
        return;
    fly_->turn(dYawDeg, dPitchDeg);
    flyOnPath_ = false;
    showFly(coarse);
}

void ViewerWindow::showFly(bool coarse) {
    const Vec3d eye = fly_->eye();
    render_->setCameraOverride(fly_->camera(), coarse);
    render_->setMarker(eye);  // at the camera itself: not drawn in 3D
    for (auto* v : {axial_, coronal_, sagittal_}) {
        v->setCrosshair(eye);
        v->setEyeMarker(SliceView::EyeMarker{eye, fly_->forward()});
    }
    // The planes in 3D keep their point while flying (following the eye would rebuild the
    // scene at full quality on every step).
    panel_->setPlanesPoint(eye, false);
    QString text = QString("Fly  eye (%1, %2, %3) mm")
                       .arg(eye.x, 0, 'f', 1)
                       .arg(eye.y, 0, 'f', 1)
                       .arg(eye.z, 0, 'f', 1);
    if (insideVolume(*volume_, eye)) {
        const double value = sampleVolume(*shownVolume(), volume_->indexFromWorld().apply(eye),
                                          Interpolation::Trilinear);
        text += QString("  value %1%2")
                    .arg(value, 0, 'g', 5)
                    .arg(volume_->info().modality == "CT" ? " HU" : "");
    }
    text += QString("  step %1 mm").arg(flyStepMm(*volume_), 0, 'g', 3);
    if (!flyFrames_.empty() && flyFrame_ >= 0) {
        text += QString(flyOnPath_ ? "  frame %1 of %2" : "  off the path, frame %1 of %2")
                    .arg(flyFrame_ + 1)
                    .arg(flyFrames_.size());
    }
    flyStatus_->setText(text);
}

bool ViewerWindow::flyEvent(QObject* watched, QEvent* event) {
    if (!fly_ || !volume_)
        return false;
    const bool inRender = watched == render_;
    const bool inSlice = watched == axial_ || watched == coronal_ || watched == sagittal_;
    if (!inRender && !inSlice)
        return false;
    switch (event->type()) {
        case QEvent::KeyPress: {
            auto* key = static_cast<QKeyEvent*>(event);
            if (key->modifiers() & ~(Qt::ShiftModifier | Qt::KeypadModifier))
                return false;  // Ctrl/Alt combinations are the menus'
            const int frameKey = inRender && !flyFrames_.empty() ? key->key() : 0;
            if (frameKey == Qt::Key_PageDown || frameKey == Qt::Key_PageUp ||
                frameKey == Qt::Key_Home || frameKey == Qt::Key_End) {
                // Along the fly-through; from off the path Page Down / Up go on from the frame
                // last reached.
                const int last = static_cast<int>(flyFrames_.size()) - 1;
                const int by = key->modifiers() & Qt::ShiftModifier ? int(kFlyFastFactor) : 1;
                int to = frameKey == Qt::Key_Home ? 0 : frameKey == Qt::Key_End ? last : flyFrame_;
                if (frameKey == Qt::Key_PageDown)
                    to = flyOnPath_ ? flyFrame_ + by : std::max(flyFrame_, 0);
                else if (frameKey == Qt::Key_PageUp)
                    to = flyOnPath_ ? flyFrame_ - by : std::max(flyFrame_, 0);
                (void)goToFlyFrame(std::clamp(to, 0, last));  // in range: cannot fail
                return true;
            }
            Vec3d steps;
            if (!moveForKey(key->key(), inRender, steps))
                return false;
            const double step =
                flyStepMm(*volume_) * (key->modifiers() & Qt::ShiftModifier ? kFlyFastFactor : 1);
            const Vec3d to = fly_->eye() + fly_->forward() * (steps.x * step) +
                             fly_->right() * (steps.y * step) + fly_->up() * (steps.z * step);
            flyTo(to, true);
            return true;
        }
        case QEvent::MouseButtonPress:
        case QEvent::MouseButtonDblClick: {
            if (!inRender)
                return false;  // a click in a slice view moves the crosshair, hence the eye
            auto* mouse = static_cast<QMouseEvent*>(event);
            if (mouse->button() == Qt::LeftButton)
                flyDrag_ = mouse->position().toPoint();
            return true;  // no orbit, zoom or pan while flying
        }
        case QEvent::MouseMove: {
            if (!inRender)
                return false;
            auto* mouse = static_cast<QMouseEvent*>(event);
            if (!flyDrag_ || !(mouse->buttons() & Qt::LeftButton))
                return true;
            const QPoint pos = mouse->position().toPoint();
            const QPoint d = pos - *flyDrag_;
            flyDrag_ = pos;
            if (d.isNull())
                return true;
            // One view width turns by the view angle: the scene moves about as far as the mouse.
            const double degPerPixel = FlyCamera::kViewAngleDeg / std::max(1, render_->width());
            flyTurn(d.x() * degPerPixel, -d.y() * degPerPixel, true);
            return true;
        }
        case QEvent::MouseButtonRelease: {
            if (!inRender)
                return false;
            if (flyDrag_ && static_cast<QMouseEvent*>(event)->button() == Qt::LeftButton) {
                flyDrag_.reset();
                showFly(false);  // the full-quality frame now
            }
            return true;
        }
        case QEvent::Wheel: {
            if (!inRender)
                return false;
            const double steps = static_cast<QWheelEvent*>(event)->angleDelta().y() / 120.0;
            if (steps != 0)
                flyTo(fly_->eye() + fly_->forward() * (steps * flyStepMm(*volume_)), true);
            return true;
        }
        default:
            return false;
    }
}

}  // namespace lucent::viewer
