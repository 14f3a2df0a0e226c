// QTest suite for the viewer's daily-use gaps of issue 18 after the crop / undo and browser /
// gallery work, run under QT_QPA_PLATFORM=offscreen and driven as a user does:
// - a right-drag in a slice view (window/level) is one undo step, and so are a W/L box entry
//   and typed W/L numbers; undo brings back the window and the box's entry;
// - the oblique MPR rotation is saved in scene files and restored by Load scene (a scene
//   without one brings back the standard planes); Reset and a new volume clear it;
// - exporting while a large ROI is still "measuring ..." writes its statistics;
// - the crop outline is not drawn (nor grabbed) on slice views tilted by oblique MPR, with a
//   status line saying so; a view turned only within its plane keeps it;
// - the preset gallery stops rendering when hidden and finishes when shown again.
#include <lucent/scene/scene_file.h>
#include <lucent/volume/phantom.h>

#include <QCheckBox>
#include <QFile>
#include <QLineEdit>
#include <QMenuBar>
#include <QMouseEvent>
#include <QStatusBar>
#include <QTemporaryDir>
#include <QtTest>
#include <cmath>
#include <memory>

#include "oblique_mpr.h"
#include "preset_gallery.h"
#include "viewer_test_util.h"
#include "viewer_window.h"

using namespace lucent;
using namespace lucent::viewer;
using namespace lucent::viewer::test;

namespace {

// Unequal sides: the coronal and sagittal slices differ in shape.
std::shared_ptr<const Volume> unequalSidesPhantom() {
    return smallHeadPhantom({40, 52, 36});
}

void drag(QWidget* w,
          QPointF from,
          QPointF to,
          int steps,
          Qt::MouseButton b,
          Qt::KeyboardModifiers modifiers = Qt::NoModifier) {
    sendMouse(w, QEvent::MouseButtonPress, from, b, b, modifiers);
    for (int i = 1; i <= steps; ++i)
        sendMouse(w, QEvent::MouseMove, from + (to - from) * (double(i) / steps), Qt::NoButton, b,
                  modifiers);
    sendMouse(w, QEvent::MouseButtonRelease, to, b, Qt::NoButton, modifiers);
}

// A Ctrl+left-drag a quarter of the way round the view's centre (oblique MPR).
void turnSlices(SliceView* v) {
    const QPointF c = v->crosshairWidgetPos();
    const double r = std::min(v->width(), v->height()) / 3.0;
    sendMouse(v, QEvent::MouseButtonPress, c + QPointF(r, 0), Qt::LeftButton, Qt::LeftButton,
              Qt::ControlModifier);
    for (int i = 1; i <= 8; ++i) {
        const double a = 0.5 * i / 8;  // radians
        sendMouse(v, QEvent::MouseMove, c + QPointF(r * std::cos(a), r * std::sin(a)), Qt::NoButton,
                  Qt::LeftButton, Qt::ControlModifier);
    }
    sendMouse(v, QEvent::MouseButtonRelease, c + QPointF(r * std::cos(0.5), r * std::sin(0.5)),
              Qt::LeftButton, Qt::NoButton, Qt::ControlModifier);
}

// With LUCENT_VIEWER_SHOTS set, the widget as shown goes to that folder as a PNG (to look at).
void saveShot(QWidget* w, const QString& name) {
    const QString dir = qEnvironmentVariable("LUCENT_VIEWER_SHOTS");
    if (!dir.isEmpty())
        w->grab().save(dir + "/" + name + ".png");
}

bool slicesReady(const ViewerWindow& w) {
    return w.axialView()->sliceReady() && w.coronalView()->sliceReady() &&
           w.sagittalView()->sliceReady();
}

struct Window {
    ViewerWindow w;
    explicit Window(std::shared_ptr<const Volume> volume = unequalSidesPhantom()) {
        w.setErrorDialogsEnabled(false);
        w.resize(1300, 900);
        w.show();
        if (!QTest::qWaitForWindowExposed(&w))
            qFatal("window not exposed");
        w.setVolume(std::move(volume), "phantom");
        [&] { QTRY_VERIFY_WITH_TIMEOUT(slicesReady(w), kTimeoutMs); }();
    }
    // The record timer fires (a zero or short single shot) and the views settle.
    void settle() {
        QTest::qWait(600);
        [&] { QTRY_VERIFY_WITH_TIMEOUT(slicesReady(w), kTimeoutMs); }();
    }
    void undoKey() { QTest::keyClick(w.renderView(), Qt::Key_Z, Qt::ControlModifier); }
    void redoKey() {
        QTest::keyClick(w.renderView(), Qt::Key_Z, Qt::ControlModifier | Qt::ShiftModifier);
    }
    QString windowEntry() const { return w.windowBox()->currentData().toString(); }
};

bool sameWindow(const mpr::WindowLevel& a, const mpr::WindowLevel& b) {
    return a.window == b.window && a.level == b.level;
}

bool sameRotation(const Mat3& a, const Mat3& b) {
    for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) {
            if (std::abs(a.m[r][c] - b.m[r][c]) > 1e-12)
                return false;
        }
    }
    return true;
}

}  // namespace

