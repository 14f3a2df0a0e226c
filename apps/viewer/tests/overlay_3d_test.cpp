// QTest suite for the fused overlay in the 3D view, run under QT_QPA_PLATFORM=offscreen: a hot
// blob around the phantom's left marker, in a rotated grid, turns the 3D view red there; an
// opacity of 0, a range above the blob's values or a new volume bring back the plain rendering,
// byte for byte; outside composite mode the overlay is left out, said on the status line.
#include <lucent/io/nifti.h>
#include <lucent/volume/phantom.h>

#include <QImage>
#include <QStatusBar>
#include <QTemporaryDir>
#include <QtTest>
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

std::shared_ptr<const Volume> phantom() {
    return std::make_shared<const Volume>(makeHeadPhantom(phantomOptions()).value());
}

// 10 inside a ball of radius 12 mm around the marker, 0 elsewhere (float, as a PET or a map).
Volume blob(const Vec3d& marker) {
    const VolumeGeometry g = test::rotatedGrid(marker, 20, {1.5, 1.7, 1.3}, 30);
    Volume v = Volume::create(g, VoxelType::Float32).value();
    const Affine3 w = g.worldFromIndex();
    for (std::int64_t k = 0; k < g.dims.z; ++k)
        for (std::int64_t j = 0; j < g.dims.y; ++j)
            for (std::int64_t i = 0; i < g.dims.x; ++i)
                if (length(w.apply({double(i), double(j), double(k)}) - marker) <= 12)
                    v.setValue(i, j, k, 10);
    return v;
}

// Pixels whose red-minus-blue rose by more than 40 from `before` to `after` (the hot map).
int redder(const QImage& before, const QImage& after) {
    int n = 0;
    for (int y = 0; y < std::min(before.height(), after.height()); ++y)
        for (int x = 0; x < std::min(before.width(), after.width()); ++x) {
            const QRgb a = before.pixel(x, y), b = after.pixel(x, y);
            if ((qRed(b) - qBlue(b)) - (qRed(a) - qBlue(a)) > 40)
                ++n;
        }
    return n;
}

void selectMode(ViewerWindow& w, const char* mode) {
    w.modeBox()->setCurrentIndex(w.modeBox()->findData(QString(mode)));
}

}  // namespace

class Overlay3dTest : public QObject {
    Q_OBJECT

private slots:
    void theThreeDViewFusesTheOverlay() {
        QTemporaryDir dir;
        const Vec3d marker = headPhantomMarkers(phantomOptions()).leftMm;
        const std::string path = (dir.path() + "/blob.nii.gz").toStdString();
        QVERIFY(io::writeNifti(blob(marker), path));

        ViewerWindow w;
        w.setErrorDialogsEnabled(false);
        w.resize(800, 600);
        w.show();
        w.setVolume(phantom(), "phantom");
        RenderView* view = w.renderView();
        QTRY_VERIFY_WITH_TIMEOUT(view->idle(), kTimeoutMs);
        const QImage plain = view->image();

        QVERIFY(w.openOverlay({path, std::pair{1.0, 20.0}, overlay::Colormap::Hot, 1.f}));
        QTRY_VERIFY_WITH_TIMEOUT(view->idle(), kTimeoutMs);
        const QImage fused = view->image();
        if (const char* out = std::getenv("LUCENT_OVERLAY_3D_PNG")) {
            plain.save(QString(out) + "-plain.png");
            fused.save(QString(out) + "-fused.png");
        }
        QVERIFY2(redder(plain, fused) > 20, "no hot overlay in the 3D view");
        QVERIFY(view->lastError().empty());

        // Nothing visible: the plain frame. Opacity 0 ...
        LayersPanel* panel = w.layersPanel();
        panel->overlayOpacity()->setValue(0);
        QTRY_VERIFY_WITH_TIMEOUT(view->idle(), kTimeoutMs);
        QCOMPARE(view->image(), plain);
        panel->overlayOpacity()->setValue(100);
        QTRY_VERIFY_WITH_TIMEOUT(view->idle(), kTimeoutMs);
        QCOMPARE(view->image(), fused);
        // ... or a range above the blob's values.
        panel->highSpin()->setValue(40);
        panel->lowSpin()->setValue(20);
        QTRY_VERIFY_WITH_TIMEOUT(view->idle(), kTimeoutMs);
        QCOMPARE(view->image(), plain);
        panel->lowSpin()->setValue(1);
        panel->highSpin()->setValue(20);
        QTRY_VERIFY_WITH_TIMEOUT(view->idle(), kTimeoutMs);
        QCOMPARE(view->image(), fused);

        // Another mode leaves it out (no error), once said on the status line.
        selectMode(w, "mip");
        QVERIFY(w.statusBar()->currentMessage().contains("composite mode only"));
        QTRY_VERIFY_WITH_TIMEOUT(view->idle(), kTimeoutMs);
        QVERIFY(view->lastError().empty());
        QVERIFY(!view->image().isNull());
        selectMode(w, "composite");
        QTRY_VERIFY_WITH_TIMEOUT(view->idle(), kTimeoutMs);
        QCOMPARE(view->image(), fused);

        // A new volume clears the layers: the plain frame again.
        w.setVolume(phantom(), "phantom");
        QTRY_VERIFY_WITH_TIMEOUT(view->idle(), kTimeoutMs);
        QCOMPARE(view->image(), plain);
    }
};

QTEST_MAIN(Overlay3dTest)
#include "overlay_3d_test.moc"
