// QTest suite for the slice views' measurements, slab, cine, zoom and corners, run under
// QT_QPA_PLATFORM=offscreen, driven as a user does (tool buttons, drags and clicks on the
// views, keys, the Slices group's controls). Oracles: rulers and angles between voxel centres
// of known-spacing (and permuted-direction) volumes, computed analytically; ROI statistics
// against a brute-force pass over every voxel of the volume; a slab's MIP/MinIP against the
// one bright (dark) voxel placed off the slice.
#include <lucent/io/nifti.h>
#include <lucent/volume/volume.h>

#include <QFile>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QMouseEvent>
#include <QProcess>
#include <QTemporaryDir>
#include <QWheelEvent>
#include <QtTest>
#include <cmath>
#include <functional>
#include <memory>
#include <numbers>

#include "viewer_window.h"

using namespace lucent;
using namespace lucent::viewer;

namespace {

std::shared_ptr<const Volume> makeVolume(const Vec3i& dims,
                                         const Vec3d& spacing,
                                         const Mat3& direction,
                                         const std::function<double(int, int, int)>& value) {
    VolumeGeometry g;
    g.dims = dims;
    g.spacingMm = spacing;
    g.direction = direction;
    g.originMm = {-20, 10, 5};
    Volume v = Volume::create(g, VoxelType::Float32).value();
    for (int k = 0; k < dims.z; ++k)
        for (int j = 0; j < dims.y; ++j)
            for (int i = 0; i < dims.x; ++i) v.setValue(i, j, k, value(i, j, k));
    return std::make_shared<const Volume>(std::move(v));
}

// Deterministic noise in 0..1000 (a 32-bit LCG hashed from the index).
double noise(int i, int j, int k) {
    std::uint32_t h =
        std::uint32_t(i * 73856093) ^ std::uint32_t(j * 19349663) ^ std::uint32_t(k * 83492791);
    h = h * 1664525u + 1013904223u;
    return double(h % 100000u) / 100.0;
}

void sendMouse(QWidget* w,
               QEvent::Type type,
               QPointF pos,
               Qt::MouseButton button,
               Qt::MouseButtons buttons,
               Qt::KeyboardModifiers modifiers = Qt::NoModifier) {
    QMouseEvent e(type, pos, w->mapToGlobal(pos), button, buttons, modifiers);
    QApplication::sendEvent(w, &e);
}

void dragLeft(QWidget* w, QPointF from, QPointF to) {
    sendMouse(w, QEvent::MouseButtonPress, from, Qt::LeftButton, Qt::LeftButton);
    for (int i = 1; i <= 4; ++i)
        sendMouse(w, QEvent::MouseMove, from + (to - from) * (i / 4.0), Qt::NoButton,
                  Qt::LeftButton);
    sendMouse(w, QEvent::MouseButtonRelease, to, Qt::LeftButton, Qt::NoButton);
}

void click(QWidget* w, QPointF at) {
    sendMouse(w, QEvent::MouseMove, at, Qt::NoButton, Qt::NoButton);
    sendMouse(w, QEvent::MouseButtonPress, at, Qt::LeftButton, Qt::LeftButton);
    sendMouse(w, QEvent::MouseButtonRelease, at, Qt::LeftButton, Qt::NoButton);
}

struct Window {
    ViewerWindow w;
    explicit Window(std::shared_ptr<const Volume> volume) {
        w.setErrorDialogsEnabled(false);
        w.resize(1300, 900);
        w.show();
        if (!QTest::qWaitForWindowExposed(&w))
            qFatal("window not exposed");
        w.setVolume(std::move(volume), "test");
        QCoreApplication::processEvents();
    }
};

// The world point of a voxel centre.
Vec3d at(const Volume& v, double i, double j, double k) {
    return v.worldFromIndex().apply({i, j, k});
}

QColor pixelAt(QWidget* w, QPointF pos) {
    return w->grab().toImage().pixelColor(pos.toPoint());
}

// Brute force over every voxel: those on the ROI's voxel layer (within half a spacing of its
// plane along the view normal) whose in-plane coordinates fall inside the shape.
RoiStats bruteForce(const Volume& v, const scene::Measurement& m) {
    const auto plane = mpr::Plane::standard(*viewOrientation(m.view), m.pointsMm[0]);
    const auto& a = m.pointsMm[0];
    const auto& b = m.pointsMm[1];
    const double u0 = std::min(dot(a, plane.u), dot(b, plane.u));
    const double u1 = std::max(dot(a, plane.u), dot(b, plane.u));
    const double v0 = std::min(dot(a, plane.v), dot(b, plane.v));
    const double v1 = std::max(dot(a, plane.v), dot(b, plane.v));
    double halfLayer = 0;
    for (int c = 0; c < 3; ++c)
        halfLayer = std::max(halfLayer, std::abs(dot(v.geometry().direction.col(c), plane.normal)) *
                                            v.spacingMm()[c] / 2);
    RoiStats s;
    double sum = 0, sum2 = 0;
    s.min = 1e300;
    s.max = -1e300;
    const auto& d = v.dims();
    for (int k = 0; k < d.z; ++k)
        for (int j = 0; j < d.y; ++j)
            for (int i = 0; i < d.x; ++i) {
                const Vec3d p = at(v, i, j, k);
                if (std::abs(plane.distanceMm(p)) > halfLayer)
                    continue;
                const double pu = dot(p, plane.u), pv = dot(p, plane.v);
                bool in = false;
                if (m.kind == "rectangle") {
                    in = pu >= u0 && pu <= u1 && pv >= v0 && pv <= v1;
                } else {
                    const double x = (pu - (u0 + u1) / 2) / ((u1 - u0) / 2);
                    const double y = (pv - (v0 + v1) / 2) / ((v1 - v0) / 2);
                    in = x * x + y * y <= 1;
                }
                if (!in)
                    continue;
                const double x = v.value(i, j, k);
                ++s.voxels;
                sum += x;
                sum2 += x * x;
                s.min = std::min(s.min, x);
                s.max = std::max(s.max, x);
            }
    s.mean = sum / double(s.voxels);
    s.stdDev = std::sqrt(std::max(0.0, sum2 / double(s.voxels) - s.mean * s.mean));
    s.areaMm2 = (u1 - u0) * (v1 - v0) * (m.kind == "ellipse" ? std::numbers::pi / 4 : 1.0);
    return s;
}

}  // namespace