class PolishTest : public QObject {
    Q_OBJECT

private slots:
    void windowLevelDragIsOneUndoStep() {
        Window win;
        SliceView* axial = win.w.axialView();
        const mpr::WindowLevel before = axial->windowLevel();
        QCOMPARE(win.windowEntry(), QString());  // "default"
        const std::size_t steps = win.w.undoStack().undoCount();
        const QImage shownBefore = axial->grab().toImage();
        // A right-drag of twelve moves: the window changes at each move, one step in all.
        const QPointF c(axial->width() / 2.0, axial->height() / 2.0);
        drag(axial, c, c + QPointF(120, -60), 12, Qt::RightButton);
        win.settle();
        const mpr::WindowLevel dragged = axial->windowLevel();
        QVERIFY(!sameWindow(dragged, before));
        QVERIFY(sameWindow(win.w.coronalView()->windowLevel(), dragged));
        QCOMPARE(win.windowEntry(), QString("custom"));
        QCOMPARE(win.w.undoStack().undoCount(), steps + 1);
        QVERIFY(win.w.undoAction()->isEnabled());
        // Ctrl+Z: the window, the boxes and the entry as they were; the slice as drawn before.
        win.undoKey();
        win.settle();
        QVERIFY(sameWindow(axial->windowLevel(), before));
        QVERIFY(sameWindow(win.w.sagittalView()->windowLevel(), before));
        QCOMPARE(win.w.windowSpin()->value(), before.window);
        QCOMPARE(win.w.levelSpin()->value(), before.level);
        QCOMPARE(win.windowEntry(), QString());
        QCOMPARE(axial->grab().toImage(), shownBefore);
        // Ctrl+Shift+Z: the dragged window again.
        win.redoKey();
        win.settle();
        QVERIFY(sameWindow(axial->windowLevel(), dragged));
        QCOMPARE(win.windowEntry(), QString("custom"));

        // A W/L box entry chosen with the keyboard is one step.
        QComboBox* box = win.w.windowBox();
        box->setFocus();
        const int presetIndex = 1;  // the first named window after "default"
        while (box->currentIndex() != presetIndex)
            QTest::keyClick(box, box->currentIndex() > presetIndex ? Qt::Key_Up : Qt::Key_Down);
        win.settle();
        const mpr::WindowLevel chosen = axial->windowLevel();
        QVERIFY(!sameWindow(chosen, dragged));
        const QString chosenEntry = win.windowEntry();
        QVERIFY(!chosenEntry.isEmpty() && chosenEntry != "custom");
        win.undoKey();
        win.settle();
        QVERIFY(sameWindow(axial->windowLevel(), dragged));
        QCOMPARE(win.windowEntry(), QString("custom"));
        win.redoKey();
        win.settle();
        QVERIFY(sameWindow(axial->windowLevel(), chosen));
        QCOMPARE(win.windowEntry(), chosenEntry);

        // Typed numbers (applied on Enter): one step.
        QDoubleSpinBox* spin = win.w.windowSpin();
        const std::size_t typedFrom = win.w.undoStack().undoCount();
        spin->setFocus();
        spin->selectAll();
        QTest::keyClicks(spin, "123");
        QTest::keyClick(spin, Qt::Key_Return);
        win.settle();
        QCOMPARE(axial->windowLevel().window, 123.0);
        QCOMPARE(win.w.undoStack().undoCount(), typedFrom + 1);
        win.w.renderView()->setFocus();
        win.undoKey();
        win.settle();
        QVERIFY(sameWindow(axial->windowLevel(), chosen));
        QCOMPARE(win.w.windowSpin()->value(), chosen.window);
    }

