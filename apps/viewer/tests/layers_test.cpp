// QTest suite for the layers of the slice views, run under QT_QPA_PLATFORM=offscreen: a label
// ball and an overlay blob in a rotated grid around the phantom's left marker show their colours
// at the marker's pixel (and not far from it), on the UI and the worker reslice paths; hiding the
// label removes it; the hover text names the label and the overlay value. Oracles: the
// phantom's marker positions (headPhantomMarkers) and the fixtures' geometry.
#include <lucent/io/nifti.h>
#include <lucent/segment/label_map.h>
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

Vec3d leftMarker() {
    return headPhantomMarkers(phantomOptions()).leftMm;
}

VolumeGeometry layerGrid() {
    return test::rotatedGrid(leftMarker(), 20, {1.5, 1.7, 1.3}, 30);
}

// Label 1 in a 10 mm ball around the left marker.
Volume labelBall() {
    return test::ballLabels(layerGrid(), leftMarker(), 10, 1);
}

// 10 inside a 10 mm ball around the left marker, 0 elsewhere (float).
Volume overlayBlob() {
    Volume v = Volume::create(layerGrid(), VoxelType::Float32).value();
    const Affine3 w = v.worldFromIndex();
    const auto& d = v.dims();
    for (std::int64_t k = 0; k < d.z; ++k)
        for (std::int64_t j = 0; j < d.y; ++j)
            for (std::int64_t i = 0; i < d.x; ++i) {
                const Vec3d p = w.apply({double(i), double(j), double(k)});
                if (length(p - leftMarker()) <= 10)
                    v.setValue(i, j, k, 10);
            }
    return v;
}

SliceLayers labelLayers() {
    SliceLayers layers;
    SliceSegmentation s;
    s.labels = std::make_shared<const segment::LabelMap>(
        segment::LabelMap::fromVolume(labelBall()).value());
    s.colors.set(1, {"lesion", {0, 1, 0}, 1, true});
    s.options.opacity = 1;
    layers.segmentations.push_back(std::move(s));
    return layers;
}

bool greenish(QRgb c) {
    return qGreen(c) > qRed(c) + 100 && qGreen(c) > qBlue(c) + 100;
}
bool reddish(QRgb c) {
    return qRed(c) > qGreen(c) + 60 && qRed(c) > qBlue(c) + 60;
}
bool grey(QRgb c) {
    return qRed(c) == qGreen(c) && qGreen(c) == qBlue(c);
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

}  // namespace

class LayersTest : public QObject {
    Q_OBJECT

private slots:
    void labelsShowAtTheMarkerOnBothReslicePaths() {
        for (const bool async : {false, true}) {
            ViewerWindow w;
            w.setErrorDialogsEnabled(false);
            w.resize(800, 600);
            w.show();
            SliceView* axial = w.axialView();
            if (async)
                axial->setAsyncResliceVoxels(0);  // every reslice on the worker
            w.setVolume(phantom(), "phantom");
            axial->setCrosshair(leftMarker());
            QTRY_VERIFY_WITH_TIMEOUT(axial->sliceReady(), kTimeoutMs);
            QVERIFY(grey(axial->shownImage().pixel(axial->imagePixelOf(leftMarker()))));

            axial->setLayers(labelLayers());
            QTRY_VERIFY_WITH_TIMEOUT(axial->sliceReady(), kTimeoutMs);
            const QImage image = axial->shownImage();
            const QPoint at = axial->imagePixelOf(leftMarker());
            QVERIFY2(greenish(image.pixel(at)), async ? "worker" : "UI thread");
            // 3 pixels (6 mm) away: still inside the 10 mm ball; 10 pixels (20 mm): outside.
            QVERIFY(greenish(image.pixel(at + QPoint(3, 0))));
            QVERIFY(grey(image.pixel(at + QPoint(0, 10))));
            QVERIFY(grey(image.pixel(at + QPoint(10, 0))) || at.x() + 10 >= image.width());
            QVERIFY(hoverAt(axial, leftMarker()).contains("label 1 lesion"));

            // Hidden: the ball is gone, the samples are not recomputed.
            SliceLayers hidden = axial->layers();
            auto& colors = hidden.segmentations.front().colors;
            auto style = colors.styleOf(1);
            style.visible = false;
            colors.set(1, style);
            const int reslices = axial->reslicesDone();
            axial->setLayers(hidden);
            QVERIFY(axial->sliceReady());
            QCOMPARE(axial->reslicesDone(), reslices);
            QVERIFY(grey(axial->shownImage().pixel(at)));
        }
    }

