// QTest suite for the viewer's workspace, run under QT_QPA_PLATFORM=offscreen: the 3D view's
// orientation marker follows the camera (L and R swap after a 180 degree orbit, drawn in the
// frame), the layouts (menu actions and Ctrl+1..4) place the views, File > Open recent lists
// and reopens inputs and keeps them in its store, Help lists the shortcuts (F1), F12 writes a
// screenshot.
#include <lucent/io/nifti.h>
#include <lucent/volume/phantom.h>

#include <QDir>
#include <QFileInfo>
#include <QMenuBar>
#include <QMouseEvent>
#include <QTemporaryDir>
#include <QtTest>
#include <memory>

#include "orientation_marker.h"
#include "viewer_test_util.h"
#include "viewer_window.h"

using namespace lucent;
using namespace lucent::viewer;
using namespace lucent::viewer::test;

namespace {

QPointF tipOf(const RenderView* view, char letter) {
    for (const auto& a : OrientationMarker::axes(view->lastCamera(), view->size())) {
        if (a.letter == letter)
            return a.tip;
    }
    return {};
}

struct Window {
    ViewerWindow w;
    Window() {
        w.setErrorDialogsEnabled(false);
        w.resize(1200, 850);
        w.show();
        if (!QTest::qWaitForWindowExposed(&w))
            qFatal("window not exposed");
    }
};

}  // namespace

class WorkspaceTest : public QObject {
    Q_OBJECT

private slots:
    void orientationMarkerFollowsTheCamera();
    void layoutsPlaceTheViews();
    void recentFilesReopenAndPersist();
    void helpListsTheShortcuts();
    void f12WritesAScreenshot();
};

void WorkspaceTest::orientationMarkerFollowsTheCamera() {
    Window t;
    t.w.setVolume(smallHeadPhantom(), "phantom");
    RenderView* view = t.w.renderView();
    QTRY_VERIFY_WITH_TIMEOUT(frameReady(view), kTimeoutMs);
    const QPointF c = OrientationMarker::centre(view->size());
    // The anterior view looks at the face: patient left on the screen's right, superior up.
    QVERIFY(tipOf(view, 'L').x() > c.x() + 20);
    QVERIFY(tipOf(view, 'R').x() < c.x() - 20);
    QVERIFY(tipOf(view, 'S').y() < c.y() - 20);
    // The marker is drawn in its colours near the L tip.
    const auto redNear = [&](QPointF at) {
        const QImage shot = view->grab().toImage();
        int red = 0;
        for (int dy = -7; dy <= 7; ++dy)
            for (int dx = -7; dx <= 7; ++dx) {
                const QColor px = shot.pixelColor((at + QPointF(dx, dy)).toPoint());
                red += px.red() > 180 && px.green() < 140 && px.blue() < 140;
            }
        return red;
    };
    QVERIFY(redNear(tipOf(view, 'L')) > 3);
    // Orbit 180 degrees in azimuth with the mouse (half a turn across the view's width): L and
    // R swap.
    const double before = view->azimuthDeg();
    const QPoint from(4, view->height() / 2);
    const auto send = [&](QEvent::Type type, QPoint at, Qt::MouseButton button,
                          Qt::MouseButtons buttons) {
        QMouseEvent e(type, QPointF(at), view->mapToGlobal(QPointF(at)), button, buttons,
                      Qt::NoModifier);
        QApplication::sendEvent(view, &e);
    };
    send(QEvent::MouseButtonPress, from, Qt::LeftButton, Qt::LeftButton);
    send(QEvent::MouseMove, from + QPoint(view->width() / 3, 0), Qt::NoButton, Qt::LeftButton);
    send(QEvent::MouseMove, from + QPoint(view->width(), 0), Qt::NoButton, Qt::LeftButton);
    send(QEvent::MouseButtonRelease, from + QPoint(view->width(), 0), Qt::LeftButton, Qt::NoButton);
    QVERIFY(std::abs(std::abs(std::remainder(view->azimuthDeg() - before, 360.0)) - 180) < 1e-6);
    QTRY_VERIFY_WITH_TIMEOUT(frameReady(view) && view->latestShown(), kTimeoutMs);
    QVERIFY(tipOf(view, 'L').x() < c.x() - 20);
    QVERIFY(tipOf(view, 'R').x() > c.x() + 20);
    QVERIFY(tipOf(view, 'S').y() < c.y() - 20);  // still up
    QVERIFY(redNear(tipOf(view, 'L')) > 3);
    // Off: not drawn.
    view->setOrientationMarker(false);
    QCOMPARE(redNear(tipOf(view, 'R')), 0);
}

