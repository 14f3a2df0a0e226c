// QTest suite for undo/redo, run under QT_QPA_PLATFORM=offscreen and driven as a user does:
// drags on the transfer-function editor, the 3D view (orbit) and its crop handles, the wheel,
// a preset chosen, the shading box; then Ctrl+Z / Ctrl+Shift+Z / Ctrl+Y and the Edit menu.
// Oracles: an undo brings back the byte-identical 3D frame and the exact state (curves,
// orbit, crop); a drag of many moves is one step; a redo returns the changed frame.
#include <lucent/volume/phantom.h>

#include <QComboBox>
#include <QMenuBar>
#include <QMouseEvent>
#include <QWheelEvent>
#include <QtTest>
#include <memory>

#include "viewer_test_util.h"
#include "viewer_window.h"

using namespace lucent;
using namespace lucent::viewer;
using namespace lucent::viewer::test;

namespace {

void drag(QWidget* w, QPointF from, QPointF to, int steps, Qt::MouseButton b = Qt::LeftButton) {
    sendMouse(w, QEvent::MouseButtonPress, from, b, b);
    for (int i = 1; i <= steps; ++i)
        sendMouse(w, QEvent::MouseMove, from + (to - from) * (double(i) / steps), Qt::NoButton, b);
    sendMouse(w, QEvent::MouseButtonRelease, to, b, Qt::NoButton);
}

void sendWheel(QWidget* w, QPointF pos, int delta) {
    QWheelEvent e(pos, w->mapToGlobal(pos), QPoint(), QPoint(0, delta), Qt::NoButton,
                  Qt::NoModifier, Qt::NoScrollPhase, false);
    QApplication::sendEvent(w, &e);
}

struct Window {
    ViewerWindow w;
    Window() {
        w.setErrorDialogsEnabled(false);
        w.resize(1200, 850);
        w.show();
        if (!QTest::qWaitForWindowExposed(&w))
            qFatal("window not exposed");
        w.setVolume(smallHeadPhantom(), "phantom");
        QTRY_VERIFY_WITH_TIMEOUT(frameReady(w.renderView()), kTimeoutMs);
    }
    QImage frame() {
        [&] { QTRY_VERIFY_WITH_TIMEOUT(frameReady(w.renderView()), kTimeoutMs); }();
        QCoreApplication::processEvents();  // the record timer
        return w.renderView()->image();
    }
    void undoKey() { QTest::keyClick(w.renderView(), Qt::Key_Z, Qt::ControlModifier); }
    void redoKey() {
        QTest::keyClick(w.renderView(), Qt::Key_Z, Qt::ControlModifier | Qt::ShiftModifier);
    }
};

}  // namespace

class UndoTest : public QObject {
    Q_OBJECT

private slots:
    // A drag of an opacity point (many moves) is one step; Ctrl+Z restores the curves and the
    // byte-identical frame, Ctrl+Shift+Z the edited ones.
    void transferFunctionDragIsOneStep() {
        Window t;
        TfEditor* editor = t.w.appearancePanel()->tfEditor();
        const QImage before = t.frame();
        const auto curves = editor->opacity();
        QCOMPARE(t.w.undoStack().undoCount(), std::size_t(0));
        QVERIFY(!t.w.undoAction()->isEnabled());
        // The first visible point, dragged up and right in 12 moves.
        int i = 0;
        while (!editor->opacityPointVisible(i)) ++i;
        const QPointF from = editor->opacityPointPos(i);
        const QPointF to = from + QPointF(0, -editor->plotRect().height() / 3);
        drag(editor, from, to, 12);
        const QImage edited = t.frame();
        QVERIFY(edited != before);
        QVERIFY(!(editor->opacity() == curves));
        QCOMPARE(t.w.undoStack().undoCount(), std::size_t(1));
        QVERIFY(t.w.undoAction()->isEnabled());
        t.undoKey();
        QVERIFY(editor->opacity() == curves);
        QVERIFY(!t.w.appearancePanel()->appearanceEdited());
        QVERIFY(t.frame() == before);
        QVERIFY(t.w.redoAction()->isEnabled());
        t.redoKey();
        QVERIFY(!(editor->opacity() == curves));
        QVERIFY(t.frame() == edited);
        QCOMPARE(t.w.undoStack().redoCount(), std::size_t(0));
    }