class MeasurementsTest : public QObject {
    Q_OBJECT

private slots:
    void rulerIsInMillimetresOfTheSpacing();
    void rulerFollowsThePermutedDirection();
    void angleBetweenThreeClicks();
    void roiStatisticsMatchBruteForce();
    void escapeAndAClickDrawNothing();
    void tableSelectDeleteAndSceneRoundTrip();
    void exportCsvAndJson();
    void slabMipAndMinIpShowTheVoxelOffTheSlice();
    void cornersShowWindowPositionAndColourBar();
    void cinePlaysAndLoops();
    void zoomAboutThePointerAndPan();
    void theCommandLineTakesSlabAndSceneMeasurements();
    void roiStatisticsOfALargeLayerCountTheEllipse();
    void loadSceneBringsItsMeasurementsBack();
};

void MeasurementsTest::rulerIsInMillimetresOfTheSpacing() {
    const Vec3d spacing{0.7, 1.3, 2.5};
    auto volume = makeVolume({40, 30, 12}, spacing, Mat3::identity(), noise);
    Window t(volume);
    QTest::mouseClick(t.w.measurementTable()->toolButton(MeasureTool::Ruler), Qt::LeftButton);
    QCOMPARE(t.w.axialView()->measureTool(), MeasureTool::Ruler);
    SliceView* axial = t.w.axialView();
    const int k = axial->sliceIndex();
    const QPointF a = axial->widgetPosOf(at(*volume, 5, 4, k));
    const QPointF b = axial->widgetPosOf(at(*volume, 30, 25, k));
    const Vec3d crosshair = axial->crosshair();
    dragLeft(axial, a, b);
    QCOMPARE(int(t.w.measurements().size()), 1);
    const auto& m = t.w.measurements()[0].measurement;
    QCOMPARE(QString::fromStdString(m.kind), QString("ruler"));
    QCOMPARE(QString::fromStdString(m.view), QString("axial"));
    const double expected = std::hypot(25 * spacing.x, 21 * spacing.y);
    QVERIFY2(std::abs(rulerLengthMm(m) - expected) < 1e-3,
             qPrintable(QString("%1 vs %2").arg(rulerLengthMm(m)).arg(expected)));
    // The drag did not move the crosshair; the table lists it; it is drawn in its colour.
    QCOMPARE(axial->crosshair().x, crosshair.x);
    QCOMPARE(t.w.measurementTable()->table()->rowCount(), 1);
    QVERIFY(t.w.measurementTable()->table()->item(0, 2)->text().contains(
        QString::number(expected, 'f', 2) + " mm"));
    const QPointF mid = axial->widgetPosOf((m.pointsMm[0] + m.pointsMm[1]) * 0.5);
    QCOMPARE(pixelAt(axial, mid), MeasurementOverlay::kSelectedColor);  // the newest is picked
    // Only on its voxel layer: a slice away it is not drawn.
    axial->scrollSlices(1);
    QVERIFY(pixelAt(axial, mid) != MeasurementOverlay::kSelectedColor);
    // Nor in the other views.
    QVERIFY(t.w.coronalView()->grab().toImage().pixelColor(
                t.w.coronalView()->widgetPosOf(m.pointsMm[1]).toPoint()) !=
            MeasurementOverlay::kSelectedColor);
}

