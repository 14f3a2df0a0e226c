// QTest suite for several segmentations at once, run under QT_QPA_PLATFORM=offscreen. Two label
// maps in different rotated grids around the phantom's left marker: A a green 10 mm ball
// (label 1 "lesion"), B a blue 10 mm ball 30 mm anterior (label 1 "cyst") and a red 5 mm core
// (label 2) inside A's ball. Oracles: the balls' centres and radii (the fixtures' geometry)
// and the drawing order (B over A, as `lucent slice --segmentation A --segmentation B`).
#include <lucent/io/nifti.h>
#include <lucent/scene/scene_file.h>
#include <lucent/volume/phantom.h>

#include <QImage>
#include <QMouseEvent>
#include <QProcess>
#include <QTemporaryDir>
#include <QtTest>
#include <fstream>
#include <memory>
#include <tuple>

#include "label_fixtures.h"
#include "viewer_window.h"

using namespace lucent;
using namespace lucent::viewer;

namespace {

constexpr int kTimeoutMs = 120000;  // the machine is slow and shared: generous

HeadPhantomOptions phantomOptions() {
    HeadPhantomOptions o;
    o.dims = {96, 112, 96};
    o.spacingMm = {2, 2, 2};
    return o;
}

std::shared_ptr<const Volume> phantom() {
    auto v = makeHeadPhantom(phantomOptions());
    if (!v)
        qFatal("phantom: %s", v.error().describe().c_str());
    return std::make_shared<const Volume>(std::move(v).value());
}

Vec3d centreA() {
    return headPhantomMarkers(phantomOptions()).leftMm;
}
Vec3d centreB() {
    return centreA() + Vec3d{0, -30, 0};  // anterior (LPS), on A's axial slice
}

// Label 1 in a 10 mm ball around A's centre.
Volume labelsA() {
    return test::ballLabels(test::rotatedGrid(centreA(), 20, {1.5, 1.7, 1.3}, 30), centreA(), 10,
                            1);
}

// Label 1 in a 10 mm ball around B's centre, label 2 in a 5 mm ball around A's centre, in one
// grid of other spacing and rotation covering both.
Volume labelsB() {
    const Vec3d middle = (centreA() + centreB()) * 0.5;
    const VolumeGeometry grid = test::rotatedGrid(middle, 32, {1.1, 1.3, 1.9}, -50);
    Volume v = test::ballLabels(grid, centreB(), 10, 1);
    const Volume core = test::ballLabels(grid, centreA(), 5, 2);
    const auto& d = grid.dims;
    for (std::int64_t k = 0; k < d.z; ++k)
        for (std::int64_t j = 0; j < d.y; ++j)
            for (std::int64_t i = 0; i < d.x; ++i) {
                if (core.value(i, j, k) != 0)
                    v.setValue(i, j, k, 2);
            }
    return v;
}

bool greenish(QRgb c) {
    return qGreen(c) > qRed(c) + 100 && qGreen(c) > qBlue(c) + 100;
}
bool bluish(QRgb c) {
    return qBlue(c) > qRed(c) + 100 && qBlue(c) > qGreen(c) + 100;
}
bool reddish(QRgb c) {
    return qRed(c) > qGreen(c) + 100 && qRed(c) > qBlue(c) + 100;
}
bool grey(QRgb c) {
    return qRed(c) == qGreen(c) && qGreen(c) == qBlue(c);
}

// Pixels whose `channel` minus red rose by more than 40 from `before` to `after`.
int moreOf(const QImage& before, const QImage& after, int (*channel)(QRgb)) {
    int n = 0;
    for (int y = 0; y < std::min(before.height(), after.height()); ++y)
        for (int x = 0; x < std::min(before.width(), after.width()); ++x) {
            const QRgb a = before.pixel(x, y), b = after.pixel(x, y);
            if ((channel(b) - qRed(b)) - (channel(a) - qRed(a)) > 40)
                ++n;
        }
    return n;
}
int greenOf(QRgb c) {
    return qGreen(c);
}
int blueOf(QRgb c) {
    return qBlue(c);
}

QString hoverAt(SliceView* view, const Vec3d& pointMm) {
    QString text;
    view->onHover = [&text](const QString& t) { text = t; };
    const QPointF pos = view->widgetPosOf(pointMm);
    QMouseEvent move(QEvent::MouseMove, pos, view->mapToGlobal(pos), Qt::NoButton, Qt::NoButton,
                     Qt::NoModifier);
    QApplication::sendEvent(view, &move);
    return text;
}

QRgb pixelAt(SliceView* view, const Vec3d& pointMm) {
    return view->shownImage().pixel(view->imagePixelOf(pointMm));
}

// The two label maps and their colour tables in `dir`.
struct Files {
    std::string a, b, colorsA, colorsB;
};
Files writeFiles(const QTemporaryDir& dir) {
    Files f{(dir.path() + "/a.nii.gz").toStdString(), (dir.path() + "/b.nii.gz").toStdString(),
            (dir.path() + "/a.json").toStdString(), (dir.path() + "/b.json").toStdString()};
    if (!io::writeNifti(labelsA(), f.a) || !io::writeNifti(labelsB(), f.b))
        qFatal("cannot write the label maps");
    std::ofstream(f.colorsA) << R"({"1": {"name": "lesion", "color": [0, 1, 0]}})";
    std::ofstream(f.colorsB) << R"({"1": {"name": "cyst", "color": [0, 0, 1]},
                                    "2": {"name": "core", "color": [1, 0, 0]}})";
    return f;
}