void WorkspaceTest::layoutsPlaceTheViews() {
    Window t;
    t.w.setVolume(smallHeadPhantom(), "phantom");
    RenderView* render = t.w.renderView();
    SliceView *axial = t.w.axialView(), *coronal = t.w.coronalView(),
              *sagittal = t.w.sagittalView();
    const auto settle = [] {
        for (int i = 0; i < 5; ++i) QCoreApplication::processEvents();
    };
    // 1x3 from the View menu: the 3D view on the left, the slices stacked on the right.
    QAction* oneByThree = menuAction(t.w, "1x3");
    QVERIFY(oneByThree);
    oneByThree->trigger();
    settle();
    QCOMPARE(t.w.viewLayout(), ViewerWindow::ViewLayout::OneByThree);
    for (auto* v : {axial, coronal, sagittal}) {
        QVERIFY(v->isVisible());
        QVERIFY(v->mapTo(&t.w, QPoint()).x() >
                render->mapTo(&t.w, QPoint()).x() + render->width() - 5);
    }
    QVERIFY(axial->y() < coronal->y() && coronal->y() < sagittal->y());
    QVERIFY(render->height() > 2.5 * axial->height());
    QVERIFY(render->width() > axial->width());
    // 3D only (Ctrl+3 through the menu's shortcut).
    QAction* only3d = menuAction(t.w, "3D only");
    QVERIFY(only3d);
    QCOMPARE(only3d->shortcut(), QKeySequence(Qt::CTRL | Qt::Key_3));
    only3d->trigger();
    settle();
    QVERIFY(render->isVisible());
    for (auto* v : {axial, coronal, sagittal}) QVERIFY(!v->isVisible());
    const int fullWidth = render->width();
    // One slice: the coronal one fills the grid.
    QAction* oneCoronal = menuAction(t.w, "One slice: coronal");
    QVERIFY(oneCoronal);
    oneCoronal->trigger();
    settle();
    QVERIFY(coronal->isVisible());
    QVERIFY(!render->isVisible() && !axial->isVisible() && !sagittal->isVisible());
    QVERIFY(coronal->width() >= fullWidth - 10);
    // Maximising within the 1x3 layout and restoring returns to it.
    menuAction(t.w, "1x3")->trigger();
    t.w.toggleMaximised(sagittal);
    settle();
    QVERIFY(sagittal->isVisible() && !axial->isVisible());
    t.w.toggleMaximised(sagittal);
    settle();
    QVERIFY(axial->isVisible() && render->isVisible());
    QVERIFY(render->height() > 2.5 * axial->height());
    // Back to 2x2: equal quarters.
    menuAction(t.w, "2x2")->trigger();
    settle();
    QVERIFY(std::abs(render->parentWidget()->height() - axial->height()) < 10);
    QVERIFY(std::abs(coronal->width() - sagittal->width()) < 5);
    // A new volume keeps the layout.
    menuAction(t.w, "3D only")->trigger();
    t.w.setVolume(smallHeadPhantom(), "again");
    settle();
    QCOMPARE(t.w.viewLayout(), ViewerWindow::ViewLayout::Only3d);
    QVERIFY(!axial->isVisible());
}

