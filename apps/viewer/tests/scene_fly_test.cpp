// QTest suite for a scene's fly-through in the viewer (scene::EndoscopyFly), run under
// QT_QPA_PLATFORM=offscreen. Oracles: endoscopy::flyThrough's frames for the scene's path (the
// cameras `lucent render --scene` renders), the scene as written (a round trip is equal).
#include <lucent/endoscopy/fly_through.h>
#include <lucent/io/nifti.h>
#include <lucent/render/render_options.h>
#include <lucent/scene/scene_file.h>

#include <QTemporaryDir>
#include <QtTest>
#include <cmath>
#include <memory>
#include <numbers>

#include "viewer_window.h"

using namespace lucent;
using namespace lucent::viewer;

namespace {

constexpr int kFrameTimeoutMs = 120000;  // the machine is slow and shared: generous
constexpr double kBendMm = 30;           // radius of the tube's centre line
constexpr double kTubeMm = 5;            // radius of the tube
constexpr double kCameraTolMm = 1e-6;

// Soft tissue (40 HU) around an air tube (-1000 HU) whose centre line is the quarter circle
// of radius kBendMm about the origin in the z = 0 plane, from +x to +y.
Volume bentTube() {
    VolumeGeometry g;
    g.dims = {48, 48, 20};
    g.originMm = {-6, -6, -9.5};
    Volume v = Volume::create(g, VoxelType::Int16).value();
    const Affine3 toWorld = g.worldFromIndex();
    for (std::int64_t k = 0; k < g.dims.z; ++k) {
        for (std::int64_t j = 0; j < g.dims.y; ++j) {
            for (std::int64_t i = 0; i < g.dims.x; ++i) {
                const Vec3d p = toWorld.apply({double(i), double(j), double(k)});
                const double ring = std::hypot(std::hypot(p.x, p.y) - kBendMm, p.z);
                const bool inArc = p.x >= 0 && p.y >= 0;
                v.setValue(i, j, k, inArc && ring < kTubeMm ? -1000 : 40);
            }
        }
    }
    return v;
}

// The tube's centre line, sampled every 3 degrees.
std::vector<Vec3d> arcPoints() {
    std::vector<Vec3d> points;
    for (int deg = 0; deg <= 90; deg += 3) {
        const double a = deg * std::numbers::pi / 180;
        points.push_back({kBendMm * std::cos(a), kBendMm * std::sin(a), 0});
    }
    return points;
}

scene::EndoscopyFly tubeFly() {
    scene::EndoscopyFly fly;
    fly.points = arcPoints();
    fly.frames = 12;
    fly.lookAheadMm = 8;
    return fly;
}

std::vector<endoscopy::FlyFrame> oracleFrames(const scene::EndoscopyFly& fly) {
    endoscopy::FlyOptions o;
    o.frames = fly.frames;
    o.lookAheadMm = fly.lookAheadMm;
    o.up = fly.up;
    auto frames = endoscopy::flyThrough(fly.points, o);
    if (!frames)
        qFatal("flyThrough: %s", frames.error().describe().c_str());
    return std::move(frames).value();
}

// Whether the 3D view's camera is the frame's (`render --scene`'s 90 degree camera).
bool atFrame(const ViewerWindow& w, const endoscopy::FlyFrame& f) {
    const auto& c = w.renderView()->cameraOverride();
    if (!c)
        return false;
    const auto expected = render::cameraLookingAt(f.eye, f.lookAt, f.up, 90);
    return expected && length(c->position - expected->position) < kCameraTolMm &&
           length(c->focalPoint - expected->focalPoint) < kCameraTolMm &&
           length(c->up() - expected->up()) < 1e-9 && c->viewAngleDeg == 90;
}

// A scene of the tube (written to dir) with this fly-through; returns its path.
std::string writeTubeScene(const QTemporaryDir& dir,
                           const std::optional<scene::EndoscopyFly>& fly,
                           const std::string& name) {
    const std::string input = (dir.path() + "/tube.nii.gz").toStdString();
    if (!std::filesystem::exists(input) && !io::writeNifti(bentTube(), input))
        qFatal("cannot write the tube");
    const std::string plain = (dir.path() + "/plain-" + QString::fromStdString(name)).toStdString();
    {
        ViewerWindow w;
        w.setErrorDialogsEnabled(false);
        if (!w.openPath(input) || !w.saveScene(plain))
            qFatal("cannot save the plain scene");
    }
    auto file = scene::loadSceneFile(plain);
    if (!file)
        qFatal("%s", file.error().describe().c_str());
    file->endoscopyFly = fly;
    auto volume = std::make_shared<const Volume>(bentTube());
    auto setup = render::buildScene(volume, file->render);
    const std::string path = (dir.path() + "/" + QString::fromStdString(name)).toStdString();
    if (!setup || !scene::saveSceneFile(path, *file, *setup))
        qFatal("cannot save the scene");
    return path;
}

}  // namespace