ViewerWindow::SegmentationRequest request(const std::string& path,
                                          const std::string& colors,
                                          float opacity = 1) {
    ViewerWindow::SegmentationRequest r;
    r.path = path;
    r.colors = colors;
    r.opacity = opacity;
    return r;
}

}  // namespace

class MultiSegmentationTest : public QObject {
    Q_OBJECT

private slots:
    void twoLabelMapsShowOnTheirSlicesInOrderAndInThreeD() {
        QTemporaryDir dir;
        const Files f = writeFiles(dir);
        ViewerWindow w;
        w.setErrorDialogsEnabled(false);
        w.resize(900, 700);
        w.show();
        w.setVolume(phantom(), "phantom");
        RenderView* view = w.renderView();
        QTRY_VERIFY_WITH_TIMEOUT(view->idle(), kTimeoutMs);
        const QImage plain = view->image();
        SliceView* axial = w.axialView();
        SliceView* coronal = w.coronalView();
        axial->setCrosshair(centreA());
        coronal->setCrosshair(centreA());

        // File > Open segmentation adds a layer: both are kept, in order.
        w.openSegmentationAsync(request(f.a, f.colorsA));
        QTRY_VERIFY_WITH_TIMEOUT(!w.layersLoading(), kTimeoutMs);
        QTRY_VERIFY_WITH_TIMEOUT(view->idle(), kTimeoutMs);
        const QImage onlyA = view->image();
        w.openSegmentationAsync(request(f.b, f.colorsB));
        QTRY_VERIFY_WITH_TIMEOUT(!w.layersLoading(), kTimeoutMs);
        QVERIFY2(w.lastError().empty(), w.lastError().c_str());
        QCOMPARE(w.layers().segmentations.size(), std::size_t(2));
        QCOMPARE(w.segmentationRequests().at(0).path.string(), f.a);
        QCOMPARE(w.segmentationRequests().at(1).path.string(), f.b);
        QTRY_VERIFY_WITH_TIMEOUT(axial->sliceReady() && coronal->sliceReady(), kTimeoutMs);

        // Axial through both: A's green ring around B's red core, B's blue ball 30 mm anterior.
        const Vec3d ringA = centreA() + Vec3d{7, 0, 0};  // inside A (10 mm), outside the core
        QVERIFY(reddish(pixelAt(axial, centreA())));     // B's core over A
        QVERIFY(greenish(pixelAt(axial, ringA)));
        QVERIFY(bluish(pixelAt(axial, centreB())));
        QVERIFY(grey(pixelAt(axial, centreA() + Vec3d{0, -15, 0})));  // between the balls
        // Coronal through A: A and the core, not B (30 mm off this plane).
        QVERIFY(reddish(pixelAt(coronal, centreA())));
        QVERIFY(greenish(pixelAt(coronal, ringA)));
        coronal->setCrosshair(centreB());
        QTRY_VERIFY_WITH_TIMEOUT(coronal->sliceReady(), kTimeoutMs);
        QVERIFY(bluish(pixelAt(coronal, centreB())));
        QVERIFY(grey(pixelAt(coronal, centreA() + Vec3d{0, -30, 20})));

        // The readout names every layer's label there, each with its file.
        const QString hover = hoverAt(axial, centreA());
        QVERIFY2(hover.contains("label 1 lesion (a.nii.gz)") &&
                     hover.contains("label 2 core (b.nii.gz)"),
                 qPrintable(hover));

        // Both in 3D.
        QCOMPARE(view->segments().size(), std::size_t(2));
        QTRY_VERIFY_WITH_TIMEOUT(view->idle(), kTimeoutMs);
        const QImage both = view->image();
        QVERIFY2(moreOf(plain, onlyA, greenOf) > 20, "no green layer A in the 3D view");
        QVERIFY2(moreOf(onlyA, both, blueOf) > 20, "no blue layer B in the 3D view");

        // The panel picks the layer its controls edit: hiding A's lesion leaves B's core.
        LayersPanel* panel = w.layersPanel();
        QCOMPARE(panel->segmentationBox()->count(), 2);
        QCOMPARE(panel->pickedSegmentation(), 1);  // the last added
        QCOMPARE(panel->labelList()->count(), 2);
        panel->pickSegmentation(0);
        QCOMPARE(panel->labelList()->count(), 1);
        QVERIFY(panel->labelList()->item(0)->text().contains("lesion"));
        panel->labelList()->item(0)->setCheckState(Qt::Unchecked);
        QVERIFY(!w.layers().segmentations[0].colors.styleOf(1).visible);
        QVERIFY(w.layers().segmentations[1].colors.styleOf(1).visible);
        QVERIFY(grey(pixelAt(axial, ringA)));
        QVERIFY(reddish(pixelAt(axial, centreA())));
        QVERIFY(bluish(pixelAt(axial, centreB())));
        // Picking B and back keeps A's edit.
        panel->pickSegmentation(1);
        panel->pickSegmentation(0);
        QCOMPARE(panel->labelList()->item(0)->checkState(), Qt::Unchecked);
        panel->labelList()->item(0)->setCheckState(Qt::Checked);

        // Removing B removes its pixels, on the slices and in 3D.
        panel->pickSegmentation(1);
        panel->removeSegmentationButton()->click();
        QCOMPARE(w.layers().segmentations.size(), std::size_t(1));
        QCOMPARE(panel->segmentationBox()->count(), 1);
        QTRY_VERIFY_WITH_TIMEOUT(axial->sliceReady(), kTimeoutMs);
        QVERIFY(greenish(pixelAt(axial, centreA())));
        QVERIFY(grey(pixelAt(axial, centreB())));
        QCOMPARE(view->segments().size(), std::size_t(1));
        QTRY_VERIFY_WITH_TIMEOUT(view->idle(), kTimeoutMs);
        QVERIFY2(view->image() == onlyA, "layer B is still in the 3D view");
        // One layer again: the readout as before, without the file.
        QVERIFY(hoverAt(axial, centreA()).contains("label 1 lesion"));
        QVERIFY(!hoverAt(axial, centreA()).contains("a.nii.gz"));

        // Another volume clears them all.
        w.setVolume(phantom(), "phantom again");
        QVERIFY(w.layers().segmentations.empty() && w.segmentationRequests().empty());
        QVERIFY(view->segments().empty());
        QCOMPARE(panel->segmentationBox()->count(), 0);
    }

