// QTest suite for the viewer's fly mode (virtual endoscopy), run under QT_QPA_PLATFORM=offscreen.
// Oracles: the crosshair and the 3D camera before entering (the eye and its direction), the
// step flyStepMm gives (exact vector moves), orthogonality of the camera basis, the camera
// before entering (restored exactly), and the marker's colour at the eye's projected pixel.
#include <lucent/io/open.h>
#include <lucent/transfer/presets.h>
#include <lucent/volume/phantom.h>

#include <QMouseEvent>
#include <QProcess>
#include <QStatusBar>
#include <QTemporaryDir>
#include <QWheelEvent>
#include <QtTest>
#include <algorithm>
#include <cmath>
#include <memory>

#include "viewer_window.h"

using namespace lucent;
using namespace lucent::viewer;

namespace {

constexpr int kFrameTimeoutMs = 120000;  // the machine is slow and shared: generous

std::shared_ptr<const Volume> phantom(std::int64_t n, double spacing) {
    HeadPhantomOptions o;
    o.dims = {n, n, n};
    o.spacingMm = {spacing, spacing, spacing};
    auto v = makeHeadPhantom(o);
    if (!v)
        qFatal("phantom: %s", v.error().describe().c_str());
    return std::make_shared<const Volume>(std::move(v).value());
}

bool frameReady(const RenderView* view, int minFullFrames) {
    return view->idle() && view->fullFramesShown() >= minFullFrames && !view->image().isNull() &&
           view->image().size() == view->size();
}

void sendMouse(
    QWidget* w, QEvent::Type type, QPointF pos, Qt::MouseButton button, Qt::MouseButtons buttons) {
    QMouseEvent e(type, pos, w->mapToGlobal(pos), button, buttons, Qt::NoModifier);
    QApplication::sendEvent(w, &e);
}

void dragMouse(QWidget* w, QPointF from, QPointF by, int steps) {
    sendMouse(w, QEvent::MouseButtonPress, from, Qt::LeftButton, Qt::LeftButton);
    for (int i = 1; i <= steps; ++i) {
        sendMouse(w, QEvent::MouseMove, from + by * (double(i) / steps), Qt::NoButton,
                  Qt::LeftButton);
    }
    sendMouse(w, QEvent::MouseButtonRelease, from + by, Qt::LeftButton, Qt::NoButton);
}

void sendWheel(QWidget* w, QPointF pos, int delta) {
    QWheelEvent e(pos, w->mapToGlobal(pos), QPoint(), QPoint(0, delta), Qt::NoButton,
                  Qt::NoModifier, Qt::NoScrollPhase, false);
    QApplication::sendEvent(w, &e);
}

double distance(const Vec3d& a, const Vec3d& b) {
    return length(a - b);
}

bool hasEndoscopyPreset() {
    const auto names = transfer::presetNames();
    return std::find(names.begin(), names.end(), ViewerWindow::kEndoscopyPreset) != names.end();
}

bool isMarkerColour(QRgb c) {
    const QColor m = SliceView::kEyeMarkerColor;
    return std::abs(qRed(c) - m.red()) <= 24 && std::abs(qGreen(c) - m.green()) <= 24 &&
           std::abs(qBlue(c) - m.blue()) <= 24;
}

// Whether any pixel within 1 pixel of (x, y) has the marker's colour.
bool markerNear(const QImage& image, QPointF at) {
    const int x0 = int(std::lround(at.x())), y0 = int(std::lround(at.y()));
    for (int y = y0 - 1; y <= y0 + 1; ++y) {
        for (int x = x0 - 1; x <= x0 + 1; ++x) {
            if (image.rect().contains(x, y) && isMarkerColour(image.pixel(x, y)))
                return true;
        }
    }
    return false;
}

int markerPixels(const QImage& image) {
    int n = 0;
    for (int y = 0; y < image.height(); ++y) {
        for (int x = 0; x < image.width(); ++x) n += isMarkerColour(image.pixel(x, y)) ? 1 : 0;
    }
    return n;
}

// A window showing the 64^3 phantom (3 mm voxels), the first full 3D frame shown.
bool showPhantom(ViewerWindow& w) {
    w.setErrorDialogsEnabled(false);
    w.resize(760, 560);
    w.setVolume(phantom(64, 3.0), "phantom");
    w.show();
    return QTest::qWaitForWindowExposed(&w);
}

}  // namespace

