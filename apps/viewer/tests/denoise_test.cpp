// QTest suite for the viewer's speckle reduction, run under QT_QPA_PLATFORM=offscreen. Oracle:
// lucent::denoise called directly on the same volume; the views must show its values byte for
// byte. Also: a newer choice wins over a filter in progress, a scene's "denoise" loads and
// saves back, another volume starts with it off (also after a choice made while it loads),
// the slices show the filtered values on both reslice paths, a superseded filter stops soon,
// and the command line's --denoise and its refused values (exit 1, one line).
#include <lucent/io/nifti.h>
#include <lucent/scene/scene_file.h>
#include <lucent/volume/denoise.h>
#include <lucent/volume/phantom.h>

#include <QElapsedTimer>
#include <QFile>
#include <QProcess>
#include <QTemporaryDir>
#include <QtTest>
#include <algorithm>
#include <atomic>
#include <memory>
#include <mutex>
#include <tuple>

#include "viewer_window.h"

using namespace lucent;
using namespace lucent::viewer;

namespace {

constexpr int kTimeoutMs = 120000;  // the machine is slow and shared: generous

// The head phantom with deterministic speckle-like noise (so every filter changes it).
std::shared_ptr<const Volume> noisyPhantom(int seed = 1) {
    HeadPhantomOptions o;
    o.dims = {40, 48, 40};
    o.spacingMm = {4, 4, 4};
    auto v = makeHeadPhantom(o);
    if (!v)
        qFatal("phantom: %s", v.error().describe().c_str());
    std::uint32_t state = std::uint32_t(seed) * 2654435761u;
    const auto& d = v->dims();
    for (std::int64_t k = 0; k < d.z; ++k)
        for (std::int64_t j = 0; j < d.y; ++j)
            for (std::int64_t i = 0; i < d.x; ++i) {
                state = state * 1664525u + 1013904223u;
                v->setValue(i, j, k, v->value(i, j, k) + double(int(state >> 24) - 128));
            }
    return std::make_shared<const Volume>(std::move(v).value());
}

Volume oracle(const Volume& volume, DenoiseMethod method, double strength) {
    DenoiseOptions o;
    o.method = method;
    o.strength = strength;
    auto filtered = denoise(volume, o);
    if (!filtered)
        qFatal("denoise: %s", filtered.error().describe().c_str());
    return std::move(filtered).value();
}

bool sameValues(const Volume& a, const Volume& b) {
    return a.type() == b.type() && a.dims() == b.dims() && std::ranges::equal(a.bytes(), b.bytes());
}

// Every view shows `expected` (the 3D view and the three slices).
bool viewsShow(const ViewerWindow& w, const Volume& expected) {
    for (const auto& v : {w.renderView()->volume(), w.axialView()->volume(),
                          w.coronalView()->volume(), w.sagittalView()->volume(), w.shownVolume()})
        if (!v || !sameValues(*v, expected))
            return false;
    return true;
}

void choose(ViewerWindow& w, const QString& method) {
    QComboBox* box = w.denoisePanel()->methodBox();
    box->setCurrentIndex(box->findData(method));
}

void settle(int ms) {  // runs the event loop (late results would arrive here)
    QElapsedTimer t;
    t.start();
    while (t.elapsed() < ms) QApplication::processEvents(QEventLoop::AllEvents, 10);
}

std::pair<int, QString> runView(const QStringList& args) {
    QProcess p;
    QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
    env.insert("QT_QPA_PLATFORM", "offscreen");
    p.setProcessEnvironment(env);
    p.start(LUCENT_VIEW_PATH, args);
    p.waitForFinished(kTimeoutMs);
    return {p.exitCode(), QString::fromUtf8(p.readAllStandardError())};
}

}  // namespace

