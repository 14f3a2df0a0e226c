#include "viewer_app.h"

#include <lucent/core/version.h>
#include <lucent/io/output_guard.h>
#include <lucent/render/render_options.h>
#include <lucent/render/renderer.h>
#include <lucent/scene/scene_file.h>
#include <lucent/volume/denoise.h>

#include <QApplication>
#include <QCommandLineParser>
#include <QElapsedTimer>
#include <QEventLoop>
#include <QMouseEvent>
#include <QTimer>
#include <QWheelEvent>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "viewer_window.h"

namespace lucent::viewer {

namespace {
// "WxH" with 1..16384 pixels a side (--size, --view-size).
Result<std::pair<int, int>> parseSize(const std::string& text, const char* option) {
    const QStringList parts =
        QString::fromStdString(text).split(QChar('x'), Qt::KeepEmptyParts, Qt::CaseInsensitive);
    bool okW = false, okH = false;
    const int w = parts.size() == 2 ? parts[0].toInt(&okW) : 0;
    const int h = parts.size() == 2 ? parts[1].toInt(&okH) : 0;
    if (!okW || !okH || w < 1 || h < 1 || w > 16384 || h > 16384) {
        return makeError(ErrorCode::InvalidArgument, std::string(option) +
                                                         " expects WxH with 1..16384 pixels per "
                                                         "side, got '" +
                                                         text + "'");
    }
    return std::pair<int, int>{w, h};
}

// "X,Y,Z": three finite numbers (--eye, --look-at; LPS mm).
Result<Vec3d> parsePoint(const QString& text, const char* option) {
    const QStringList parts = text.split(QChar(','));
    Vec3d p;
    bool ok = parts.size() == 3;
    for (int i = 0; ok && i < 3; ++i) {
        p[i] = parts[i].trimmed().toDouble(&ok);
        ok = ok && std::isfinite(p[i]);
    }
    if (!ok) {
        return makeError(ErrorCode::InvalidArgument, std::string(option) +
                                                         " expects X,Y,Z (three finite numbers, "
                                                         "LPS mm), got '" +
                                                         text.toStdString() + "'");
    }
    return p;
}

int fail(int code, const std::string& message) {
    std::fprintf(stderr, "lucent view: %s\n", message.c_str());
    return code;
}

// Qt's own lines (platform plugin, fonts, image-format warnings) would come before or instead
// of the one error line: they are shown only with --verbose. Fatal ones always print.
bool& qtVerbose() {
    static bool verbose = false;
    return verbose;
}

void onQtMessage(QtMsgType type, const QMessageLogContext&, const QString& message) {
    if (qtVerbose() || type == QtFatalMsg) {
        std::fprintf(stderr, "lucent view: qt: %s\n", message.toLocal8Bit().constData());
    }
}

std::int64_t nowNs() {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(
               std::chrono::steady_clock::now().time_since_epoch())
        .count();
}

// CPU time of the calling thread: a dispatch that took long in wall time but little CPU was
// preempted (the render threads and other work share the cores), not busy.
std::int64_t threadCpuNs() {
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return std::int64_t(ts.tv_sec) * 1000000000 + ts.tv_nsec;
}

// The p-quantile (0..1) of a sorted sample, nearest rank; 0 for an empty one.
double quantile(const std::vector<double>& sorted, double p) {
    if (sorted.empty())
        return 0;
    const auto i = static_cast<std::size_t>(std::lround(p * double(sorted.size() - 1)));
    return sorted[std::min(i, sorted.size() - 1)];
}

// A QApplication that can time every event it dispatches (outermost dispatches only: nested
// ones are inside them), by event type, for --bench-interact's "what blocks the UI thread".
class TimingApplication : public QApplication {
public:
    using QApplication::QApplication;
    struct Slowest {
        double maxMs = 0;
        double maxCpuMs = 0;  // the UI thread's CPU time in that longest dispatch
        double totalMs = 0;
        int count = 0;
    };
    bool timing = false;
    std::map<int, Slowest> byType;