class FlyTest : public QObject {
    Q_OBJECT

private slots:
    // The camera basis stays orthonormal, yaw turns about the reference up, pitch is clamped.
    void flyCameraTurnsWithoutFlipping() {
        auto c = FlyCamera::start({1, 2, 3}, {0, 1, 0}, {0, 0, 1});
        QVERIFY(c.has_value());
        QVERIFY(distance(c->forward(), {0, 1, 0}) < 1e-12);
        QVERIFY(distance(c->right(), {1, 0, 0}) < 1e-12);  // forward x up
        c->turn(90, 0);                                    // looks right: +x
        QVERIFY(distance(c->forward(), {1, 0, 0}) < 1e-12);
        QVERIFY(distance(c->up(), {0, 0, 1}) < 1e-12);
        for (int i = 0; i < 10; ++i) c->turn(0, 30);
        QCOMPARE(c->pitchDeg(), FlyCamera::kMaxPitchDeg);
        QVERIFY(std::abs(dot(c->forward(), c->up())) < 1e-12);
        QVERIFY(dot(c->up(), c->referenceUp()) > 0.01);  // cos 89 degrees: still upright
        QVERIFY(distance(cross(c->forward(), c->up()), c->right()) < 1e-12);
        const render::Camera cam = c->camera();
        QCOMPARE(cam.viewAngleDeg, 90.0);
        QVERIFY(!cam.parallel);
        QVERIFY(distance(cam.position, {1, 2, 3}) == 0);
        QVERIFY(distance(cam.forward(), c->forward()) < 1e-12);
        QVERIFY(distance(cam.up(), c->up()) < 1e-9);
        c->turn(0, -1000);
        QCOMPARE(c->pitchDeg(), -FlyCamera::kMaxPitchDeg);
        QVERIFY(dot(c->up(), c->referenceUp()) > 0.01);
        c->turn(std::nan(""), 5);  // ignored
        QCOMPARE(c->pitchDeg(), -FlyCamera::kMaxPitchDeg);
        QVERIFY(!FlyCamera::start({0, 0, 0}, {0, 0, 1}, {0, 0, 2}).has_value());
        QVERIFY(!FlyCamera::start({0, 0, 0}, {0, 0, 0}, {0, 0, 1}).has_value());
    }

    void enteringPutsTheCameraAtTheCrosshairLookingAlongTheView() {
        ViewerWindow w;
        QVERIFY(showPhantom(w));
        RenderView* view = w.renderView();
        QTRY_VERIFY_WITH_TIMEOUT(frameReady(view, 1), kFrameTimeoutMs);
        // Move the crosshair off the centre: five axial layers up, then orbit a little.
        for (int i = 0; i < 5; ++i) QTest::keyClick(w.axialView(), Qt::Key_Up);
        view->orbit(20, 10, false);
        QTRY_VERIFY_WITH_TIMEOUT(frameReady(view, 2), kFrameTimeoutMs);
        const Vec3d crosshair = w.axialView()->crosshair();
        const render::Camera before = view->lastCamera();
        const std::string presetBefore = view->baseOptions().preset;

        w.flyAction()->trigger();
        QVERIFY(w.flyMode());
        QVERIFY(w.flyAction()->isChecked());
        QVERIFY(view->cameraOverride().has_value());
        const render::Camera& fly = *view->cameraOverride();
        QVERIFY(distance(fly.position, crosshair) == 0);
        QCOMPARE(fly.viewAngleDeg, 90.0);
        QVERIFY(!fly.parallel);
        QVERIFY(distance(fly.forward(), before.forward()) < 1e-9);
        QVERIFY(distance(fly.up(), before.up()) < 1e-9);
        QTRY_VERIFY_WITH_TIMEOUT(frameReady(view, 3), kFrameTimeoutMs);
        QVERIFY(view->lastError().empty());
        QVERIFY(distance(view->lastCamera().position, crosshair) == 0);
        QCOMPARE(view->lastCamera().viewAngleDeg, 90.0);
        // The phantom is CT: the endoscopy preset when the library has one, else unchanged.
        const std::string presetInFly = view->baseOptions().preset;
        if (hasEndoscopyPreset())
            QCOMPARE(presetInFly, std::string(ViewerWindow::kEndoscopyPreset));
        else
            QCOMPARE(presetInFly, presetBefore);
        QCOMPARE(w.viewBox()->currentData().toString(), QString("custom"));
        QVERIFY(w.flyStatus()->isVisible());
        QVERIFY2(w.flyStatus()->text().startsWith("Fly  eye ("), qPrintable(w.flyStatus()->text()));
        QVERIFY(w.flyStatus()->text().contains(" HU"));

        // Leaving restores the camera (orbit included) and the preset exactly.
        w.flyAction()->trigger();
        QVERIFY(!w.flyMode());
        QVERIFY(!view->cameraOverride().has_value());
        QVERIFY(!w.flyStatus()->isVisible());
        QCOMPARE(view->baseOptions().preset, presetBefore);
        QTRY_VERIFY_WITH_TIMEOUT(frameReady(view, 4) && view->latestShown(), kFrameTimeoutMs);
        const render::Camera after = view->lastCamera();
        QVERIFY(after.position == before.position);
        QVERIFY(after.focalPoint == before.focalPoint);
        QVERIFY(after.viewUp == before.viewUp);
        QCOMPARE(after.viewAngleDeg, before.viewAngleDeg);
        QCOMPARE(after.parallel, before.parallel);
        QCOMPARE(view->azimuthDeg(), 20.0);
        for (auto* v : {w.axialView(), w.coronalView(), w.sagittalView()})
            QVERIFY(!v->eyeMarker().has_value());
    }

