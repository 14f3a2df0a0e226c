// QTest suite for lucent-view, run under QT_QPA_PLATFORM=offscreen. Frames are awaited with
// QTRY_VERIFY_WITH_TIMEOUT on the 3D view's "full-quality frame of the latest request shown"
// flag; there are no timing assertions. Oracles: the phantom's geometry (chosen here), the
// dimensions SOURCES.md gives for the real dataset, and plain pixel comparisons.
#include <lucent/io/dicom.h>
#include <lucent/io/open.h>
#include <lucent/render/render_options.h>
#include <lucent/render/renderer.h>
#include <lucent/scene/scene_file.h>
#include <lucent/transfer/presets.h>
#include <lucent/volume/phantom.h>

#include <QMouseEvent>
#include <QProcess>
#include <QScrollArea>
#include <QScrollBar>
#include <QStatusBar>
#include <QTemporaryDir>
#include <QWheelEvent>
#include <QtTest>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <memory>
#include <optional>
#include <thread>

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

// Fraction of pixels whose RGB differs by more than 8 in any channel.
double differingFraction(const QImage& a, const QImage& b) {
    if (a.size() != b.size())
        return 1.0;
    const QImage x = a.convertToFormat(QImage::Format_RGBA8888);
    const QImage y = b.convertToFormat(QImage::Format_RGBA8888);
    qint64 diff = 0;
    for (int r = 0; r < x.height(); ++r) {
        const uchar* p = x.constScanLine(r);
        const uchar* q = y.constScanLine(r);
        for (int c = 0; c < x.width(); ++c) {
            for (int k = 0; k < 3; ++k) {
                if (std::abs(int(p[4 * c + k]) - int(q[4 * c + k])) > 8) {
                    ++diff;
                    break;
                }
            }
        }
    }
    return double(diff) / double(x.width() * x.height());
}

// PSNR over RGB in dB (infinity for identical images).
double psnr(const QImage& a, const QImage& b) {
    if (a.size() != b.size())
        return 0;
    const QImage x = a.convertToFormat(QImage::Format_RGBA8888);
    const QImage y = b.convertToFormat(QImage::Format_RGBA8888);
    double sum = 0;
    for (int r = 0; r < x.height(); ++r) {
        const uchar* p = x.constScanLine(r);
        const uchar* q = y.constScanLine(r);
        for (int c = 0; c < 3 * x.width(); ++c) {
            const double d = double(p[c + c / 3]) - double(q[c + c / 3]);
            sum += d * d;
        }
    }
    const double mse = sum / (3.0 * x.width() * x.height());
    return mse == 0 ? std::numeric_limits<double>::infinity()
                    : 10 * std::log10(255.0 * 255.0 / mse);
}

void sendMouse(
    QWidget* w, QEvent::Type type, QPointF pos, Qt::MouseButton button, Qt::MouseButtons buttons) {
    QMouseEvent e(type, pos, w->mapToGlobal(pos), button, buttons, Qt::NoModifier);
    QApplication::sendEvent(w, &e);
}

void sendMouseWith(QWidget* w,
                   QEvent::Type type,
                   QPointF pos,
                   Qt::MouseButton button,
                   Qt::MouseButtons buttons,
                   Qt::KeyboardModifiers modifiers) {
    QMouseEvent e(type, pos, w->mapToGlobal(pos), button, buttons, modifiers);
    QApplication::sendEvent(w, &e);
}

// A drag in `steps` moves of the given button (and modifiers), released at the end.
void drag(QWidget* w,
          QPointF from,
          QPointF by,
          Qt::MouseButton button,
          Qt::KeyboardModifiers modifiers,
          int steps = 4) {
    sendMouseWith(w, QEvent::MouseButtonPress, from, button, button, modifiers);
    for (int i = 1; i <= steps; ++i) {
        sendMouseWith(w, QEvent::MouseMove, from + by * (double(i) / steps), Qt::NoButton, button,
                      modifiers);
    }
    sendMouseWith(w, QEvent::MouseButtonRelease, from + by, button, Qt::NoButton, modifiers);
}

// Triangle count from a binary STL: 80-byte header, uint32 count; the size must match it.
std::optional<std::uint32_t> stlTriangles(const std::string& path) {
    std::ifstream f(path, std::ios::binary);
    char header[84];
    if (!f.read(header, 84))
        return std::nullopt;
    std::uint32_t n = 0;
    std::memcpy(&n, header + 80, 4);
    f.seekg(0, std::ios::end);
    if (std::int64_t(f.tellg()) != 84 + 50 * std::int64_t(n))
        return std::nullopt;
    return n;
}

// "element face N" from a PLY header.
std::optional<long long> plyFaces(const std::string& path) {
    std::ifstream f(path, std::ios::binary);
    std::string line;
    while (std::getline(f, line) && line != "end_header") {
        if (line.rfind("element face ", 0) == 0)
            return std::stoll(line.substr(13));
    }
    return std::nullopt;
}

void sendWheel(QWidget* w, QPointF pos, int delta) {
    QWheelEvent e(pos, w->mapToGlobal(pos), QPoint(), QPoint(0, delta), Qt::NoButton,
                  Qt::NoModifier, Qt::NoScrollPhase, false);
    QApplication::sendEvent(w, &e);
}

std::string sharedData(const std::string& relative) {
    const char* env = std::getenv("LUCENT_DATA_DIR");
    const std::string dir = env && *env ? env : LUCENT_DEFAULT_DATA_DIR;
    return dir + "/" + relative;
}

}  // namespace

// ---- appearance panel and transfer-function editor
namespace {

const char* const kSmallMri =
    "mri_head_small_mhd/HeadMRVolume.mhd";  // 48 x 62 x 42, 4 mm, uint8 0..255

void dragMouse(QWidget* w, QPointF from, QPointF to, int steps) {
    sendMouse(w, QEvent::MouseButtonPress, from, Qt::LeftButton, Qt::LeftButton);
    for (int i = 1; i <= steps; ++i) {
        sendMouse(w, QEvent::MouseMove, from + (to - from) * (double(i) / steps), Qt::NoButton,
                  Qt::LeftButton);
    }
    sendMouse(w, QEvent::MouseButtonRelease, to, Qt::LeftButton, Qt::NoButton);
}

// Shows the window at 1100x760 (room for the side panel) and opens `path` in it.
bool showWithFile(ViewerWindow& w, const std::string& path) {
    w.setErrorDialogsEnabled(false);
    w.resize(1100, 760);
    w.show();
    return QTest::qWaitForWindowExposed(&w) && w.openPath(path);
}

void clickMouse(QWidget* w, QPointF pos, Qt::MouseButton button) {
    sendMouse(w, QEvent::MouseButtonPress, pos, button, button);
    sendMouse(w, QEvent::MouseButtonRelease, pos, button, Qt::NoButton);
}

// The index of an opacity point strictly inside the editor's domain and not at either end.
int innerVisiblePoint(const TfEditor* editor) {
    const int n = int(editor->opacity().points().size());
    for (int i = 1; i + 1 < n; ++i) {
        if (editor->opacityPointVisible(i))
            return i;
    }
    return -1;
}

}  // namespace

class ViewerTest : public QObject {
    Q_OBJECT

private slots:
    void leftDragOrbitsTheCameraAndChangesTheImage() {
        ViewerWindow w;
        w.setErrorDialogsEnabled(false);
        w.resize(700, 520);
        w.setVolume(phantom(64, 3.0), "phantom");
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        RenderView* view = w.renderView();
        QTRY_VERIFY_WITH_TIMEOUT(frameReady(view, 1), kFrameTimeoutMs);
        QVERIFY(view->lastError().empty());
        const render::Camera before = view->lastCamera();
        const QImage imageBefore = view->image();
        const int frames = view->fullFramesShown();

        const QPointF c(view->width() / 2.0, view->height() / 2.0);
        sendMouse(view, QEvent::MouseButtonPress, c, Qt::LeftButton, Qt::LeftButton);
        for (int i = 1; i <= 6; ++i) {
            sendMouse(view, QEvent::MouseMove, c + QPointF(10.0 * i, 0), Qt::NoButton,
                      Qt::LeftButton);
        }
        sendMouse(view, QEvent::MouseButtonRelease, c + QPointF(60, 0), Qt::LeftButton,
                  Qt::NoButton);
        QVERIFY(view->azimuthDeg() != 0.0);
        QTRY_VERIFY_WITH_TIMEOUT(frameReady(view, frames + 1), kFrameTimeoutMs);

        const render::Camera after = view->lastCamera();
        const double moved = length(after.position - before.position);
        QVERIFY2(moved > 1.0, qPrintable(QString("camera moved %1 mm").arg(moved)));
        // The focal point (volume centre) stays: it is an orbit.
        QVERIFY(length(after.focalPoint - before.focalPoint) < 1e-6);
        const double changed = differingFraction(imageBefore, view->image());
        QVERIFY2(changed > 0.01, qPrintable(QString("%1 of the pixels changed").arg(changed)));

        // The mode box switches to MIP: a different image, same camera.
        const QImage composite = view->image();
        const int framesBefore = view->fullFramesShown();
        w.modeBox()->setCurrentIndex(w.modeBox()->findData(QString("mip")));
        QTRY_VERIFY_WITH_TIMEOUT(frameReady(view, framesBefore + 1), kFrameTimeoutMs);
        QVERIFY(view->lastError().empty());
        QVERIFY(length(view->lastCamera().position - after.position) < 1e-9);
        QVERIFY(differingFraction(composite, view->image()) > 0.01);
        // An unknown preset is an error shown in the view, and the app keeps working.
        view->setPreset("no-such-preset");
        QTRY_VERIFY_WITH_TIMEOUT(view->idle() && !view->lastError().empty(), kFrameTimeoutMs);
        w.presetBox()->setCurrentIndex(0);
        view->setPreset("");
        QTRY_VERIFY_WITH_TIMEOUT(view->idle() && view->lastError().empty(), kFrameTimeoutMs);
    }