    bool notify(QObject* receiver, QEvent* event) override {
        if (!timing || depth_ > 0)
            return QApplication::notify(receiver, event);
        const int type = int(event->type());
        ++depth_;
        const std::int64_t t0 = nowNs();
        const std::int64_t c0 = threadCpuNs();
        const bool result = QApplication::notify(receiver, event);
        const double ms = double(nowNs() - t0) / 1e6;
        const double cpuMs = double(threadCpuNs() - c0) / 1e6;
        --depth_;
        Slowest& s = byType[type];
        if (ms > s.maxMs) {
            s.maxMs = ms;
            s.maxCpuMs = cpuMs;
        }
        s.totalMs += ms;
        ++s.count;
        return result;
    }

private:
    int depth_ = 0;
};

// --bench-interact: a scripted left-drag rotation of `seconds` with mouse-move events at 60 Hz
// sent to the 3D view from a 1 ms precise timer on the UI thread. The same timer measures how
// long the UI thread is blocked (the gap between two ticks minus the interval: event handlers,
// painting, delivering frames). Latency is from the mouse event to the paint of the first frame
// that reflects it (or a later event), and, per painted coarse frame, from the event it answers.
// After the release: the full-quality frame's time to screen and render time, then the same
// camera rendered by the library on this thread (no viewer in between) for comparison.
struct DragEvent {
    std::int64_t ns;
    std::uint64_t generation;
};

// What one --bench-interact drag recorded.
struct DragTrace {
    std::vector<DragEvent> events;  // the mouse moves and the generation each requested
    std::vector<RenderView::PaintedFrame> painted;
    std::vector<double> gapsMs;  // between timer ticks
    std::int64_t startNs = 0;
    std::int64_t releaseNs = 0;
    bool timedOut = false;
};

// Drags across the view at 60 events a second for `seconds`, then waits for the full frame.
DragTrace dragOrbit(TimingApplication& app,
                    RenderView* view,
                    double seconds,
                    double timeoutSeconds) {
    DragTrace trace;
    auto& events = trace.events;
    auto& painted = trace.painted;
    auto& gapsMs = trace.gapsMs;
    view->onPainted = [&](const RenderView::PaintedFrame& f) { painted.push_back(f); };
    const int moves = std::max(1, int(std::lround(seconds * 60)));
    const double eventIntervalNs = 1e9 / 60;
    const QPointF centre(view->width() / 2.0, view->height() / 2.0);
    // 270 degrees over the drag (half a turn per view width) and a slow vertical wave.
    const double dxPerMove = 1.5 * view->width() / moves;
    const auto positionAt = [&](int i) {
        return centre + QPointF(dxPerMove * i - 0.75 * view->width(),
                                0.15 * view->height() * std::sin(6.28318530718 * i / moves));
    };
    const auto send = [&](QEvent::Type type, QPointF pos, Qt::MouseButton button,
                          Qt::MouseButtons buttons) {
        QMouseEvent e(type, pos, view->mapToGlobal(pos), button, buttons, Qt::NoModifier);
        QApplication::sendEvent(view, &e);
    };
    enum class Phase { Dragging, WaitFull, Done } phase = Phase::Dragging;
    int sent = 0;
    std::int64_t& releaseNs = trace.releaseNs;
    std::uint64_t releaseGeneration = 0;
    const std::int64_t startNs = trace.startNs = nowNs();
    std::int64_t lastTickNs = startNs;
    send(QEvent::MouseButtonPress, positionAt(0), Qt::LeftButton, Qt::LeftButton);
    QEventLoop loop;
    QTimer tick;
    tick.setTimerType(Qt::PreciseTimer);
    tick.setInterval(1);
    bool& timedOut = trace.timedOut;
    QObject::connect(&tick, &QTimer::timeout, &loop, [&] {
        const std::int64_t t = nowNs();
        gapsMs.push_back(double(t - lastTickNs) / 1e6);
        lastTickNs = t;
        if (phase == Phase::Dragging && double(t - startNs) >= eventIntervalNs * sent) {
            ++sent;
            if (sent <= moves) {
                send(QEvent::MouseMove, positionAt(sent), Qt::NoButton, Qt::LeftButton);
                events.push_back({t, view->requestedGeneration()});
            } else {
                send(QEvent::MouseButtonRelease, positionAt(moves), Qt::LeftButton, Qt::NoButton);
                releaseNs = t;
                releaseGeneration = view->requestedGeneration();
                phase = Phase::WaitFull;
            }
        } else if (phase == Phase::WaitFull && view->idle() && !painted.empty() &&
                   painted.back().full && painted.back().generation >= releaseGeneration) {
            phase = Phase::Done;
            loop.quit();
        }
        if (double(t - startNs) > timeoutSeconds * 1e9) {
            timedOut = true;
            loop.quit();
        }
    });
    tick.start();
    app.timing = true;
    loop.exec();
    app.timing = false;
    tick.stop();
    view->onPainted = nullptr;
    return trace;
}

struct LibraryComparison {
    std::vector<double> direct, viewerRender, viewerToScreen;  // sorted ms
};

// The viewer's full frame against the library rendering the same camera on this thread:
// 0, or the exit code after fail().
int compareWithLibrary(RenderView* view, double timeoutSeconds, LibraryComparison& out) {
    // The same camera and size through the library alone, on this thread, alternated with
    // the viewer re-rendering its full frame (same camera) so both see the same machine load.
    std::vector<double>& direct = out.direct;
    std::vector<double>& viewerRender = out.viewerRender;
    std::vector<double>& viewerToScreen = out.viewerToScreen;
    auto setup = render::buildScene(view->volume(), view->currentOptions());
    if (!setup)
        return fail(2, setup.error().describe());
    render::Renderer renderer;
    if (auto warm = renderer.render(setup->scene, setup->params); !warm)
        return fail(4, warm.error().describe());
    for (int i = 0; i < 3; ++i) {
        auto r = renderer.render(setup->scene, setup->params);
        if (!r)
            return fail(4, r.error().describe());
        direct.push_back(r->stats.milliseconds);
        RenderView::PaintedFrame last;
        view->onPainted = [&](const RenderView::PaintedFrame& f) { last = f; };
        view->orbit(0, 0, false);  // a full request, same camera
        const std::uint64_t gen = view->requestedGeneration();
        QEventLoop l;
        QTimer poll;
        poll.setTimerType(Qt::PreciseTimer);
        const std::int64_t t0 = nowNs();
        QObject::connect(&poll, &QTimer::timeout, &l, [&] {
            if ((last.full && last.generation >= gen) ||
                double(nowNs() - t0) > timeoutSeconds * 1e9)
                l.quit();
        });
        poll.start(1);
        l.exec();
        view->onPainted = nullptr;
        if (!(last.full && last.generation >= gen))
            return fail(4, "--bench-interact timed out");
        viewerRender.push_back(last.renderMs);
        viewerToScreen.push_back(double(last.paintedNs - last.requestedNs) / 1e6);
    }
    std::sort(direct.begin(), direct.end());
    std::sort(viewerRender.begin(), viewerRender.end());
    std::sort(viewerToScreen.begin(), viewerToScreen.end());
    return 0;
}

// The "slowest_events" list of the --bench-interact report.
std::string slowestEvents(const TimingApplication& app) {
    // The three event types whose longest dispatch was longest (the tick timer's own
    // QEvent::Timer includes the mouse events it sends).
    std::vector<std::pair<int, TimingApplication::Slowest>> types(app.byType.begin(),
                                                                  app.byType.end());
    std::sort(types.begin(), types.end(),
              [](const auto& a, const auto& b) { return a.second.maxMs > b.second.maxMs; });
    std::string slowest;
    for (std::size_t i = 0; i < std::min<std::size_t>(4, types.size()); ++i) {
        char item[200];
        std::snprintf(item, sizeof item,
                      "%s{\"qevent_type\": %d, \"max_ms\": %.1f, \"max_cpu_ms\": %.1f, "
                      "\"total_ms\": %.0f, \"count\": %d}",
                      i ? ", " : "", types[i].first, types[i].second.maxMs,
                      types[i].second.maxCpuMs, types[i].second.totalMs, types[i].second.count);
        slowest += item;
    }
    return slowest;
}

int benchInteract(TimingApplication& app, RenderView* view, double seconds, double timeoutSeconds) {
    const DragTrace trace = dragOrbit(app, view, seconds, timeoutSeconds);
    if (trace.timedOut)
        return fail(4, "--bench-interact timed out");
    if (!view->lastError().empty())
        return fail(2, view->lastError());
    const auto& events = trace.events;
    const auto& painted = trace.painted;
    const std::int64_t releaseNs = trace.releaseNs, startNs = trace.startNs;

    // Latencies.
    std::vector<double> eventLatency, frameLatency, coarseRender;
    std::size_t next = 0;
    int coarseFrames = 0;
    for (const auto& f : painted) {
        if (f.full)
            continue;
        ++coarseFrames;
        frameLatency.push_back(double(f.paintedNs - f.requestedNs) / 1e6);
        coarseRender.push_back(f.renderMs);
    }
    int eventsWithoutCoarse = 0;
    for (const auto& e : events) {
        while (next < painted.size() && painted[next].generation < e.generation) ++next;
        if (next == painted.size() || painted[next].full) {
            ++eventsWithoutCoarse;  // answered by the full frame after the release
            continue;
        }
        eventLatency.push_back(double(painted[next].paintedNs - e.ns) / 1e6);
    }
    std::sort(eventLatency.begin(), eventLatency.end());
    std::sort(frameLatency.begin(), frameLatency.end());
    std::sort(coarseRender.begin(), coarseRender.end());
    std::vector<double> blocks;
    for (double g : trace.gapsMs) blocks.push_back(std::max(0.0, g - 1.0));
    std::sort(blocks.begin(), blocks.end());
    const auto& full = painted.back();
    const double fullToScreenMs = double(full.paintedNs - releaseNs) / 1e6;
    const double dragSeconds = double(releaseNs - startNs) / 1e9;

    LibraryComparison library;
    if (const int code = compareWithLibrary(view, timeoutSeconds, library))
        return code;
    const auto& direct = library.direct;
    const auto& viewerRender = library.viewerRender;
    const auto& viewerToScreen = library.viewerToScreen;
    const std::string slowest = slowestEvents(app);

    std::printf(
        "{\"benchmark\": \"view-interact\", \"view_width\": %d, \"view_height\": %d, "
        "\"drag_seconds\": %.2f, \"mouse_events\": %zu, \"coarse_frames_painted\": %d, "
        "\"coarse_fps\": %.1f, \"coarse_render_ms_median\": %.1f, \"coarse_downscale_final\": %d, "
        "\"event_to_frame_ms\": {\"median\": %.1f, \"p90\": %.1f, \"max\": %.1f}, "
        "\"events_answered_by_full_frame\": %d, "
        "\"coarse_frame_latency_ms\": {\"median\": %.1f, \"p90\": %.1f, \"max\": %.1f}, "
        "\"ui_block_ms\": {\"max\": %.1f, \"p99\": %.2f, \"median\": %.2f, \"over_16ms\": %zu, "
        "\"ticks\": %zu}, "
        "\"full_frame\": {\"to_screen_ms\": %.1f, \"render_ms\": %.1f, "
        "\"repeat_to_screen_ms\": %.1f, \"repeat_render_ms\": %.1f, "
        "\"library_same_camera_ms\": %.1f}, \"slowest_events\": [%s]}\n",
        view->width(), view->height(), dragSeconds, events.size(), coarseFrames,
        coarseFrames / std::max(1e-9, dragSeconds), quantile(coarseRender, 0.5),
        view->coarseDownscale(), quantile(eventLatency, 0.5), quantile(eventLatency, 0.9),
        eventLatency.empty() ? 0.0 : eventLatency.back(), eventsWithoutCoarse,
        quantile(frameLatency, 0.5), quantile(frameLatency, 0.9),
        frameLatency.empty() ? 0.0 : frameLatency.back(), blocks.empty() ? 0.0 : blocks.back(),
        quantile(blocks, 0.99), quantile(blocks, 0.5),
        std::size_t(std::count_if(blocks.begin(), blocks.end(), [](double b) { return b > 16; })),
        blocks.size(), fullToScreenMs, full.renderMs, quantile(viewerToScreen, 0.5),
        quantile(viewerRender, 0.5), quantile(direct, 0.5), slowest.c_str());
    return 0;
}

// --bench-slices: per slice view, `steps` wheel notches one at a time, each awaited: the wheel
// event's dispatch (the UI thread's block) and the time until its slice is on screen; then a
// burst of 10 notches at 60 Hz and the time until the newest is shown. Prints one JSON object
// with the load and first-frame times measured by the caller.
std::string benchSliceViews(ViewerWindow& window, int steps, double timeoutSeconds) {
    std::string views;
    for (SliceView* view : {window.axialView(), window.coronalView(), window.sagittalView()}) {
        const QPointF centre(view->width() / 2.0, view->height() / 2.0);
        const auto wheel = [&](int delta) {
            QWheelEvent e(centre, view->mapToGlobal(centre), {}, {0, delta}, Qt::NoButton,
                          Qt::NoModifier, Qt::NoScrollPhase, false);
            QApplication::sendEvent(view, &e);
        };
        const auto awaitShown = [&] {
            QElapsedTimer t;
            t.start();
            while (!view->sliceReady() && double(t.elapsed()) < timeoutSeconds * 1000) {
                QApplication::processEvents(QEventLoop::WaitForMoreEvents, 5);
            }
            QApplication::processEvents();  // the paint
        };
        // Step away from the middle and back, so every step is a new slice.
        const int direction = view->sliceIndex() + steps < view->sliceCount() ? 1 : -1;
        std::vector<double> dispatch, shown;
        for (int i = 0; i < steps; ++i) {
            const std::int64_t t0 = nowNs();
            wheel(120 * direction);
            const std::int64_t t1 = nowNs();
            awaitShown();
            dispatch.push_back(double(t1 - t0) / 1e6);
            shown.push_back(double(nowNs() - t0) / 1e6);
        }
        std::sort(dispatch.begin(), dispatch.end());
        std::sort(shown.begin(), shown.end());
        // A burst: 10 notches 16 ms apart (a fast wheel), then until the last one is shown.
        const std::int64_t b0 = nowNs();
        double burstDispatchMax = 0;
        for (int i = 0; i < 10; ++i) {
            const std::int64_t t0 = nowNs();
            wheel(-120 * direction);
            burstDispatchMax = std::max(burstDispatchMax, double(nowNs() - t0) / 1e6);
            QElapsedTimer gap;
            gap.start();
            while (gap.elapsed() < 16)
                QApplication::processEvents(QEventLoop::WaitForMoreEvents, 2);
        }
        awaitShown();
        const double burstMs = double(nowNs() - b0) / 1e6;
        char item[400];
        std::snprintf(item, sizeof item,
                      "%s\"%s\": {\"step_to_screen_ms\": {\"median\": %.1f, \"max\": %.1f}, "
                      "\"wheel_dispatch_ms\": {\"median\": %.1f, \"max\": %.1f}, "
                      "\"burst_of_10_to_newest_ms\": %.0f, \"burst_dispatch_max_ms\": %.1f}",
                      views.empty() ? "" : ", ",
                      view == window.axialView()     ? "axial"
                      : view == window.coronalView() ? "coronal"
                                                     : "sagittal",
                      quantile(shown, 0.5), shown.back(), quantile(dispatch, 0.5), dispatch.back(),
                      burstMs, burstDispatchMax);
        views += item;
    }
    return "{" + views + "}";
}

// Then the same steps with every reslice on the UI thread (as before the worker), for the
// comparison under the same machine load.
int benchSlices(ViewerWindow& window,
                int steps,
                double timeoutSeconds,
                double loadMs,
                double slicesMs,
                double firstFrameMs,
                bool alsoSync) {
    const std::string views = benchSliceViews(window, steps, timeoutSeconds);
    std::string sync = "null";
    if (alsoSync) {
        for (SliceView* v : {window.axialView(), window.coronalView(), window.sagittalView()}) {
            v->setAsyncResliceVoxels(std::numeric_limits<std::int64_t>::max());
        }
        sync = benchSliceViews(window, steps, timeoutSeconds);
    }
    const auto& d = window.volume()->dims();
    std::printf(
        "{\"benchmark\": \"view-slices\", \"dims\": [%lld, %lld, %lld], \"load_ms\": %.0f, "
        "\"slices_shown_ms\": %.0f, \"first_3d_frame_ms\": %.0f, \"views\": %s, "
        "\"views_ui_thread_reslice\": %s}\n",
        (long long)d.x, (long long)d.y, (long long)d.z, loadMs, slicesMs, firstFrameMs,
        views.c_str(), sync.c_str());
    return 0;
}

struct LayerRequests {
    std::vector<ViewerWindow::SegmentationRequest> segmentations;  // in drawing order
    std::optional<ViewerWindow::OverlayRequest> overlay;
};

// --segmentation, --segment-colors (both repeatable, the k-th table with the k-th label map),
// --overlay, --overlay-range, --overlay-colormap, with the messages of `lucent slice`.
Result<LayerRequests> layerRequests(const QCommandLineParser& parser,
                                    const QCommandLineOption& segmentation,
                                    const QCommandLineOption& colors,
                                    const QCommandLineOption& overlayFile,
                                    const QCommandLineOption& range,
                                    const QCommandLineOption& colormap) {
    LayerRequests r;
    const QStringList maps = parser.values(segmentation);
    const QStringList tables = parser.values(colors);
    if (std::size_t(maps.size()) > scene::kMaxSegmentations) {
        return makeError(ErrorCode::InvalidArgument,
                         "--segmentation is given " + std::to_string(maps.size()) +
                             " times; at most " + std::to_string(scene::kMaxSegmentations));
    }
    for (const auto& [values, flag] :
         {std::pair{&maps, "--segmentation"}, std::pair{&tables, "--segment-colors"}}) {
        if (values->contains(QString()))
            return makeError(ErrorCode::InvalidArgument, std::string(flag) + " needs a file name");
    }
    if (maps.isEmpty() && !tables.isEmpty())
        return makeError(ErrorCode::InvalidArgument, "--segment-colors needs --segmentation");
    if (tables.size() > maps.size()) {
        return makeError(ErrorCode::InvalidArgument,
                         "--segment-colors is given " + std::to_string(tables.size()) +
                             " times for " + std::to_string(maps.size()) +
                             " --segmentation (the k-th table goes with the k-th label map)");
    }
    for (qsizetype i = 0; i < maps.size(); ++i) {
        ViewerWindow::SegmentationRequest request;
        request.path = maps[i].toStdString();
        if (i < tables.size())
            request.colors = tables[i].toStdString();
        r.segmentations.push_back(std::move(request));
    }
    if (!parser.isSet(overlayFile)) {
        if (parser.isSet(range) || parser.isSet(colormap))
            return makeError(ErrorCode::InvalidArgument,
                             "--overlay-range and --overlay-colormap need --overlay");
        return r;
    }
    r.overlay = ViewerWindow::OverlayRequest{};
    r.overlay->path = parser.value(overlayFile).toStdString();
    if (parser.isSet(range)) {
        const QString text = parser.value(range);
        const QStringList parts = text.split(',');
        bool ok1 = false, ok2 = false;
        const double lo = parts.size() == 2 ? parts[0].toDouble(&ok1) : 0;
        const double hi = parts.size() == 2 ? parts[1].toDouble(&ok2) : 0;
        if (!ok1 || !ok2 || !std::isfinite(lo) || !std::isfinite(hi)) {
            return makeError(ErrorCode::InvalidArgument,
                             "--overlay-range takes two numbers separated by a comma, got '" +
                                 text.toStdString() + "'");
        }
        r.overlay->range = std::pair{lo, hi};
    }
    if (parser.isSet(colormap)) {
        const std::string name = parser.value(colormap).toStdString();
        const auto map = overlay::colormapFromString(name);
        if (!map) {
            std::string names;
            for (const auto m : overlay::allColormaps()) names += std::string(" ") + toString(m);
            return makeError(ErrorCode::InvalidArgument,
                             "--overlay-colormap must be one of" + names + ", got '" + name + "'");
        }
        r.overlay->colormap = *map;
    }
    return r;
}

// --denoise METHOD and --strength S with `lucent render`'s names and range. As there,
// --strength without --denoise changes the scene's denoising (and is otherwise unused).
Result<std::optional<scene::Denoising>> denoiseRequest(const QCommandLineParser& parser,
                                                       const QCommandLineOption& method,
                                                       const QCommandLineOption& strength,
                                                       std::optional<scene::Denoising> denoising) {
    double s = 1;
    if (parser.isSet(strength)) {
        bool ok = false;
        const QString text = parser.value(strength);
        s = text.toDouble(&ok);
        if (!ok || !(s >= 0.1 && s <= 10)) {  // NaN fails too
            return makeError(
                ErrorCode::InvalidArgument,
                "--strength must be a number from 0.1 to 10, got '" + text.toStdString() + "'");
        }
    }
    if (parser.isSet(method)) {
        const std::string name = parser.value(method).toStdString();
        if (!denoiseMethodFromString(name)) {
            return makeError(
                ErrorCode::InvalidArgument,
                "--denoise must be median, bilateral or diffusion, got '" + name + "'");
        }
        return std::optional(scene::Denoising{name, s});
    }
    if (parser.isSet(strength) && denoising)
        denoising->strength = s;
    return denoising;
}

constexpr const char* kUsage =
    "Usage: lucent view [INPUT] [--scene FILE] [--screenshot OUT.png] [--size WxH] [--timeout S]\n"
    "Lucent viewer: 3D rendering and axial, coronal, sagittal slices.\n"
    "  INPUT              volume file or folder (DICOM, NIfTI, NRRD, MetaImage, image stack)\n"
    "  --scene FILE       scene file (as `lucent render --scene` reads) for the 3D view; its\n"
    "                     fly-through starts fly mode at frame 1 (PageDown/PageUp step along)\n"
    "  --screenshot OUT   lay the window out (QT_QPA_PLATFORM=offscreen works), wait for the\n"
    "                     full-quality 3D frame, save the window as a PNG and exit\n"
    "  --size WxH         window size for --screenshot (default 1200x850)\n"
    "  --view-size WxH    instead: resize the window until the 3D view is WxH\n"
    "  --timeout S        seconds --screenshot waits for the frame (default 600)\n"
    "  --segmentation F   label map (integer labels, any grid) drawn over the slices and in\n"
    "                     3D; repeatable (up to 32 layers, later drawn over earlier)\n"
    "  --segment-colors F its names and colours (Lucent JSON, niivue JSON, ITK-SNAP);\n"
    "                     repeatable: the k-th goes with the k-th --segmentation\n"
    "  --denoise METHOD   speckle reduction of the volume: median, bilateral or diffusion\n"
    "                     (as `lucent render --denoise`); the 3D view and the slices show it\n"
    "  --strength S       its strength, 0.1..10 (default 1)\n"
    "  --slab MM          the slice views show a thick slab of MM mm (0 = thin, up to 1000)\n"
    "  --slab-mode MODE   mip, minip or mean (default mip)\n"
    "  --eye X,Y,Z        start in fly mode (virtual endoscopy) with the eye there (LPS mm)\n"
    "  --look-at X,Y,Z    and looking at this point (default: along the standard view)\n"
    "  --overlay F        a second volume (any grid) fused over the slices, and in 3D in\n"
    "                     composite mode\n"
    "  --overlay-range LO,HI  transparent below LO (default 40 % to 100 % of the 99.5th\n"
    "                     percentile of the non-zero |value|)\n"
    "  --overlay-colormap NAME  gray|hot|jet|turbo|viridis|two-sided (default hot, or two-sided\n"
    "                     when the overlay has both signs)\n"
    "  --bench-rotate N   headless: N coarse orbit steps of 3 degrees, each awaited, then the\n"
    "                     full frame; prints the latencies (request to frame on screen)\n"
    "  --bench-slices N   headless: N wheel notches per slice view, each awaited, and a burst\n"
    "                     of 10, with the worker then on the UI thread; prints one JSON object\n"
    "                     (load, first frame, per-step times)\n"
    "  --bench-fly N      headless: fly mode (at --eye, else the crosshair), N steps forward,\n"
    "                     each awaited; prints the coarse latencies and the full frame\n"
    "  --sync-reslice     reslice every volume on the UI thread (to compare with the worker)\n"
    "  --bench-interact S headless: a scripted S-second left-drag rotation, mouse events at\n"
    "                     60 Hz; prints one JSON object: event-to-frame latency, the longest UI\n"
    "                     thread blocks, the full frame after the release\n"
    "  --verbose          show Qt's own messages on stderr (hidden otherwise)\n";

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
        if (a.rfind("--screenshot", 0) == 0 || a.rfind("--bench-", 0) == 0)
            wantsScreenshot = true;
        if (a == "--verbose")
            qtVerbose() = true;
    }
    qInstallMessageHandler(onQtMessage);
    const auto set = [](const char* name) {
        const char* v = std::getenv(name);
        return v && *v;
    };
    if (!set("QT_QPA_PLATFORM")) {
        if (wantsScreenshot) {
            ::setenv("QT_QPA_PLATFORM", "offscreen", 1);  // headless: no display needed
        } else if (!set("DISPLAY") && !set("WAYLAND_DISPLAY")) {
            return fail(1,
                        "no display (DISPLAY and WAYLAND_DISPLAY are unset); use --screenshot "
                        "OUT.png for headless use");
        }
    }
    TimingApplication app(argc, argv);
    QApplication::setApplicationName("lucent-view");
    QApplication::setApplicationVersion(kVersion);
    QCommandLineParser parser;
    parser.setApplicationDescription(
        "Lucent viewer: 3D rendering and axial, coronal, sagittal slices");
    parser.addPositionalArgument(
        "INPUT", "volume file or folder (DICOM, NIfTI, NRRD, MetaImage, image stack)");
    QCommandLineOption screenshot(
        "screenshot", "save the window as a PNG once the 3D view is at full quality, then exit",
        "OUT.png");
    QCommandLineOption scene(
        "scene", "scene file (as `lucent render --scene` reads) for the 3D view", "FILE");
    QCommandLineOption size("size", "window size for --screenshot (default 1200x850)", "WxH",
                            "1200x850");
    QCommandLineOption benchRotate("bench-rotate", "measure N coarse orbit frames", "N");
    QCommandLineOption benchFly("bench-fly", "measure N coarse fly-mode steps", "N");
    parser.addOption(benchFly);
    QCommandLineOption benchSlicesOption("bench-slices", "measure N slice steps per slice view",
                                         "N");
    QCommandLineOption syncReslice("sync-reslice",
                                   "reslice on the UI thread, whatever the volume size");
    parser.addOption(benchSlicesOption);
    parser.addOption(syncReslice);
    QCommandLineOption viewSize("view-size", "resize the window so that the 3D view is WxH", "WxH");
    QCommandLineOption benchInteractOption("bench-interact",
                                           "script a rotation of S seconds at 60 Hz", "S");
    QCommandLineOption timeout("timeout", "seconds --screenshot waits for the full-quality frame",
                               "S", "600");
    parser.addOption(screenshot);
    parser.addOption(scene);
    parser.addOption(size);
    parser.addOption(timeout);
    parser.addOption(benchRotate);
    parser.addOption(benchInteractOption);
    parser.addOption(viewSize);
    QCommandLineOption segmentation("segmentation", "label map drawn over the slices (repeatable)",
                                    "F");
    QCommandLineOption segmentColors(
        "segment-colors", "names and colours of the k-th label map's labels (repeatable)", "F");
    QCommandLineOption overlayFile("overlay", "a second volume fused over the slices and in 3D",
                                   "F");
    QCommandLineOption overlayRange("overlay-range", "LO,HI of the overlay's colour map", "LO,HI");
    QCommandLineOption overlayColormap("overlay-colormap", "the overlay's colour map", "NAME");
    for (const auto* o :
         {&segmentation, &segmentColors, &overlayFile, &overlayRange, &overlayColormap})
        parser.addOption(*o);
    QCommandLineOption eyeOption("eye", "start in fly mode with the eye at X,Y,Z (LPS mm)",
                                 "X,Y,Z");
    QCommandLineOption lookAtOption("look-at", "fly mode: look at X,Y,Z (LPS mm)", "X,Y,Z");
    parser.addOption(eyeOption);
    parser.addOption(lookAtOption);
    QCommandLineOption denoiseOption("denoise", "speckle reduction: median|bilateral|diffusion",
                                     "METHOD");
    QCommandLineOption strengthOption("strength", "denoising strength 0.1..10 (default 1)", "S");
    parser.addOption(denoiseOption);
    parser.addOption(strengthOption);
    QCommandLineOption slabOption("slab", "slice views: a thick slab of MM mm (0 = thin)", "MM");
    QCommandLineOption slabModeOption("slab-mode", "the slab: mip|minip|mean (default mip)",
                                      "MODE");
    parser.addOption(slabOption);
    parser.addOption(slabModeOption);
    QCommandLineOption verbose("verbose", "show Qt's own messages on stderr");
    parser.addOption(verbose);
    if (!parser.parse(QApplication::arguments()))
        return fail(1, parser.errorText().toStdString());
    const QStringList positional = parser.positionalArguments();
    if (positional.size() > 1)
        return fail(1, "expected at most one INPUT");
    const bool headless = parser.isSet(screenshot) || parser.isSet(benchRotate) ||
                          parser.isSet(benchFly) || parser.isSet(benchInteractOption) ||
                          parser.isSet(benchSlicesOption);