    // Unnamed labels are named after their file with two layers or more (as the CLI).
    void unnamedLabelsAreNamedAfterTheirFileWithSeveralLayers() {
        QTemporaryDir dir;
        const Files f = writeFiles(dir);
        ViewerWindow w;
        w.setErrorDialogsEnabled(false);
        w.setVolume(phantom(), "phantom");
        QVERIFY(w.openSegmentation(request(f.a, {})));
        QCOMPARE(w.layers().segmentations[0].colors.styleOf(1).name, std::string("Segment 1"));
        QVERIFY(w.openSegmentation(request(f.b, {})));
        QCOMPARE(w.layers().segmentations[0].colors.styleOf(1).name, std::string("a"));
        QCOMPARE(w.layers().segmentations[1].colors.styleOf(2).name, std::string("b 2"));
        // Distinct colours: B's label 1 is drawn in label 2's default colour (offset 1).
        QVERIFY(w.layers().segmentations[0].colors.styleOf(1).color !=
                w.layers().segmentations[1].colors.styleOf(1).color);
        QVERIFY(w.removeSegmentation(0));
        QCOMPARE(w.layers().segmentations[0].colors.styleOf(2).name, std::string("Segment 2"));
        QVERIFY(!w.removeSegmentation(1) && !w.removeSegmentation(-1));
    }