class DenoiseTest : public QObject {
    Q_OBJECT

private slots:
    void choosingMedianShowsTheLibrarysFilter() {
        ViewerWindow w;
        w.setErrorDialogsEnabled(false);
        w.resize(800, 600);
        w.show();
        QVERIFY(!w.denoisePanel()->isEnabled());  // nothing to filter yet
        const auto raw = noisyPhantom();
        w.setVolume(raw, "phantom");
        QVERIFY(w.denoisePanel()->isEnabled());
        QTRY_VERIFY_WITH_TIMEOUT(w.renderView()->fullFramesShown() > 0, kTimeoutMs);
        QVERIFY(w.renderView()->volume() == raw);

        choose(w, "median");
        QVERIFY(w.denoising());
        QVERIFY(!w.denoisePanel()->progressBar()->isHidden());
        // The previous image stays until the filtered volume is ready.
        QVERIFY(w.renderView()->volume() == raw);
        QVERIFY(!w.renderView()->image().isNull());
        QTRY_VERIFY_WITH_TIMEOUT(!w.denoising(), kTimeoutMs);
        QVERIFY(w.denoisePanel()->progressBar()->isHidden());
        const Volume median = oracle(*raw, DenoiseMethod::Median, 1);
        QVERIFY(!sameValues(median, *raw));  // the filter really changes this volume
        QVERIFY(viewsShow(w, median));
        QVERIFY(w.volume() == raw);  // the volume as read is kept
        QCOMPARE(w.denoise()->method, std::string("median"));
        QTRY_VERIFY_WITH_TIMEOUT(w.renderView()->idle() && w.axialView()->sliceReady(), kTimeoutMs);

        // A stronger median: the library's again.
        w.denoisePanel()->strengthSpin()->setValue(2);
        QTRY_VERIFY_WITH_TIMEOUT(!w.denoising(), kTimeoutMs);
        QVERIFY(viewsShow(w, oracle(*raw, DenoiseMethod::Median, 2)));
        QCOMPARE(w.denoise()->strength, 2.0);

        // Off: the values as read, at once.
        choose(w, "");
        QVERIFY(!w.denoising() && !w.denoise());
        QVERIFY(w.renderView()->volume() == raw && w.axialView()->volume() == raw);
        QVERIFY(!w.denoisePanel()->strengthSpin()->isEnabled());
    }

    void theSlicesShowTheFilteredValuesOnBothReslicePaths() {
        const auto raw = noisyPhantom();
        const auto median = std::make_shared<const Volume>(oracle(*raw, DenoiseMethod::Median, 1));
        for (const bool async : {false, true}) {
            ViewerWindow w;
            w.setErrorDialogsEnabled(false);
            w.resize(800, 600);
            w.show();
            SliceView* axial = w.axialView();
            if (async)
                axial->setAsyncResliceVoxels(0);  // every reslice on the worker
            w.setVolume(raw, "phantom");
            QTRY_VERIFY_WITH_TIMEOUT(axial->sliceReady(), kTimeoutMs);
            const QImage before = axial->sliceImage();
            QVERIFY(w.setDenoise(scene::Denoising{"median", 1}));
            QTRY_VERIFY_WITH_TIMEOUT(!w.denoising() && axial->sliceReady(), kTimeoutMs);
            // Oracle: a slice view given the library's filtered volume, same plane and window.
            SliceView reference(mpr::Orientation::Axial);
            reference.resize(axial->size());
            reference.setVolume(median, axial->windowLevel());
            reference.setCrosshair(axial->crosshair());
            QTRY_VERIFY_WITH_TIMEOUT(reference.sliceReady(), kTimeoutMs);
            QVERIFY(axial->sliceImage() == reference.sliceImage());
            QVERIFY(axial->sliceImage() != before);
        }
    }

    void aSupersededFilterStopsSoon() {
        // The worker alone, on a volume whose filter takes seconds: cancel() ends it at its
        // next slice, and the UI thread never waits (request and cancel return at once).
        HeadPhantomOptions o;
        o.dims = {96, 112, 96};
        auto big = std::make_shared<const Volume>(makeHeadPhantom(o).value());
        std::atomic<int> reports{0};
        std::atomic<bool> finished{false};
        std::optional<ErrorCode> outcome;
        std::mutex m;
        DenoiseWorker worker([&](std::uint64_t, double) { ++reports; },
                             [&](std::uint64_t, Result<Volume> r) {
                                 const std::lock_guard lock(m);
                                 outcome = r ? std::nullopt : std::optional(r.error().code);
                                 finished = true;
                             });
        DenoiseOptions slow;
        slow.method = DenoiseMethod::Median;
        slow.strength = 6;  // a 13^3 cube per voxel
        QElapsedTimer t;
        t.start();
        worker.request(big, slow);
        QVERIFY(t.elapsed() < 50);
        QTRY_VERIFY_WITH_TIMEOUT(reports > 0, kTimeoutMs);
        t.restart();
        worker.cancel();
        QTRY_VERIFY_WITH_TIMEOUT(finished.load(), kTimeoutMs);
        const std::lock_guard lock(m);
        QVERIFY(outcome && *outcome == ErrorCode::Cancelled);
        qInfo("median strength 6 on 96x112x96 cancelled %lld ms after cancel()",
              static_cast<long long>(t.elapsed()));
        QVERIFY(t.elapsed() < 5000);
    }