    std::optional<render::RenderOptions> sceneOptions;
    scene::SceneFile sceneLayers;  // the scene's segmentation, overlay and denoising
    std::string input = positional.isEmpty() ? std::string() : positional.front().toStdString();
    io::ReadOptions readOptions;  // the scene's series, spacing, ... when its input is read
    if (parser.isSet(scene)) {
        auto loaded = scene::loadSceneFile(parser.value(scene).toStdString());
        if (!loaded)
            return fail(exitCodeFor(loaded.error().code), loaded.error().describe());
        sceneOptions = loaded->render;
        sceneLayers.segmentations = loaded->segmentations;
        sceneLayers.overlay = loaded->overlay;
        sceneLayers.denoise = loaded->denoise;
        sceneLayers.endoscopyFly = loaded->endoscopyFly;
        sceneLayers.measurements = loaded->measurements;
        if (input.empty()) {
            input = loaded->inputPath;
            readOptions = loaded->readOptions;
        }
    }
    if (headless && input.empty())
        return fail(1, "--screenshot needs an INPUT (or a scene file naming one)");
    if (parser.isSet(screenshot)) {
        // Before any loading: the screenshot must be a PNG name and must not overwrite an input.
        const std::string out = parser.value(screenshot).toStdString();
        if (auto ok = io::checkOutputExtension(out, {".png"}, "PNG"); !ok)
            return fail(1, ok.error().describe());
        std::vector<std::filesystem::path> inputs{input};
        if (parser.isSet(scene))
            inputs.emplace_back(parser.value(scene).toStdString());
        for (const auto* layerOption : {&segmentation, &segmentColors, &overlayFile}) {
            for (const QString& file : parser.values(*layerOption))
                inputs.emplace_back(file.toStdString());
        }
        if (auto ok = io::checkOutputs(inputs, {{out}}); !ok)
            return fail(1, ok.error().describe());
        // A folder that does not exist is bad input (exit 2).
        const std::filesystem::path folder = std::filesystem::path(out).parent_path().empty()
                                                 ? "."
                                                 : std::filesystem::path(out).parent_path();
        std::error_code ec;
        if (!std::filesystem::is_directory(folder, ec)) {
            return fail(2, out + ": the folder " + folder.string() + " does not exist");
        }
    }

