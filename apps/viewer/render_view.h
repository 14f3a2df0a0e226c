// RenderView: the 3D view. Shows frames of lucent::render::Renderer rendered on a worker
// thread; left-drag orbits, wheel and right-drag zoom, middle-drag or shift+left-drag pans,
// double-click resets. While the mouse moves frames are coarse (downscaled, adapted so that a
// coarse frame renders in about 20 ms, and a larger step);
// shortly after it stops a full-quality frame replaces them. Every request bumps a generation
// counter. A full-quality frame in flight is cancelled by any newer request; a coarse frame in
// flight is only cancelled by a full request or a scene change, so that while the mouse moves
// faster than coarse frames render, each finished coarse frame is still shown (the newest
// pending request is rendered next) instead of every frame being cancelled by the next event.
#pragma once

#include <lucent/render/render_options.h>
#include <lucent/volume/volume.h>

#include <QImage>
#include <QPainter>
#include <QPoint>
#include <QTimer>
#include <QWidget>
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

namespace lucent::viewer {

class RenderView : public QWidget {
public:
    explicit RenderView(QWidget* parent = nullptr);
    ~RenderView() override;

    // The volume and the options the view starts from (preset, mode, camera, ...); the view's
    // own orbit and zoom are applied on top. Requests a full-quality frame.
    void setVolume(std::shared_ptr<const Volume> volume);
    // New values on the same grid (a filtered copy): the camera, orbit and zoom stay, and the
    // last frame stays on screen until the new one is rendered.
    void replaceVolume(std::shared_ptr<const Volume> volume);
    void setBaseOptions(const render::RenderOptions& options);
    // The same with the quality of the first frame: full = false (a control being dragged)
    // renders a coarse frame now and the full-quality one once the changes pause.
    void setBaseOptions(const render::RenderOptions& options, bool full);
    const render::RenderOptions& baseOptions() const { return base_; }
    const std::shared_ptr<const Volume>& volume() const { return volume_; }
    void setPreset(const std::string& preset);
    // The segmentations drawn in 3D (empty: none), in order; the renderer keeps each layer's
    // field while its label volume and shown labels stay the same.
    using SegmentLayers = std::vector<std::shared_ptr<const render::SegmentLayer>>;
    void setSegments(SegmentLayers segments);
    const SegmentLayers& segments() const { return segments_; }
    // The overlay fused in 3D (nullopt: none), in composite mode only: the other modes leave
    // it out. A new frame only when the volume or the style changes.
    void setOverlay(std::optional<render::OverlayVolume> overlay);

    // The linked crosshair point, drawn as a marker over the 3D image (world mm).
    void setMarker(const Vec3d& pointMm);
    // Where the marker is drawn (widget coordinates); nullopt when behind the camera or unset.
    std::optional<QPointF> markerWidgetPos() const;

    // The orientation marker (orientation_marker.h) in the bottom-left corner, on by default;
    // it follows the camera of the frame shown.
    void setOrientationMarker(bool on) {
        orientationMarker_ = on;
        update();
    }
    bool orientationMarker() const { return orientationMarker_; }

    // The interactive camera offsets.
    double azimuthDeg() const { return azimuthDeg_; }
    double elevationDeg() const { return elevationDeg_; }
    double zoom() const { return zoom_; }
    // The pan offset: the camera (position and focal point) moved along the view's right and
    // up axes, millimetres.
    double panRightMm() const { return panRightMm_; }
    double panUpMm() const { return panUpMm_; }
    void orbit(double dAzimuthDeg, double dElevationDeg, bool coarse);
    // Pans by a mouse movement in widget pixels (x right, y down): the point under the mouse at
    // the focal depth stays under the mouse.
    void pan(double dxPixels, double dyPixels, bool coarse);
    // Millimetres per widget pixel at the focal depth of the current camera.
    double mmPerPixelAtFocus() const;
    // Clears orbit, zoom and pan.
    void resetView();
    // The orbit, zoom and pan together (undo/redo restores them; setPose requests a full frame
    // and calls onViewChanged).
    struct Pose {
        double azimuthDeg = 0, elevationDeg = 0, zoom = 1, panRightMm = 0, panUpMm = 0;
        bool operator==(const Pose&) const = default;
    };
    Pose pose() const { return {azimuthDeg_, elevationDeg_, zoom_, panRightMm_, panUpMm_}; }
    void setPose(const Pose& pose);
    // Fly mode: a camera that replaces base + orbit + zoom + pan while set (they are kept and
    // apply again once it is cleared). coarse: a coarse frame now, the full one once the moves
    // pause, as while orbiting.
    void setCameraOverride(std::optional<render::Camera> camera, bool coarse);
    const std::optional<render::Camera>& cameraOverride() const { return cameraOverride_; }

