// QTest suite for the crop box, run under QT_QPA_PLATFORM=offscreen and driven as a user does:
// the panel's "Box in views", left drags on the 3D view's face handles and on the slices'
// edges, Reset crop. Oracles: the CT head phantom seen from the front (anterior view: the
// patient's right on the image's left), cropped at its middle plane, has an empty (background)
// left half and keeps its right half; the labels give patient positions computed from the
// geometry by hand; scenes carry the crop; the exported mesh stays inside the box and is
// decimated to the fraction asked.
#include <lucent/io/nifti.h>
#include <lucent/scene/scene_file.h>
#include <lucent/volume/phantom.h>
#include <time.h>

#include <QElapsedTimer>
#include <QFile>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QMouseEvent>
#include <QProcess>
#include <QTemporaryDir>
#include <QtTest>
#include <ctime>
#include <memory>

#include "crop_box.h"
#include "viewer_test_util.h"
#include "viewer_window.h"

using namespace lucent;
using namespace lucent::viewer;
using namespace lucent::viewer::test;

namespace {

void dragLeft(QWidget* w, QPointF from, QPointF to, int steps = 8) {
    sendMouse(w, QEvent::MouseButtonPress, from, Qt::LeftButton, Qt::LeftButton);
    for (int i = 1; i <= steps; ++i)
        sendMouse(w, QEvent::MouseMove, from + (to - from) * (double(i) / steps), Qt::NoButton,
                  Qt::LeftButton);
    sendMouse(w, QEvent::MouseButtonRelease, to, Qt::LeftButton, Qt::NoButton);
}

// Pixels brighter than the background (black) in a column range of the frame.
int litPixels(const QImage& image, int x0, int x1) {
    int n = 0;
    for (int y = 0; y < image.height(); ++y)
        for (int x = x0; x < x1; ++x) {
            const QRgb c = image.pixel(x, y);
            if (qRed(c) + qGreen(c) + qBlue(c) > 0)
                ++n;
        }
    return n;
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
        w.appearancePanel()->cropBoxShown()->setChecked(true);
    }
};

}  // namespace

class CropTest : public QObject {
    Q_OBJECT

private slots:
    // Patient-direction labels from the geometry (faces at index -0.5 and n - 0.5).
    void labelsArePatientPositions() {
        VolumeGeometry g;
        g.dims = {10, 8, 6};
        g.spacingMm = {2, 3, 4};
        g.originMm = {-100, 50, 7};
        g.direction.setCol(0, {-1, 0, 0});  // i runs towards the patient's right
        const Volume v = Volume::create(g, VoxelType::Int16).value();
        render::CropBox b = fullCropBox(v);
        b.lower = {2, 1, 0};
        b.upper = {5, 7, 5};
        // x: index 1.5 -> -103, 5.5 -> -111 (both right of the origin plane x = 0).
        QCOMPARE(cropAxisText(v, b, 0), QString("R 111.0 mm \u2026 R 103.0 mm"));
        QCOMPARE(cropAxisText(v, b, 1), QString("P 51.5 mm \u2026 P 72.5 mm"));
        QCOMPARE(cropAxisText(v, b, 2), QString("S 5.0 mm \u2026 S 29.0 mm"));
        QCOMPARE(patientPosition(-12, 0), QString("R 12.0 mm"));
        QCOMPARE(patientPosition(80.5, 0), QString("L 80.5 mm"));
        QCOMPARE(patientPosition(-3, 1), QString("A 3.0 mm"));
        QCOMPARE(patientPosition(-0.01, 2), QString("S 0.0 mm"));  // no "I 0.0"
        QVERIFY(!normalizedCrop(v, fullCropBox(v)).has_value());
    }

