// ViewerWindow's undo/redo (undo_stack.h). The state is recorded after each finished change:
// the panel's final changes (a released slider or editor drag, a chosen preset), the end of a
// drag in the 3D view (the orbit, zoom or pan as released), a wheel burst (recorded once the
// wheel has rested kWheelRestMs), a standard view or reset. Restoring sets the panel and the 3D
// view from the snapshot without recording. The slices' window/level is a step too: a right-drag
// in a slice view at its release, a W/L box entry when chosen, typed numbers once they rest.
#include <QEvent>
#include <QKeySequence>
#include <QMenuBar>
#include <QMouseEvent>
#include <QSignalBlocker>
#include <QStatusBar>
#include <algorithm>

#include "viewer_window.h"

namespace lucent::viewer {

namespace {
constexpr int kWheelRestMs = 400;

// Watches the 3D view's mouse for the window: a drag is recorded at its release, the wheel
// once it rests.
class UndoMouseWatch : public QObject {
public:
    UndoMouseWatch(QObject* parent, std::function<void(QEvent*)> seen)
        : QObject(parent), seen_(std::move(seen)) {}

protected:
    bool eventFilter(QObject*, QEvent* event) override {
        const auto t = event->type();
        if (t == QEvent::MouseButtonPress || t == QEvent::MouseButtonRelease ||
            t == QEvent::Wheel || t == QEvent::MouseButtonDblClick)
            seen_(event);
        return false;
    }

private:
    std::function<void(QEvent*)> seen_;
};
}  // namespace

void ViewerWindow::buildUndo() {
    undoTimer_ = new QTimer(this);
    undoTimer_->setSingleShot(true);
    QObject::connect(undoTimer_, &QTimer::timeout, this, [this] { recordUndo(); });
    undoAction_ = new QAction("&Undo", this);
    undoAction_->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_Z));
    redoAction_ = new QAction("&Redo", this);
    redoAction_->setShortcuts(
        {QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_Z), QKeySequence(Qt::CTRL | Qt::Key_Y)});
    QObject::connect(undoAction_, &QAction::triggered, this, [this] { undo(); });
    QObject::connect(redoAction_, &QAction::triggered, this, [this] { redo(); });
    // The Edit menu between File and View.
    auto* edit = new QMenu("&Edit", this);
    edit->addAction(undoAction_);
    edit->addAction(redoAction_);
    const auto menus = menuBar()->actions();
    menuBar()->insertMenu(menus.size() > 1 ? menus[1] : nullptr, edit);
    addAction(undoAction_);  // the shortcuts also with the menu bar hidden
    addAction(redoAction_);
    updateUndoActions();

    auto view = render_->onViewChanged;
    render_->onViewChanged = [this, view] {
        if (view)
            view();
        if (!mouseDownIn3d_)
            scheduleUndoRecord();  // a standard view, Reset, a scene's camera
    };
    render_->installEventFilter(new UndoMouseWatch(this, [this](QEvent* event) {
        const auto t = event->type();
        if (t == QEvent::MouseButtonPress) {
            mouseDownIn3d_ = true;
        } else if (t == QEvent::MouseButtonRelease) {
            mouseDownIn3d_ = false;
            scheduleUndoRecord();
        } else if (t == QEvent::Wheel) {
            scheduleUndoRecord(kWheelRestMs);
        }
    }));
    // A right-drag in a slice view sets the window at each move: one step at its release.
    for (auto* v : {axial_, coronal_, sagittal_}) {
        v->installEventFilter(new UndoMouseWatch(this, [this](QEvent* event) {
            const auto t = event->type();
            if (t == QEvent::Wheel)
                return;
            const auto* mouse = static_cast<QMouseEvent*>(event);
            if (t == QEvent::MouseButtonPress && mouse->button() == Qt::RightButton) {
                windowDragInSlice_ = true;
            } else if (t == QEvent::MouseButtonRelease && mouse->button() == Qt::RightButton &&
                       windowDragInSlice_) {
                windowDragInSlice_ = false;
                scheduleUndoRecord();
            }
        }));
    }
    const auto windowChosen = [this] { scheduleUndoRecord(); };
    QObject::connect(windowBox_, &QComboBox::activated, this, windowChosen);
    QObject::connect(windowBox_, &QComboBox::currentIndexChanged, this, windowChosen);
    for (auto* spin : {windowSpin_, levelSpin_}) {  // typed digits: one step once they rest
        QObject::connect(spin, &QDoubleSpinBox::valueChanged, this,
                         [this] { scheduleUndoRecord(kWheelRestMs); });
    }
}

ViewState ViewerWindow::viewState() const {
    return {render_->baseOptions(), render_->pose(), axial_->windowLevel(),
            windowBox_->currentData().toString().toStdString()};
}

void ViewerWindow::resetUndo() {
    undoTimer_->stop();
    undo_.reset(viewState());
    updateUndoActions();
}

void ViewerWindow::scheduleUndoRecord(int delayMs) {
    if (restoringUndo_ || !undoTimer_)
        return;
    undoTimer_->start(delayMs);
    updateUndoActions();
}

void ViewerWindow::recordUndo() {
    // Not while flying (the eye is fly mode's own) or a drag is still going on.
    if (!volume_ || fly_ || restoringUndo_ || mouseDownIn3d_ || windowDragInSlice_ ||
        cropOverlay_->dragging())
        return;
    undo_.record(viewState());
    updateUndoActions();
}

void ViewerWindow::restoreViewState(const ViewState& state) {
    restoringUndo_ = true;
    undoTimer_->stop();
    render::RenderOptions o = state.options;
    // Not undone: the planes' point follows the crosshair, the threads are the user's.
    o.planesPointMm = render_->baseOptions().planesPointMm;
    o.threads = render_->baseOptions().threads;
    panel_->setOptions(o);  // the curves, sliders, crop as they were (no onChanged)
    render_->setBaseOptions(o);
    render_->setPose(state.pose);
    setWindowLevel(state.windowLevel, false);
    {
        const QSignalBlocker block(windowBox_);  // the entry as it was, without applying it
        windowBox_->setCurrentIndex(
            std::max(0, windowBox_->findData(QString::fromStdString(state.windowEntry))));
    }
    cropOverlay_->repaint();
    updateViewBox();
    restoringUndo_ = false;
    undo_.setCurrent(viewState());
    updateUndoActions();
}

void ViewerWindow::undo() {
    if (fly_) {  // the eye is fly mode's: its steps are not in the history
        statusBar()->showMessage("leave fly mode (F) to undo", 3000);
        return;
    }
    recordUndo();  // a change still waiting for its timer is a step of its own
    if (auto state = undo_.undo()) {
        restoreViewState(*state);
        statusBar()->showMessage("undo", 2000);
    }
}

void ViewerWindow::redo() {
    if (fly_) {
        statusBar()->showMessage("leave fly mode (F) to redo", 3000);
        return;
    }
    if (auto state = undo_.redo()) {
        restoreViewState(*state);
        statusBar()->showMessage("redo", 2000);
    }
}

void ViewerWindow::updateUndoActions() {
    if (!undoAction_)
        return;
    undoAction_->setEnabled(undo_.canUndo() || undoTimer_->isActive());
    redoAction_->setEnabled(undo_.canRedo());
}

}  // namespace lucent::viewer
