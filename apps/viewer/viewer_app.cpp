#include "viewer_app.h"

#include <QApplication>
#include <QCommandLineParser>
#include <QElapsedTimer>
#include <QEventLoop>
#include <QTimer>

#include <algorithm>
#include <cstdio>
#include <vector>
#include <cstdlib>
#include <string>

#include <lucent/render/render_options.h>

#include "viewer_window.h"

namespace lucent::viewer {

namespace {
int fail(int code, const std::string& message) {
    std::fprintf(stderr, "lucent view: %s\n", message.c_str());
    return code;
}

constexpr const char* kUsage =
    "Usage: lucent view [INPUT] [--scene FILE] [--screenshot OUT.png] [--size WxH] [--timeout S]\n"
    "Lucent viewer: 3D rendering and axial, coronal, sagittal slices.\n"
    "  INPUT              volume file or folder (DICOM, NIfTI, NRRD, MetaImage, image stack)\n"
    "  --scene FILE       scene file (as `lucent render --scene` reads) for the 3D view\n"
    "  --screenshot OUT   lay the window out (QT_QPA_PLATFORM=offscreen works), wait for the\n"
    "                     full-quality 3D frame, save the window as a PNG and exit\n"
    "  --size WxH         window size for --screenshot (default 1200x850)\n"
    "  --timeout S        seconds --screenshot waits for the frame (default 600)\n"
    "  --bench-rotate N   headless: N coarse orbit steps of 3 degrees, each awaited, then the\n"
    "                     full frame; prints the latencies (request to frame on screen)\n";

}  // namespace

int runViewer(int argc, char** argv) {
    // Help needs no display: answer it before Qt looks for a platform plugin.
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "-h" || a == "--help" || a == "--help-all") {
            std::fputs(kUsage, stdout);
            return 0;
        }
    }
    bool wantsScreenshot = false;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a.rfind("--screenshot", 0) == 0 || a.rfind("--bench-rotate", 0) == 0) wantsScreenshot = true;
    }
    const auto set = [](const char* name) {
        const char* v = std::getenv(name);
        return v && *v;
    };
    if (!set("QT_QPA_PLATFORM")) {
        if (wantsScreenshot) {
            ::setenv("QT_QPA_PLATFORM", "offscreen", 1);  // headless: no display needed
        } else if (!set("DISPLAY") && !set("WAYLAND_DISPLAY")) {
            return fail(1, "no display (DISPLAY and WAYLAND_DISPLAY are unset); use --screenshot OUT.png for headless use");
        }
    }
    QApplication app(argc, argv);
    QApplication::setApplicationName("lucent-view");
    QCommandLineParser parser;
    parser.setApplicationDescription("Lucent viewer: 3D rendering and axial, coronal, sagittal slices");
    parser.addPositionalArgument("INPUT", "volume file or folder (DICOM, NIfTI, NRRD, MetaImage, image stack)");
    QCommandLineOption screenshot("screenshot", "save the window as a PNG once the 3D view is at full quality, then exit", "OUT.png");
    QCommandLineOption scene("scene", "scene file (as `lucent render --scene` reads) for the 3D view", "FILE");
    QCommandLineOption size("size", "window size for --screenshot (default 1200x850)", "WxH", "1200x850");
    QCommandLineOption benchRotate("bench-rotate", "measure N coarse orbit frames", "N");
    QCommandLineOption timeout("timeout", "seconds --screenshot waits for the full-quality frame", "S", "600");
    parser.addOption(screenshot);
    parser.addOption(scene);
    parser.addOption(size);
    parser.addOption(timeout);
    parser.addOption(benchRotate);
    if (!parser.parse(QApplication::arguments())) return fail(1, parser.errorText().toStdString());
    const QStringList positional = parser.positionalArguments();
    if (positional.size() > 1) return fail(1, "expected at most one INPUT");
    const bool headless = parser.isSet(screenshot) || parser.isSet(benchRotate);

    std::optional<render::RenderOptions> sceneOptions;
    if (parser.isSet(scene)) {
        auto loaded = render::loadSceneFile(parser.value(scene).toStdString());
        if (!loaded) return fail(2, loaded.error().describe());
        sceneOptions = std::move(loaded).value();
    }
    std::string input = positional.isEmpty() ? std::string() : positional.front().toStdString();
    if (input.empty() && sceneOptions) input = sceneOptions->inputPath;
    if (headless && input.empty()) return fail(1, "--screenshot needs an INPUT (or a scene file naming one)");

    ViewerWindow window;
    window.setErrorDialogsEnabled(!headless);
    if (!headless) {
        if (sceneOptions) window.setRenderOptions(*sceneOptions);
        window.setSeriesChooser(ViewerWindow::dialogSeriesChooser(&window));
        if (!input.empty()) window.openPathAsync(input);
        window.show();
        return app.exec();
    }
    if (!window.openPath(input)) return fail(2, window.lastError());
    if (sceneOptions) window.setRenderOptions(*sceneOptions);
    auto wh = render::parseSize(parser.value(size).toStdString());
    if (!wh) return fail(1, wh.error().describe());
    bool okTimeout = false;
    const double seconds = parser.value(timeout).toDouble(&okTimeout);
    if (!okTimeout || seconds <= 0) return fail(1, "--timeout must be a positive number of seconds");
    window.resize(wh->first, wh->second);
    window.show();
    RenderView* view = window.renderView();
    // Poll the view from the event loop (no busy waiting: the worker needs the CPU).
    QElapsedTimer timer;
    timer.start();
    QEventLoop loop;
    QTimer poll;
    int code = 0;
    std::string message;
    QObject::connect(&poll, &QTimer::timeout, &loop, [&] {
        if (view->idle() && !view->lastError().empty()) {
            code = 2;
            message = view->lastError();
            loop.quit();
        } else if (view->idle() && view->fullFramesShown() > 0 && view->image().size() == view->size()) {
            loop.quit();
        } else if (timer.elapsed() > seconds * 1000) {
            code = 4;
            message = "timed out waiting for the full-quality frame";
            loop.quit();
        }
    });
    poll.start(50);
    loop.exec();
    poll.stop();
    if (code != 0) return fail(code, message);
    QApplication::processEvents();
    if (parser.isSet(benchRotate)) {
        const int steps = parser.value(benchRotate).toInt();
        if (steps < 1 || steps > 100000) return fail(1, "--bench-rotate must be 1..100000");
        std::vector<double> coarse;
        const auto waitFor = [&](auto done) {
            QEventLoop l;
            QTimer t;
            QObject::connect(&t, &QTimer::timeout, &l, [&] {
                if (done() || timer.elapsed() > seconds * 1000) l.quit();
            });
            t.start(1);
            l.exec();
        };
        for (int i = 0; i < steps; ++i) {
            const int before = view->framesShown();
            view->orbit(3, 0, true);
            waitFor([&] { return view->framesShown() > before && view->latestShown(); });
            coarse.push_back(view->lastLatencyMs());
        }
        waitFor([&] { return view->idle(); });
        std::sort(coarse.begin(), coarse.end());
        std::printf("3D view %dx%d: %d coarse frames (1/4 resolution, 2x step): median %.1f ms, max %.1f ms "
                    "request to screen; full frame %.1f ms render, %.1f ms to screen\n",
                    view->width(), view->height(), steps, coarse[coarse.size() / 2], coarse.back(),
                    view->lastFrameMs(), view->lastLatencyMs());
        if (!parser.isSet(screenshot)) return 0;
    }
    const QString out = parser.value(screenshot);
    if (!window.grab().save(out, "PNG")) return fail(4, out.toStdString() + ": cannot write the PNG");
    return 0;
}

}  // namespace lucent::viewer