    void overlayShowsItsColourAndValue() {
        ViewerWindow w;
        w.setErrorDialogsEnabled(false);
        w.resize(800, 600);
        w.show();
        SliceView* axial = w.axialView();
        w.setVolume(phantom(), "phantom");
        axial->setCrosshair(leftMarker());
        SliceLayers layers;
        layers.overlay = std::make_shared<const Volume>(overlayBlob());
        layers.overlayStyle = {overlay::Colormap::Hot, 1, 30, 1};
        axial->setLayers(layers);
        QTRY_VERIFY_WITH_TIMEOUT(axial->sliceReady(), kTimeoutMs);
        const QPoint at = axial->imagePixelOf(leftMarker());
        QVERIFY(reddish(axial->shownImage().pixel(at)));
        QVERIFY(grey(axial->shownImage().pixel(at + QPoint(0, 10))));
        QVERIFY2(hoverAt(axial, leftMarker()).contains("overlay 10"),
                 qPrintable(hoverAt(axial, leftMarker())));

        // The labels go on top of the overlay.
        SliceLayers both = labelLayers();
        both.overlay = layers.overlay;
        both.overlayStyle = layers.overlayStyle;
        axial->setLayers(both);
        QTRY_VERIFY_WITH_TIMEOUT(axial->sliceReady(), kTimeoutMs);
        QVERIFY(greenish(axial->shownImage().pixel(at)));
        const QString hover = hoverAt(axial, leftMarker());
        QVERIFY(hover.contains("label 1 lesion") && hover.contains("overlay 10"));
    }

    void filesOpenOnTheLoaderThreadAndANewVolumeClearsThem() {
        QTemporaryDir dir;
        const std::string labelsPath = (dir.path() + "/ball.nii.gz").toStdString();
        const std::string overlayPath = (dir.path() + "/blob.nii.gz").toStdString();
        const std::string colorsPath = (dir.path() + "/colors.json").toStdString();
        QVERIFY(io::writeNifti(labelBall(), labelsPath));
        QVERIFY(io::writeNifti(overlayBlob(), overlayPath));
        {
            std::ofstream out(colorsPath);
            out << R"({"1": {"name": "lesion", "color": [0, 1, 0]}})";
        }
        ViewerWindow w;
        w.setErrorDialogsEnabled(false);
        w.resize(800, 600);
        w.show();
        SliceView* axial = w.axialView();
        w.setVolume(phantom(), "phantom");
        axial->setCrosshair(leftMarker());
        w.openSegmentationAsync({labelsPath, colorsPath, 1.0f, {}, {}});
        w.openOverlayAsync({overlayPath, std::pair{1.0, 30.0}, {}, 1.0f});
        QTRY_VERIFY_WITH_TIMEOUT(!w.layersLoading(), kTimeoutMs);
        QVERIFY2(w.lastError().empty(), w.lastError().c_str());
        QVERIFY(w.layers().segmentations.size() == 1 && w.layers().overlay);
        QTRY_VERIFY_WITH_TIMEOUT(axial->sliceReady(), kTimeoutMs);
        const QPoint at = axial->imagePixelOf(leftMarker());
        QVERIFY(greenish(axial->shownImage().pixel(at)));

        // The panel lists the label; unchecking it shows the overlay under it.
        LayersPanel* panel = w.layersPanel();
        QCOMPARE(panel->labelList()->count(), 1);
        QVERIFY(panel->labelList()->item(0)->text().contains("lesion"));
        panel->labelList()->item(0)->setCheckState(Qt::Unchecked);
        QVERIFY(reddish(axial->shownImage().pixel(at)));
        QVERIFY(reddish(
            w.coronalView()->shownImage().pixel(w.coronalView()->imagePixelOf(leftMarker()))));
        panel->overlayOpacity()->setValue(0);
        QVERIFY(grey(axial->shownImage().pixel(at)));
        QCOMPARE(panel->lowSpin()->value(), 1.0);
        QCOMPARE(panel->highSpin()->value(), 30.0);

        // Every volume opens fresh: no layers.
        w.setVolume(phantom(), "phantom again");
        QVERIFY(w.layers().segmentations.empty() && !w.layers().overlay);
        QCOMPARE(panel->labelList()->count(), 0);
        QCOMPARE(panel->segmentationBox()->count(), 0);
        QVERIFY(w.segmentationRequests().empty() && w.overlayPath().empty());
        axial->setCrosshair(leftMarker());
        QTRY_VERIFY_WITH_TIMEOUT(axial->sliceReady(), kTimeoutMs);
        QVERIFY(grey(axial->shownImage().pixel(axial->imagePixelOf(leftMarker()))));

        // The CLI's defaults (overlay::defaultStyleFor): hot, 40 % .. 100 % of the (robust)
        // largest magnitude.
        QVERIFY(w.openOverlay({overlayPath, {}, {}, {}}));
        QCOMPARE(w.layers().overlayStyle.colormap, overlay::Colormap::Hot);
        QCOMPARE(w.layers().overlayStyle.low, 4.0);
        QCOMPARE(w.layers().overlayStyle.high, 10.0);
        QCOMPARE(panel->colormapBox()->currentText(), QString("hot"));
    }