    void theUiKeepsRunningWhileItFilters() {
        // The longest gap between two turns of the event loop while a median of a few seconds
        // runs (the machine is shared: the bound is loose, the figure is reported).
        HeadPhantomOptions o;
        o.dims = {96, 112, 96};
        ViewerWindow w;
        w.setErrorDialogsEnabled(false);
        w.resize(800, 600);
        w.show();
        w.setVolume(std::make_shared<const Volume>(makeHeadPhantom(o).value()), "phantom");
        QTRY_VERIFY_WITH_TIMEOUT(w.renderView()->idle(), kTimeoutMs);
        QElapsedTimer total, gap;
        total.start();
        QVERIFY(w.setDenoise(scene::Denoising{"median", 3}));
        const qint64 requestMs = total.elapsed();
        qint64 longest = 0;
        gap.start();
        while (w.denoising() && total.elapsed() < kTimeoutMs) {
            QApplication::processEvents(QEventLoop::AllEvents, 5);
            longest = std::max(longest, gap.restart());
        }
        QVERIFY(!w.denoising());
        qInfo(
            "median strength 3 on 96x112x96: %lld ms; setDenoise returned in %lld ms, longest "
            "event-loop gap %lld ms",
            static_cast<long long>(total.elapsed()), static_cast<long long>(requestMs),
            static_cast<long long>(longest));
        QVERIFY(requestMs < 100);
        QVERIFY(longest < 1000);
    }

    void thePanelActsOnTheVolumeShownWhileAnotherLoads() {
        QTemporaryDir dir;
        const QString input = dir.path() + "/phantom.nii.gz";
        QVERIFY(io::writeNifti(*noisyPhantom(2), input.toStdString()));
        ViewerWindow w;
        w.setErrorDialogsEnabled(false);
        const auto first = noisyPhantom(1);
        w.setVolume(first, "first");
        w.openPathAsync(input.toStdString());
        QVERIFY(w.loading());
        choose(w, "median");  // for the volume shown
        QVERIFY(w.loading() && w.denoising());
        QCOMPARE(w.denoise()->method, std::string("median"));
        QTRY_VERIFY_WITH_TIMEOUT(!w.loading() && !w.denoising(), kTimeoutMs);
        QVERIFY(w.volume() != first);  // the new one opened with it off
        QVERIFY(!w.denoise());
        QVERIFY(w.renderView()->volume() == w.volume());
    }

    void aNewerChoiceWinsOverTheFilterInProgress() {
        ViewerWindow w;
        w.setErrorDialogsEnabled(false);
        const auto raw = noisyPhantom();
        w.setVolume(raw, "phantom");
        QVERIFY(w.setDenoise(scene::Denoising{"diffusion", 10}));  // 60 steps: slow
        QVERIFY(w.setDenoise(scene::Denoising{"bilateral", 1}));
        QTRY_VERIFY_WITH_TIMEOUT(!w.denoising(), kTimeoutMs);
        settle(300);  // the cancelled filter's result, if any, must not replace this one
        QVERIFY(viewsShow(w, oracle(*raw, DenoiseMethod::Bilateral, 1)));
        QCOMPARE(w.denoisePanel()->methodBox()->currentData().toString(), QString("bilateral"));
        // Bad values are refused and change nothing.
        QVERIFY(!w.setDenoise(scene::Denoising{"gaussian", 1}));
        QVERIFY(!w.setDenoise(scene::Denoising{"median", 0}));
        QVERIFY(!w.setDenoise(scene::Denoising{"median", std::nan("")}));
        QCOMPARE(w.denoise()->method, std::string("bilateral"));
    }

    void openingAnotherVolumeResetsIt() {
        ViewerWindow w;
        w.setErrorDialogsEnabled(false);
        w.setVolume(noisyPhantom(1), "first");
        // While the filter runs, and once it is shown.
        for (const bool wait : {false, true}) {
            QVERIFY(w.setDenoise(scene::Denoising{"median", 1}));
            if (wait)
                QTRY_VERIFY_WITH_TIMEOUT(!w.denoising(), kTimeoutMs);
            const auto next = noisyPhantom(wait ? 3 : 2);
            w.setVolume(next, "next");
            QVERIFY(!w.denoise() && !w.denoising());
            QCOMPARE(w.denoisePanel()->methodBox()->currentIndex(), 0);
            QVERIFY(w.denoisePanel()->progressBar()->isHidden());
            settle(300);
            QVERIFY(w.renderView()->volume() == next && w.axialView()->volume() == next);
            QVERIFY(w.shownVolume() == next);
        }
    }