    auto layers = layerRequests(parser, segmentation, segmentColors, overlayFile, overlayRange,
                                overlayColormap);
    if (!layers)
        return fail(1, layers.error().describe());
    // The command line's layers replace the scene's.
    if (!layers->segmentations.empty())
        sceneLayers.segmentations.clear();
    if (layers->overlay)
        sceneLayers.overlay.reset();
    if ((!layers->segmentations.empty() || layers->overlay) && input.empty())
        return fail(1, "--segmentation and --overlay need an INPUT");

    std::optional<Vec3d> eye, lookAt;
    if (parser.isSet(eyeOption)) {
        auto p = parsePoint(parser.value(eyeOption), "--eye");
        if (!p)
            return fail(1, p.error().describe());
        eye = *p;
    }
    if (parser.isSet(lookAtOption)) {
        if (!eye)
            return fail(1, "--look-at needs --eye");
        auto p = parsePoint(parser.value(lookAtOption), "--look-at");
        if (!p)
            return fail(1, p.error().describe());
        if (*p == *eye)
            return fail(1, "--look-at must differ from --eye");
        lookAt = *p;
    }
    if (eye && input.empty())
        return fail(1, "--eye needs an INPUT (or a scene file naming one)");
    if (eye)
        sceneLayers.endoscopyFly.reset();  // --eye replaces the scene's fly-through (as `render`)
    const auto denoising =
        denoiseRequest(parser, denoiseOption, strengthOption, sceneLayers.denoise);
    if (!denoising)
        return fail(1, denoising.error().describe());
    if (parser.isSet(denoiseOption) && input.empty())
        return fail(1, "--denoise needs an INPUT (or a scene file naming one)");
    double slabMm = 0;
    if (parser.isSet(slabOption)) {
        bool ok = false;
        slabMm = parser.value(slabOption).toDouble(&ok);
        if (!ok || !(slabMm >= 0 && slabMm <= 1000))
            return fail(1, "--slab must be 0..1000 mm, got '" +
                               parser.value(slabOption).toStdString() + "'");
    }
    const auto slabMode = mpr::slabModeFromString(parser.value(slabModeOption).toStdString().empty()
                                                      ? std::string("mip")
                                                      : parser.value(slabModeOption).toStdString());
    if (!slabMode)
        return fail(1, "--slab-mode must be mip, minip or mean, got '" +
                           parser.value(slabModeOption).toStdString() + "'");