    // Dragging the right face's handle (image left) to the middle removes the patient's right
    // half: the left half of the 3D image becomes background, the right half stays; the panel's
    // sliders and label follow; Reset crop brings the byte-identical full frame back.
    void dragHandleIn3dCropsTheRender() {
        Window t;
        RenderView* view = t.w.renderView();
        QTRY_VERIFY_WITH_TIMEOUT(frameReady(view), kTimeoutMs);
        const QImage full = view->image();
        const int w = full.width();
        QVERIFY(litPixels(full, 0, w * 2 / 5) > 100);
        CropOverlay* overlay = t.w.cropOverlay();
        const auto handle = overlay->handlePos(0, false);
        QVERIFY(handle.has_value());
        QVERIFY(handle->x() < w / 2.0);  // the patient's right is on the image's left
        saveIfAsked(view, "crop_3d_before");
        dragLeft(view, *handle, QPointF(view->width() / 2.0, handle->y()));
        const auto crop = t.w.appearancePanel()->crop();
        QVERIFY(crop.has_value());
        QVERIFY2(crop->lower[0] >= 23 && crop->lower[0] <= 25,
                 qPrintable(QString::number(crop->lower[0])));
        QCOMPARE(crop->upper[0], std::int64_t(47));
        QCOMPARE(t.w.appearancePanel()->cropSlider(0, false)->value(), int(crop->lower[0]));
        // The phantom's voxel 0 is at x = -94 mm, 4 mm apart: the cut face (index lower - 0.5)
        // and the left face (index 47.5, x = 96 mm, the patient's left).
        const double cutMm = -94 + 4 * (double(crop->lower[0]) - 0.5);
        QCOMPARE(t.w.volume()->originMm().x, -94.0);
        QCOMPARE(t.w.appearancePanel()->cropLabel(0)->text(), QString("%1 %2 mm \u2026 L 96.0 mm")
                                                                  .arg(cutMm < 0 ? "R" : "L")
                                                                  .arg(std::abs(cutMm), 0, 'f', 1));
        QTRY_VERIFY_WITH_TIMEOUT(frameReady(view), kTimeoutMs);
        QVERIFY(view->currentOptions().crop.has_value());
        const QImage cropped = view->image();
        saveIfAsked(view, "crop_3d_after");
        QCOMPARE(litPixels(cropped, 0, w * 2 / 5), 0);
        QVERIFY(litPixels(cropped, w * 3 / 5, w) > 100);
        // The orbit is untouched by a handle drag.
        QCOMPARE(view->azimuthDeg(), 0.0);
        QTest::mouseClick(t.w.appearancePanel()->cropResetButton(), Qt::LeftButton);
        QVERIFY(!t.w.appearancePanel()->crop().has_value());
        QTRY_VERIFY_WITH_TIMEOUT(frameReady(view), kTimeoutMs);
        QVERIFY(view->image() == full);
    }

    // A drag away from the handles still orbits; with the box hidden the handles take nothing.
    void dragOffTheHandlesOrbits() {
        Window t;
        RenderView* view = t.w.renderView();
        QTRY_VERIFY_WITH_TIMEOUT(frameReady(view), kTimeoutMs);
        const QPointF centre(view->width() / 2.0, view->height() / 2.0);
        dragLeft(view, centre, centre + QPointF(40, 0));
        QVERIFY(view->azimuthDeg() != 0);
        QVERIFY(!t.w.appearancePanel()->crop().has_value());
        t.w.appearancePanel()->cropBoxShown()->setChecked(false);
        QVERIFY(!t.w.cropOverlay()->handlePos(0, false).has_value());
    }

    // On the axial slice: the posterior edge dragged up to the middle sets the y crop's upper
    // end; the coronal slice shows the box dashed once it is outside it.
    void dragEdgeOnSlice() {
        Window t;
        SliceView* axial = t.w.axialView();
        QTRY_VERIFY(!axial->sliceImage().isNull());
        CropOverlay* overlay = t.w.cropOverlay();
        // Axial: y runs down the image (posterior at the bottom); its upper face is an edge.
        const auto edge = overlay->edgePos(axial, 1, true);
        QVERIFY(edge.has_value());
        QVERIFY(!overlay->edgePos(axial, 2, true).has_value());  // the slice normal: no edge
        const Volume& v = *t.w.volume();
        const QPointF middle = axial->widgetPosOf(v.worldFromIndex().apply({23.5, 27.5, 23.5}));
        QVERIFY(edge->y() > middle.y());
        saveIfAsked(axial, "crop_axial_before");
        // Hovering the edge shows the way it drags; off it the cursor is the view's again.
        const Qt::CursorShape shape = axial->cursor().shape();
        sendMouse(axial, QEvent::MouseMove, *edge, Qt::NoButton, Qt::NoButton);
        QCOMPARE(axial->cursor().shape(), Qt::SizeVerCursor);
        sendMouse(axial, QEvent::MouseMove, middle, Qt::NoButton, Qt::NoButton);
        QCOMPARE(axial->cursor().shape(), shape);
        dragLeft(axial, *edge, QPointF(edge->x(), middle.y()));
        const auto crop = t.w.appearancePanel()->crop();
        QVERIFY(crop.has_value());
        QVERIFY2(crop->upper[1] >= 26 && crop->upper[1] <= 28,
                 qPrintable(QString::number(crop->upper[1])));
        QCOMPARE(crop->lower[1], std::int64_t(0));
        // The crosshair stayed where it was (the edge drag was the box's).
        QCOMPARE(axial->crosshair(), t.w.coronalView()->crosshair());
        saveIfAsked(axial, "crop_axial_after");
        saveIfAsked(&t.w, "crop_window");
        QVERIFY(t.w.renderView()->baseOptions().crop.has_value());
        QCOMPARE(t.w.renderView()->baseOptions().crop->upper[1], crop->upper[1]);
    }