class SceneFlyTest : public QObject {
    Q_OBJECT

private slots:
    void aSceneWithAFlyThroughLoadsIntoFlyModeAtFrameOne() {
        QTemporaryDir dir;
        const scene::EndoscopyFly fly = tubeFly();
        const std::string path = writeTubeScene(dir, fly, "fly.json");
        const auto frames = oracleFrames(fly);
        QCOMPARE(frames.size(), std::size_t(12));

        ViewerWindow w;
        w.setErrorDialogsEnabled(false);
        w.resize(760, 560);
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        auto loaded = w.loadScene(path);
        QVERIFY2(loaded, loaded ? "" : loaded.error().describe().c_str());
        QVERIFY(w.flyMode());
        QVERIFY(w.flyPath() && *w.flyPath() == fly);
        QCOMPARE(w.flyFrame(), 0);
        QVERIFY(w.flyOnPath());
        QVERIFY(atFrame(w, frames[0]));
        QVERIFY2(w.flyStatus()->text().contains("frame 1 of 12"),
                 qPrintable(w.flyStatus()->text()));
        // The path on each slice view: the eyes of the frames.
        for (auto* v : {w.axialView(), w.coronalView(), w.sagittalView()}) {
            QCOMPARE(v->flyPath().size(), frames.size());
            QVERIFY(length(v->flyPath().front() - frames.front().eye) == 0);
            QVERIFY(v->eyeMarker().has_value());
        }
        RenderView* view = w.renderView();
        QTRY_VERIFY_WITH_TIMEOUT(view->idle() && view->fullFramesShown() >= 1, kFrameTimeoutMs);
        QVERIFY(view->lastError().empty());
        QVERIFY(length(view->lastCamera().position - frames[0].eye) < kCameraTolMm);

        // Page Down / Page Up step along it, Home / End jump to its ends.
        QTest::keyClick(view, Qt::Key_PageDown);
        QCOMPARE(w.flyFrame(), 1);
        QVERIFY(atFrame(w, frames[1]));
        QVERIFY(w.flyStatus()->text().contains("frame 2 of 12"));
        QTest::keyClick(view, Qt::Key_PageDown, Qt::ShiftModifier);
        QCOMPARE(w.flyFrame(), 6);
        QVERIFY(atFrame(w, frames[6]));
        QTest::keyClick(view, Qt::Key_PageUp);
        QVERIFY(atFrame(w, frames[5]));
        QTest::keyClick(view, Qt::Key_End);
        QVERIFY(atFrame(w, frames[11]));
        QTest::keyClick(view, Qt::Key_PageDown);  // stays at the last
        QVERIFY(atFrame(w, frames[11]));
        QTest::keyClick(view, Qt::Key_Home);
        QVERIFY(atFrame(w, frames[0]));
        QTest::keyClick(view, Qt::Key_PageUp);  // stays at the first
        QVERIFY(atFrame(w, frames[0]));

        // The free keys still work, off the path; Page Down then comes back to the frame.
        const Vec3d eye = w.flyCamera()->eye();
        const Vec3d forward = w.flyCamera()->forward();
        QTest::keyClick(view, Qt::Key_W);
        QVERIFY(length(w.flyCamera()->eye() - (eye + forward * flyStepMm(*w.volume()))) < 1e-9);
        QVERIFY(!w.flyOnPath());
        QVERIFY2(w.flyStatus()->text().contains("off the path, frame 1 of 12"),
                 qPrintable(w.flyStatus()->text()));
        QTest::keyClick(view, Qt::Key_PageDown);
        QVERIFY(atFrame(w, frames[0]));
        QVERIFY(w.flyOnPath());
        QVERIFY(w.goToFlyFrame(3));
        QVERIFY(atFrame(w, frames[3]));
        QVERIFY(!w.goToFlyFrame(12));
        QVERIFY(!w.goToFlyFrame(-1));
        QVERIFY(atFrame(w, frames[3]));

        // Leaving fly mode keeps the path (Save scene still writes it); F enters at the
        // crosshair as ever, Page Down takes the eye back onto the path.
        w.setFlyMode(false);
        QVERIFY(!w.flyMode() && w.flyPath());
        QCOMPARE(w.axialView()->flyPath().size(), frames.size());
        QVERIFY(w.goToFlyFrame(2));
        QVERIFY(w.flyMode() && atFrame(w, frames[2]));
    }