    void wheelInAxialMovesTheSliceAndTheOtherCrosshairs() {
        ViewerWindow w;
        w.setErrorDialogsEnabled(false);
        w.resize(700, 520);
        const double spacing = 3.0;
        w.setVolume(phantom(64, spacing), "phantom");
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        SliceView* axial = w.axialView();
        SliceView* coronal = w.coronalView();
        SliceView* sagittal = w.sagittalView();
        QCOMPARE(axial->sliceCount(), 64);
        const int index = axial->sliceIndex();
        const Vec3d coronalBefore = coronal->crosshair();
        const QPointF coronalPosBefore = coronal->crosshairWidgetPos();
        const QPointF sagittalPosBefore = sagittal->crosshairWidgetPos();

        const QPointF c(axial->width() / 2.0, axial->height() / 2.0);
        sendWheel(axial, c, 120);
        sendWheel(axial, c, 120);
        QCOMPARE(axial->sliceIndex(), index + 2);
        // Two axial layers up: +z (superior) by two spacings, in both other views.
        QVERIFY(std::abs(coronal->crosshair().z - (coronalBefore.z + 2 * spacing)) < 1e-6);
        QVERIFY(std::abs(sagittal->crosshair().z - (coronalBefore.z + 2 * spacing)) < 1e-6);
        QVERIFY(std::abs(coronal->crosshair().x - coronalBefore.x) < 1e-6);
        // Superior is up in coronal and sagittal views: the horizontal line moves up.
        QVERIFY(coronal->crosshairWidgetPos().y() < coronalPosBefore.y() - 0.5);
        QVERIFY(sagittal->crosshairWidgetPos().y() < sagittalPosBefore.y() - 0.5);
        QCOMPARE(coronal->sliceIndex(), 32);  // the coronal slice itself did not move

        // Arrow keys scroll too.
        QTest::keyClick(axial, Qt::Key_Up);
        QCOMPARE(axial->sliceIndex(), index + 3);
        QTest::keyClick(axial, Qt::Key_Down);
        QCOMPARE(axial->sliceIndex(), index + 2);
        // Wheel at the last layer stays there.
        for (int i = 0; i < 80; ++i) sendWheel(axial, c, 120);
        QCOMPARE(axial->sliceIndex(), 63);
        for (int i = 0; i < 61 - index; ++i) sendWheel(axial, c, -120);
        QCOMPARE(axial->sliceIndex(), index + 2);

        // A click in the coronal view sets the point in the other two.
        const QPointF target = coronal->crosshairWidgetPos() + QPointF(-20, 15);
        sendMouse(coronal, QEvent::MouseButtonPress, target, Qt::LeftButton, Qt::LeftButton);
        sendMouse(coronal, QEvent::MouseButtonRelease, target, Qt::LeftButton, Qt::NoButton);
        QVERIFY(axial->sliceIndex() < index + 2);  // lower on screen = inferior
        QVERIFY(sagittal->sliceIndex() < 32);      // left on screen = patient right (-x)
        QVERIFY(std::abs(axial->crosshair().x - coronal->crosshair().x) < 1e-9);
        QVERIFY(std::abs(sagittal->crosshair().z - coronal->crosshair().z) < 1e-9);

        // The 3D marker follows: anterior view, patient right (-x) is on the image left and
        // inferior is down, so the click (left of and below the crosshair) moves it left and down.
        RenderView* view = w.renderView();
        QTRY_VERIFY_WITH_TIMEOUT(frameReady(view, 1), kFrameTimeoutMs);
        const auto markerBefore = view->markerWidgetPos();
        QVERIFY(markerBefore.has_value());
        const QPointF t2 = coronal->crosshairWidgetPos() + QPointF(-20, 15);
        sendMouse(coronal, QEvent::MouseButtonPress, t2, Qt::LeftButton, Qt::LeftButton);
        sendMouse(coronal, QEvent::MouseButtonRelease, t2, Qt::LeftButton, Qt::NoButton);
        const auto markerAfter = view->markerWidgetPos();
        QVERIFY(markerAfter.has_value());
        QVERIFY(markerAfter->x() < markerBefore->x() - 1);
        QVERIFY(markerAfter->y() > markerBefore->y() + 1);
    }

    void rightDragChangesWindowLevelInAllSliceViews() {
        ViewerWindow w;
        w.setErrorDialogsEnabled(false);
        w.resize(700, 520);
        w.setVolume(phantom(32, 4.0), "phantom");
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        SliceView* axial = w.axialView();
        const mpr::WindowLevel before = axial->windowLevel();
        const QPointF c(axial->width() / 2.0, axial->height() / 2.0);
        sendMouse(axial, QEvent::MouseButtonPress, c, Qt::RightButton, Qt::RightButton);
        sendMouse(axial, QEvent::MouseMove, c + QPointF(40, 20), Qt::NoButton, Qt::RightButton);
        sendMouse(axial, QEvent::MouseButtonRelease, c + QPointF(40, 20), Qt::RightButton,
                  Qt::NoButton);
        QVERIFY(axial->windowLevel().window > before.window);  // drag right widens
        QVERIFY(axial->windowLevel().level < before.level);    // drag down lowers the level
        QCOMPARE(w.coronalView()->windowLevel().window, axial->windowLevel().window);
        QCOMPARE(w.sagittalView()->windowLevel().level, axial->windowLevel().level);
    }

    void lucentViewRunsTheViewer() {
#ifdef LUCENT_CLI_PATH
        QProcess p;
        p.start(LUCENT_CLI_PATH, {"view", "--help"});
        QVERIFY(p.waitForStarted(30000));
        QVERIFY(p.waitForFinished(120000));
        QCOMPARE(p.exitCode(), 0);
        QVERIFY(QString::fromLocal8Bit(p.readAllStandardOutput()).contains("--screenshot"));
#else
        QSKIP("the lucent CLI is not built");
#endif
    }

    void unreadableFolderShowsAnErrorAndTheNextDatasetOpens() {
        QTemporaryDir tmp;
        QVERIFY(tmp.isValid());
        const std::string bad = (tmp.path() + "/unreadable").toStdString();
        std::filesystem::create_directories(bad);
        {
            std::ofstream junk(bad + "/slice001.dcm", std::ios::binary);
            junk << "this is not a DICOM file at all, just some bytes";
        }
        const std::string good = (tmp.path() + "/phantom.mha").toStdString();
        QVERIFY(io::writeVolume(*phantom(32, 4.0), good).has_value());

        ViewerWindow w;
        w.setErrorDialogsEnabled(false);
        w.resize(700, 520);
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        QVERIFY(!w.openPath(bad));
        QVERIFY(!w.lastError().empty());
        QVERIFY(w.lastError().find('\n') == std::string::npos);
        QVERIFY(w.statusBar()->currentMessage().contains("unreadable"));
        QVERIFY(!w.volume());
        QVERIFY(!w.openPath(tmp.path().toStdString() + "/does-not-exist.nii"));

        QVERIFY(w.openPath(good));
        QVERIFY(w.lastError().empty());
        QVERIFY(w.volume());
        QCOMPARE(w.volume()->dims().x, std::int64_t(32));
        QCOMPARE(w.axialView()->sliceCount(), 32);
        QTRY_VERIFY_WITH_TIMEOUT(frameReady(w.renderView(), 1), kFrameTimeoutMs);
        QVERIFY(w.renderView()->lastError().empty());

        // The same through the background loader (File > Open, drag and drop).
        w.openPathAsync(bad);
        QTRY_VERIFY_WITH_TIMEOUT(!w.loading(), kFrameTimeoutMs);
        QVERIFY(!w.lastError().empty());
        QCOMPARE(w.volume()->dims().x, std::int64_t(32));  // the loaded volume stays
        const std::string other = (tmp.path() + "/phantom24.mha").toStdString();
        QVERIFY(io::writeVolume(*phantom(24, 5.0), other).has_value());
        w.openPathAsync(other);
        QTRY_VERIFY_WITH_TIMEOUT(!w.loading(), kFrameTimeoutMs);
        QVERIFY(w.lastError().empty());
        QCOMPARE(w.volume()->dims().x, std::int64_t(24));
        QTRY_VERIFY_WITH_TIMEOUT(frameReady(w.renderView(), 1), kFrameTimeoutMs);
    }