    void aSceneWithDenoiseLoadsAndSavesBack() {
        QTemporaryDir dir;
        const QString input = dir.path() + "/phantom.nii.gz";
        const auto raw = noisyPhantom();
        QVERIFY(io::writeNifti(*raw, input.toStdString()));
        const std::string first = (dir.path() + "/first.json").toStdString();
        {
            ViewerWindow w;
            w.setErrorDialogsEnabled(false);
            QVERIFY(w.openPath(input.toStdString()));
            QVERIFY(w.setDenoise(scene::Denoising{"bilateral", 1.234}));
            QVERIFY(w.saveScene(first));
        }
        auto saved = scene::loadSceneFile(first);
        QVERIFY(saved && saved->denoise);
        QCOMPARE(saved->denoise->method, std::string("bilateral"));
        QCOMPARE(saved->denoise->strength, 1.234);

        ViewerWindow w;
        w.setErrorDialogsEnabled(false);
        auto loaded = w.loadScene(first);
        QVERIFY2(loaded, loaded ? "" : loaded.error().describe().c_str());
        QCOMPARE(w.denoisePanel()->methodBox()->currentData().toString(), QString("bilateral"));
        QCOMPARE(w.denoise()->strength, 1.234);  // exact, the box showing 1.23
        QTRY_VERIFY_WITH_TIMEOUT(!w.denoising(), kTimeoutMs);
        QVERIFY(viewsShow(w, oracle(*w.volume(), DenoiseMethod::Bilateral, 1.234)));
        const std::string second = (dir.path() + "/second.json").toStdString();
        QVERIFY(w.saveScene(second));
        auto again = scene::loadSceneFile(second);
        QVERIFY(again && again->denoise == saved->denoise);

        // A scene without "denoise" turns it off (a scene is the whole state of the study).
        scene::SceneFile plain = *again;
        plain.denoise.reset();
        const std::string third = (dir.path() + "/plain.json").toStdString();
        {
            auto setup = render::buildScene(w.volume(), plain.render);
            QVERIFY(setup);
            QVERIFY(scene::saveSceneFile(third, plain, *setup));
        }
        QVERIFY(w.loadScene(third));
        QVERIFY(!w.denoise());
        QVERIFY(w.renderView()->volume() == w.volume());
    }

    void theCommandLineDenoises() {
        QTemporaryDir dir;
        const QString input = dir.path() + "/phantom.nii.gz";
        QVERIFY(io::writeNifti(*noisyPhantom(), input.toStdString()));
        const QString plain = dir.path() + "/plain.png", denoised = dir.path() + "/denoised.png";
        const QStringList common = {"--size", "640x480"};
        auto [rc, err] = runView(QStringList{input, "--screenshot", plain} + common);
        QVERIFY2(rc == 0, qPrintable(err));
        std::tie(rc, err) =
            runView(QStringList{input, "--denoise", "median", "--screenshot", denoised} + common);
        QVERIFY2(rc == 0, qPrintable(err));
        QVERIFY(err.isEmpty());
        const QImage a(plain), b(denoised);
        QCOMPARE(a.size(), QSize(640, 480));
        QCOMPARE(b.size(), a.size());
        QVERIFY(a != b);  // the 3D view and the slices show the filtered volume

        // Refused values: exit 1, one line naming the flag, no screenshot.
        const QString shot = dir.path() + "/bad.png";
        const std::vector<std::pair<QStringList, QString>> bad = {
            {{input, "--denoise", "gaussian"}, "--denoise"},
            {{input, "--denoise", ""}, "--denoise"},
            {{input, "--denoise", "median", "--strength", "0"}, "--strength"},
            {{input, "--denoise", "median", "--strength", "-1"}, "--strength"},
            {{input, "--denoise", "median", "--strength", "11"}, "--strength"},
            {{input, "--denoise", "median", "--strength", "nan"}, "--strength"},
            {{input, "--denoise", "median", "--strength", "1e308"}, "--strength"},
            {{input, "--denoise", "median", "--strength", "two"}, "--strength"},
            {{"--denoise", "median"}, "--"},  // no INPUT
        };
        for (const auto& [args, flag] : bad) {
            std::tie(rc, err) = runView(args + QStringList{"--screenshot", shot});
            QVERIFY2(rc == 1, qPrintable(args.join(' ') + ": " + err));
            QVERIFY2(err.contains(flag), qPrintable(err));
            QCOMPARE(err.trimmed().count('\n'), 0);
            QVERIFY(!QFile::exists(shot));
        }
    }
};

QTEST_MAIN(DenoiseTest)
#include "denoise_test.moc"