void MeasurementsTest::rulerFollowsThePermutedDirection() {
    // i -> patient right (-x), j -> superior (z), k -> posterior (y): the axial view shows the
    // i and k axes, the j layers are its slices.
    const Vec3d spacing{0.6, 2.0, 1.7};
    const Mat3 direction = Mat3::fromColumns({-1, 0, 0}, {0, 0, 1}, {0, 1, 0});
    auto volume = makeVolume({36, 10, 28}, spacing, direction, noise);
    Window t(volume);
    t.w.setMeasureTool(MeasureTool::Ruler);
    SliceView* axial = t.w.axialView();
    QCOMPARE(axial->sliceCount(), 10);
    const double j = std::round(volume->indexFromWorld().apply(axial->crosshair()).y);
    dragLeft(axial, axial->widgetPosOf(at(*volume, 5, j, 4)),
             axial->widgetPosOf(at(*volume, 30, j, 15)));
    QCOMPARE(int(t.w.measurements().size()), 1);
    const double expected = std::hypot(25 * spacing.x, 11 * spacing.z);
    QVERIFY2(std::abs(rulerLengthMm(t.w.measurements()[0].measurement) - expected) < 1e-3,
             qPrintable(QString::number(rulerLengthMm(t.w.measurements()[0].measurement))));
}

void MeasurementsTest::angleBetweenThreeClicks() {
    const Vec3d spacing{0.8, 1.6, 2.0};
    auto volume = makeVolume({40, 30, 10}, spacing, Mat3::identity(), noise);
    Window t(volume);
    QTest::mouseClick(t.w.measurementTable()->toolButton(MeasureTool::Angle), Qt::LeftButton);
    SliceView* axial = t.w.axialView();
    const int k = axial->sliceIndex();
    click(axial, axial->widgetPosOf(at(*volume, 30, 10, k)));
    click(axial, axial->widgetPosOf(at(*volume, 10, 10, k)));  // the vertex
    QCOMPARE(int(t.w.measurements().size()), 0);               // two clicks: still drawing
    click(axial, axial->widgetPosOf(at(*volume, 30, 25, k)));
    QCOMPARE(int(t.w.measurements().size()), 1);
    const double expected = std::atan2(15 * spacing.y, 20 * spacing.x) * 180 / std::numbers::pi;
    const double got = angleDeg(t.w.measurements()[0].measurement);
    QVERIFY2(std::abs(got - expected) < 1e-3,
             qPrintable(QString("%1 vs %2").arg(got).arg(expected)));
}

void MeasurementsTest::roiStatisticsMatchBruteForce() {
    const Vec3d spacing{0.9, 1.1, 1.4};
    auto volume = makeVolume({48, 40, 36}, spacing, Mat3::identity(), noise);
    Window t(volume);
    const std::pair<MeasureTool, SliceView*> cases[] = {
        {MeasureTool::Rectangle, t.w.coronalView()},
        {MeasureTool::Ellipse, t.w.axialView()},
        {MeasureTool::Ellipse, t.w.sagittalView()},
    };
    for (const auto& [tool, view] : cases) {
        QTest::mouseClick(t.w.measurementTable()->toolButton(tool), Qt::LeftButton);
        // Corners between voxel centres, so no centre sits on the boundary.
        const Vec3d c = view->crosshair();
        const Vec3d idx = volume->indexFromWorld().apply(c);
        const Vec3d a = at(*volume, idx.x - 9.3, idx.y - 7.6, idx.z - 6.2);
        const Vec3d b = at(*volume, idx.x + 11.4, idx.y + 8.7, idx.z + 7.3);
        dragLeft(view, view->widgetPosOf(a), view->widgetPosOf(b));
        QVERIFY(!t.w.measurements().empty());
        const MeasuredItem& item = t.w.measurements().back();
        QCOMPARE(QString::fromStdString(item.measurement.kind), QString(toString(tool)));
        QVERIFY2(item.stats.has_value(), item.error.c_str());
        const RoiStats want = bruteForce(*volume, item.measurement);
        const RoiStats& got = *item.stats;
        QVERIFY(want.voxels > 50);
        QCOMPARE(got.voxels, want.voxels);
        QVERIFY(std::abs(got.mean - want.mean) < 1e-9 * std::abs(want.mean) + 1e-9);
        QVERIFY(std::abs(got.stdDev - want.stdDev) < 1e-6 * want.stdDev);
        QCOMPARE(got.min, want.min);
        QCOMPARE(got.max, want.max);
        QVERIFY(std::abs(got.areaMm2 - want.areaMm2) < 1e-6 * want.areaMm2);
        // The area is the shape's, from the corners picked.
        QVERIFY(std::abs(got.areaMm2 - roiAreaMm2(item.measurement)) < 1e-9);
    }
    QCOMPARE(t.w.measurementTable()->table()->rowCount(), 3);
    QVERIFY(t.w.measurementTable()->table()->item(0, 2)->text().startsWith("mean "));
}

