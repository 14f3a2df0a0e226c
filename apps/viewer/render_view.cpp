#include "render_view.h"

#include <QMouseEvent>
#include <QPainter>
#include <QWheelEvent>
#include <algorithm>
#include <chrono>
#include <cmath>

#ifdef __linux__
#include <pthread.h>
#include <sched.h>
#endif

#include <lucent/render/renderer.h>
#include <lucent/render/segment_layer.h>

#include "orientation_marker.h"

namespace lucent::viewer {

namespace {
// Coarse frames: the downscale adapts so that one renders in about kCoarseTargetMs (the view
// then follows the mouse within two frame times on this 2-core machine), between kMin and kMax.
constexpr int kCoarseDownscaleStart = 4;
constexpr int kCoarseDownscaleMin = 2;
constexpr int kCoarseDownscaleMax = 8;
constexpr double kCoarseTargetMs = 20;
constexpr double kCoarseStepScale = 2.0;
constexpr int kRefineDelayMs = 150;

std::int64_t nowNs() {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(
               std::chrono::steady_clock::now().time_since_epoch())
        .count();
}
}  // namespace

RenderView::RenderView(QWidget* parent) : QWidget(parent) {
    setMinimumSize(64, 64);
    setFocusPolicy(Qt::StrongFocus);
    setAttribute(Qt::WA_OpaquePaintEvent);
    coarseDownscale_.store(kCoarseDownscaleStart);
    refineTimer_.setSingleShot(true);
    refineTimer_.setInterval(kRefineDelayMs);
    QObject::connect(&refineTimer_, &QTimer::timeout, this, [this] { request(true); });
    worker_ = std::thread([this] { workerLoop(); });
}

RenderView::~RenderView() {
    {
        std::lock_guard lock(mutex_);
        quit_ = true;
        generation_.fetch_add(1);  // cancels the frame in flight
    }
    wake_.notify_all();
    worker_.join();
}

void RenderView::setVolume(std::shared_ptr<const Volume> volume) {
    ++sceneRevision_;
    volume_ = std::move(volume);
    image_ = QImage();
    lastError_.clear();
    resetView();
}

void RenderView::replaceVolume(std::shared_ptr<const Volume> volume) {
    ++sceneRevision_;
    volume_ = std::move(volume);
    lastError_.clear();
    request(true);
}

void RenderView::setSegments(SegmentLayers segments) {
    // The slices' fill opacity or outline changing leaves the 3D look as it is: no new frame.
    const auto same = [](const std::shared_ptr<const render::SegmentLayer>& a,
                         const std::shared_ptr<const render::SegmentLayer>& b) {
        return a == b || (a && b && a->labels == b->labels && a->shown == b->shown &&
                          a->anatomyOpacity == b->anatomyOpacity);
    };
    if (std::equal(segments.begin(), segments.end(), segments_.begin(), segments_.end(), same))
        return;
    segments_ = std::move(segments);
    request(true);
}

void RenderView::setOverlay(std::optional<render::OverlayVolume> overlay) {
    const auto same = [](const render::OverlayVolume& a, const render::OverlayVolume& b) {
        return a.volume == b.volume && a.style.colormap == b.style.colormap &&
               a.style.low == b.style.low && a.style.high == b.style.high &&
               a.style.opacity == b.style.opacity;
    };
    if ((!overlay && !overlay_) || (overlay && overlay_ && same(*overlay, *overlay_)))
        return;
    overlay_ = std::move(overlay);
    request(true);
}

void RenderView::setBaseOptions(const render::RenderOptions& options) {
    ++sceneRevision_;
    base_ = options;
    request(true);
}

void RenderView::setBaseOptions(const render::RenderOptions& options, bool full) {
    if (full) {
        refineTimer_.stop();
        setBaseOptions(options);
        return;
    }
    ++sceneRevision_;
    base_ = options;
    request(false);
    refineTimer_.start();
}

void RenderView::setPreset(const std::string& preset) {
    ++sceneRevision_;
    base_.preset = preset;
    base_.appearance.reset();
    base_.tfPath.clear();
    request(true);
}

void RenderView::resetView() {
    azimuthDeg_ = 0;
    elevationDeg_ = 0;
    zoom_ = 1;
    panRightMm_ = 0;
    panUpMm_ = 0;
    request(true);
    if (onViewChanged)
        onViewChanged();
}

void RenderView::setPose(const Pose& pose) {
    azimuthDeg_ = pose.azimuthDeg;
    elevationDeg_ = pose.elevationDeg;
    zoom_ = pose.zoom;
    panRightMm_ = pose.panRightMm;
    panUpMm_ = pose.panUpMm;
    refineTimer_.stop();
    request(true);
    if (onViewChanged)
        onViewChanged();
}

double RenderView::mmPerPixelAtFocus() const {
    if (!volume_)
        return 0;
    const render::RenderOptions o = currentOptions();
    const render::Camera c = render::cameraFor(*volume_, o);
    const double halfHeightMm = c.parallel
                                    ? c.parallelScale
                                    : length(c.focalPoint - c.position) *
                                          std::tan(c.viewAngleDeg * 3.14159265358979323846 / 360.0);
    return 2 * halfHeightMm / double(o.height);
}

void RenderView::pan(double dxPixels, double dyPixels, bool coarse) {
    if (!volume_)
        return;
    // Moving the camera right moves the picture left: the camera goes against the mouse.
    const double mm = mmPerPixelAtFocus();
    panRightMm_ -= dxPixels * mm;
    panUpMm_ += dyPixels * mm;
    if (coarse) {
        request(false);
        refineTimer_.start();
    } else {
        request(true);
    }
}

void RenderView::orbit(double dAzimuthDeg, double dElevationDeg, bool coarse) {
    azimuthDeg_ = std::remainder(azimuthDeg_ + dAzimuthDeg, 360.0);
    elevationDeg_ = std::clamp(elevationDeg_ + dElevationDeg, -89.0, 89.0);
    if (coarse) {
        request(false);
        refineTimer_.start();
    } else {
        request(true);
    }
    if (onViewChanged)
        onViewChanged();
}

void RenderView::setCameraOverride(std::optional<render::Camera> camera, bool coarse) {
    cameraOverride_ = std::move(camera);
    if (coarse) {
        request(false);
        refineTimer_.start();
    } else {
        refineTimer_.stop();
        request(true);
    }
}

render::RenderOptions RenderView::currentOptions() const {
    render::RenderOptions o = base_;
    o.width = std::max(16, width());
    o.height = std::max(16, height());
    if (cameraOverride_) {
        o.camera = cameraOverride_;
        return o;
    }
    if (o.camera) {
        o.camera->azimuth(azimuthDeg_);
        o.camera->elevation(elevationDeg_);
        o.camera->zoom(zoom_);
    } else {
        o.azimuthDeg = base_.azimuthDeg + azimuthDeg_;
        o.elevationDeg = std::clamp(base_.elevationDeg + elevationDeg_, -89.0, 89.0);
        o.zoom = base_.zoom * zoom_;
    }
    if ((panRightMm_ != 0 || panUpMm_ != 0) && volume_) {
        // The pan moves the camera in its own view plane: an explicit camera.
        render::Camera c = render::cameraFor(*volume_, o);
        const Vec3d shift = c.right() * panRightMm_ + c.up() * panUpMm_;
        c.position = c.position + shift;
        c.focalPoint = c.focalPoint + shift;
        o.camera = c;
    }
    return o;
}

bool RenderView::idle() const {
    return volume_ && shownFull_ && shownGeneration_ == generation_.load() &&
           !refineTimer_.isActive();
}

void RenderView::request(bool full) {
    if (!volume_)
        return;
    Request r;
    r.volume = volume_;
    r.segments = segments_;
    r.overlay = overlay_;
    r.options = currentOptions();
    r.full = full;
    r.sceneRevision = sceneRevision_;
    r.requestedNs = nowNs();
    {
        std::lock_guard lock(mutex_);
        r.generation = generation_.fetch_add(1) + 1;
        if (full)
            cancelBelow_.store(r.generation);
        pending_ = std::move(r);
    }
    wake_.notify_all();
}

void RenderView::workerLoop() {
#ifdef __linux__
    // SCHED_BATCH: the same CPU share as before, but the UI thread's wake-ups (mouse events,
    // painting) preempt the render threads more readily. The renderer's threads are started
    // from this one and inherit the policy.
    const sched_param param{};
    pthread_setschedparam(pthread_self(), SCHED_BATCH, &param);
#endif
    render::Renderer renderer;
    // buildScene resolves the appearance (a pass over the volume for its value range); while
    // only the camera or the size changes the cached setup is reused with a new camera, as
    // buildScene itself would compute it.
    std::optional<render::SceneSetup> cached;
    std::uint64_t cachedRevision = 0;
    std::shared_ptr<const Volume> cachedVolume;
    for (;;) {
        Request r;
        {
            std::unique_lock lock(mutex_);
            wake_.wait(lock, [this] { return quit_ || pending_.has_value(); });
            if (quit_)
                return;
            r = std::move(*pending_);
            pending_.reset();
        }
        const std::uint64_t gen = r.generation;
        const auto fail = [&](std::string e) {
            QMetaObject::invokeMethod(
                this,
                [this, gen, full = r.full, ns = r.requestedNs, e] {
                    deliver(gen, full, QImage(), {}, 0, ns, e);
                },
                Qt::QueuedConnection);
        };
        if (!cached || cachedRevision != r.sceneRevision || cachedVolume != r.volume) {
            cached.reset();
            auto setup = render::buildScene(r.volume, r.options);
            if (!setup) {
                fail(setup.error().describe());
                continue;
            }
            cached = std::move(setup).value();
            cachedRevision = r.sceneRevision;
            cachedVolume = r.volume;
        } else {
            cached->scene.camera = render::cameraFor(*r.volume, r.options);
            cached->params.width = r.options.width;
            cached->params.height = r.options.height;
        }
        // Segments draw in the composite and isosurface modes (the others show the anatomy).
        const auto mode = cached->scene.mode;
        const bool segmentsDrawn =
            mode == render::RenderMode::Composite || mode == render::RenderMode::Isosurface;
        cached->scene.segments = segmentsDrawn ? r.segments : SegmentLayers{};
        // The renderer fuses an overlay in composite mode only (an error in the others).
        cached->scene.overlay = mode == render::RenderMode::Composite ? r.overlay : std::nullopt;
        render::RenderParams params = cached->params;
        if (!r.full) {
            // Rendered at 1/d of the size and scaled up smoothly below (the renderer's own
            // downscale would repeat each pixel into d x d blocks).
            const int d = coarseDownscale_.load();
            params.width = std::max(1, (r.options.width + d - 1) / d);
            params.height = std::max(1, (r.options.height + d - 1) / d);
            params.stepScale = kCoarseStepScale;
        }
        // A full frame gives way to any newer request; a coarse one only to a full request or
        // a scene change (the next coarse request waits for it: the view keeps moving).
        const bool full = r.full;
        auto result = renderer.render(cached->scene, params, [this, gen, full](double) {
            return full ? generation_.load() == gen : gen >= cancelBelow_.load();
        });
        if (!result) {
            fail(result.error().describe());
            continue;
        }
        if (result->cancelled)
            continue;
        if (!r.full) {
            // Adapt the next coarse frame's resolution to the time this one took.
            const double took = result->stats.milliseconds;
            int d = coarseDownscale_.load();
            if (took > 1.4 * kCoarseTargetMs && d < kCoarseDownscaleMax)
                ++d;
            else if (took < 0.5 * kCoarseTargetMs && d > kCoarseDownscaleMin)
                --d;
            coarseDownscale_.store(d);
        }
        const auto& img = result->image;
        const QImage qimg(img.rgba.data(), img.width, img.height, img.width * 4,
                          QImage::Format_RGBA8888);
        // Converted here to the format the painter blits without a per-paint conversion (opaque
        // frames: RGB32; transparent ones: premultiplied), which is also the deep copy.
        QImage copy = qimg.convertToFormat(cached->scene.transparentBackground
                                               ? QImage::Format_ARGB32_Premultiplied
                                               : QImage::Format_RGB32);
        if (copy.width() != r.options.width || copy.height() != r.options.height) {
            copy = copy.scaled(r.options.width, r.options.height, Qt::IgnoreAspectRatio,
                               Qt::SmoothTransformation);
        }
        const render::Camera camera = cached->scene.camera;
        const double ms = result->stats.milliseconds;
        QMetaObject::invokeMethod(
            this,
            [this, gen, full = r.full, copy, camera, ms, ns = r.requestedNs] {
                deliver(gen, full, copy, camera, ms, ns, {});
            },
            Qt::QueuedConnection);
    }
}

void RenderView::deliver(std::uint64_t generation,
                         bool full,
                         QImage image,
                         render::Camera camera,
                         double ms,
                         std::int64_t requestedNs,
                         std::string error) {
    if (full || !error.empty()) {
        if (generation != generation_.load())
            return;  // a newer request is on its way
    } else if (generation <= shownGeneration_ || generation < cancelBelow_.load()) {
        return;  // older than what is shown, or superseded by a full request
    }
    shownGeneration_ = generation;
    shownRequestedNs_ = requestedNs;
    shownFull_ = full;
    lastError_ = std::move(error);
    if (lastError_.empty()) {
        image_ = std::move(image);
        lastCamera_ = camera;
        lastFrameMs_ = ms;
        lastLatencyMs_ = double(nowNs() - requestedNs) / 1e6;
    }
    if (full)
        ++fullFramesShown_;
    ++framesShown_;
    update();
    if (onFrame)
        onFrame(full);
}

void RenderView::setMarker(const Vec3d& pointMm) {
    marker_ = pointMm;
    update();
}

std::optional<QPointF> RenderView::markerWidgetPos() const {
    if (!marker_ || image_.isNull())
        return std::nullopt;
    // The inverse of Camera::generateRay: (u, v) in [-1, 1]^2, u right, v up.
    const render::Camera& c = lastCamera_;
    const double aspect = double(image_.width()) / double(image_.height());
    const Vec3d d = *marker_ - c.position;
    const double z = dot(d, c.forward());
    double u = 0, v = 0;
    if (c.parallel) {
        u = dot(d, c.right()) / (c.parallelScale * aspect);
        v = dot(d, c.up()) / c.parallelScale;
    } else {
        if (z <= 1e-9)
            return std::nullopt;
        const double t = std::tan(c.viewAngleDeg * 3.14159265358979323846 / 360.0);
        u = dot(d, c.right()) / (z * t * aspect);
        v = dot(d, c.up()) / (z * t);
    }
    return QPointF((u + 1) / 2 * width(), (1 - v) / 2 * height());
}

void RenderView::paintEvent(QPaintEvent*) {
    QPainter p(this);
    if (image_.size() != size())
        p.fillRect(rect(), Qt::black);  // else the frame covers it
    if (!image_.isNull()) {
        if (image_.size() == size()) {
            p.drawImage(QPoint(0, 0), image_);
        } else {
            p.drawImage(rect(), image_);  // only while a resize waits for its frame
        }
        if (auto m = markerWidgetPos()) {
            p.setPen(QPen(QColor(255, 200, 0), 2));
            p.drawLine(*m - QPointF(6, 0), *m + QPointF(6, 0));
            p.drawLine(*m - QPointF(0, 6), *m + QPointF(0, 6));
        }
    }
    p.setPen(Qt::white);
    if (!volume_) {
        p.drawText(rect(), Qt::AlignCenter, "File > Open to load a volume");
    } else if (!lastError_.empty()) {
        p.drawText(rect().adjusted(8, 8, -8, -8), Qt::AlignCenter | Qt::TextWordWrap,
                   QString::fromStdString(lastError_));
    }
    p.drawText(rect().adjusted(6, 4, -6, -4), Qt::AlignLeft | Qt::AlignTop, "3D");
    if (!image_.isNull() && orientationMarker_)
        OrientationMarker::paint(p, lastCamera_, size());
    if (!image_.isNull() && paintOverlay)
        paintOverlay(p);
    if (!image_.isNull() && paintedGeneration_ != shownGeneration_) {
        paintedGeneration_ = shownGeneration_;
        if (onPainted) {
            onPainted({shownGeneration_, shownFull_, shownRequestedNs_, nowNs(), lastFrameMs_});
        }
    }
}

void RenderView::resizeEvent(QResizeEvent*) {
    if (!volume_)
        return;
    request(false);
    refineTimer_.start();
}

void RenderView::mousePressEvent(QMouseEvent* event) {
    if (drag_ != Drag::None)
        return;  // one drag at a time; its button's release ends it
    const Qt::MouseButton b = event->button();
    if (b == Qt::MiddleButton ||
        (b == Qt::LeftButton && (event->modifiers() & Qt::ShiftModifier))) {
        drag_ = Drag::Pan;
    } else if (b == Qt::LeftButton) {
        drag_ = Drag::Rotate;
    } else if (b == Qt::RightButton) {
        drag_ = Drag::Zoom;
    } else {
        return;
    }
    dragButton_ = b;
    lastMouse_ = event->position().toPoint();
}

void RenderView::mouseMoveEvent(QMouseEvent* event) {
    if (drag_ == Drag::None || !(event->buttons() & dragButton_))
        return;
    const QPoint pos = event->position().toPoint();
    const QPoint d = pos - lastMouse_;
    lastMouse_ = pos;
    if (d.isNull())
        return;
    switch (drag_) {
        case Drag::Zoom:  // up zooms in
            zoom_ = std::clamp(zoom_ * std::exp(-2.0 * d.y() / std::max(1, height())), 0.1, 20.0);
            request(false);
            refineTimer_.start();
            break;
        case Drag::Pan:
            pan(d.x(), d.y(), true);
            break;
        case Drag::Rotate: {
            // Half a turn across the view's width; dragging right turns the volume to the right.
            const double degPerPixel = 180.0 / std::max(1, width());
            orbit(-d.x() * degPerPixel, d.y() * degPerPixel, true);
            break;
        }
        case Drag::None:
            break;
    }
}

void RenderView::mouseReleaseEvent(QMouseEvent* event) {
    if (drag_ != Drag::None && event->button() == dragButton_) {
        drag_ = Drag::None;
        refineTimer_.stop();
        request(true);
    }
}

void RenderView::mouseDoubleClickEvent(QMouseEvent*) {
    resetView();
}

void RenderView::wheelEvent(QWheelEvent* event) {
    const double steps = event->angleDelta().y() / 120.0;
    if (steps == 0 || !volume_)
        return;
    zoom_ = std::clamp(zoom_ * std::pow(1.1, steps), 0.1, 20.0);
    request(false);
    refineTimer_.start();
    event->accept();
}

}  // namespace lucent::viewer