    void aSceneWithTwoLayersLoadsAndSavesBackEqual() {
        QTemporaryDir dir;
        const Files f = writeFiles(dir);
        const std::string input = (dir.path() + "/phantom.nii.gz").toStdString();
        const std::string first = (dir.path() + "/first.json").toStdString();
        const std::string second = (dir.path() + "/second.json").toStdString();
        QVERIFY(io::writeNifti(*phantom(), input));
        {
            ViewerWindow w;
            w.setErrorDialogsEnabled(false);
            w.resize(800, 600);
            QVERIFY(w.openPath(input));
            auto a = request(f.a, f.colorsA, 0.3f);
            a.outline = true;
            auto b = request(f.b, f.colorsB, 0.8f);
            b.hidden = {2};
            b.surfaceOpacity = 0.7f;
            b.anatomyOpacity = 0.2f;
            QVERIFY(w.openSegmentation(a));
            QVERIFY(w.openSegmentation(b));
            QVERIFY(w.saveScene(first));
        }
        const auto saved = scene::loadSceneFile(first);
        QVERIFY2(saved, saved ? "" : saved.error().describe().c_str());
        QCOMPARE(saved->segmentations.size(), std::size_t(2));
        const scene::SegmentationLayer& a = saved->segmentations[0];
        const scene::SegmentationLayer& b = saved->segmentations[1];
        QCOMPARE(a.path, f.a);
        QCOMPARE(a.colors, f.colorsA);
        QCOMPARE(a.opacity, 0.3f);
        QVERIFY(a.outline && a.hidden.empty());
        QCOMPARE(b.path, f.b);
        QCOMPARE(b.opacity, 0.8f);
        QVERIFY(!b.outline);
        QCOMPARE(b.hidden, std::vector<int>{2});
        QCOMPARE(b.surfaceOpacity, 0.7f);
        QCOMPARE(b.anatomyOpacity, 0.2f);

        // Loaded in another window (synchronously and on the loader thread), saved again.
        for (const bool async : {false, true}) {
            ViewerWindow w;
            w.setErrorDialogsEnabled(false);
            w.resize(800, 600);
            if (async) {
                QVERIFY(w.openPath(input));
                w.openSceneLayers(*saved, true);
                QTRY_VERIFY_WITH_TIMEOUT(!w.layersLoading(), kTimeoutMs);
            } else {
                const auto loaded = w.loadScene(first);
                QVERIFY2(loaded, loaded ? "" : loaded.error().describe().c_str());
            }
            QCOMPARE(w.layers().segmentations.size(), std::size_t(2));
            QVERIFY(!w.layers().segmentations[1].colors.styleOf(2).visible);
            QCOMPARE(w.renderView()->segments().size(), std::size_t(2));
            QVERIFY(w.saveScene(second));
            const auto again = scene::loadSceneFile(second);
            QVERIFY2(again, again ? "" : again.error().describe().c_str());
            QVERIFY2(again->segmentations == saved->segmentations, async ? "async" : "sync");
        }
    }