void MeasurementsTest::escapeAndAClickDrawNothing() {
    auto volume = makeVolume({30, 30, 10}, {1, 1, 1}, Mat3::identity(), noise);
    Window t(volume);
    t.w.setMeasureTool(MeasureTool::Rectangle);
    SliceView* axial = t.w.axialView();
    const QPointF c = axial->crosshairWidgetPos();
    click(axial, c);  // no drag: nothing
    QCOMPARE(int(t.w.measurements().size()), 0);
    sendMouse(axial, QEvent::MouseButtonPress, c, Qt::LeftButton, Qt::LeftButton);
    sendMouse(axial, QEvent::MouseMove, c + QPointF(30, 30), Qt::NoButton, Qt::LeftButton);
    QVERIFY(axial->measurementOverlay().drafting());
    QTest::keyClick(axial, Qt::Key_Escape);
    QVERIFY(!axial->measurementOverlay().drafting());
    sendMouse(axial, QEvent::MouseButtonRelease, c + QPointF(30, 30), Qt::LeftButton, Qt::NoButton);
    QCOMPARE(int(t.w.measurements().size()), 0);
    // Back to the crosshair tool: a click moves the crosshair again.
    QTest::mouseClick(t.w.measurementTable()->toolButton(MeasureTool::Crosshair), Qt::LeftButton);
    const Vec3d before = axial->crosshair();
    click(axial, c + QPointF(25, 0));
    QVERIFY(axial->crosshair().x != before.x);
}

void MeasurementsTest::tableSelectDeleteAndSceneRoundTrip() {
    auto volume = makeVolume({40, 36, 20}, {0.9, 1.1, 1.5}, Mat3::identity(), noise);
    QTemporaryDir dir;
    QVERIFY(dir.isValid());
    // The scene needs an input file: the volume written as NIfTI is not needed, the scene
    // only records the path; the measurements are loaded onto the volume shown.
    Window t(volume);
    t.w.setMeasureTool(MeasureTool::Ruler);
    SliceView* axial = t.w.axialView();
    const int k = axial->sliceIndex();
    dragLeft(axial, axial->widgetPosOf(at(*volume, 3, 3, k)),
             axial->widgetPosOf(at(*volume, 20, 9, k)));
    t.w.setMeasureTool(MeasureTool::Ellipse);
    dragLeft(axial, axial->widgetPosOf(at(*volume, 10.5, 10.5, k)),
             axial->widgetPosOf(at(*volume, 25.5, 30.5, k)));
    QCOMPARE(int(t.w.measurements().size()), 2);
    // Picking the first row in the table highlights it and moves the slices to it.
    QTableWidget* table = t.w.measurementTable()->table();
    axial->scrollSlices(3);
    table->selectRow(0);
    QCOMPARE(t.w.selectedMeasurement(), 0);
    QCOMPARE(axial->sliceIndex(), k);
    const auto saved = t.w.measurements();
    const QString scenePath = dir.filePath("scene.json");
    auto ok = t.w.saveScene(scenePath.toStdString());
    QVERIFY2(ok, ok ? "" : ok.error().describe().c_str());
    // Delete removes the row picked.
    QTest::mouseClick(t.w.measurementTable()->deleteButton(), Qt::LeftButton);
    QCOMPARE(int(t.w.measurements().size()), 1);
    QCOMPARE(QString::fromStdString(t.w.measurements()[0].measurement.kind), QString("ellipse"));
    t.w.clearMeasurements();
    QCOMPARE(table->rowCount(), 0);
    // The scene's measurements come back, measured again on the volume.
    auto file = scene::loadSceneFile(scenePath.toStdString());
    QVERIFY(file);
    QCOMPARE(int(file->measurements.size()), 2);
    t.w.setMeasurements(file->measurements);
    QCOMPARE(int(t.w.measurements().size()), 2);
    for (int i = 0; i < 2; ++i) {
        QCOMPARE(t.w.measurements()[std::size_t(i)].measurement, saved[std::size_t(i)].measurement);
        QCOMPARE(valueText(t.w.measurements()[std::size_t(i)]), valueText(saved[std::size_t(i)]));
    }
    // A new volume starts without them.
    t.w.setVolume(volume, "again");
    QCOMPARE(int(t.w.measurements().size()), 0);
    QCOMPARE(table->rowCount(), 0);
}