    // Save scene writes the crop; Load scene brings it back into the panel, the box and the 3D
    // view; the new volume starts uncropped.
    void sceneKeepsTheCrop() {
        QTemporaryDir dir;
        Window t;
        render::CropBox box = fullCropBox(*t.w.volume());
        box.lower = {4, 5, 6};
        box.upper = {40, 50, 30};
        t.w.appearancePanel()->setCrop(box, true);
        const std::string path = dir.filePath("crop.json").toStdString();
        QVERIFY(t.w.saveScene(path).has_value());
        const auto saved = scene::loadSceneFile(path);
        QVERIFY(saved.has_value());
        QVERIFY(saved->render.crop.has_value());
        QCOMPARE(saved->render.crop->lower, box.lower);
        QCOMPARE(saved->render.crop->upper, box.upper);
        t.w.appearancePanel()->setCrop(std::nullopt, true);
        QVERIFY(t.w.loadScene(path).has_value());
        QVERIFY(t.w.appearancePanel()->crop().has_value());
        QCOMPARE(t.w.appearancePanel()->crop()->upper, box.upper);
        QCOMPARE(t.w.renderView()->baseOptions().crop->lower, box.lower);
        t.w.setVolume(smallHeadPhantom(), "again");
        QVERIFY(!t.w.appearancePanel()->crop().has_value());
    }

    // The crop dragged in the viewer, saved in a scene, renders the same in `lucent render
    // --scene`: the left half of the CLI's image is background too.
    void sceneCropRendersInTheCli() {
#ifdef LUCENT_CLI_PATH
        QTemporaryDir dir;
        const std::string input = dir.filePath("phantom.nii").toStdString();
        QVERIFY(io::writeNifti(*smallHeadPhantom(), input).has_value());
        Window t;
        QVERIFY(t.w.openPath(input));
        t.w.appearancePanel()->cropBoxShown()->setChecked(true);
        RenderView* view = t.w.renderView();
        QTRY_VERIFY_WITH_TIMEOUT(frameReady(view), kTimeoutMs);
        const auto handle = t.w.cropOverlay()->handlePos(0, false);
        QVERIFY(handle.has_value());
        dragLeft(view, *handle, QPointF(view->width() / 2.0, handle->y()));
        QVERIFY(t.w.appearancePanel()->crop().has_value());
        const QString scenePath = dir.filePath("scene.json");
        const QString png = dir.filePath("cli.png");
        QVERIFY(t.w.saveScene(scenePath.toStdString()).has_value());
        QProcess cli;
        cli.start(LUCENT_CLI_PATH,
                  {"render", "--scene", scenePath, "-o", png, "--size", "200x200"});
        QVERIFY(cli.waitForStarted(30000));
        QVERIFY(cli.waitForFinished(kTimeoutMs));
        QVERIFY2(cli.exitCode() == 0, cli.readAllStandardError().constData());
        const QImage image(png);
        QCOMPARE(image.size(), QSize(200, 200));
        QCOMPARE(litPixels(image.convertToFormat(QImage::Format_RGB32), 0, 80), 0);
        QVERIFY(litPixels(image.convertToFormat(QImage::Format_RGB32), 120, 200) > 100);
#else
        QSKIP("the lucent CLI is not built");
#endif
    }