    void atMostThirtyTwoLayers() {
        QTemporaryDir dir;
        const Files f = writeFiles(dir);
        ViewerWindow w;
        w.setErrorDialogsEnabled(false);
        w.setVolume(phantom(), "phantom");
        for (std::size_t i = 0; i < scene::kMaxSegmentations; ++i)
            QVERIFY(w.openSegmentation(request(f.a, {})));
        QVERIFY(!w.openSegmentation(request(f.a, {})));
        QVERIFY2(w.lastError().find("32 segmentations are shown already") != std::string::npos,
                 w.lastError().c_str());
        QCOMPARE(w.layers().segmentations.size(), scene::kMaxSegmentations);
    }

    void theCommandLineTakesSeveralSegmentations() {
        QTemporaryDir dir;
        const Files f = writeFiles(dir);
        const QString input = dir.path() + "/phantom.nii.gz";
        QVERIFY(io::writeNifti(*phantom(), input.toStdString()));
        const auto run = [](const QStringList& args) {
            QProcess p;
            QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
            env.insert("QT_QPA_PLATFORM", "offscreen");
            p.setProcessEnvironment(env);
            p.start(LUCENT_VIEW_PATH, args);
            p.waitForFinished(kTimeoutMs);
            return std::pair{p.exitCode(), QString::fromUtf8(p.readAllStandardError())};
        };
        const QString a = QString::fromStdString(f.a), b = QString::fromStdString(f.b);
        const QString ca = QString::fromStdString(f.colorsA);
        const QString cb = QString::fromStdString(f.colorsB);
        const QString shot = dir.path() + "/shot.png";
        auto [rc, err] =
            run({input, "--segmentation", a, "--segmentation", b, "--segment-colors", ca,
                 "--segment-colors", cb, "--screenshot", shot, "--size", "640x480"});
        QVERIFY2(rc == 0, qPrintable(err));
        QCOMPARE(QImage(shot).width(), 640);
        // A scene saved from such a window would hold both; here the counts are checked.
        std::tie(rc, err) = run({input, "--segmentation", a, "--segment-colors", ca,
                                 "--segment-colors", cb, "--screenshot", shot});
        QCOMPARE(rc, 1);
        QVERIFY2(err.contains("--segment-colors is given 2 times for 1 --segmentation"),
                 qPrintable(err));
        QCOMPARE(err.count('\n'), 1);
        QStringList many{input, "--screenshot", shot};
        for (int i = 0; i < 33; ++i) many << "--segmentation" << a;
        std::tie(rc, err) = run(many);
        QCOMPARE(rc, 1);
        QVERIFY2(err.contains("--segmentation is given 33 times; at most 32"), qPrintable(err));
        std::tie(rc, err) = run({input, "--segment-colors", ca, "--screenshot", shot});
        QCOMPARE(rc, 1);
        std::tie(rc, err) =
            run({input, "--segmentation", a, "--segmentation", "", "--screenshot", shot});
        QCOMPARE(rc, 1);
        QVERIFY2(err.contains("--segmentation needs a file name"), qPrintable(err));
        // The second file missing: bad input.
        std::tie(rc, err) = run({input, "--segmentation", a, "--segmentation",
                                 dir.path() + "/missing.nii.gz", "--screenshot", shot});
        QCOMPARE(rc, 2);
        QVERIFY2(err.contains("missing.nii.gz"), qPrintable(err));
        // The screenshot must not overwrite a label map.
        std::tie(rc, err) = run({input, "--segmentation", shot, "--screenshot", shot});
        QCOMPARE(rc, 1);
    }
};

QTEST_MAIN(MultiSegmentationTest)
#include "multi_segmentation_test.moc"