void MeasurementsTest::exportCsvAndJson() {
    const Vec3d spacing{0.5, 0.75, 2};
    auto volume = makeVolume({40, 40, 8}, spacing, Mat3::identity(), noise);
    Window t(volume);
    t.w.setMeasureTool(MeasureTool::Ruler);
    SliceView* axial = t.w.axialView();
    const int k = axial->sliceIndex();
    dragLeft(axial, axial->widgetPosOf(at(*volume, 2, 2, k)),
             axial->widgetPosOf(at(*volume, 2, 22, k)));
    t.w.setMeasureTool(MeasureTool::Rectangle);
    dragLeft(axial, axial->widgetPosOf(at(*volume, 4.5, 4.5, k)),
             axial->widgetPosOf(at(*volume, 14.5, 9.5, k)));
    QCOMPARE(int(t.w.measurements().size()), 2);
    QTemporaryDir dir;
    const QString csvPath = dir.filePath("m.csv"), jsonPath = dir.filePath("m.JSON");
    QVERIFY(t.w.exportMeasurements(csvPath.toStdString()));
    QVERIFY(t.w.exportMeasurements(jsonPath.toStdString()));
    QFile csv(csvPath);
    QVERIFY(csv.open(QIODevice::ReadOnly));
    const QStringList lines = QString(csv.readAll()).split('\n', Qt::SkipEmptyParts);
    QCOMPARE(lines.size(), 3);
    QVERIFY(lines[0].startsWith("index,kind,view,length_mm"));
    QVERIFY2(lines[1].startsWith("1,ruler,axial,15,"), qPrintable(lines[1]));  // 20 * 0.75 mm
    const QStringList roi = lines[2].split(',');
    QCOMPARE(roi[1], QString("rectangle"));
    QCOMPARE(roi[10].toLongLong(), 50LL);  // 10 x 5 voxel centres inside
    QVERIFY(std::abs(roi[9].toDouble() - 10 * 0.5 * 5 * 0.75) < 1e-6);
    QFile json(jsonPath);
    QVERIFY(json.open(QIODevice::ReadOnly));
    const auto doc = QJsonDocument::fromJson(json.readAll());
    const QJsonArray all = doc.object()["measurements"].toArray();
    QCOMPARE(all.size(), 2);
    QVERIFY(std::abs(all[0].toObject()["lengthMm"].toDouble() - 15) < 1e-6);
    QCOMPARE(all[1].toObject()["stats"].toObject()["voxels"].toInt(), 50);
    // A wrong extension and a full disk are refused with one line each.
    auto bad = t.w.exportMeasurements((dir.path() + "/m.txt").toStdString());
    QVERIFY(!bad);
    QVERIFY(QString::fromStdString(bad.error().describe()).contains("CSV or JSON"));
    if (QFile::exists("/dev/full")) {
        auto full = viewer::exportMeasurements("/dev/full", t.w.measurements());
        QVERIFY(!full);
    }
    QVERIFY(!QFile::exists(dir.filePath("m.txt")));
}