void WorkspaceTest::recentFilesReopenAndPersist() {
    QTemporaryDir dir;
    QVERIFY(dir.isValid());
    const QString a = dir.filePath("a.nii"), b = dir.filePath("b.nii");
    QVERIFY(io::writeNifti(*smallHeadPhantom(), a.toStdString()));
    QVERIFY(io::writeNifti(*smallHeadPhantom(), b.toStdString()));
    const QString store = dir.filePath("config/recent.ini");
    {
        Window t;
        t.w.setRecentFilesStore(store);
        QVERIFY(t.w.recentFiles().paths().isEmpty());
        QVERIFY(t.w.openPath(a.toStdString()));
        QVERIFY(t.w.openPath(b.toStdString()));
        QVERIFY(t.w.openPath(a.toStdString()));  // again: moves to the top, no duplicate
        QCOMPARE(t.w.recentFiles().paths(), (QStringList{a, b}));
        // The menu lists them, newest first; choosing one opens it.
        QMenu* menu = t.w.recentMenu();
        QCOMPARE(menu->actions()[0]->text(), a);
        QCOMPARE(menu->actions()[1]->text(), b);
        menu->actions()[1]->trigger();
        QTRY_VERIFY_WITH_TIMEOUT(!t.w.loading(), kTimeoutMs);
        QVERIFY(t.w.windowTitle().contains("b.nii"));
        QCOMPARE(t.w.recentFiles().paths().front(), b);
        // A file gone from the disk: one clear line, and it leaves the list.
        QVERIFY(QFile::remove(a));
        t.w.recentMenu()->actions()[1]->trigger();
        QVERIFY(QString::fromStdString(t.w.lastError()).contains("no longer exists"));
        QCOMPARE(t.w.recentFiles().paths(), (QStringList{b}));
    }
    // The next session reads the store.
    Window next;
    next.w.setRecentFilesStore(store);
    QCOMPARE(next.w.recentFiles().paths(), (QStringList{b}));
    QCOMPARE(next.w.recentMenu()->actions()[0]->text(), b);
    // Without a store the list is memory only (tests and headless runs leave no trace).
    Window memory;
    QVERIFY(memory.w.recentFiles().store().isEmpty());
}

void WorkspaceTest::helpListsTheShortcuts() {
    Window t;
    QAction* help = menuAction(t.w, "Keyboard shortcuts");
    QVERIFY(help);
    QCOMPARE(help->shortcut(), QKeySequence(Qt::Key_F1));
    const QString text = ViewerWindow::shortcutsText();
    for (const char* key : {"F11", "F12", "Ctrl+1", "Ctrl+wheel", "Space", "Escape", "Page Up"})
        QVERIFY2(text.contains(key), key);
    help->trigger();
    QVERIFY(t.w.shortcutsBox() && t.w.shortcutsBox()->isVisible());
    QVERIFY(t.w.shortcutsBox()->text().contains("cine"));
    t.w.shortcutsBox()->close();
}

void WorkspaceTest::f12WritesAScreenshot() {
    QTemporaryDir dir;
    Window t;
    t.w.setVolume(smallHeadPhantom(), "phantom");
    t.w.setScreenshotFolder(dir.path());
    QTRY_VERIFY_WITH_TIMEOUT(frameReady(t.w.renderView()), kTimeoutMs);
    t.w.activateWindow();
    QVERIFY(QTest::qWaitForWindowActive(&t.w));
    QTest::keyClick(t.w.axialView(), Qt::Key_F12);
    QTRY_VERIFY_WITH_TIMEOUT(QDir(dir.path()).entryList({"lucent-*.png"}).size() == 1, 10000);
    const QString shot = dir.filePath(QDir(dir.path()).entryList({"lucent-*.png"}).front());
    const QImage image(shot);
    QCOMPARE(image.size(), t.w.grab().size());
    // A second one in the same second gets its own name.
    auto again = t.w.quickScreenshot();
    QVERIFY(again);
    QVERIFY(QDir(dir.path()).entryList({"lucent-*.png"}).size() == 2);
    // A folder that is not writable: one line, no crash.
    t.w.setScreenshotFolder("/proc");
    QVERIFY(!t.w.quickScreenshot());
}

QTEST_MAIN(WorkspaceTest)
#include "workspace_test.moc"