    ViewerWindow window;
    window.setErrorDialogsEnabled(!headless);
    if (slabMm > 0)
        window.setSlab(slabMm, *slabMode);
    if (!headless) {
        if (sceneOptions)
            window.setRenderOptions(*sceneOptions);
        window.setSeriesChooser(ViewerWindow::dialogSeriesChooser(&window));
        window.setRecentFilesStore(RecentFiles::defaultStore());
        if (!input.empty())
            window.openPathAsync(input, readOptions);
        // They wait for the volume, then load on their own threads.
        window.openSceneLayers(sceneLayers, true);
        if (!sceneLayers.measurements.empty() && !input.empty())
            window.setMeasurements(sceneLayers.measurements);  // waits for the volume
        for (const auto& request : layers->segmentations) window.openSegmentationAsync(request);
        if (layers->overlay)
            window.openOverlayAsync(*layers->overlay);
        if (eye)
            (void)window.startFly(*eye, lookAt);  // waits for the volume; points checked above
        if (sceneLayers.endoscopyFly && !input.empty())
            (void)window.setFlyPath(sceneLayers.endoscopyFly);  // waits; errors on the status bar
        if (*denoising && !input.empty())
            (void)window.setDenoise(*denoising);  // waits for the volume; checked above
        window.show();
        return app.exec();
    }
    if (parser.isSet(syncReslice)) {
        for (SliceView* v : {window.axialView(), window.coronalView(), window.sagittalView()}) {
            v->setAsyncResliceVoxels(std::numeric_limits<std::int64_t>::max());
        }
    }
    QElapsedTimer sinceStart;
    sinceStart.start();
    if (!window.openPath(input, readOptions))
        return fail(2, window.lastError());
    if (!window.openSceneLayers(sceneLayers, false))
        return fail(2, window.lastError());
    window.setMeasurements(sceneLayers.measurements);
    for (const auto& request : layers->segmentations) {
        if (!window.openSegmentation(request))
            return fail(2, window.lastError());
    }
    if (layers->overlay && !window.openOverlay(*layers->overlay))
        return fail(2, window.lastError());
    const double loadMs = double(sinceStart.elapsed());
    if (sceneOptions)
        window.setRenderOptions(*sceneOptions);
    if (eye) {
        if (auto started = window.startFly(*eye, lookAt); !started)
            return fail(1, started.error().describe());
    }
    if (sceneLayers.endoscopyFly) {  // the scene file's path: bad input
        if (auto flown = window.setFlyPath(sceneLayers.endoscopyFly); !flown)
            return fail(2, flown.error().describe());
    }
    if (*denoising) {  // on its worker; the frame awaited below is the filtered volume's
        if (auto ok = window.setDenoise(*denoising); !ok)
            return fail(1, ok.error().describe());
    }
    auto wh = parseSize(parser.value(size).toStdString(), "--size");
    if (!wh)
        return fail(1, wh.error().describe());
    bool okTimeout = false;
    const double seconds = parser.value(timeout).toDouble(&okTimeout);
    if (!okTimeout || !(seconds > 0) || !std::isfinite(seconds)) {
        return fail(1, "--timeout must be a positive, finite number of seconds");
    }
    window.resize(wh->first, wh->second);
    window.show();
    RenderView* view = window.renderView();
    if (parser.isSet(viewSize)) {
        // Grow or shrink the window until the 3D view has the asked size (the side column's
        // width depends on its contents).
        auto want = parseSize(parser.value(viewSize).toStdString(), "--view-size");
        if (!want)
            return fail(1, want.error().describe());
        // The view gets half of what the window gains (2 x 2 grid): twice the difference.
        QApplication::processEvents();
        for (int i = 0; i < 8 && view->size() != QSize(want->first, want->second); ++i) {
            window.resize(window.size() + 2 * (QSize(want->first, want->second) - view->size()));
            QApplication::processEvents();
        }
        if (view->size() != QSize(want->first, want->second)) {
            return fail(4, "--view-size: the 3D view cannot be made that size");
        }
    }
    // Poll the view from the event loop (no busy waiting: the worker needs the CPU).
    QElapsedTimer timer;
    timer.start();
    QEventLoop loop;
    QTimer poll;
    int code = 0;
    std::string message;
    QObject::connect(&poll, &QTimer::timeout, &loop, [&] {
        if (*denoising && !window.denoising() && !window.denoise()) {
            code = 2;  // the filter failed (too large, ...): the window went back to off
            message = window.lastError();
            loop.quit();
        } else if (window.denoising()) {  // the views still show the unfiltered volume
            if (double(timer.elapsed()) > seconds * 1000) {
                code = 4;
                message = "timed out waiting for the denoised volume";
                loop.quit();
            }
        } else if (view->idle() && !view->lastError().empty()) {
            code = 2;
            message = view->lastError();
            loop.quit();
        } else if (view->idle() && view->fullFramesShown() > 0 &&
                   view->image().size() == view->size()) {
            loop.quit();
        } else if (double(timer.elapsed()) > seconds * 1000) {
            code = 4;
            message = "timed out waiting for the full-quality frame";
            loop.quit();
        }
    });
    double slicesMs = -1;
    const auto slicesReady = [&] {
        return window.axialView()->sliceReady() && window.coronalView()->sliceReady() &&
               window.sagittalView()->sliceReady();
    };
    QObject::connect(&poll, &QTimer::timeout, &loop, [&] {
        if (slicesMs < 0 && slicesReady()) {
            slicesMs = double(sinceStart.elapsed());
        }
    });
    poll.start(parser.isSet(benchSlicesOption) ? 5 : 50);
    loop.exec();
    poll.stop();
    if (code != 0)
        return fail(code, message);
    const double firstFrameMs = double(sinceStart.elapsed());
    while (slicesMs < 0 && double(sinceStart.elapsed()) < seconds * 1000) {
        if (slicesReady())
            slicesMs = double(sinceStart.elapsed());
        else
            QApplication::processEvents(QEventLoop::WaitForMoreEvents, 5);
    }
    QApplication::processEvents();
    // Runs the event loop until done() or the timeout (the --bench-rotate/--bench-fly steps).
    const auto waitFor = [&](auto done) {
        QEventLoop l;
        QTimer t;
        QObject::connect(&t, &QTimer::timeout, &l, [&] {
            if (done() || double(timer.elapsed()) > seconds * 1000)
                l.quit();
        });
        t.start(1);
        l.exec();
    };
    if (parser.isSet(benchRotate)) {
        const int steps = parser.value(benchRotate).toInt();
        if (steps < 1 || steps > 100000)
            return fail(1, "--bench-rotate must be 1..100000");
        std::vector<double> coarse;
        for (int i = 0; i < steps; ++i) {
            const int before = view->framesShown();
            view->orbit(3, 0, true);
            waitFor([&] { return view->framesShown() > before && view->latestShown(); });
            coarse.push_back(view->lastLatencyMs());
        }
        waitFor([&] { return view->idle(); });
        std::sort(coarse.begin(), coarse.end());
        std::printf(
            "3D view %dx%d: %d coarse frames (adaptive downscale, now 1/%d; 2x step): median %.1f "
            "ms, max %.1f ms "
            "request to screen; full frame %.1f ms render, %.1f ms to screen\n",
            view->width(), view->height(), steps, view->coarseDownscale(),
            coarse[coarse.size() / 2], coarse.back(), view->lastFrameMs(), view->lastLatencyMs());
        if (!parser.isSet(screenshot))
            return 0;
    }
    if (parser.isSet(benchFly)) {
        const int steps = parser.value(benchFly).toInt();
        if (steps < 1 || steps > 100000)
            return fail(1, "--bench-fly must be 1..100000");
        if (!window.flyMode())
            window.setFlyMode(true);  // at the crosshair, without --eye
        waitFor([&] { return view->idle(); });
        // One key step forward each (W), awaited; a step the volume's edge stops is still timed.
        const double step = flyStepMm(*window.volume());
        std::vector<double> coarse;
        for (int i = 0; i < steps; ++i) {
            const int before = view->framesShown();
            const FlyCamera& c = *window.flyCamera();
            window.flyTo(c.eye() + c.forward() * step, true);
            waitFor([&] { return view->framesShown() > before && view->latestShown(); });
            coarse.push_back(view->lastLatencyMs());
        }
        waitFor([&] { return view->idle(); });
        std::sort(coarse.begin(), coarse.end());
        std::printf(
            "fly mode, 3D view %dx%d: %d steps of %.3g mm, coarse frames (now 1/%d): median %.1f "
            "ms, max %.1f ms request to screen; full frame %.1f ms render, %.1f ms to screen\n",
            view->width(), view->height(), steps, step, view->coarseDownscale(),
            coarse[coarse.size() / 2], coarse.back(), view->lastFrameMs(), view->lastLatencyMs());
        if (!parser.isSet(screenshot))
            return 0;
    }
    if (parser.isSet(benchSlicesOption)) {
        const int steps = parser.value(benchSlicesOption).toInt();
        if (steps < 1 || steps > 10000)
            return fail(1, "--bench-slices must be 1..10000");
        return benchSlices(window, steps, seconds, loadMs, slicesMs, firstFrameMs,
                           !parser.isSet(syncReslice));
    }
    if (parser.isSet(benchInteractOption)) {
        bool ok = false;
        const double s = parser.value(benchInteractOption).toDouble(&ok);
        if (!ok || !(s > 0 && s <= 3600))
            return fail(1, "--bench-interact must be 0..3600 seconds");
        if (const int rc = benchInteract(app, view, s, seconds); rc != 0)
            return rc;
        if (!parser.isSet(screenshot))
            return 0;
    }
    const QString out = parser.value(screenshot);
    if (auto saved = window.saveScreenshot(out.toStdString(), ViewerWindow::Screenshot::Window);
        !saved) {
        return fail(saved.error().code == ErrorCode::Io ? 2 : 4, saved.error().describe());
    }
    return 0;
}

}  // namespace lucent::viewer