    void keysMoveTheEyeByOneStepAlongTheViewAxes() {
        ViewerWindow w;
        QVERIFY(showPhantom(w));
        RenderView* view = w.renderView();
        QCOMPARE(w.viewBox()->currentData().toString(), QString("anterior"));
        w.setFlyMode(true);
        QVERIFY(w.flyMode());
        QCOMPARE(w.viewBox()->currentData().toString(), QString("custom"));
        const double step = flyStepMm(*w.volume());
        QCOMPARE(step, 6.0);  // twice the 3 mm spacing
        const auto expectMove = [&](int key, Qt::KeyboardModifiers mods, Vec3d dirSteps) {
            const FlyCamera c = *w.flyCamera();
            QTest::keyClick(view, Qt::Key(key), mods);
            const Vec3d expected = c.eye() + c.forward() * (dirSteps.x * step) +
                                   c.right() * (dirSteps.y * step) + c.up() * (dirSteps.z * step);
            return distance(w.flyCamera()->eye(), expected) < 1e-9;
        };
        // Forward first along the view direction (anterior: the camera looks along +y).
        const Vec3d eye0 = w.flyCamera()->eye();
        QTest::keyClick(view, Qt::Key_W);
        QVERIFY(distance(w.flyCamera()->eye(), eye0 + Vec3d{0, step, 0}) < 1e-9);
        QVERIFY(expectMove(Qt::Key_S, Qt::NoModifier, {-1, 0, 0}));
        QVERIFY(distance(w.flyCamera()->eye(), eye0) < 1e-9);
        QVERIFY(expectMove(Qt::Key_Up, Qt::NoModifier, {1, 0, 0}));
        QVERIFY(expectMove(Qt::Key_Down, Qt::NoModifier, {-1, 0, 0}));
        QVERIFY(expectMove(Qt::Key_D, Qt::NoModifier, {0, 1, 0}));
        QVERIFY(expectMove(Qt::Key_A, Qt::NoModifier, {0, -1, 0}));
        QVERIFY(expectMove(Qt::Key_Q, Qt::NoModifier, {0, 0, 1}));
        QVERIFY(expectMove(Qt::Key_E, Qt::NoModifier, {0, 0, -1}));
        QVERIFY(expectMove(Qt::Key_PageUp, Qt::NoModifier, {0, 0, 1}));
        QVERIFY(expectMove(Qt::Key_PageDown, Qt::NoModifier, {0, 0, -1}));
        QVERIFY(expectMove(Qt::Key_W, Qt::ShiftModifier, {ViewerWindow::kFlyFastFactor, 0, 0}));
        // The wheel: one notch forward is one step.
        {
            const FlyCamera c = *w.flyCamera();
            sendWheel(view, QPointF(view->width() / 2.0, view->height() / 2.0), 120);
            QVERIFY(distance(w.flyCamera()->eye(), c.eye() + c.forward() * step) < 1e-9);
        }
        // The slice views follow the eye and the camera is at it.
        for (auto* v : {w.axialView(), w.coronalView(), w.sagittalView()})
            QVERIFY(distance(v->crosshair(), w.flyCamera()->eye()) < 1e-9);
        QVERIFY(distance(view->cameraOverride()->position, w.flyCamera()->eye()) == 0);
        // The eye stays in the volume however far it flies.
        for (int i = 0; i < 60; ++i) QTest::keyClick(view, Qt::Key_W, Qt::ShiftModifier);
        const Box3 box = w.volume()->geometry().worldBounds();
        const Vec3d e = w.flyCamera()->eye();
        for (int a = 0; a < 3; ++a) {
            QVERIFY(e[a] >= box.lower[a] - 1e-9);
            QVERIFY(e[a] <= box.upper[a] + 1e-9);
        }
        for (auto* v : {w.axialView(), w.coronalView(), w.sagittalView()})
            QVERIFY(v->sliceIndex() >= 0 && v->sliceIndex() < v->sliceCount());  // on a layer
        // A click in a slice view moves the eye there (the crosshair is the eye).
        SliceView* axial = w.axialView();
        const QPointF at(axial->width() / 2.0 + 20, axial->height() / 2.0 - 15);
        const auto target = axial->worldAt(at);
        QVERIFY(target.has_value());
        sendMouse(axial, QEvent::MouseButtonPress, at, Qt::LeftButton, Qt::LeftButton);
        sendMouse(axial, QEvent::MouseButtonRelease, at, Qt::LeftButton, Qt::NoButton);
        QVERIFY(distance(w.flyCamera()->eye(), *target) < 1e-9);
        QTRY_VERIFY_WITH_TIMEOUT(frameReady(view, 1) && view->latestShown(), kFrameTimeoutMs);
        QVERIFY(view->lastError().empty());
    }