    void aNonIntegerLabelMapIsRefusedWithTheLibrarysMessage() {
        QTemporaryDir dir;
        const std::string path = (dir.path() + "/half.nii.gz").toStdString();
        Volume v = Volume::create(layerGrid(), VoxelType::Float32).value();
        v.setValue(3, 4, 5, 0.5);
        QVERIFY(io::writeNifti(v, path));
        ViewerWindow w;
        w.setErrorDialogsEnabled(false);
        w.setVolume(phantom(), "phantom");
        w.openSegmentationAsync({path, {}, {}, {}, {}});
        QTRY_VERIFY_WITH_TIMEOUT(!w.layersLoading(), kTimeoutMs);
        QVERIFY2(w.lastError().find("is not a label map") != std::string::npos,
                 w.lastError().c_str());
        QVERIFY(w.layers().segmentations.empty());
    }

    void scenesRecordTheLayers() {
        QTemporaryDir dir;
        const std::string input = (dir.path() + "/phantom.nii.gz").toStdString();
        const std::string labelsPath = (dir.path() + "/ball.nii.gz").toStdString();
        const std::string overlayPath = (dir.path() + "/blob.nii.gz").toStdString();
        const std::string scenePath = (dir.path() + "/scene.json").toStdString();
        QVERIFY(io::writeNifti(*phantom(), input));
        QVERIFY(io::writeNifti(labelBall(), labelsPath));
        QVERIFY(io::writeNifti(overlayBlob(), overlayPath));
        ViewerWindow w;
        w.setErrorDialogsEnabled(false);
        w.resize(800, 600);
        QVERIFY(w.openPath(input));
        QVERIFY(w.openSegmentation({labelsPath, {}, 0.3f, true, {1}}));
        QVERIFY(
            w.openOverlay({overlayPath, std::pair{2.0, 20.0}, overlay::Colormap::Viridis, 0.6f}));
        QVERIFY(w.saveScene(scenePath));
        w.clearLayers();
        QVERIFY(w.layers().segmentations.empty());
        const auto loaded = w.loadScene(scenePath);
        QVERIFY2(loaded, loaded ? "" : loaded.error().describe().c_str());
        const SliceLayers& l = w.layers();
        QVERIFY(l.segmentations.size() == 1 && l.overlay);
        QCOMPARE(l.segmentations[0].options.opacity, 0.3f);
        QVERIFY(l.segmentations[0].options.outline);
        QVERIFY(!l.segmentations[0].colors.styleOf(1).visible);
        QCOMPARE(w.layersPanel()->labelList()->item(0)->checkState(), Qt::Unchecked);
        QCOMPARE(l.overlayStyle.colormap, overlay::Colormap::Viridis);
        QCOMPARE(l.overlayStyle.low, 2.0);
        QCOMPARE(l.overlayStyle.high, 20.0);
        QCOMPARE(l.overlayStyle.opacity, 0.6f);
        QCOMPARE(w.segmentationRequests().at(0).path.string(), labelsPath);
    }

    void theCommandLineTakesTheLayers() {
        QTemporaryDir dir;
        const QString input = dir.path() + "/phantom.nii.gz";
        const QString labels = dir.path() + "/ball.nii.gz";
        QVERIFY(io::writeNifti(*phantom(), input.toStdString()));
        QVERIFY(io::writeNifti(labelBall(), labels.toStdString()));
        const auto run = [](const QStringList& args) {
            QProcess p;
            QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
            env.insert("QT_QPA_PLATFORM", "offscreen");
            p.setProcessEnvironment(env);
            p.start(LUCENT_VIEW_PATH, args);
            p.waitForFinished(kTimeoutMs);
            return std::pair{p.exitCode(), QString::fromUtf8(p.readAllStandardError())};
        };
        const QString shot = dir.path() + "/shot.png";
        auto [rc, err] =
            run({input, "--segmentation", labels, "--overlay", labels, "--overlay-range", "0.5,1",
                 "--screenshot", shot, "--size", "640x480"});
        QVERIFY2(rc == 0, qPrintable(err));
        QVERIFY(QImage(shot).width() == 640);
        std::tie(rc, err) = run(
            {input, "--overlay", labels, "--overlay-colormap", "rainbow", "--screenshot", shot});
        QCOMPARE(rc, 1);
        QVERIFY2(err.contains("--overlay-colormap must be one of"), qPrintable(err));
        std::tie(rc, err) =
            run({input, "--overlay", labels, "--overlay-range", "1", "--screenshot", shot});
        QCOMPARE(rc, 1);
        std::tie(rc, err) =
            run({input, "--segmentation", dir.path() + "/missing.nii", "--screenshot", shot});
        QCOMPARE(rc, 2);
    }
};

QTEST_MAIN(LayersTest)
#include "layers_test.moc"