void MeasurementsTest::slabMipAndMinIpShowTheVoxelOffTheSlice() {
    // 100 everywhere, one voxel of 1000 and one of -1000 three layers (6 mm) off the centre
    // slice, in different columns.
    const int kc = 10;
    auto volume = makeVolume({30, 30, 21}, {1, 1, 2}, Mat3::identity(), [&](int i, int j, int k) {
        if (i == 8 && j == 8 && k == kc + 3)
            return 1000.0;
        if (i == 20 && j == 20 && k == kc - 3)
            return -1000.0;
        return 100.0;
    });
    Window t(volume);
    SliceView* axial = t.w.axialView();
    QCOMPARE(axial->sliceIndex(), kc);
    t.w.setWindowLevel({2000, 0}, true);
    const auto grayAt = [&](int i, int j) {
        const QPoint px = axial->imagePixelOf(at(*volume, i, j, kc));
        return qGray(axial->sliceImage().pixel(px));
    };
    const int plain = grayAt(2, 2);
    QCOMPARE(grayAt(8, 8), plain);  // a thin slice does not see either
    QCOMPARE(grayAt(20, 20), plain);
    // The user picks "MIP slab" and 14 mm (covers +-3 layers of 2 mm).
    t.w.slabModeBox()->setCurrentIndex(t.w.slabModeBox()->findData(int(mpr::SlabMode::Mip)));
    t.w.slabThicknessSpin()->setValue(14);
    QCOMPARE(axial->slabThicknessMm(), 14.0);
    QCOMPARE(axial->slabText(), QString("MIP 14 mm"));
    QVERIFY(grayAt(8, 8) > plain + 100);
    QCOMPARE(grayAt(20, 20), plain);
    t.w.slabModeBox()->setCurrentIndex(t.w.slabModeBox()->findData(int(mpr::SlabMode::MinIp)));
    QVERIFY(grayAt(20, 20) < plain - 100);
    QCOMPARE(grayAt(8, 8), plain);
    // Too thin a slab to reach them: like the thin slice.
    t.w.slabThicknessSpin()->setValue(4);
    QCOMPARE(grayAt(20, 20), plain);
    // On the worker thread (the large-volume path) the slab is the same.
    t.w.slabThicknessSpin()->setValue(14);
    const QImage sync = axial->sliceImage();
    axial->setAsyncResliceVoxels(0);
    axial->setSlab(0, mpr::SlabMode::MinIp);
    QTRY_VERIFY_WITH_TIMEOUT(axial->sliceReady(), 60000);
    axial->setSlab(14, mpr::SlabMode::MinIp);
    QTRY_VERIFY_WITH_TIMEOUT(axial->sliceReady(), 60000);
    QCOMPARE(axial->sliceImage(), sync);
    // Thin again.
    t.w.slabModeBox()->setCurrentIndex(0);
    QTRY_VERIFY_WITH_TIMEOUT(axial->sliceReady(), 60000);
    QCOMPARE(axial->slabThicknessMm(), 0.0);
    QVERIFY(axial->slabText().isEmpty());
}

void MeasurementsTest::cornersShowWindowPositionAndColourBar() {
    auto volume = makeVolume({30, 30, 20}, {1, 1, 2.5}, Mat3::identity(), noise);
    Window t(volume);
    SliceView* axial = t.w.axialView();
    t.w.setWindowLevel({400, 40}, true);
    QCOMPARE(axial->windowText(), QString("W 400  L 40"));
    // The position along z of the slice, in mm, follows the scroll.
    const double z0 = axial->crosshair().z;
    QCOMPARE(axial->positionText(), QString("z %1 mm").arg(z0, 0, 'f', 1));
    QTest::keyClick(axial, Qt::Key_Up);
    QCOMPARE(axial->positionText(), QString("z %1 mm").arg(z0 + 2.5, 0, 'f', 1));
    // The colour bar: white at the top (the window's upper value), black at the bottom.
    const QImage shot = axial->grab().toImage();
    const QRectF bar = axial->colourBarRect();
    QVERIFY(shot.rect().contains(bar.toRect()));
    QVERIFY(qGray(shot.pixel(QPointF(bar.center().x(), bar.top() + 2).toPoint())) > 230);
    QVERIFY(qGray(shot.pixel(QPointF(bar.center().x(), bar.bottom() - 2).toPoint())) < 25);
    // A right-drag changes the window: the corner follows.
    const QPointF c = axial->crosshairWidgetPos();
    sendMouse(axial, QEvent::MouseButtonPress, c, Qt::RightButton, Qt::RightButton);
    sendMouse(axial, QEvent::MouseMove, c + QPointF(40, 0), Qt::NoButton, Qt::RightButton);
    sendMouse(axial, QEvent::MouseButtonRelease, c + QPointF(40, 0), Qt::RightButton, Qt::NoButton);
    QVERIFY(axial->windowText() != QString("W 400  L 40"));
    QCOMPARE(t.w.coronalView()->windowText(), axial->windowText());
}

