// QTest suite for the segmentation in the 3D view, run under QT_QPA_PLATFORM=offscreen: a green
// label ball around the phantom's left marker, in a rotated grid, turns the 3D view greener
// there; hiding the label in the Layers panel brings back the plain rendering, byte for byte.
#include <lucent/io/nifti.h>
#include <lucent/volume/phantom.h>

#include <QImage>
#include <QTemporaryDir>
#include <QtTest>
#include <fstream>
#include <memory>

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

// Pixels whose green-minus-red rose by more than 40 from `before` to `after`.
int greener(const QImage& before, const QImage& after) {
    int n = 0;
    for (int y = 0; y < std::min(before.height(), after.height()); ++y)
        for (int x = 0; x < std::min(before.width(), after.width()); ++x) {
            const QRgb a = before.pixel(x, y), b = after.pixel(x, y);
            if ((qGreen(b) - qRed(b)) - (qGreen(a) - qRed(a)) > 40)
                ++n;
        }
    return n;
}

}  // namespace

class Segments3dTest : public QObject {
    Q_OBJECT

private slots:
    void theThreeDViewDrawsTheVisibleLabels() {
        QTemporaryDir dir;
        const Vec3d marker = headPhantomMarkers(phantomOptions()).leftMm;
        const std::string labels = (dir.path() + "/ball.nii.gz").toStdString();
        const std::string colors = (dir.path() + "/colors.json").toStdString();
        QVERIFY(io::writeNifti(
            test::ballLabels(test::rotatedGrid(marker, 20, {1.5, 1.7, 1.3}, 30), marker, 12, 1),
            labels));
        std::ofstream(colors) << R"({"1": {"name": "lesion", "color": [0, 1, 0]}})";

        ViewerWindow w;
        w.setErrorDialogsEnabled(false);
        w.resize(800, 600);
        w.show();
        w.setVolume(std::make_shared<const Volume>(makeHeadPhantom(phantomOptions()).value()),
                    "phantom");
        RenderView* view = w.renderView();
        QTRY_VERIFY_WITH_TIMEOUT(view->idle(), kTimeoutMs);
        const QImage plain = view->image();

        QVERIFY(w.openSegmentation({labels, colors, {}, {}, {}}));
        QTRY_VERIFY_WITH_TIMEOUT(view->idle(), kTimeoutMs);
        QVERIFY2(greener(plain, view->image()) > 20, "no green label in the 3D view");

        w.layersPanel()->labelList()->item(0)->setCheckState(Qt::Unchecked);
        QTRY_VERIFY_WITH_TIMEOUT(view->idle(), kTimeoutMs);
        QCOMPARE(view->image(), plain);
    }

    // A scene's anatomyOpacity and surfaceOpacity reach the 3D view and are saved again.
    void aScenesOpacitiesReachTheThreeDViewAndAreSaved() {
        QTemporaryDir dir;
        const Vec3d marker = headPhantomMarkers(phantomOptions()).leftMm;
        const std::string labels = (dir.path() + "/ball.nii.gz").toStdString();
        QVERIFY(io::writeNifti(
            test::ballLabels(test::rotatedGrid(marker, 20, {1.5, 1.7, 1.3}, 30), marker, 12, 1),
            labels));
        ViewerWindow w;
        w.setErrorDialogsEnabled(false);
        w.resize(800, 600);
        w.show();
        w.setVolume(std::make_shared<const Volume>(makeHeadPhantom(phantomOptions()).value()),
                    "phantom");
        RenderView* view = w.renderView();
        QTRY_VERIFY_WITH_TIMEOUT(view->idle(), kTimeoutMs);
        QVERIFY(w.openSegmentation({labels, {}, {}, {}, {}, 1.0f, 0.5f}));
        QTRY_VERIFY_WITH_TIMEOUT(view->idle(), kTimeoutMs);
        const QImage halfAnatomy = view->image();
        // Anatomy 0: only the ball is left; everything else is background.
        QVERIFY(w.removeSegmentation(0));
        QVERIFY(w.openSegmentation({labels, {}, {}, {}, {}, 1.0f, 0.0f}));
        QTRY_VERIFY_WITH_TIMEOUT(view->idle(), kTimeoutMs);
        const QImage segmentsOnly = view->image();
        QVERIFY(segmentsOnly != halfAnatomy);
        int lit = 0;
        for (int y = 0; y < segmentsOnly.height(); ++y)
            for (int x = 0; x < segmentsOnly.width(); ++x)
                lit += qGray(segmentsOnly.pixel(x, y)) > 10;
        QVERIFY2(lit > 20 && lit < segmentsOnly.width() * segmentsOnly.height() / 10,
                 "anatomy opacity 0 should leave only the ball");
        const QString scenePath = dir.path() + "/scene.json";
        QVERIFY(w.saveScene(scenePath.toStdString()));
        std::ifstream in(scenePath.toStdString());
        const std::string text((std::istreambuf_iterator<char>(in)), {});
        QVERIFY2(text.find("\"anatomyOpacity\": 0.0") != std::string::npos, text.c_str());
    }
};

QTEST_MAIN(Segments3dTest)
#include "segments_3d_test.moc"