    void sceneKeepsTheSliceRotation() {
        QTemporaryDir dir;
        QVERIFY(dir.isValid());
        Window win;
        SliceView* axial = win.w.axialView();
        SliceView* coronal = win.w.coronalView();
        turnSlices(axial);
        QTRY_VERIFY_WITH_TIMEOUT(slicesReady(win.w), kTimeoutMs);
        const Mat3 turned = axial->rotation();
        QVERIFY(!isIdentity(turned));
        const std::string scene = (dir.path() + "/oblique.json").toStdString();
        auto saved = win.w.saveScene(scene);
        QVERIFY2(saved, saved ? "" : saved.error().describe().c_str());
        QFile file(QString::fromStdString(scene));
        QVERIFY(file.open(QIODevice::ReadOnly));
        QVERIFY(file.readAll().contains("\"sliceRotation\""));
        // Reset slice rotation: the standard planes.
        QAction* reset = menuAction(win.w, "Reset slice rotation");
        QVERIFY(reset != nullptr);
        reset->trigger();
        QVERIFY(isIdentity(axial->rotation()));
        QVERIFY(isIdentity(coronal->rotation()));
        // Load scene: the scene's planes in all three views.
        auto loaded = win.w.loadScene(scene);
        QVERIFY2(loaded, loaded ? "" : loaded.error().describe().c_str());
        QVERIFY(sameRotation(axial->rotation(), turned));
        QVERIFY(sameRotation(coronal->rotation(), turned));
        QVERIFY(sameRotation(win.w.sagittalView()->rotation(), turned));
        QTRY_VERIFY_WITH_TIMEOUT(slicesReady(win.w), kTimeoutMs);
        saveShot(&win.w, "oblique_scene_loaded");
        // A scene saved with the standard planes brings them back over a turned view.
        reset->trigger();
        const std::string standard = (dir.path() + "/standard.json").toStdString();
        QVERIFY(win.w.saveScene(standard));
        QFile plain(QString::fromStdString(standard));
        QVERIFY(plain.open(QIODevice::ReadOnly));
        QVERIFY(!plain.readAll().contains("sliceRotation"));
        QVERIFY(win.w.loadScene(scene));
        QVERIFY(!isIdentity(axial->rotation()));
        QVERIFY(win.w.loadScene(standard));
        QVERIFY(isIdentity(axial->rotation()));
        // A new volume starts with the standard planes.
        QVERIFY(win.w.loadScene(scene));
        win.w.setVolume(unequalSidesPhantom(), "again");
        QVERIFY(isIdentity(axial->rotation()));
        QVERIFY(isIdentity(coronal->rotation()));
    }

    void sceneRejectsABadSliceRotation() {
        const auto parse = [](const std::string& rotation) {
            return scene::sceneFromJson(R"({"lucentScene": 1, "sliceRotation": )" + rotation + "}");
        };
        auto good = parse("[[0, -1, 0], [1, 0, 0], [0, 0, 1]]");
        QVERIFY2(good, good ? "" : good.error().describe().c_str());
        QVERIFY(good->sliceRotation.has_value());
        QCOMPARE(good->sliceRotation->m[0][1], -1.0);
        auto none = scene::sceneFromJson(R"({"lucentScene": 1})");
        QVERIFY(none && !none->sliceRotation);
        for (const char* bad :
             {"[[1, 0, 0], [0, 1, 0]]", "[[1, 0, 0], [0, 1, 0], [0, 0, \"x\"]]",
              "[[2, 0, 0], [0, 1, 0], [0, 0, 1]]", "[[1, 0, 0], [0, 1, 0], [0, 0, -1]]",
              "[[1, 0, 0], [0, 1, 0], [0, 0, 1], [0, 0, 0]]", "7"}) {
            auto r = parse(bad);
            QVERIFY2(!r, bad);
            QVERIFY2(r.error().describe().find("sliceRotation") != std::string::npos,
                     r.error().describe().c_str());
        }
    }

    void exportWhileMeasuringWritesTheStatistics() {
        HeadPhantomOptions o;
        o.dims = {1024, 1024, 3};
        o.spacingMm = {0.25, 0.25, 1};
        auto volume = std::make_shared<const Volume>(makeHeadPhantom(o).value());
        Window win(volume);
        SliceView* axial = win.w.axialView();
        win.w.setMeasureTool(MeasureTool::Rectangle);
        const auto at = [&](double i, double j) {
            return volume->worldFromIndex().apply({i, j, 1});
        };
        drag(axial, axial->widgetPosOf(at(40, 40)), axial->widgetPosOf(at(980, 980)), 1,
             Qt::LeftButton);
        QCOMPARE(int(win.w.measurements().size()), 1);
        QVERIFY(win.w.measurementsPending());  // its values come through the event loop
        QTemporaryDir dir;
        const QString csv = dir.path() + "/m.csv";
        const QString json = dir.path() + "/m.json";
        QVERIFY(win.w.exportMeasurements(csv.toStdString()));
        QVERIFY(win.w.exportMeasurements(json.toStdString()));
        QVERIFY(win.w.measurementsPending());  // exported before the worker's values arrived
        QTRY_VERIFY_WITH_TIMEOUT(!win.w.measurementsPending(), kTimeoutMs);
        const RoiStats& stats = *win.w.measurements()[0].stats;
        // The files hold the values the worker measured.
        QFile c(csv);
        QVERIFY(c.open(QIODevice::ReadOnly));
        const QList<QByteArray> lines = c.readAll().split('\n');
        QVERIFY(lines.size() >= 2);
        const QList<QByteArray> fields = lines[1].split(',');
        QVERIFY2(fields.size() >= 11, lines[1].constData());
        QVERIFY2(!fields[5].isEmpty(), lines[1].constData());  // mean
        QCOMPARE(fields[5].toDouble(),
                 std::stod(QString::number(stats.mean, 'g', 8).toStdString()));
        QCOMPARE(fields[10].toLongLong(), static_cast<long long>(stats.voxels));
        QFile j(json);
        QVERIFY(j.open(QIODevice::ReadOnly));
        const QByteArray text = j.readAll();
        QVERIFY2(text.contains("\"mean\""), text.constData());
        QVERIFY2(!text.contains("measuring"), text.constData());
    }