    void dragTurnsTheViewAndNeverFlips() {
        ViewerWindow w;
        QVERIFY(showPhantom(w));
        RenderView* view = w.renderView();
        w.setFlyMode(true);
        const Vec3d eye = w.flyCamera()->eye();
        const QPointF c(view->width() / 2.0, view->height() / 2.0);
        // Half a view width to the right: 45 degrees of yaw to the right, no pitch.
        dragMouse(view, c, QPointF(view->width() / 2.0, 0), 5);
        QVERIFY(std::abs(w.flyCamera()->yawDeg() - 45) < 1.0);
        QCOMPARE(w.flyCamera()->pitchDeg(), 0.0);
        QVERIFY(distance(w.flyCamera()->eye(), eye) == 0);  // turning does not move the eye
        QCOMPARE(view->azimuthDeg(), 0.0);                  // no orbit while flying
        // Far up, then far down: the pitch stops at +-89 degrees and the view stays upright.
        for (const double dy : {-20.0 * view->height(), 40.0 * view->height()}) {
            dragMouse(view, c, QPointF(0, dy), 8);
            const double expected = dy < 0 ? FlyCamera::kMaxPitchDeg : -FlyCamera::kMaxPitchDeg;
            QCOMPARE(w.flyCamera()->pitchDeg(), expected);
            const render::Camera& cam = *view->cameraOverride();
            QVERIFY(std::abs(dot(cam.up(), cam.forward())) < 1e-9);
            QVERIFY(dot(cam.up(), w.flyCamera()->referenceUp()) > 0.01);
            QVERIFY(std::abs(w.flyCamera()->yawDeg() - 45) < 1.0);
        }
        QTRY_VERIFY_WITH_TIMEOUT(frameReady(view, 1) && view->latestShown(), kFrameTimeoutMs);
        QVERIFY(view->lastError().empty());
    }