    // The options of the next frame (base + orbit + zoom, at the view's size).
    render::RenderOptions currentOptions() const;
    // The camera of the last displayed frame.
    const render::Camera& lastCamera() const { return lastCamera_; }
    const QImage& image() const { return image_; }
    // True when the displayed frame is full quality and of the latest request.
    bool idle() const;
    int fullFramesShown() const { return fullFramesShown_; }
    int framesShown() const { return framesShown_; }
    // The displayed frame (or error) answers the latest request.
    bool latestShown() const { return shownGeneration_ == generation_.load(); }
    double lastFrameMs() const { return lastFrameMs_; }
    // The coarse frames' current downscale (adapted to their render time, 2..8).
    int coarseDownscale() const { return coarseDownscale_.load(); }
    // From the request (mouse event) to the frame on screen, milliseconds.
    double lastLatencyMs() const { return lastLatencyMs_; }
    const std::string& lastError() const { return lastError_; }

    // Called on the UI thread after each displayed frame (full: whether it was full quality).
    std::function<void(bool full)> onFrame;
    // Called when the orbit changes or is reset (the owner shows which view this is).
    std::function<void()> onViewChanged;
    // Called at the end of paintEvent over the frame (the crop box's handles draw there).
    std::function<void(QPainter&)> paintOverlay;

    // The generation of the latest request (each request bumps it).
    std::uint64_t requestedGeneration() const { return generation_.load(); }
    // A frame painted on screen, for benchmarks: the request it answers and when it was made
    // and painted (steady clock nanoseconds), and its render time.
    struct PaintedFrame {
        std::uint64_t generation = 0;
        bool full = false;
        std::int64_t requestedNs = 0;
        std::int64_t paintedNs = 0;
        double renderMs = 0;
    };
    // Called from paintEvent the first time a frame is painted.
    std::function<void(const PaintedFrame&)> onPainted;

    QSize sizeHint() const override { return {400, 400}; }

protected:
    void paintEvent(QPaintEvent* event) override;
    void resizeEvent(QResizeEvent* event) override;
    void mousePressEvent(QMouseEvent* event) override;
    void mouseMoveEvent(QMouseEvent* event) override;
    void mouseReleaseEvent(QMouseEvent* event) override;
    void mouseDoubleClickEvent(QMouseEvent* event) override;
    void wheelEvent(QWheelEvent* event) override;

private:
    struct Request {
        std::uint64_t generation = 0;
        std::shared_ptr<const Volume> volume;
        render::RenderOptions options;
        bool full = true;
        SegmentLayers segments;
        std::optional<render::OverlayVolume> overlay;
        std::uint64_t sceneRevision = 0;  // same revision: only the camera and size changed
        std::int64_t requestedNs = 0;     // steady clock, for the latency figure
    };
    void request(bool full);
    void workerLoop();
    void deliver(std::uint64_t generation,
                 bool full,
                 QImage image,
                 render::Camera camera,
                 double ms,
                 std::int64_t requestedNs,
                 std::string error);

    render::RenderOptions base_;
    std::shared_ptr<const Volume> volume_;
    SegmentLayers segments_;
    std::optional<render::OverlayVolume> overlay_;
    double azimuthDeg_ = 0, elevationDeg_ = 0, zoom_ = 1;
    double panRightMm_ = 0, panUpMm_ = 0;
    std::optional<render::Camera> cameraOverride_;
    QPoint lastMouse_;
    enum class Drag { None, Rotate, Zoom, Pan };
    Drag drag_ = Drag::None;
    Qt::MouseButton dragButton_ = Qt::NoButton;
    QTimer refineTimer_;

    QImage image_;
    std::optional<Vec3d> marker_;
    bool orientationMarker_ = true;
    render::Camera lastCamera_;
    bool shownFull_ = false;
    std::uint64_t shownGeneration_ = 0;
    std::int64_t shownRequestedNs_ = 0;
    std::uint64_t paintedGeneration_ = 0;
    int fullFramesShown_ = 0;
    int framesShown_ = 0;
    double lastFrameMs_ = 0;
    double lastLatencyMs_ = 0;
    std::uint64_t sceneRevision_ = 0;
    std::string lastError_;

    std::atomic<std::uint64_t> generation_{0};
    // Frames of generations below this are cancelled whatever their quality (full requests
    // and scene changes set it); full frames are also cancelled by any newer generation.
    std::atomic<std::uint64_t> cancelBelow_{0};
    std::atomic<int> coarseDownscale_{4};
    std::mutex mutex_;
    std::condition_variable wake_;
    std::optional<Request> pending_;
    bool quit_ = false;
    std::thread worker_;
};

}  // namespace lucent::viewer