    // Export mesh: inside the crop box only (every vertex within the box grown by one voxel),
    // fewer triangles than the whole, and decimated to about the fraction asked.
    void meshExportHonoursCropAndDecimation() {
        QTemporaryDir dir;
        Window t;
        const Volume& v = *t.w.volume();
        const auto countAndBounds = [](const QString& path, Box3& bounds) {
            QFile f(path);
            if (!f.open(QIODevice::ReadOnly | QIODevice::Text))
                return -1;
            int faces = 0;
            bounds = {{1e300, 1e300, 1e300}, {-1e300, -1e300, -1e300}};
            while (!f.atEnd()) {
                const QByteArray line = f.readLine();
                if (line.startsWith("v ")) {
                    const auto parts = line.simplified().split(' ');
                    for (int a = 0; a < 3; ++a) {
                        const double x = parts[a + 1].toDouble();
                        bounds.lower[a] = std::min(bounds.lower[a], x);
                        bounds.upper[a] = std::max(bounds.upper[a], x);
                    }
                } else if (line.startsWith("f ")) {
                    ++faces;
                }
            }
            return faces;
        };
        ViewerWindow::MeshExport whole;
        whole.iso = 300;  // bone
        const QString wholePath = dir.filePath("whole.obj");
        const auto n = t.w.exportMesh(wholePath.toStdString(), whole);
        QVERIFY2(n.has_value(), n ? "" : n.error().describe().c_str());
        render::CropBox box = fullCropBox(v);
        box.lower.x = 24;  // the patient's left half
        t.w.appearancePanel()->setCrop(box, true);
        ViewerWindow::MeshExport cropped = t.w.meshExportDefaults();
        QVERIFY(cropped.crop.has_value());
        cropped.iso = 300;
        const QString croppedPath = dir.filePath("cropped.obj");
        const auto m = t.w.exportMesh(croppedPath.toStdString(), cropped);
        QVERIFY(m.has_value());
        QVERIFY(*m < *n);
        Box3 bounds;
        QCOMPARE(countAndBounds(croppedPath, bounds), int(*m));
        // x of index 23 (the closing layer) and beyond: world x >= origin + 23 * 4.
        const double xCut = v.worldFromIndex().apply({23.0, 0, 0}).x;
        QVERIFY2(bounds.lower.x >= xCut - 1e-6, qPrintable(QString::number(bounds.lower.x)));
        cropped.keepFraction = 0.25;
        const QString smallPath = dir.filePath("small.obj");
        const auto k = t.w.exportMesh(smallPath.toStdString(), cropped);
        QVERIFY(k.has_value());
        QVERIFY2(*k < *m / 3 && *k > *m / 6, qPrintable(QString("%1 of %2").arg(*k).arg(*m)));
        cropped.keepFraction = 0;
        QVERIFY(!t.w.exportMesh(smallPath.toStdString(), cropped).has_value());
        cropped.keepFraction = std::nan("");
        QVERIFY(!t.w.exportMesh(smallPath.toStdString(), cropped).has_value());
    }

    // LUCENT_CROP_BENCH=<volume>: mesh export of the whole volume, its half i >= dims.x / 2 and
    // that half decimated to 25 %, with the triangle counts and the CPU seconds of each
    // (docs/PERFORMANCE.md). Skipped otherwise.
    void benchMeshExport() {
        const char* input = std::getenv("LUCENT_CROP_BENCH");
        if (!input || !*input)
            QSKIP("LUCENT_CROP_BENCH is not set");
        QTemporaryDir dir;
        Window t;
        QVERIFY(t.w.openPath(input));
        const Volume& v = *t.w.volume();
        const auto run = [&](const char* name, const ViewerWindow::MeshExport& m) {
            const std::clock_t c0 = std::clock();
            QElapsedTimer wall;
            wall.start();
            const auto n = t.w.exportMesh(dir.filePath("m.stl").toStdString(), m);
            const double cpu = double(std::clock() - c0) / CLOCKS_PER_SEC;
            QVERIFY(n.has_value());
            qInfo("%s: %zu triangles, %.2f s CPU, %.2f s wall", name, *n, cpu,
                  double(wall.elapsed()) / 1000);
        };
        // The box's cost in paint events: 200 repaints of the 3D and axial views, hidden / shown.
        RenderView* view = t.w.renderView();
        QTRY_VERIFY_WITH_TIMEOUT(frameReady(view), kTimeoutMs);
        for (const bool shown : {false, true}) {
            t.w.appearancePanel()->cropBoxShown()->setChecked(shown);
            for (QWidget* w :
                 {static_cast<QWidget*>(view), static_cast<QWidget*>(t.w.axialView())}) {
                // The UI thread's CPU time (the machine is shared: wall time is not).
                timespec a{}, b{};
                clock_gettime(CLOCK_THREAD_CPUTIME_ID, &a);
                for (int i = 0; i < 200; ++i) w->repaint();
                clock_gettime(CLOCK_THREAD_CPUTIME_ID, &b);
                const double ns = double(b.tv_sec - a.tv_sec) * 1e9 + double(b.tv_nsec - a.tv_nsec);
                qInfo("%s box %s: %.3f ms CPU per paint", w == view ? "3D" : "axial",
                      shown ? "shown" : "hidden", ns / 200e6);
            }
        }
        ViewerWindow::MeshExport m;
        m.iso = 300;
        run("whole", m);
        render::CropBox half = fullCropBox(v);
        half.lower.x = v.dims().x / 2;
        m.crop = half;
        run("half (i >= dims.x / 2), cut closed", m);
        m.keepFraction = 0.25;
        run("that half decimated to 25 %", m);
    }
};

QTEST_MAIN(CropTest)
#include "crop_test.moc"