    void theEyeMarkerIsDrawnAtTheEyeOnEverySliceView() {
        ViewerWindow w;
        QVERIFY(showPhantom(w));
        w.setFlyMode(true);
        QTest::keyClick(w.renderView(), Qt::Key_D);  // off the centre
        const Vec3d eye = w.flyCamera()->eye();
        for (SliceView* v : {w.axialView(), w.coronalView(), w.sagittalView()}) {
            QTRY_VERIFY_WITH_TIMEOUT(v->sliceReady(), kFrameTimeoutMs);
            const auto pos = v->eyeMarkerWidgetPos();
            QVERIFY(pos.has_value());
            const QPointF expected = v->widgetPosOf(eye);
            QVERIFY(std::abs(pos->x() - expected.x()) < 1e-9 &&
                    std::abs(pos->y() - expected.y()) < 1e-9);
            const QImage shot = v->grab().toImage();
            // On the circle at the four diagonals (off the crosshair lines through the centre).
            const double r = SliceView::kEyeMarkerRadius / std::sqrt(2.0);
            for (const QPointF d : {QPointF(r, r), QPointF(-r, r), QPointF(r, -r), QPointF(-r, -r)})
                QVERIFY2(markerNear(shot, *pos + d), qPrintable(QString("at %1, %2 + %3, %4")
                                                                    .arg(pos->x())
                                                                    .arg(pos->y())
                                                                    .arg(d.x())
                                                                    .arg(d.y())));
        }
        // The slice view scrolled away from the eye hides it: a standalone view, same volume.
        SliceView solo(mpr::Orientation::Axial);
        solo.resize(300, 300);
        solo.setVolume(w.volume(), w.axialView()->windowLevel());
        solo.setCrosshair(eye);
        solo.setEyeMarker(SliceView::EyeMarker{eye, {0, 1, 0}});
        QVERIFY(solo.eyeMarkerWidgetPos().has_value());
        QVERIFY(markerPixels(solo.grab().toImage()) > 10);
        solo.setCrosshair(eye + Vec3d{0, 0, 3.0 * SliceView::kEyeSlabVoxels});  // on the slab edge
        QVERIFY(solo.eyeMarkerWidgetPos().has_value());
        solo.setCrosshair(eye + Vec3d{0, 0, 3.0 * (SliceView::kEyeSlabVoxels + 1)});
        QVERIFY(!solo.eyeMarkerWidgetPos().has_value());
        QCOMPARE(markerPixels(solo.grab().toImage()), 0);
    }

    void aNewVolumeLeavesFlyMode() {
        ViewerWindow w;
        QVERIFY(showPhantom(w));
        w.setFlyMode(true);
        QVERIFY(w.flyMode());
        w.setVolume(phantom(48, 4.0), "second");
        QVERIFY(!w.flyMode());
        QVERIFY(!w.flyAction()->isChecked());
        QVERIFY(!w.renderView()->cameraOverride().has_value());
        QVERIFY(!w.axialView()->eyeMarker().has_value());
        QVERIFY(!w.flyStatus()->isVisible());
        // Keys are the slice views' again (Up scrolls the axial view, W does nothing).
        const int index = w.axialView()->sliceIndex();
        QTest::keyClick(w.axialView(), Qt::Key_Up);
        QCOMPARE(w.axialView()->sliceIndex(), index + 1);
        // A standard view leaves it too; entering without a volume does nothing.
        w.setFlyMode(true);
        w.setStandardView("left");
        QVERIFY(!w.flyMode());
        QCOMPARE(w.viewBox()->currentData().toString(), QString("left"));
        ViewerWindow empty;
        empty.setFlyMode(true);
        QVERIFY(!empty.flyMode());
        QVERIFY(!empty.flyAction()->isChecked());
    }