    void cropOutlineIsHiddenOnTiltedSlices() {
        Window win;
        SliceView* axial = win.w.axialView();
        SliceView* coronal = win.w.coronalView();
        SliceView* sagittal = win.w.sagittalView();
        QCheckBox* shown = win.w.appearancePanel()->cropBoxShown();
        QTest::mouseClick(shown, Qt::LeftButton, {}, QPoint(8, shown->height() / 2));
        QVERIFY(shown->isChecked());
        CropOverlay* crop = win.w.cropOverlay();
        const auto edges = [&](const SliceView* v) {
            int n = 0;
            for (int a = 0; a < 3; ++a)
                for (const bool upper : {false, true}) n += crop->edgePos(v, a, upper) ? 1 : 0;
            return n;
        };
        QCOMPARE(edges(axial), 4);
        QCOMPARE(edges(coronal), 4);
        QCOMPARE(edges(sagittal), 4);
        // A turn about the axial normal: the axial plane turns within itself (its outline
        // stays, turned with it), coronal and sagittal are tilted off their planes.
        turnSlices(axial);
        QTRY_VERIFY_WITH_TIMEOUT(slicesReady(win.w), kTimeoutMs);
        QVERIFY(!CropOverlay::tilted(axial));
        QVERIFY(CropOverlay::tilted(coronal));
        QVERIFY(CropOverlay::tilted(sagittal));
        QCOMPARE(edges(axial), 4);
        QCOMPARE(edges(coronal), 0);
        QCOMPARE(edges(sagittal), 0);
        QVERIFY2(win.w.statusBar()->currentMessage().contains("oblique"),
                 qPrintable(win.w.statusBar()->currentMessage()));
        saveShot(&win.w, "crop_on_tilted_slices");
        // Nothing of the box is drawn on a tilted view: as with the box off.
        const QImage withBox = coronal->grab().toImage();
        QTest::mouseClick(shown, Qt::LeftButton, {}, QPoint(8, shown->height() / 2));
        QVERIFY(!shown->isChecked());
        QCOMPARE(coronal->grab().toImage(), withBox);
        QVERIFY(axial->grab().toImage() != QImage());
        // Checked again while tilted: the status line says why.
        win.w.statusBar()->clearMessage();
        QTest::mouseClick(shown, Qt::LeftButton, {}, QPoint(8, shown->height() / 2));
        QVERIFY(win.w.statusBar()->currentMessage().contains("oblique"));
        // The standard planes: the outline is back everywhere.
        menuAction(win.w, "Reset slice rotation")->trigger();
        QCOMPARE(edges(coronal), 4);
        QCOMPARE(edges(sagittal), 4);
    }

    void galleryStopsWhenHidden() {
        Window win;
        win.w.showPresetGallery();
        PresetGallery* gallery = win.w.presetGallery();
        QVERIFY(gallery->rendering());
        const int total = gallery->list()->count();
        QVERIFY(total > 2);
        gallery->hide();  // at once, with the worker on its first thumbnails
        QVERIFY(!gallery->rendering());
        QTest::qWait(3000);  // the whole gallery takes well under this on the phantom
        const int received = gallery->thumbnailCount();
        QVERIFY2(received < total, qPrintable(QString("%1 of %2").arg(received).arg(total)));
        QVERIFY(gallery->statusLabel()->text().contains("stopped"));
        // Shown again: every thumbnail.
        win.w.showPresetGallery();
        QVERIFY(gallery->rendering());
        QTRY_VERIFY_WITH_TIMEOUT(!gallery->rendering(), kTimeoutMs);
        QCOMPARE(gallery->thumbnailCount(), total);
    }
};

QTEST_MAIN(PolishTest)
#include "polish_test.moc"