    void savedSceneRerendersLikeTheView() {
        QTemporaryDir tmp;
        QVERIFY(tmp.isValid());
        const std::string input = (tmp.path() + "/phantom.mha").toStdString();
        QVERIFY(io::writeVolume(*phantom(48, 4.0), input).has_value());
        const std::string scenePath = (tmp.path() + "/scene.json").toStdString();
        QImage viewImage;
        {
            ViewerWindow w;
            w.setErrorDialogsEnabled(false);
            w.resize(700, 520);
            w.show();
            QVERIFY(QTest::qWaitForWindowExposed(&w));
            QVERIFY(w.openPath(input));
            w.modeBox()->setCurrentIndex(w.modeBox()->findData(QString("composite")));
            w.renderView()->orbit(35, 20, false);
            QTRY_VERIFY_WITH_TIMEOUT(frameReady(w.renderView(), 1), kFrameTimeoutMs);
            viewImage = w.renderView()->image();
            QVERIFY2(w.saveScene(scenePath).has_value(), w.lastError().c_str());
        }
        // What `lucent render --scene` does: load the scene, build it, render.
        auto file = scene::loadSceneFile(scenePath);
        QVERIFY2(file.has_value(), file ? "" : file.error().describe().c_str());
        QCOMPARE(QString::fromStdString(file->inputPath), QString::fromStdString(input));
        auto volume = io::open(file->inputPath);
        QVERIFY(volume.has_value());
        auto setup = render::buildScene(std::make_shared<const Volume>(std::move(volume).value()),
                                        file->render);
        QVERIFY(setup.has_value());
        auto result = render::renderImage(setup->scene, setup->params);
        QVERIFY(result.has_value());
        const auto& img = result->image;
        const QImage cli(img.rgba.data(), img.width, img.height, img.width * 4,
                         QImage::Format_RGBA8888);
        const double db = psnr(cli, viewImage);
        QVERIFY2(db >= 40, qPrintable(QString("PSNR %1 dB").arg(db)));

        // Loading the scene into a fresh window shows the same 3D image.
        ViewerWindow w2;
        w2.setErrorDialogsEnabled(false);
        w2.resize(700, 520);
        w2.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w2));
        QVERIFY2(w2.loadScene(scenePath).has_value(), w2.lastError().c_str());
        QTRY_VERIFY_WITH_TIMEOUT(frameReady(w2.renderView(), 1), kFrameTimeoutMs);
        const double db2 = psnr(w2.renderView()->image(), viewImage);
        QVERIFY2(db2 >= 40, qPrintable(QString("PSNR %1 dB").arg(db2)));
    }

    void folderWithTwoSeriesAsksWhichOne() {
        QTemporaryDir tmp;
        QVERIFY(tmp.isValid());
        const std::string dir = tmp.path().toStdString();
        auto big = phantom(40, 4.0);
        auto small = phantom(24, 6.0);
        if (auto r = io::writeDicomSeries(*big, dir + "/a"); !r)
            QSKIP(r.error().describe().c_str());
        QVERIFY(io::writeDicomSeries(*small, dir + "/b").has_value());
        auto listed = io::listDicomSeries(dir);
        QVERIFY(listed.has_value());
        if (listed->size() != 2)
            QSKIP("the two written series share a SeriesInstanceUID");

        ViewerWindow w;
        w.setErrorDialogsEnabled(false);
        w.resize(700, 520);
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        int asked = 0;
        w.setSeriesChooser(
            [&](const std::vector<io::DicomSeriesSummary>& series) -> std::optional<std::string> {
                ++asked;
                for (const auto& s : series) {
                    if (s.imageCount == 24)
                        return s.seriesInstanceUid;  // the smaller one
                }
                return std::nullopt;
            });
        w.openPathAsync(dir);
        QTRY_VERIFY_WITH_TIMEOUT(!w.loading(), kFrameTimeoutMs);
        QCOMPARE(asked, 1);
        QVERIFY2(w.volume(), w.lastError().c_str());
        QCOMPARE(w.volume()->dims().z, std::int64_t(24));
        // Cancelling the choice keeps what is loaded.
        w.setSeriesChooser([](const auto&) { return std::optional<std::string>(); });
        w.openPathAsync(dir);
        QTRY_VERIFY_WITH_TIMEOUT(!w.loading(),
                                 kFrameTimeoutMs);  // the listing runs on the loader thread
        QCOMPARE(w.volume()->dims().z, std::int64_t(24));
    }

    void opensTheSmallMriHead() {
        const std::string path = sharedData("mri_head_small_mhd/HeadMRVolume.mhd");
        if (!std::filesystem::exists(path))
            QSKIP("shared data mri_head_small_mhd not present");
        ViewerWindow w;
        w.setErrorDialogsEnabled(false);
        w.resize(700, 520);
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        QVERIFY2(w.openPath(path), w.lastError().c_str());
        // SOURCES.md: 48 x 62 x 42, 4 mm isotropic.
        QCOMPARE(w.volume()->dims().x, std::int64_t(48));
        QCOMPARE(w.volume()->dims().y, std::int64_t(62));
        QCOMPARE(w.volume()->dims().z, std::int64_t(42));
        QCOMPARE(w.axialView()->sliceCount(), 42);
        QCOMPARE(w.coronalView()->sliceCount(), 62);
        QCOMPARE(w.sagittalView()->sliceCount(), 48);
        QTRY_VERIFY_WITH_TIMEOUT(frameReady(w.renderView(), 1), kFrameTimeoutMs);
        // Something was rendered: not every pixel is the background.
        const QImage img = w.renderView()->image().convertToFormat(QImage::Format_RGBA8888);
        int lit = 0;
        for (int y = 0; y < img.height(); ++y)
            for (int x = 0; x < img.width(); ++x) lit += qGray(img.pixel(x, y)) > 20;
        QVERIFY(lit > img.width() * img.height() / 50);
    }

    void screenshotWritesAPng() {
        QTemporaryDir tmp;
        QVERIFY(tmp.isValid());
        const QString input = tmp.path() + "/phantom.mha";
        QVERIFY(io::writeVolume(*phantom(48, 4.0), input.toStdString()).has_value());
        const QString out = tmp.path() + "/shot.png";
        QProcess p;
        QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
        env.insert("QT_QPA_PLATFORM", "offscreen");
        p.setProcessEnvironment(env);
        p.start(LUCENT_VIEW_PATH, {input, "--screenshot", out, "--size", "640x480"});
        QVERIFY(p.waitForStarted(30000));
        QVERIFY2(p.waitForFinished(300000), "lucent-view --screenshot did not finish");
        QVERIFY2(p.exitStatus() == QProcess::NormalExit && p.exitCode() == 0,
                 p.readAllStandardError().constData());
        QImage shot(out);
        QVERIFY(!shot.isNull());
        QCOMPARE(shot.size(), QSize(640, 480));

        // A scene file naming the input (as `lucent render --save-scene` writes), MIP mode.
        scene::SceneFile file;
        file.inputPath = input.toStdString();
        file.render.mode = render::RenderMode::Mip;
        auto volume = io::open(input.toStdString());
        QVERIFY(volume.has_value());
        auto setup = render::buildScene(std::make_shared<const Volume>(std::move(volume).value()),
                                        file.render);
        QVERIFY(setup.has_value());
        const QString scenePath = tmp.path() + "/scene.json";
        {
            std::ofstream f(scenePath.toStdString());
            f << scene::sceneToJson(file, *setup);
        }
        const QString out2 = tmp.path() + "/scene.png";
        QProcess r;
        r.setProcessEnvironment(env);
        r.start(LUCENT_VIEW_PATH,
                {"--scene", scenePath, "--screenshot", out2, "--size", "640x480"});
        QVERIFY(r.waitForStarted(30000));
        QVERIFY(r.waitForFinished(300000));
        QVERIFY2(r.exitCode() == 0, r.readAllStandardError().constData());
        QImage sceneShot(out2);
        QCOMPARE(sceneShot.size(), QSize(640, 480));
        QVERIFY(sceneShot != shot);  // MIP instead of the automatic composite preset

        // An unreadable input: exit code 2 and a one-line message.
        QProcess q;
        q.setProcessEnvironment(env);
        q.start(LUCENT_VIEW_PATH,
                {tmp.path() + "/missing.nii", "--screenshot", tmp.path() + "/no.png"});
        QVERIFY(q.waitForStarted(30000));
        QVERIFY(q.waitForFinished(120000));
        QCOMPARE(q.exitCode(), 2);
        // Qt may print its own notes first; the viewer's message is the last line.
        const QStringList lines =
            QString::fromLocal8Bit(q.readAllStandardError()).trimmed().split('\n');
        QVERIFY(lines.last().startsWith("lucent view: "));
        QVERIFY(lines.last().contains("missing.nii"));
        QVERIFY(!QFile::exists(tmp.path() + "/no.png"));
    }

    void panMovesThePointUnderTheMouseWithIt() {
        ViewerWindow w;
        w.setErrorDialogsEnabled(false);
        w.resize(700, 520);
        w.setVolume(phantom(48, 4.0), "phantom");
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        RenderView* view = w.renderView();
        QTRY_VERIFY_WITH_TIMEOUT(frameReady(view, 1), kFrameTimeoutMs);
        const render::Camera before = view->lastCamera();
        // A marker at the focal point (the volume centre): it is at the focal depth, so a pan
        // must move it on screen by exactly the mouse movement.
        view->setMarker(before.focalPoint);
        const auto m0 = view->markerWidgetPos();
        QVERIFY(m0.has_value());
        const QImage imageBefore = view->image();
        const QPointF c(view->width() / 2.0, view->height() / 2.0);

        int frames = view->fullFramesShown();
        drag(view, c, QPointF(30, -20), Qt::LeftButton, Qt::ShiftModifier);
        QCOMPARE(view->azimuthDeg(), 0.0);  // shift+left pans, it does not orbit
        QVERIFY(view->panRightMm() != 0.0);
        QTRY_VERIFY_WITH_TIMEOUT(frameReady(view, frames + 1), kFrameTimeoutMs);
        const render::Camera panned = view->lastCamera();
        // Position and focal point moved together in the view plane; the direction stays.
        QVERIFY(length(panned.forward() - before.forward()) < 1e-9);
        QVERIFY(length(panned.focalPoint - before.focalPoint) > 1.0);
        QVERIFY(std::abs(dot(panned.focalPoint - before.focalPoint, before.forward())) < 1e-6);
        QVERIFY(length((panned.position - before.position) -
                       (panned.focalPoint - before.focalPoint)) < 1e-6);
        auto m1 = view->markerWidgetPos();
        QVERIFY(m1.has_value());
        QVERIFY2(
            std::abs(m1->x() - (m0->x() + 30)) < 0.5 && std::abs(m1->y() - (m0->y() - 20)) < 0.5,
            qPrintable(QString("marker %1,%2 -> %3,%4")
                           .arg(m0->x())
                           .arg(m0->y())
                           .arg(m1->x())
                           .arg(m1->y())));
        QVERIFY(differingFraction(imageBefore, view->image()) > 0.01);

        // Middle-drag pans too: back by the same amount.
        frames = view->fullFramesShown();
        drag(view, c, QPointF(-30, 20), Qt::MiddleButton, Qt::NoModifier);
        QTRY_VERIFY_WITH_TIMEOUT(frameReady(view, frames + 1), kFrameTimeoutMs);
        m1 = view->markerWidgetPos();
        QVERIFY(std::abs(m1->x() - m0->x()) < 0.5 && std::abs(m1->y() - m0->y()) < 0.5);

        // Reset clears the pan (double-click on the view).
        drag(view, c, QPointF(25, 25), Qt::MiddleButton, Qt::NoModifier);
        QVERIFY(view->panRightMm() != 0.0);
        frames = view->fullFramesShown();
        QTest::mouseDClick(view, Qt::LeftButton, Qt::NoModifier, c.toPoint());
        QCOMPARE(view->panRightMm(), 0.0);
        QCOMPARE(view->panUpMm(), 0.0);
        QTRY_VERIFY_WITH_TIMEOUT(frameReady(view, frames + 1), kFrameTimeoutMs);
        QVERIFY(length(view->lastCamera().focalPoint - before.focalPoint) < 1e-6);
    }

    void coarseFramesKeepUpWithAStreamOfMouseMoves() {
        ViewerWindow w;
        w.setErrorDialogsEnabled(false);
        w.resize(1200, 900);
        w.setVolume(phantom(160, 1.2), "phantom");
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        RenderView* view = w.renderView();
        QTRY_VERIFY_WITH_TIMEOUT(frameReady(view, 1), kFrameTimeoutMs);
        const int before = view->framesShown();
        const int fullBefore = view->fullFramesShown();
        // A stream of moves 2 ms apart with no event processing in between (a busy UI thread):
        // a coarse frame in flight is not cancelled by the next move, and a finished one is
        // shown even though newer moves came in meanwhile. If every request cancelled the
        // previous one only the frame of the last move would ever be shown.
        const QPointF c(view->width() / 2.0, view->height() / 2.0);
        sendMouse(view, QEvent::MouseButtonPress, c, Qt::LeftButton, Qt::LeftButton);
        for (int i = 1; i <= 100; ++i) {
            sendMouse(view, QEvent::MouseMove, c + QPointF(i, 0), Qt::NoButton, Qt::LeftButton);
            std::this_thread::sleep_for(std::chrono::milliseconds(2));
        }
        QTRY_VERIFY_WITH_TIMEOUT(view->latestShown(), kFrameTimeoutMs);
        // (The refine timer may have asked for a full frame meanwhile on a slow machine.)
        const int coarseShown =
            (view->framesShown() - before) - (view->fullFramesShown() - fullBefore);
        sendMouse(view, QEvent::MouseButtonRelease, c + QPointF(100, 0), Qt::LeftButton,
                  Qt::NoButton);
        QVERIFY2(coarseShown >= 2, qPrintable(QString("%1 coarse frames shown").arg(coarseShown)));
        QTRY_VERIFY_WITH_TIMEOUT(frameReady(view, fullBefore + 1), kFrameTimeoutMs);
        QVERIFY(view->coarseDownscale() >= 2 && view->coarseDownscale() <= 8);
    }

    void standardViewButtonsPointTheCamera() {
        ViewerWindow w;
        w.setErrorDialogsEnabled(false);
        w.resize(700, 520);
        w.setVolume(phantom(32, 4.0), "phantom");
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        RenderView* view = w.renderView();
        QTRY_VERIFY_WITH_TIMEOUT(frameReady(view, 1), kFrameTimeoutMs);
        view->orbit(40, 15, false);
        // camera.h: the anterior camera stands in front of the face (-y) looking towards +y;
        // left: at the patient's left (+x) looking towards -x; superior: above, looking down.
        const std::pair<const char*, Vec3d> expected[] = {
            {"anterior", {0, 1, 0}}, {"posterior", {0, -1, 0}}, {"left", {-1, 0, 0}},
            {"right", {1, 0, 0}},    {"superior", {0, 0, -1}},  {"inferior", {0, 0, 1}}};
        for (const auto& [name, forward] : expected) {
            QAbstractButton* b = w.standardViewButton(name);
            QVERIFY2(b, name);
            QVERIFY(b->isVisible());
            const int frames = view->fullFramesShown();
            QTest::mouseClick(b, Qt::LeftButton);
            QCOMPARE(view->azimuthDeg(), 0.0);
            QCOMPARE(view->elevationDeg(), 0.0);
            QTRY_VERIFY_WITH_TIMEOUT(frameReady(view, frames + 1), kFrameTimeoutMs);
            const Vec3d f = view->lastCamera().forward();
            QVERIFY2(
                dot(f, forward) > 0.9999,
                qPrintable(QString("%1: forward %2 %3 %4").arg(name).arg(f.x).arg(f.y).arg(f.z)));
        }
        QVERIFY(w.standardViewButton("oblique") == nullptr);
    }

    void everyViewMaximisesAndRestores() {
        ViewerWindow w;
        w.setErrorDialogsEnabled(false);
        w.resize(1000, 700);
        w.setVolume(phantom(32, 4.0), "phantom");
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        QWidget* views[] = {w.renderView(), w.axialView(), w.coronalView(), w.sagittalView()};
        QSize grid[4];
        for (int i = 0; i < 4; ++i) grid[i] = views[i]->size();
        for (int i = 0; i < 4; ++i) {
            QWidget* v = views[i];
            v->setFocus();
            QTest::keyClick(v, Qt::Key_F11);
            QCOMPARE(w.maximisedView(), v);
            for (QWidget* other : views) QCOMPARE(other->isVisible(), other == v);
            // It fills the grid: about twice the width and height of its grid cell.
            QTRY_VERIFY2(v->width() > 1.9 * grid[i].width() && v->height() > 1.9 * grid[i].height(),
                         qPrintable(QString("view %1: %2x%3 in the grid, %4x%5 maximised")
                                        .arg(i)
                                        .arg(grid[i].width())
                                        .arg(grid[i].height())
                                        .arg(v->width())
                                        .arg(v->height())));
            QTest::keyClick(v, Qt::Key_F11);  // again: back to the grid
            QVERIFY(w.maximisedView() == nullptr);
            for (QWidget* other : views) QVERIFY(other->isVisible());
            QTRY_COMPARE(v->size(), grid[i]);
        }
        // A double-click maximises a slice view; the 3D view's button and toggleMaximised too.
        QTest::mouseDClick(w.sagittalView(), Qt::LeftButton);
        QCOMPARE(w.maximisedView(), static_cast<QWidget*>(w.sagittalView()));
        w.toggleMaximised(w.renderView());
        QCOMPARE(w.maximisedView(), static_cast<QWidget*>(w.renderView()));
        QVERIFY(!w.sagittalView()->isVisible() && w.renderView()->isVisible());
        w.toggleMaximised(nullptr);
        for (QWidget* other : views) QVERIFY(other->isVisible());
    }

    void exportsTheIsosurfaceAsAMesh() {
        QTemporaryDir tmp;
        QVERIFY(tmp.isValid());
        ViewerWindow w;
        w.setErrorDialogsEnabled(false);
        w.resize(700, 520);
        const std::string dir = tmp.path().toStdString();
        QVERIFY(!w.exportMesh(dir + "/none.stl", 300).has_value());  // no volume yet
        w.setVolume(phantom(48, 4.0), "phantom");
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));

        // The default: the automatic CT preset's opaque (bone) surface, inside the HU range.
        const double iso = w.defaultIsoValue();
        const ValueRange range = w.volume()->range();
        QVERIFY2(iso > range.min && iso < range.max, qPrintable(QString("iso %1").arg(iso)));
        const std::string stl = dir + "/bone.stl";
        auto n = w.exportMesh(stl, iso);
        QVERIFY2(n.has_value(), n ? "" : n.error().describe().c_str());
        QVERIFY(*n > 0);
        const auto stlCount = stlTriangles(stl);
        QVERIFY2(stlCount.has_value(), "STL size does not match its triangle count");
        QCOMPARE(std::size_t(*stlCount), *n);

        // The isosurface mode's value wins over the preset.
        render::RenderOptions o = w.renderView()->baseOptions();
        o.isoValues = {-200};
        w.renderView()->setBaseOptions(o);
        QCOMPARE(w.defaultIsoValue(), -200.0);

        // Errors: an unknown extension and an iso value above the data, and no file is left.
        auto bad = w.exportMesh(dir + "/mesh.xyz", iso);
        QVERIFY(!bad.has_value());
        QVERIFY(bad.error().describe().find("mesh.xyz") != std::string::npos);
        QVERIFY(!w.exportMesh(dir + "/high.stl", range.max + 100).has_value());
        QVERIFY(!std::filesystem::exists(dir + "/high.stl"));
        QVERIFY(!std::filesystem::exists(dir + "/mesh.xyz"));

        // In the background (File > Export): PLY, with the outcome in the status bar.
        const std::string ply = dir + "/skin.ply";
        w.exportMeshAsync(ply, -200);
        QVERIFY(w.exporting());
        QTRY_VERIFY_WITH_TIMEOUT(!w.exporting(), kFrameTimeoutMs);
        QVERIFY2(w.lastError().empty(), w.lastError().c_str());
        QVERIFY(w.statusBar()->currentMessage().contains("exported"));
        const auto faces = plyFaces(ply);
        QVERIFY(faces.has_value());
        QVERIFY(*faces > 0);
        // A failing background export leaves an error line and the app usable.
        w.exportMeshAsync(dir + "/none.obj", range.max + 100);
        QTRY_VERIFY_WITH_TIMEOUT(!w.exporting(), kFrameTimeoutMs);
        QVERIFY(!w.lastError().empty());
        QVERIFY(w.lastError().find('\n') == std::string::npos);
        QVERIFY(!std::filesystem::exists(dir + "/none.obj"));
    }

    void exportsAMeshOfTheSmallMriHead() {
        const std::string path = sharedData("mri_head_small_mhd/HeadMRVolume.mhd");
        if (!std::filesystem::exists(path))
            QSKIP("shared data mri_head_small_mhd not present");
        QTemporaryDir tmp;
        QVERIFY(tmp.isValid());
        ViewerWindow w;
        w.setErrorDialogsEnabled(false);
        w.resize(700, 520);
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        QVERIFY2(w.openPath(path), w.lastError().c_str());
        // SOURCES.md: uint8 0..255; 100 lies inside, so there is a surface.
        const std::string obj = (tmp.path() + "/head.obj").toStdString();
        auto n = w.exportMesh(obj, 100);
        QVERIFY2(n.has_value(), n ? "" : n.error().describe().c_str());
        std::ifstream f(obj);
        std::string line;
        std::size_t faces = 0;
        while (std::getline(f, line)) faces += line.rfind("f ", 0) == 0;
        QVERIFY(faces > 0);
        QCOMPARE(faces, *n);
    }

    void draggingATransferFunctionPointChangesTheOpacityAndThe3DImage() {
        const std::string path = sharedData(kSmallMri);
        if (!std::filesystem::exists(path))
            QSKIP("shared data mri_head_small_mhd not present");
        ViewerWindow w;
        QVERIFY2(showWithFile(w, path), w.lastError().c_str());
        RenderView* view = w.renderView();
        TfEditor* editor = w.appearancePanel()->tfEditor();
        QTRY_VERIFY_WITH_TIMEOUT(frameReady(view, 1) && editor->hasHistogram(), kFrameTimeoutMs);
        QVERIFY(view->lastError().empty());
        // The axis is the value range SOURCES.md gives; the histogram holds every voxel.
        QCOMPARE(editor->domainLower(), 0.0);
        QCOMPARE(editor->domainUpper(), 255.0);
        QVERIFY(!w.appearancePanel()->appearanceEdited());
        QVERIFY(!view->baseOptions().appearance.has_value());

        const int i = innerVisiblePoint(editor);
        QVERIFY(i > 0);
        const auto before = editor->opacity().points();
        const QImage imageBefore = view->image();
        const int frames = view->fullFramesShown();
        const int framesAll = view->framesShown();
        // Drag the point up to opacity 0.9 (and a few pixels right): y is opacity, x is value.
        const QRectF plot = editor->plotRect();
        const QPointF from = editor->opacityPointPos(i);
        const QPointF to(from.x() + 3, plot.bottom() - 0.9 * plot.height());
        dragMouse(editor, from, to, 8);
        const auto after = editor->opacity().points();
        QCOMPARE(after.size(), before.size());
        QVERIFY2(std::abs(after[std::size_t(i)].y - 0.9) < 0.02,
                 qPrintable(QString("opacity %1").arg(after[std::size_t(i)].y)));
        QVERIFY(after[std::size_t(i)].x > before[std::size_t(i)].x);
        QVERIFY(after[std::size_t(i)].x >
                after[std::size_t(i) - 1].x);  // still between its neighbours
        QVERIFY(after[std::size_t(i)].x < after[std::size_t(i) + 1].x);
        // The render options carry the edited curve inline.
        QVERIFY(w.appearancePanel()->appearanceEdited());
        QVERIFY(view->baseOptions().appearance.has_value());
        QVERIFY(view->baseOptions().appearance->scalarOpacity == editor->opacity());
        QCOMPARE(view->baseOptions().shiftHu, 0.0);

        QTRY_VERIFY_WITH_TIMEOUT(frameReady(view, frames + 1), kFrameTimeoutMs);
        QVERIFY(view->lastError().empty());
        QVERIFY(view->framesShown() > framesAll);
        const double changed = differingFraction(imageBefore, view->image());
        QVERIFY2(changed > 0.01, qPrintable(QString("%1 of the pixels changed").arg(changed)));

        // A point dragged far past its neighbour stops before it (the order is kept).
        const QPointF p2 = editor->opacityPointPos(i);
        dragMouse(editor, p2, QPointF(plot.right() + 50, plot.top() - 50), 4);
        const auto clamped = editor->opacity().points();
        QCOMPARE(clamped.size(), before.size());
        QVERIFY(clamped[std::size_t(i)].x < clamped[std::size_t(i) + 1].x);
        QCOMPARE(clamped[std::size_t(i)].y, 1.0);

        // Changing the shift reloads the curves from the preset, shifted.
        w.appearancePanel()->shiftBox()->setValue(20);
        QVERIFY(!w.appearancePanel()->appearanceEdited());
        QCOMPARE(editor->opacity().points().size(), before.size());
        QVERIFY(std::abs(editor->opacity().points()[std::size_t(i)].x -
                         (before[std::size_t(i)].x + 20)) < 1e-9);
        QCOMPARE(editor->opacity().points()[std::size_t(i)].y, before[std::size_t(i)].y);
        QCOMPARE(view->baseOptions().shiftHu, 20.0);
        QVERIFY(!view->baseOptions().appearance.has_value());
        // And a preset change reloads them from that preset.
        w.presetBox()->setCurrentIndex(w.presetBox()->findData(QString("mr-default")));
        auto mr = transfer::loadPreset("mr-default");
        QVERIFY(mr.has_value());
        QCOMPARE(editor->opacity().points().size(), mr->scalarOpacity.points().size());
        QTRY_VERIFY_WITH_TIMEOUT(frameReady(view, 1) && view->latestShown(), kFrameTimeoutMs);
        QVERIFY(view->lastError().empty());
    }

    void transferFunctionPointsAndColourStopsAreAddedAndRemovedByMouse() {
        const std::string path = sharedData(kSmallMri);
        if (!std::filesystem::exists(path))
            QSKIP("shared data mri_head_small_mhd not present");
        ViewerWindow w;
        QVERIFY2(showWithFile(w, path), w.lastError().c_str());
        TfEditor* editor = w.appearancePanel()->tfEditor();
        RenderView* view = w.renderView();
        const std::size_t n = editor->opacity().points().size();
        QVERIFY(n >= 3);
        const QRectF plot = editor->plotRect();

        // A click on empty space (10% in from the left, 70% up) adds a point there.
        const QPointF empty(plot.left() + 0.1 * plot.width(), plot.bottom() - 0.7 * plot.height());
        clickMouse(editor, empty, Qt::LeftButton);
        QCOMPARE(editor->opacity().points().size(), n + 1);
        const double value = 0.1 * 255;  // the domain is 0..255
        int added = -1;
        for (int k = 0; k < int(n + 1); ++k) {
            if (std::abs(editor->opacity().points()[std::size_t(k)].x - value) <
                255.0 / plot.width())
                added = k;
        }
        QVERIFY(added >= 0);
        QVERIFY(std::abs(editor->opacity().points()[std::size_t(added)].y - 0.7) < 0.02);
        QCOMPARE(view->baseOptions().appearance->scalarOpacity.points().size(), n + 1);
        // A right click on it removes it.
        clickMouse(editor, editor->opacityPointPos(added), Qt::RightButton);
        QCOMPARE(editor->opacity().points().size(), n);
        QCOMPARE(view->baseOptions().appearance->scalarOpacity.points().size(), n);
        // So does a double click.
        clickMouse(editor, empty, Qt::LeftButton);
        QCOMPARE(editor->opacity().points().size(), n + 1);
        sendMouse(editor, QEvent::MouseButtonDblClick, empty, Qt::LeftButton, Qt::LeftButton);
        sendMouse(editor, QEvent::MouseButtonRelease, empty, Qt::LeftButton, Qt::NoButton);
        QCOMPARE(editor->opacity().points().size(), n);
        // Removing stops at two points.
        for (int round = 0; round < 10; ++round) {
            for (int k = 0; k < int(editor->opacity().points().size()); ++k) {
                if (editor->opacityPointVisible(k)) {
                    clickMouse(editor, editor->opacityPointPos(k), Qt::RightButton);
                    break;
                }
            }
        }
        QCOMPARE(editor->opacity().points().size(), std::size_t(2));

        // Colour stops: a click on the strip adds one, a double click picks its colour, a right
        // click removes it.
        editor->pickColor = [](const QColor&) { return std::optional<QColor>(QColor(255, 0, 0)); };
        const std::size_t c = editor->color().points().size();
        const QRectF strip = editor->stripRect();
        const QPointF onStrip(strip.left() + 0.93 * strip.width(), strip.center().y());
        clickMouse(editor, onStrip, Qt::LeftButton);
        QCOMPARE(editor->color().points().size(), c + 1);
        int stop = -1;
        for (int k = 0; k < int(c + 1); ++k) {
            if (std::abs(editor->colorStopPos(k).x() - onStrip.x()) < 1.0)
                stop = k;
        }
        QVERIFY(stop >= 0);
        sendMouse(editor, QEvent::MouseButtonDblClick, onStrip, Qt::LeftButton, Qt::LeftButton);
        sendMouse(editor, QEvent::MouseButtonRelease, onStrip, Qt::LeftButton, Qt::NoButton);
        const auto red = editor->color().points()[std::size_t(stop)].rgb;
        QCOMPARE(red[0], 1.0);
        QCOMPARE(red[1], 0.0);
        QVERIFY(view->baseOptions().appearance->color == editor->color());
        // Dragging the stop left moves it to smaller values.
        const double x0 = editor->color().points()[std::size_t(stop)].x;
        dragMouse(editor, editor->colorStopPos(stop), editor->colorStopPos(stop) - QPointF(4, 0),
                  2);
        QVERIFY(editor->color().points()[std::size_t(stop)].x < x0);
        clickMouse(editor, editor->colorStopPos(stop), Qt::RightButton);
        QCOMPARE(editor->color().points().size(), c);
        QTRY_VERIFY_WITH_TIMEOUT(frameReady(view, 1) && view->latestShown(), kFrameTimeoutMs);
        QVERIFY(view->lastError().empty());
    }

    void lightingQualityCropAndPlanesChangeTheRenderOptions() {
        const std::string path = sharedData(kSmallMri);
        if (!std::filesystem::exists(path))
            QSKIP("shared data mri_head_small_mhd not present");
        ViewerWindow w;
        QVERIFY2(showWithFile(w, path), w.lastError().c_str());
        AppearancePanel* panel = w.appearancePanel();
        RenderView* view = w.renderView();
        QTRY_VERIFY_WITH_TIMEOUT(frameReady(view, 1), kFrameTimeoutMs);

        // Crop to the first half of x (48 voxels: 0..23): a visibly different image.
        const QImage uncropped = view->image();
        int frames = view->fullFramesShown();
        QCOMPARE(panel->cropSlider(0, true)->maximum(), 47);
        QCOMPARE(panel->cropSlider(2, true)->value(), 41);
        panel->cropSlider(0, true)->setValue(23);
        QVERIFY(view->baseOptions().crop.has_value());
        const render::CropBox box = *view->baseOptions().crop;
        QCOMPARE(box.lower.x, std::int64_t(0));
        QCOMPARE(box.upper.x, std::int64_t(23));
        QCOMPARE(box.upper.y, std::int64_t(61));
        QCOMPARE(box.upper.z, std::int64_t(41));
        QTRY_VERIFY_WITH_TIMEOUT(frameReady(view, frames + 1), kFrameTimeoutMs);
        QVERIFY(view->lastError().empty());
        const double changed = differingFraction(uncropped, view->image());
        QVERIFY2(changed > 0.05, qPrintable(QString("%1 of the pixels changed").arg(changed)));
        // The lower end cannot pass the upper one.
        panel->cropSlider(0, false)->setValue(30);
        QCOMPARE(view->baseOptions().crop->lower.x, std::int64_t(30));
        QCOMPARE(view->baseOptions().crop->upper.x, std::int64_t(30));
        panel->cropSlider(0, false)->setValue(0);
        panel->cropSlider(0, true)->setValue(47);
        QVERIFY(!view->baseOptions().crop.has_value());  // the whole volume again

        // Lighting: the sliders override the appearance's shading terms.
        panel->lightingSlider(0)->setValue(50);
        panel->lightingSlider(1)->setValue(30);
        panel->lightingSlider(2)->setValue(80);
        panel->lightingSlider(3)->setValue(40);
        const render::RenderOptions lit = view->baseOptions();
        QVERIFY(lit.ambient && std::abs(*lit.ambient - 0.5) < 1e-12);
        QVERIFY(lit.diffuse && std::abs(*lit.diffuse - 0.3) < 1e-12);
        QVERIFY(lit.specular && std::abs(*lit.specular - 0.8) < 1e-12);
        QVERIFY(lit.specularPower && std::abs(*lit.specularPower - 40) < 1e-12);
        panel->shadingBox()->setChecked(false);
        QVERIFY(view->baseOptions().noShade);
        panel->shadingBox()->setChecked(true);
        QVERIFY(!view->baseOptions().noShade);

        // Quality: the default is the renderer's (half the 4 mm spacing); two steps right halve
        // the distance, two steps left double it.
        QCOMPARE(panel->qualitySlider()->value(), 4);
        QCOMPARE(view->baseOptions().sampleDistanceMm, 0.0);
        panel->qualitySlider()->setValue(6);
        QVERIFY(std::abs(view->baseOptions().sampleDistanceMm - 1.0) < 1e-9);
        panel->qualitySlider()->setValue(2);
        QVERIFY(std::abs(view->baseOptions().sampleDistanceMm - 4.0) < 1e-9);

        // The planes in 3D, through the crosshair.
        QVERIFY(panel->planesBox()->isEnabled());
        panel->planesBox()->setChecked(true);
        QVERIFY(view->baseOptions().planes);
        QVERIFY(view->baseOptions().planesPointMm.has_value());
        QVERIFY(length(*view->baseOptions().planesPointMm - w.axialView()->crosshair()) < 1e-9);
        frames = view->fullFramesShown();
        QTRY_VERIFY_WITH_TIMEOUT(frameReady(view, frames + 1), kFrameTimeoutMs);
        QVERIFY2(view->lastError().empty(), view->lastError().c_str());
        // MIP cannot show them: the box is disabled and the options leave them out.
        w.modeBox()->setCurrentIndex(w.modeBox()->findData(QString("mip")));
        QVERIFY(!panel->planesBox()->isEnabled());
        QVERIFY(!view->baseOptions().planes);

        // Isosurface mode: per-surface value, colour and opacity, carried inline.
        w.modeBox()->setCurrentIndex(w.modeBox()->findData(QString("isosurface")));
        QVERIFY(panel->isoSurfaceBox()->count() >= 1);
        panel->pickColor = [](const QColor&) { return std::optional<QColor>(QColor(0, 0, 255)); };
        panel->isoColorButton()->click();
        panel->isoOpacitySlider()->setValue(40);
        panel->isoValueSlider()->setValue(600);  // 60% along 0..255
        const render::RenderOptions iso = view->baseOptions();
        QVERIFY(iso.appearance.has_value());
        const auto& surface =
            iso.appearance->isosurfaces.at(std::size_t(panel->isoSurfaceBox()->currentIndex()));
        QCOMPARE(surface.rgb[2], 1.0);
        QCOMPARE(surface.rgb[0], 0.0);
        QVERIFY(std::abs(surface.opacity - 0.4) < 1e-12);
        QVERIFY(std::abs(surface.value - 153.0) < 1e-9);
        frames = view->fullFramesShown();
        QTRY_VERIFY_WITH_TIMEOUT(frameReady(view, frames + 1), kFrameTimeoutMs);
        QVERIFY2(view->lastError().empty(), view->lastError().c_str());
    }

    void sceneSavedAfterATransferFunctionEditRerendersWithLucentRender() {
        const std::string path = sharedData(kSmallMri);
        if (!std::filesystem::exists(path))
            QSKIP("shared data mri_head_small_mhd not present");
        QTemporaryDir tmp;
        QVERIFY(tmp.isValid());
        const std::string scenePath = (tmp.path() + "/scene.json").toStdString();
        QImage viewImage;
        transfer::PiecewiseFunction edited;
        {
            ViewerWindow w;
            w.setErrorDialogsEnabled(false);
            w.resize(1000, 700);
            w.show();
            QVERIFY(QTest::qWaitForWindowExposed(&w));
            QVERIFY2(w.openPath(path), w.lastError().c_str());
            TfEditor* editor = w.appearancePanel()->tfEditor();
            const int i = innerVisiblePoint(editor);
            QVERIFY(i > 0);
            const QRectF plot = editor->plotRect();
            const QPointF from = editor->opacityPointPos(i);
            dragMouse(editor, from, QPointF(from.x() - 5, plot.bottom() - 0.8 * plot.height()), 5);
            // A colour stop moved too.
            const QPointF stop = editor->colorStopPos(int(editor->color().points().size()) - 1);
            dragMouse(editor, stop, stop - QPointF(30, 0), 3);
            edited = editor->opacity();
            w.renderView()->orbit(30, 15, false);
            QTRY_VERIFY_WITH_TIMEOUT(frameReady(w.renderView(), 1), kFrameTimeoutMs);
            QVERIFY(w.renderView()->lastError().empty());
            viewImage = w.renderView()->image();
            QVERIFY2(w.saveScene(scenePath).has_value(), w.lastError().c_str());
        }
        // The scene holds the edited curve.
        auto file = scene::loadSceneFile(scenePath);
        QVERIFY2(file.has_value(), file ? "" : file.error().describe().c_str());
        const render::RenderOptions* options = &file->render;
        QVERIFY(options->appearance.has_value());
        const auto& saved = options->appearance->scalarOpacity.points();
        QCOMPARE(saved.size(), edited.points().size());
        for (std::size_t k = 0; k < saved.size(); ++k) {
            QVERIFY(std::abs(saved[k].x - edited.points()[k].x) < 1e-9);
            QVERIFY(std::abs(saved[k].y - edited.points()[k].y) < 1e-9);
        }

        QImage cli;
#ifdef LUCENT_CLI_PATH
        const QString out = tmp.path() + "/cli.png";
        QProcess p;
        p.start(LUCENT_CLI_PATH,
                {"render", "--scene", QString::fromStdString(scenePath), "-o", out});
        QVERIFY(p.waitForStarted(30000));
        QVERIFY2(p.waitForFinished(300000), "lucent render --scene did not finish");
        QVERIFY2(p.exitStatus() == QProcess::NormalExit && p.exitCode() == 0,
                 p.readAllStandardError().constData());
        cli = QImage(out);
#else
        auto volume = io::open(file->inputPath);
        QVERIFY(volume.has_value());
        auto setup =
            render::buildScene(std::make_shared<const Volume>(std::move(volume).value()), *options);
        QVERIFY(setup.has_value());
        auto result = render::renderImage(setup->scene, setup->params);
        QVERIFY(result.has_value());
        const auto& img = result->image;
        cli = QImage(img.rgba.data(), img.width, img.height, img.width * 4, QImage::Format_RGBA8888)
                  .copy();
#endif
        QVERIFY(!cli.isNull());
        QCOMPARE(cli.size(), viewImage.size());
        const double db = psnr(cli, viewImage);
        QVERIFY2(db >= 40, qPrintable(QString("PSNR %1 dB").arg(db)));

        // Loading the scene shows the edited curve in the editor and the same 3D image.
        ViewerWindow w2;
        w2.setErrorDialogsEnabled(false);
        w2.resize(1000, 700);
        w2.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w2));
        QVERIFY2(w2.loadScene(scenePath).has_value(), w2.lastError().c_str());
        QVERIFY(w2.appearancePanel()->appearanceEdited());
        QCOMPARE(w2.appearancePanel()->tfEditor()->opacity().points().size(),
                 edited.points().size());
        QTRY_VERIFY_WITH_TIMEOUT(frameReady(w2.renderView(), 1), kFrameTimeoutMs);
        const double db2 = psnr(w2.renderView()->image(), viewImage);
        QVERIFY2(db2 >= 40, qPrintable(QString("PSNR %1 dB").arg(db2)));
    }

    // File > Save screenshot / Save 3D view image: the window as on screen, or the 3D view's
    // rendered frame; an unwritable path gives an error and no file.
    void screenshotsOfTheWindowAndTheThreeDView() {
        ViewerWindow w;
        w.setErrorDialogsEnabled(false);
        w.resize(760, 560);
        w.setVolume(phantom(48, 4.0), "phantom");
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        QTRY_VERIFY_WITH_TIMEOUT(frameReady(w.renderView(), 1), kFrameTimeoutMs);
        QTemporaryDir tmp;
        QVERIFY(tmp.isValid());
        const std::string windowPng = (tmp.path() + "/window.png").toStdString();
        const std::string viewPng = (tmp.path() + "/view.png").toStdString();
        QVERIFY(w.saveScreenshot(windowPng, ViewerWindow::Screenshot::Window).has_value());
        QVERIFY(w.saveScreenshot(viewPng, ViewerWindow::Screenshot::View3d).has_value());
        const QImage window(QString::fromStdString(windowPng)),
            view(QString::fromStdString(viewPng));
        QCOMPARE(window.size(), w.size());
        QCOMPARE(view.size(), w.renderView()->image().size());
        QVERIFY(differingFraction(view, w.renderView()->image()) == 0.0);
        QVERIFY(view.size() != window.size());
        const std::string bad = (tmp.path() + "/missing-folder/x.png").toStdString();
        const auto failed = w.saveScreenshot(bad, ViewerWindow::Screenshot::View3d);
        QVERIFY(!failed.has_value());
        QVERIFY(failed.error().describe().find("x.png") != std::string::npos);
        QVERIFY(!QFile::exists(QString::fromStdString(bad)));
    }
    // ---- per-volume state (issue 18, defects 1, 2, 3, 5, 9) and the side column's wheel (4)

    // After Load scene, the next volume opens with its own default camera, as in a fresh
    // window, and Reset / double-click go back to that camera, not to the scene's.
    void aSceneCameraDoesNotStickToTheNextVolume() {
        QTemporaryDir tmp;
        QVERIFY(tmp.isValid());
        const std::string first = (tmp.path() + "/small.mha").toStdString();
        const std::string second = (tmp.path() + "/big.mha").toStdString();
        QVERIFY(io::writeVolume(*phantom(32, 3.0), first).has_value());
        QVERIFY(io::writeVolume(*phantom(48, 5.0), second).has_value());
        const std::string scenePath = (tmp.path() + "/scene.json").toStdString();
        {
            ViewerWindow w;
            QVERIFY(showWithFile(w, first));
            w.renderView()->orbit(70, 30, false);
            QTRY_VERIFY_WITH_TIMEOUT(frameReady(w.renderView(), 1), kFrameTimeoutMs);
            QVERIFY(w.saveScene(scenePath).has_value());
        }
        ViewerWindow fresh;
        QVERIFY(showWithFile(fresh, second));
        QTRY_VERIFY_WITH_TIMEOUT(frameReady(fresh.renderView(), 1), kFrameTimeoutMs);
        const render::Camera reference = fresh.renderView()->lastCamera();

        ViewerWindow w;
        QVERIFY(showWithFile(w, first));
        QVERIFY(w.loadScene(scenePath).has_value());
        QTRY_VERIFY_WITH_TIMEOUT(frameReady(w.renderView(), 1), kFrameTimeoutMs);
        QVERIFY(w.renderView()->baseOptions().camera.has_value());  // the scene's camera
        QVERIFY(w.openPath(second));
        RenderView* view = w.renderView();
        QTRY_VERIFY_WITH_TIMEOUT(frameReady(view, 1), kFrameTimeoutMs);
        QVERIFY(!view->baseOptions().camera.has_value());
        QVERIFY2(length(view->lastCamera().position - reference.position) < 1e-6,
                 qPrintable(QString("camera %1 mm from the fresh window's")
                                .arg(length(view->lastCamera().position - reference.position))));
        const double db = psnr(view->image(), fresh.renderView()->image());
        QVERIFY2(db >= 40, qPrintable(QString("PSNR %1 dB against a fresh window").arg(db)));
        // Orbit, then double-click: back to this volume's default camera.
        drag(view, QPointF(view->width() / 2.0, view->height() / 2.0), QPointF(60, 20),
             Qt::LeftButton, Qt::NoModifier);
        QVERIFY(view->azimuthDeg() != 0);
        const int frames = view->fullFramesShown();
        sendMouse(view, QEvent::MouseButtonDblClick, QPointF(20, 20), Qt::LeftButton,
                  Qt::LeftButton);
        QTRY_VERIFY_WITH_TIMEOUT(frameReady(view, frames + 1), kFrameTimeoutMs);
        QVERIFY(length(view->lastCamera().position - reference.position) < 1e-6);
    }

    // A CT in brain window, us-fetal, MIP and orbited, with the axial view maximised; then an
    // MR (NIfTI, positive values) opens as in a fresh window: default W/L (its full range),
    // automatic -> mr-default, preset default mode, default camera; the layout stays.
    void openingAVolumeResetsWhatBelongsToTheVolumeAndKeepsTheLayout() {
        QTemporaryDir tmp;
        QVERIFY(tmp.isValid());
        const std::string ct = (tmp.path() + "/ct.mha").toStdString();
        QVERIFY(io::writeVolume(*phantom(40, 4.0), ct).has_value());
        // The phantom shifted to non-negative values, as NIfTI (no modality tag).
        auto mr = Volume::create(phantom(40, 4.0)->geometry(), VoxelType::Int16);
        QVERIFY(mr.has_value());
        {
            auto source = phantom(40, 4.0);
            for (std::int64_t k = 0; k < 40; ++k)
                for (std::int64_t j = 0; j < 40; ++j)
                    for (std::int64_t i = 0; i < 40; ++i)
                        mr->setValue(i, j, k, source->value(i, j, k) + 1000);
        }
        const std::string mrPath = (tmp.path() + "/mr.nii").toStdString();
        QVERIFY(io::writeVolume(*mr, mrPath).has_value());

        ViewerWindow w;
        QVERIFY(showWithFile(w, ct));
        QTRY_VERIFY_WITH_TIMEOUT(frameReady(w.renderView(), 1), kFrameTimeoutMs);
        QCOMPARE(w.axialView()->windowLevel().window, 400.0);  // CT: W400 L40 by default
        w.windowBox()->setCurrentIndex(w.windowBox()->findData(QString("brain")));
        QCOMPARE(w.axialView()->windowLevel().window, 80.0);
        w.presetBox()->setCurrentIndex(w.presetBox()->findData(QString("us-fetal")));
        w.modeBox()->setCurrentIndex(w.modeBox()->findData(QString("mip")));
        w.appearancePanel()->shiftBox()->setValue(50);
        drag(w.renderView(), QPointF(100, 100), QPointF(50, 30), Qt::LeftButton, Qt::NoModifier);
        QVERIFY(w.renderView()->azimuthDeg() != 0);
        w.toggleMaximised(w.axialView());

        QVERIFY(w.openPath(mrPath));
        QCOMPARE(w.maximisedView(), static_cast<QWidget*>(w.axialView()));  // the user's layout
        QCOMPARE(w.windowBox()->currentData().toString(), QString());       // "default"
        const mpr::WindowLevel full = mpr::fullRangeWindow(w.volume()->range());
        QCOMPARE(w.axialView()->windowLevel().window, full.window);
        QCOMPARE(w.coronalView()->windowLevel().level, full.level);
        QCOMPARE(w.windowSpin()->value(), full.window);
        QCOMPARE(w.presetBox()->currentIndex(), 0);  // automatic
        QCOMPARE(w.modeBox()->currentIndex(), 0);    // preset default
        QCOMPARE(w.appearancePanel()->shiftBox()->value(), 0.0);
        QCOMPARE(w.appearancePanel()->modalityGuess().modality, std::string("MR"));
        QVERIFY2(w.appearancePanel()->presetInfo()->text().contains("mr-default"),
                 qPrintable(w.appearancePanel()->presetInfo()->text()));
        QCOMPARE(w.renderView()->azimuthDeg(), 0.0);
        QCOMPARE(w.viewBox()->currentData().toString(), QString("anterior"));
        w.toggleMaximised(nullptr);
        QTRY_VERIFY_WITH_TIMEOUT(frameReady(w.renderView(), 1), kFrameTimeoutMs);

        ViewerWindow fresh;
        QVERIFY(showWithFile(fresh, mrPath));
        QTRY_VERIFY_WITH_TIMEOUT(frameReady(fresh.renderView(), 1), kFrameTimeoutMs);
        QCOMPARE(w.renderView()->size(), fresh.renderView()->size());
        QVERIFY(length(w.renderView()->lastCamera().position -
                       fresh.renderView()->lastCamera().position) < 1e-6);
        const double db = psnr(w.renderView()->image(), fresh.renderView()->image());
        QVERIFY2(db >= 40, qPrintable(QString("PSNR %1 dB against a fresh window").arg(db)));
    }

    // Volumes without a modality tag: "automatic" uses the guess and the panel says so.
    void automaticGuessesTheModalityOfUntaggedVolumes() {
        struct Case {
            const char* path;
            const char* modality;
            const char* preset;
        };
        const Case cases[] = {
            {"mri_t1_head_chris_nifti/chris_t1.nii.gz", "MR", "mr-default"},
            {"us_3d_spine_phantom_plus/SpinePhantomFreehandReconstructed.mha", "US", "us-fetal"},
        };
        int tested = 0;
        for (const Case& c : cases) {
            const std::string path = sharedData(c.path);
            if (!std::filesystem::exists(path)) {
                qWarning("shared data %s not present: skipped", c.path);
                continue;
            }
            ViewerWindow w;
            QVERIFY2(showWithFile(w, path), w.lastError().c_str());
            QTRY_VERIFY_WITH_TIMEOUT(frameReady(w.renderView(), 1), kFrameTimeoutMs);
            QVERIFY(w.renderView()->lastError().empty());
            const QString info = w.appearancePanel()->presetInfo()->text();
            QVERIFY2(info.startsWith(QString("%1:").arg(c.preset)), qPrintable(info));
            QVERIFY2(info.contains(QString("%1 (guessed: ").arg(c.modality)), qPrintable(info));
            QVERIFY2(w.infoLabel()->text().contains(QString("%1 (guessed: ").arg(c.modality)),
                     qPrintable(w.infoLabel()->text()));
            // The info box has no line starting with a space (it read " uint8").
            for (const QString& line : w.infoLabel()->text().split('\n'))
                QVERIFY2(!line.startsWith(' '), qPrintable(line));
            ++tested;
        }
        if (tested == 0)
            QSKIP("shared data mri_t1_head_chris_nifti and us_3d_spine_phantom_plus not present");
    }

    // Every control of the side column fits its width with the vertical scroll bar shown: the
    // content is never wider than the viewport (its right edge, spin box arrows and buttons
    // included, used to be cut off once the column grew taller than the window).
    void sideColumnContentFitsItsWidth() {
        ViewerWindow w;
        w.setErrorDialogsEnabled(false);
        w.resize(1100, 600);
        w.setVolume(phantom(32, 4.0), "phantom");
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        auto* area = w.findChild<QScrollArea*>();
        QVERIFY(area && area->widget());
        QVERIFY2(area->verticalScrollBar()->maximum() > 0, "the column must scroll at this height");
        const int viewport = area->viewport()->width();
        QVERIFY2(area->widget()->width() <= viewport,
                 qPrintable(QString("content %1 px wide in a %2 px viewport (minimum %3)")
                                .arg(area->widget()->width())
                                .arg(viewport)
                                .arg(area->widget()->minimumSizeHint().width())));
    }

    // The wheel over the side column scrolls it; an unfocused slider or combo box under the
    // pointer keeps its value. Once a control has the focus (clicked), the wheel changes it.
    void wheelOverTheSideColumnScrollsItWithoutChangingControls() {
        ViewerWindow w;
        w.setErrorDialogsEnabled(false);
        w.resize(1100, 600);
        w.setVolume(phantom(32, 4.0), "phantom");
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        auto* area = w.findChild<QScrollArea*>();
        QVERIFY(area);
        QScrollBar* bar = area->verticalScrollBar();
        QVERIFY2(bar->maximum() > 0, "the side column must be scrollable at this height");
        QSlider* diffuse = w.appearancePanel()->lightingSlider(1);
        QVERIFY(diffuse->isEnabled());
        area->ensureWidgetVisible(diffuse);
        bar->setValue(std::max(0, bar->value() - 20) == 0 ? bar->value() : bar->value() - 20);
        area->ensureWidgetVisible(diffuse);
        const int diffuseBefore = diffuse->value();
        const int scrollBefore = bar->value();
        const int delta = scrollBefore < bar->maximum() ? -120 : 120;  // down, unless at the end
        sendWheel(diffuse, QPointF(diffuse->width() / 2.0, diffuse->height() / 2.0), delta);
        QCOMPARE(diffuse->value(), diffuseBefore);
        QVERIFY2(bar->value() != scrollBefore,
                 qPrintable(QString("scroll %1 -> %2").arg(scrollBefore).arg(bar->value())));

        QComboBox* mode = w.modeBox();
        bar->setValue(0);
        const int modeBefore = mode->currentIndex();
        sendWheel(mode, QPointF(mode->width() / 2.0, mode->height() / 2.0), -120);
        QCOMPARE(mode->currentIndex(), modeBefore);
        QVERIFY(bar->value() > 0);

        // Focused: the wheel is the control's.
        w.activateWindow();
        if (!QTest::qWaitForWindowActive(&w))
            QSKIP("the window cannot be activated on this platform");
        diffuse->setFocus(Qt::MouseFocusReason);
        QVERIFY(diffuse->hasFocus());
        sendWheel(diffuse, QPointF(diffuse->width() / 2.0, diffuse->height() / 2.0), 120);
        QVERIFY(diffuse->value() != diffuseBefore);
    }

    // Window/level: the numbers are shown and editable; a right-drag makes the box say
    // "custom"; choosing an entry (even the one shown) applies it.
    void windowLevelHasNumbersCustomAndReselectablePresets() {
        ViewerWindow w;
        w.setErrorDialogsEnabled(false);
        w.resize(900, 700);
        w.setVolume(phantom(32, 4.0), "phantom");
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        SliceView* axial = w.axialView();
        QCOMPARE(w.windowSpin()->value(), 400.0);  // the CT default
        QCOMPARE(w.levelSpin()->value(), 40.0);
        const QPointF c(axial->width() / 2.0, axial->height() / 2.0);
        drag(axial, c, QPointF(40, 20), Qt::RightButton, Qt::NoModifier);
        const mpr::WindowLevel dragged = axial->windowLevel();
        QVERIFY(dragged.window > 400);
        QCOMPARE(w.windowBox()->currentData().toString(), QString("custom"));
        QVERIFY(std::abs(w.windowSpin()->value() - dragged.window) < 0.5);
        QVERIFY(std::abs(w.levelSpin()->value() - dragged.level) < 0.5);
        // Choosing "default" with the keyboard (Home: the first entry) goes back to W400 L40.
        QTest::keyClick(w.windowBox(), Qt::Key_Home);
        QCOMPARE(axial->windowLevel().window, 400.0);
        QCOMPARE(w.sagittalView()->windowLevel().level, 40.0);
        QCOMPARE(w.windowSpin()->value(), 400.0);
        // Typing a width: all three views, and the box says "custom".
        QDoubleSpinBox* spin = w.windowSpin();
        spin->setFocus();
        spin->selectAll();
        QTest::keyClicks(spin, "250");
        QTest::keyClick(spin, Qt::Key_Return);
        QCOMPARE(axial->windowLevel().window, 250.0);
        QCOMPARE(w.coronalView()->windowLevel().window, 250.0);
        QCOMPARE(w.windowBox()->currentData().toString(), QString("custom"));
        // A preset chosen, dragged away from, chosen again: applied again.
        const int brain = w.windowBox()->findData(QString("brain"));
        w.windowBox()->setCurrentIndex(brain);
        QCOMPARE(axial->windowLevel().window, 80.0);
        drag(axial, c, QPointF(-30, 10), Qt::RightButton, Qt::NoModifier);
        QVERIFY(axial->windowLevel().window != 80.0);
        QCOMPARE(w.windowBox()->currentData().toString(), QString("custom"));
        QTest::keyClick(w.windowBox(), Qt::Key_Home);
        for (int i = 0; i < brain; ++i) QTest::keyClick(w.windowBox(), Qt::Key_Down);
        QCOMPARE(w.windowBox()->currentIndex(), brain);
        QCOMPARE(axial->windowLevel().window, 80.0);
    }

    // The slice view under the mouse takes the keyboard focus: arrow keys scroll it without
    // a click, and the crosshair stays where it was in the slice's plane.
    void hoverGivesTheSliceViewTheArrowKeys() {
        ViewerWindow w;
        w.setErrorDialogsEnabled(false);
        w.resize(800, 600);
        w.setVolume(phantom(32, 4.0), "phantom");
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        SliceView* axial = w.axialView();
        w.appearancePanel()->presetBox()->setFocus();
        QVERIFY(w.focusWidget() != axial);
        const Vec3d before = axial->crosshair();
        const int index = axial->sliceIndex();
        const QPointF p(axial->width() / 3.0, axial->height() / 3.0);
        QEnterEvent enter(p, axial->mapTo(&w, p), axial->mapToGlobal(p));
        QApplication::sendEvent(axial, &enter);
        QCOMPARE(w.focusWidget(), static_cast<QWidget*>(axial));
        QTest::keyClick(w.focusWidget(), Qt::Key_Up);
        QCOMPARE(axial->sliceIndex(), index + 1);
        QCOMPARE(axial->crosshair().x, before.x);  // not moved to the pointer
        QCOMPARE(axial->crosshair().y, before.y);
        // Moving the mouse over another view hands the focus to it.
        SliceView* coronal = w.coronalView();
        sendMouse(coronal, QEvent::MouseMove, QPointF(30, 30), Qt::NoButton, Qt::NoButton);
        QCOMPARE(w.focusWidget(), static_cast<QWidget*>(coronal));
    }

    // The view box follows the camera: "custom" after an orbit, the view's name again after
    // a standard view button.
    void theViewBoxFollowsOrbiting() {
        ViewerWindow w;
        w.setErrorDialogsEnabled(false);
        w.resize(700, 520);
        w.setVolume(phantom(32, 4.0), "phantom");
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        QCOMPARE(w.viewBox()->currentData().toString(), QString("anterior"));
        RenderView* view = w.renderView();
        drag(view, QPointF(view->width() / 2.0, view->height() / 2.0), QPointF(40, 0),
             Qt::LeftButton, Qt::NoModifier);
        QCOMPARE(w.viewBox()->currentData().toString(), QString("custom"));
        QTest::mouseClick(w.standardViewButton("left"), Qt::LeftButton);
        QCOMPARE(w.viewBox()->currentData().toString(), QString("left"));
        drag(view, QPointF(view->width() / 2.0, view->height() / 2.0), QPointF(0, 30),
             Qt::LeftButton, Qt::NoModifier);
        QCOMPARE(w.viewBox()->currentData().toString(), QString("custom"));
        sendMouse(view, QEvent::MouseButtonDblClick, QPointF(20, 20), Qt::LeftButton,
                  Qt::LeftButton);
        QCOMPARE(w.viewBox()->currentData().toString(), QString("left"));
        // Choosing "custom" by hand changes nothing: the box goes back to the view shown.
        w.viewBox()->setCurrentIndex(w.viewBox()->findData(QString("custom")));
        QCOMPARE(w.viewBox()->currentData().toString(), QString("left"));
        QCOMPARE(w.renderView()->baseOptions().view, render::StandardView::Left);
    }

    // Load scene with an edited (inline) appearance: the description under the preset box is
    // the scene's, not the one of the volume shown before.
    void thePresetDescriptionFollowsALoadedScene() {
        QTemporaryDir tmp;
        QVERIFY(tmp.isValid());
        const std::string input = (tmp.path() + "/phantom.mha").toStdString();
        QVERIFY(io::writeVolume(*phantom(32, 4.0), input).has_value());
        const std::string scenePath = (tmp.path() + "/scene.json").toStdString();
        {
            ViewerWindow w;
            QVERIFY(showWithFile(w, input));
            w.presetBox()->setCurrentIndex(w.presetBox()->findData(QString("ct-bone")));
            TfEditor* editor = w.appearancePanel()->tfEditor();
            const int i = innerVisiblePoint(editor);
            QVERIFY(i > 0);
            const QRectF plot = editor->plotRect();
            const QPointF from = editor->opacityPointPos(i);
            dragMouse(editor, from, QPointF(from.x(), plot.bottom() - 0.7 * plot.height()), 4);
            QVERIFY(w.appearancePanel()->appearanceEdited());
            QVERIFY(w.appearancePanel()->presetInfo()->text().contains("(edited)"));
            QVERIFY(w.saveScene(scenePath).has_value());
        }
        ViewerWindow w;
        QVERIFY(showWithFile(w, input));
        const QString before = w.appearancePanel()->presetInfo()->text();
        QVERIFY2(before.startsWith("ct-skin-bone:"), qPrintable(before));
        QVERIFY2(w.loadScene(scenePath).has_value(), w.lastError().c_str());
        QVERIFY(w.appearancePanel()->appearanceEdited());
        const QString after = w.appearancePanel()->presetInfo()->text();
        QVERIFY2(after.startsWith("ct-bone:") && after.contains("(edited)"), qPrintable(after));
        auto bone = transfer::loadPreset("ct-bone");
        QVERIFY(bone.has_value());
        QVERIFY2(after.contains(QString::fromStdString(bone->description)), qPrintable(after));
    }
    // `lucent view --scene S` (not headless): the scene's options are given before its volume
    // is loaded in the background; the volume's fresh start must not wipe them.
    void aSceneGivenBeforeItsVolumeLoadsAppliesToIt() {
        QTemporaryDir tmp;
        QVERIFY(tmp.isValid());
        const std::string input = (tmp.path() + "/phantom.mha").toStdString();
        QVERIFY(io::writeVolume(*phantom(32, 4.0), input).has_value());
        const std::string scenePath = (tmp.path() + "/scene.json").toStdString();
        {
            ViewerWindow w;
            QVERIFY(showWithFile(w, input));
            w.presetBox()->setCurrentIndex(w.presetBox()->findData(QString("ct-bone")));
            w.modeBox()->setCurrentIndex(w.modeBox()->findData(QString("mip")));
            w.renderView()->orbit(40, 10, false);
            QTRY_VERIFY_WITH_TIMEOUT(frameReady(w.renderView(), 1), kFrameTimeoutMs);
            QVERIFY(w.saveScene(scenePath).has_value());
        }
        auto file = scene::loadSceneFile(scenePath);
        QVERIFY(file.has_value());
        const render::RenderOptions* scene = &file->render;
        ViewerWindow w;
        w.setErrorDialogsEnabled(false);
        w.resize(700, 520);
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        w.setRenderOptions(*scene);
        w.openPathAsync(input);
        QTRY_VERIFY_WITH_TIMEOUT(!w.loading() && w.volume(), kFrameTimeoutMs);
        QCOMPARE(w.presetBox()->currentData().toString(), QString("ct-bone"));
        QCOMPARE(w.modeBox()->currentData().toString(), QString("mip"));
        QVERIFY(w.renderView()->baseOptions().camera.has_value());
        QVERIFY(length(w.renderView()->baseOptions().camera->position - scene->camera->position) <
                1e-9);
        QCOMPARE(w.viewBox()->currentData().toString(), QString("custom"));
        QTRY_VERIFY_WITH_TIMEOUT(frameReady(w.renderView(), 1), kFrameTimeoutMs);
        QVERIFY(w.renderView()->lastError().empty());
    }

    // The crop labels give patient positions (LPS mm, worldFromIndex) of the kept extent's
    // faces (index lo - 0.5 and hi + 0.5), with patient directions, not voxel indices.
    void cropLabelShowsPatientPositions() {
        VolumeGeometry g;
        g.dims = {10, 8, 6};
        g.spacingMm = {2, 3, 4};
        g.originMm = {-100, 50, 7};
        g.direction.setCol(0, {-1, 0, 0});  // i runs towards the patient's right
        auto v = Volume::create(g, VoxelType::Int16);
        QVERIFY(v.has_value());
        ViewerWindow w;
        w.setErrorDialogsEnabled(false);
        w.setVolume(std::make_shared<const Volume>(std::move(v).value()), "crop");
        AppearancePanel* panel = w.appearancePanel();
        panel->cropSlider(0, true)->setValue(5);
        panel->cropSlider(0, false)->setValue(2);
        QCOMPARE(panel->cropLabel(0)->text(), QString("R 111.0 mm \u2026 R 103.0 mm"));
        panel->cropSlider(1, false)->setValue(1);
        QCOMPARE(panel->cropLabel(1)->text(), QString("P 51.5 mm \u2026 P 72.5 mm"));
        QCOMPARE(panel->cropLabel(2)->text(), QString("S 5.0 mm \u2026 S 29.0 mm"));
    }
};

QTEST_MAIN(ViewerTest)
#include "viewer_test.moc"