    // startFly while the volume loads (lucent view INPUT --eye on a display) waits for it.
    void flyingAskedForWhileLoadingStartsOnTheVolume() {
        QTemporaryDir tmp;
        QVERIFY(tmp.isValid());
        const QString input = tmp.path() + "/phantom.mha";
        QVERIFY(io::writeVolume(*phantom(48, 4.0), input.toStdString()).has_value());
        ViewerWindow w;
        w.setErrorDialogsEnabled(false);
        w.openPathAsync(input.toStdString());
        QVERIFY(w.startFly({0, 10, 0}, Vec3d{0, 40, 0}).has_value());
        QVERIFY(!w.flyMode());
        QTRY_VERIFY_WITH_TIMEOUT(w.flyMode(), kFrameTimeoutMs);
        QVERIFY(distance(w.flyCamera()->eye(), {0, 10, 0}) < 1e-9);
        QVERIFY(distance(w.flyCamera()->forward(), {0, 1, 0}) < 1e-12);
        QVERIFY(distance(w.axialView()->crosshair(), {0, 10, 0}) < 1e-9);
        // Now loaded: at once, and a look-at on the eye is refused.
        QVERIFY(w.startFly({0, 0, 0}, std::nullopt).has_value());
        QVERIFY(distance(w.flyCamera()->eye(), {0, 0, 0}) < 1e-9);
        QVERIFY(!w.startFly({1, 1, 1}, Vec3d{1, 1, 1}).has_value());
        QVERIFY(w.flyMode());  // the refused start left the eye where it was
        QVERIFY(distance(w.flyCamera()->eye(), {0, 0, 0}) < 1e-9);
        QVERIFY(w.startFly({0, 0, 0}, Vec3d{40, 0, 0}).has_value());  // turns, still flying
        QVERIFY(distance(w.flyCamera()->forward(), {1, 0, 0}) < 1e-12);
        QVERIFY(distance(w.renderView()->cameraOverride()->forward(), {1, 0, 0}) < 1e-12);
    }

    // lucent-view --eye/--look-at starts in fly mode (the window's screenshot shows the marker);
    // bad points are one line and exit code 1 (usage), before anything is read.
    void theCommandLineStartsInFlyMode() {
        QTemporaryDir tmp;
        QVERIFY(tmp.isValid());
        const QString input = tmp.path() + "/phantom.mha";
        QVERIFY(io::writeVolume(*phantom(48, 4.0), input.toStdString()).has_value());
        QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
        env.insert("QT_QPA_PLATFORM", "offscreen");
        const auto run = [&](const QStringList& args, int& code, QString& err) {
            QProcess p;
            p.setProcessEnvironment(env);
            p.start(LUCENT_VIEW_PATH, args);
            if (!p.waitForStarted(30000) || !p.waitForFinished(300000))
                return false;
            code = p.exitCode();
            err = QString::fromLocal8Bit(p.readAllStandardError()).trimmed();
            return p.exitStatus() == QProcess::NormalExit;
        };
        int code = -1;
        QString err;
        const QString out = tmp.path() + "/fly.png";
        QVERIFY(run({input, "--eye", "0,10,0", "--look-at", "0,40,0", "--screenshot", out, "--size",
                     "800x600"},
                    code, err));
        QVERIFY2(code == 0, qPrintable(err));
        const QImage shot(out);
        QCOMPARE(shot.size(), QSize(800, 600));
        QVERIFY(markerPixels(shot) > 30);  // the eye on the three slice views
        const QString plain = tmp.path() + "/plain.png";
        QVERIFY(run({input, "--screenshot", plain, "--size", "800x600"}, code, err));
        QVERIFY2(code == 0, qPrintable(err));
        QVERIFY(markerPixels(QImage(plain)) < 5);  // without --eye: no marker colour
        for (const QStringList& bad : {QStringList{"--eye", "nan,0,0"}, QStringList{"--eye", "1,2"},
                                       QStringList{"--eye", "1,2,3", "--look-at", "1,2,3"},
                                       QStringList{"--look-at", "1,2,3"},
                                       QStringList{"--eye", "0,0,0", "--look-at", "1e999,0,0"}}) {
            const QString none = tmp.path() + "/none.png";
            QVERIFY(run(QStringList{input} + bad + QStringList{"--screenshot", none}, code, err));
            QCOMPARE(code, 1);
            const QString last = err.split('\n').last();
            QVERIFY2(
                last.startsWith("lucent view: --eye") || last.startsWith("lucent view: --look-at"),
                qPrintable(last));
            QVERIFY(!QFile::exists(none));
        }
    }
};

QTEST_MAIN(FlyTest)
#include "fly_test.moc"