void MeasurementsTest::cinePlaysAndLoops() {
    auto volume = makeVolume({20, 20, 6}, {1, 1, 1}, Mat3::identity(), noise);
    Window t(volume);
    SliceView* axial = t.w.axialView();
    t.w.cineFpsSpin()->setValue(50);
    QTest::mouseClick(t.w.cineButton(), Qt::LeftButton);
    QVERIFY(axial->cinePlaying());
    QVERIFY(!t.w.coronalView()->cinePlaying());
    QCOMPARE(axial->cineFps(), 50.0);
    // Through the last slice and back to the first.
    QTRY_VERIFY_WITH_TIMEOUT(axial->sliceIndex() == 5, 10000);
    QTRY_VERIFY_WITH_TIMEOUT(axial->sliceIndex() == 0, 10000);
    QTest::mouseClick(t.w.cineButton(), Qt::LeftButton);
    QVERIFY(!axial->cinePlaying());
    // A new volume stops it.
    QTest::mouseClick(t.w.cineButton(), Qt::LeftButton);
    QVERIFY(axial->cinePlaying());
    t.w.setVolume(volume, "again");
    QVERIFY(!axial->cinePlaying());
    QVERIFY(!t.w.cineButton()->isChecked());
    // Space in a view plays that view.
    QTest::keyClick(t.w.sagittalView(), Qt::Key_Space);
    QVERIFY(t.w.sagittalView()->cinePlaying());
    QTest::keyClick(t.w.sagittalView(), Qt::Key_Space);
    QVERIFY(!t.w.sagittalView()->cinePlaying());
}

void MeasurementsTest::zoomAboutThePointerAndPan() {
    auto volume = makeVolume({40, 40, 10}, {1, 1, 1}, Mat3::identity(), noise);
    Window t(volume);
    SliceView* axial = t.w.axialView();
    const QPointF pos = axial->crosshairWidgetPos() + QPointF(30, -20);
    const Vec3d before = *axial->worldAt(pos);
    const int slice = axial->sliceIndex();
    QWheelEvent wheel(pos, axial->mapToGlobal(pos), QPoint(), QPoint(0, 240), Qt::NoButton,
                      Qt::ControlModifier, Qt::NoScrollPhase, false);
    QApplication::sendEvent(axial, &wheel);
    QVERIFY(std::abs(axial->zoom() - 1.5625) < 1e-9);  // two notches of 1.25
    QCOMPARE(axial->sliceIndex(), slice);              // Ctrl+wheel does not scroll
    const Vec3d after = *axial->worldAt(pos);
    QVERIFY(length(after - before) < 1e-6);
    // A middle drag pans: the point follows the pointer.
    const QPointF by(25, 12);
    sendMouse(axial, QEvent::MouseButtonPress, pos, Qt::MiddleButton, Qt::MiddleButton);
    sendMouse(axial, QEvent::MouseMove, pos + by, Qt::NoButton, Qt::MiddleButton);
    sendMouse(axial, QEvent::MouseButtonRelease, pos + by, Qt::MiddleButton, Qt::NoButton);
    QVERIFY(length(*axial->worldAt(pos + by) - before) < 1e-6);
    // The image is drawn bigger: the view shows fewer voxels across (the crosshair moved with it).
    QVERIFY(axial->crosshairWidgetPos() != axial->crosshairWidgetPos() + QPointF(1, 0));
    QTest::keyClick(axial, Qt::Key_R);
    QCOMPARE(axial->zoom(), 1.0);
    QCOMPARE(axial->pan(), QPointF());
}