    // An orbit drag is one step, a wheel burst is one step, and they undo in order.
    void viewChangesUndoInOrder() {
        Window t;
        RenderView* view = t.w.renderView();
        const QImage start = t.frame();
        const QPointF c(view->width() / 2.0, view->height() / 2.0);
        drag(view, c, c + QPointF(60, 20), 10);
        const QImage orbited = t.frame();
        const RenderView::Pose afterOrbit = view->pose();
        QVERIFY(afterOrbit.azimuthDeg != 0);
        for (int k = 0; k < 3; ++k) sendWheel(view, c, 120);
        QTRY_COMPARE_WITH_TIMEOUT(t.w.undoStack().undoCount(), std::size_t(2), 5000);
        QVERIFY(view->pose().zoom > 1.3);
        t.frame();
        t.undoKey();
        QVERIFY(view->pose() == afterOrbit);
        QVERIFY(t.frame() == orbited);
        t.undoKey();
        QVERIFY(view->pose() == RenderView::Pose{});
        QVERIFY(t.frame() == start);
        QCOMPARE(t.w.viewBox()->currentData().toString(), QString("anterior"));
        // A new change after an undo drops the redo steps.
        t.redoKey();
        QVERIFY(view->pose() == afterOrbit);
        t.w.setStandardView("left");
        QCoreApplication::processEvents();
        QCOMPARE(t.w.undoStack().redoCount(), std::size_t(0));
        t.undoKey();
        QVERIFY(view->pose() == afterOrbit);
        QCOMPARE(view->baseOptions().view, render::StandardView::Anterior);
    }

    // A crop handle drag in 3D is one step; a preset and the shading box are steps too; Edit >
    // Undo and Ctrl+Y walk them.
    void cropAndAppearanceSteps() {
        Window t;
        AppearancePanel* panel = t.w.appearancePanel();
        panel->cropBoxShown()->setChecked(true);
        RenderView* view = t.w.renderView();
        const QImage start = t.frame();
        const auto handle = t.w.cropOverlay()->handlePos(0, true);
        QVERIFY(handle.has_value());
        drag(view, *handle, QPointF(view->width() / 2.0, handle->y()), 10);
        QVERIFY(panel->crop().has_value());
        const QImage cropped = t.frame();
        QCOMPARE(t.w.undoStack().undoCount(), std::size_t(1));
        QCOMPARE(view->azimuthDeg(), 0.0);  // the handle drag did not orbit
        panel->shadingBox()->click();
        t.frame();
        QCOMPARE(t.w.undoStack().undoCount(), std::size_t(2));
        const int bone = panel->presetBox()->findData(QString("ct-bone"));
        QVERIFY(bone > 0);
        panel->presetBox()->setCurrentIndex(bone);
        t.frame();
        QCOMPARE(t.w.undoStack().undoCount(), std::size_t(3));
        // Edit > Undo from the menu bar.
        QAction* editUndo = nullptr;
        for (QAction* top : t.w.menuBar()->actions()) {
            if (top->text().remove('&') == "Edit")
                editUndo = top->menu()->actions().value(0);
        }
        QVERIFY(editUndo);
        editUndo->trigger();
        QCOMPARE(panel->presetBox()->currentIndex(), 0);
        t.undoKey();
        QVERIFY(panel->shadingBox()->isChecked());
        t.undoKey();
        QVERIFY(!panel->crop().has_value());
        QCOMPARE(panel->cropSlider(0, true)->value(), 47);
        QVERIFY(t.frame() == start);
        QTest::keyClick(view, Qt::Key_Y, Qt::ControlModifier);
        QVERIFY(panel->crop().has_value());
        QVERIFY(t.frame() == cropped);
    }

    // In fly mode Ctrl+Z leaves the eye alone; after leaving it the history is as it was.
    void flyModeIsOutsideTheHistory() {
        Window t;
        t.w.appearancePanel()->shadingBox()->click();
        t.frame();
        QCOMPARE(t.w.undoStack().undoCount(), std::size_t(1));
        t.w.setFlyMode(true);
        QVERIFY(t.w.flyMode());
        t.undoKey();
        QVERIFY(t.w.flyMode());
        QCOMPARE(t.w.undoStack().undoCount(), std::size_t(1));
        t.w.setFlyMode(false);
        t.frame();
        t.undoKey();
        QVERIFY(t.w.appearancePanel()->shadingBox()->isChecked());
    }

    // A new volume starts a new history.
    void newVolumeClearsTheHistory() {
        Window t;
        t.w.appearancePanel()->shadingBox()->click();
        t.frame();
        QCOMPARE(t.w.undoStack().undoCount(), std::size_t(1));
        t.w.setVolume(smallHeadPhantom(), "again");
        QCOMPARE(t.w.undoStack().undoCount(), std::size_t(0));
        QVERIFY(!t.w.undoAction()->isEnabled());
        t.undoKey();  // nothing to undo: nothing changes
        QVERIFY(t.w.appearancePanel()->shadingBox()->isChecked());
    }
};

QTEST_MAIN(UndoTest)
#include "undo_test.moc"