    void savingWritesTheFlyThroughBackUnchanged() {
        QTemporaryDir dir;
        scene::EndoscopyFly fly = tubeFly();
        fly.up = Vec3d{0, 0, -1};
        fly.frames = 7;
        const std::string path = writeTubeScene(dir, fly, "fly.json");
        ViewerWindow w;
        w.setErrorDialogsEnabled(false);
        QVERIFY(w.loadScene(path));
        QVERIFY(atFrame(w, oracleFrames(fly)[0]));
        // Moved along and off the path: the scene still records the path as loaded.
        QTest::keyClick(w.renderView(), Qt::Key_PageDown);
        QTest::keyClick(w.renderView(), Qt::Key_D);
        const std::string again = (dir.path() + "/again.json").toStdString();
        QVERIFY(w.saveScene(again));
        auto saved = scene::loadSceneFile(again);
        QVERIFY2(saved, saved ? "" : saved.error().describe().c_str());
        QVERIFY(saved->endoscopyFly.has_value());
        QVERIFY(*saved->endoscopyFly == fly);
        // And that scene loads into frame 0 again.
        ViewerWindow second;
        second.setErrorDialogsEnabled(false);
        QVERIFY(second.loadScene(again));
        QVERIFY(second.flyPath() && *second.flyPath() == fly);
        QVERIFY(atFrame(second, oracleFrames(fly)[0]));
    }

    void anotherVolumeOrASceneWithoutOneClearsIt() {
        QTemporaryDir dir;
        const std::string path = writeTubeScene(dir, tubeFly(), "fly.json");
        ViewerWindow w;
        w.setErrorDialogsEnabled(false);
        QVERIFY(w.loadScene(path));
        QVERIFY(w.flyPath());
        w.setVolume(std::make_shared<const Volume>(bentTube()), "other");
        QVERIFY(!w.flyPath() && w.flyFrames().empty() && w.flyFrame() == -1);
        QVERIFY(!w.flyMode());
        for (auto* v : {w.axialView(), w.coronalView(), w.sagittalView()})
            QVERIFY(v->flyPath().empty());
        QVERIFY(!w.goToFlyFrame(0));
        const std::string saved = (dir.path() + "/after.json").toStdString();
        // (no input path recorded for a volume set directly: Save scene records what it has)
        if (w.saveScene(saved)) {
            auto file = scene::loadSceneFile(saved);
            QVERIFY(file && !file->endoscopyFly);
        }

        // A scene without a fly-through drops the one shown.
        QVERIFY(w.loadScene(path));
        QVERIFY(w.flyPath());
        const std::string plain = writeTubeScene(dir, std::nullopt, "plain.json");
        QVERIFY(w.loadScene(plain));
        QVERIFY(!w.flyPath() && !w.flyMode());
        QVERIFY(w.axialView()->flyPath().empty());
    }

    // `lucent view --scene S`: the path is given while the volume loads and waits for it.
    void aFlyThroughGivenWhileLoadingWaitsForTheVolume() {
        QTemporaryDir dir;
        const scene::EndoscopyFly fly = tubeFly();
        (void)writeTubeScene(dir, std::nullopt, "plain.json");  // writes the tube
        ViewerWindow w;
        w.setErrorDialogsEnabled(false);
        w.openPathAsync((dir.path() + "/tube.nii.gz").toStdString());
        QVERIFY(w.loading());
        QVERIFY(w.setFlyPath(fly));
        QVERIFY(!w.flyMode());
        QTRY_VERIFY_WITH_TIMEOUT(!w.loading() && w.volume(), kFrameTimeoutMs);
        QVERIFY(w.flyMode() && w.flyPath() && *w.flyPath() == fly);
        QVERIFY(atFrame(w, oracleFrames(fly)[0]));
    }

    void aBadFlyThroughIsRefusedWithoutEnteringFlyMode() {
        QTemporaryDir dir;
        scene::EndoscopyFly one = tubeFly();
        one.points.assign(3, Vec3d{kBendMm, 0, 0});  // no two distinct points
        const std::string path = writeTubeScene(dir, one, "bad.json");
        ViewerWindow w;
        w.setErrorDialogsEnabled(false);
        auto loaded = w.loadScene(path);
        if (loaded) {
            QFAIL("a path without two distinct points loaded");
        }
        QVERIFY2(loaded.error().describe().find("fly-through") != std::string::npos,
                 loaded.error().describe().c_str());
        QVERIFY(!w.flyMode() && !w.flyPath());
        QVERIFY(w.openPath((dir.path() + "/tube.nii.gz").toStdString()));
        QVERIFY(!w.setFlyPath(one));
        scene::EndoscopyFly parallelUp = tubeFly();
        parallelUp.points = {{kBendMm, 0, 0}, {kBendMm, 10, 0}, {kBendMm, 20, 0}};
        parallelUp.up = Vec3d{0, 1, 0};  // along the path
        QVERIFY(!w.setFlyPath(parallelUp));
        QVERIFY(!w.flyPath());
        QVERIFY(w.setFlyPath(tubeFly()));
        QVERIFY(w.flyMode());
        QVERIFY(w.setFlyPath(std::nullopt));
        QVERIFY(!w.flyPath());
    }
};

QTEST_MAIN(SceneFlyTest)
#include "scene_fly_test.moc"