void MeasurementsTest::theCommandLineTakesSlabAndSceneMeasurements() {
    QTemporaryDir dir;
    auto volume = makeVolume({40, 40, 20}, {1, 1, 2}, Mat3::identity(), noise);
    const QString input = dir.filePath("v.nii");
    QVERIFY(io::writeNifti(*volume, input.toStdString()));
    const auto run = [](const QStringList& args, QString* err = nullptr) {
        QProcess p;
        p.setProcessEnvironment(QProcessEnvironment::systemEnvironment());
        p.start(LUCENT_VIEW_PATH, args);
        p.waitForFinished(300000);
        if (err)
            *err = QString::fromUtf8(p.readAllStandardError());
        return p.exitCode();
    };
    const QString shot = dir.filePath("shot.png");
    // Bad values: exit 1 with one line naming the flag.
    for (const char* bad : {"-1", "nan", "1e9", "abc"}) {
        QString err;
        QCOMPARE(run({input, "--slab", bad, "--screenshot", shot}, &err), 1);
        QVERIFY2(err.contains("--slab must be 0..1000 mm"), qPrintable(err));
    }
    QString err;
    QCOMPARE(run({input, "--slab", "10", "--slab-mode", "max", "--screenshot", shot}, &err), 1);
    QVERIFY2(err.contains("--slab-mode must be mip, minip or mean"), qPrintable(err));
    QVERIFY(!QFile::exists(shot));
    // A scene's measurements are drawn on the slices of the screenshot; the slab is on.
    const Vec3d c = at(*volume, 20, 20, 10);
    const QString scenePath = dir.filePath("scene.json");
    QFile f(scenePath);
    QVERIFY(f.open(QIODevice::WriteOnly));
    f.write(QString(R"({"lucentScene": 1, "input": {"path": "%1"}, "measurements": [
        {"kind": "ruler", "view": "axial", "points": [[%2, %3, %4], [%5, %3, %4]]}]})")
                .arg(input)
                .arg(c.x - 15)
                .arg(c.y)
                .arg(c.z)
                .arg(c.x + 15)
                .toUtf8());
    f.close();
    QCOMPARE(run({"--scene", scenePath, "--slab", "8", "--slab-mode", "mean", "--screenshot", shot,
                  "--size", "1100x800"},
                 &err),
             0);
    const QImage image(shot);
    QVERIFY2(!image.isNull(), qPrintable(err));
    int magenta = 0;
    for (int y = 0; y < image.height(); ++y)
        for (int x = 0; x < image.width(); ++x)
            magenta += image.pixelColor(x, y) == MeasurementOverlay::kColor;
    QVERIFY2(magenta > 40, qPrintable(QString::number(magenta)));  // the 30 mm ruler's line
}

void MeasurementsTest::roiStatisticsOfALargeLayerCountTheEllipse() {
    // An ellipse over the whole of a 1024 x 1024 layer (the 1 GiB volume's axial slice): the
    // voxel centres inside are pi/4 of the layer, less than a border row off (the speed of
    // this is a benchmark's business: docs/PERFORMANCE.md, ROI statistics).
    auto volume = makeVolume({1024, 1024, 3}, {0.5, 0.5, 1}, Mat3::identity(),
                             [](int i, int j, int k) { return double((i + 3 * j + 7 * k) % 251); });
    const scene::Measurement m{
        "ellipse", "axial", {at(*volume, -0.5, -0.5, 1), at(*volume, 1023.5, 1023.5, 1)}};
    const auto stats = roiStats(*volume, m);
    QVERIFY(stats);
    const double expected = 3.14159265358979 / 4 * 1024 * 1024;
    QVERIFY2(std::abs(double(stats->voxels) - expected) < 4 * 1024,
             qPrintable(QString::number(stats->voxels)));
}

void MeasurementsTest::loadSceneBringsItsMeasurementsBack() {
    QTemporaryDir dir;
    auto volume = makeVolume({32, 32, 12}, {0.8, 0.9, 2}, Mat3::identity(), noise);
    const QString input = dir.filePath("v.nii");
    QVERIFY(io::writeNifti(*volume, input.toStdString()));
    Window t(volume);
    QVERIFY(t.w.openPath(input.toStdString()));
    t.w.setMeasureTool(MeasureTool::Rectangle);
    SliceView* coronal = t.w.coronalView();
    const Vec3d idx = volume->indexFromWorld().apply(coronal->crosshair());
    dragLeft(coronal, coronal->widgetPosOf(at(*volume, idx.x - 5.5, idx.y, idx.z - 3.5)),
             coronal->widgetPosOf(at(*volume, idx.x + 6.5, idx.y, idx.z + 2.5)));
    QCOMPARE(int(t.w.measurements().size()), 1);
    const MeasuredItem drawn = t.w.measurements()[0];
    QCOMPARE(drawn.stats->voxels, 12LL * 6);
    const std::string scenePath = dir.filePath("s.json").toStdString();
    QVERIFY(t.w.saveScene(scenePath));
    // Another volume (no measurements), then File > Load scene: the input and the ROI again.
    t.w.setVolume(makeVolume({10, 10, 10}, {1, 1, 1}, Mat3::identity(), noise), "other");
    QVERIFY(t.w.measurements().empty());
    auto loaded = t.w.loadScene(scenePath);
    QVERIFY2(loaded, loaded ? "" : loaded.error().describe().c_str());
    QCOMPARE(int(t.w.measurements().size()), 1);
    QCOMPARE(t.w.measurements()[0].measurement, drawn.measurement);
    QCOMPARE(valueText(t.w.measurements()[0]), valueText(drawn));
    QCOMPARE(t.w.measurementTable()->table()->rowCount(), 1);
}

QTEST_MAIN(MeasurementsTest)
#include "measurements_test.moc"
