// RenderView: the 3D view. Shows frames of lucent::render::Renderer rendered on a worker
// thread; left-drag orbits, wheel and right-drag zoom, double-click resets. While the mouse moves frames are coarse (downscaled,
// larger step); shortly after it stops a full-quality frame replaces them. Every request bumps
// a generation counter; the renderer's progress callback cancels frames of older generations.
#pragma once

#include <QImage>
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

#include <lucent/render/render_options.h>
#include <lucent/volume/volume.h>

namespace lucent::viewer {

class RenderView : public QWidget {
public:
    explicit RenderView(QWidget* parent = nullptr);
    ~RenderView() override;

    // The volume and the options the view starts from (preset, mode, camera, ...); the view's
    // own orbit and zoom are applied on top. Requests a full-quality frame.
    void setVolume(std::shared_ptr<const Volume> volume);
    void setBaseOptions(const render::RenderOptions& options);
    const render::RenderOptions& baseOptions() const { return base_; }
    void setPreset(const std::string& preset);
    void setMode(const std::string& mode);

    // The linked crosshair point, drawn as a marker over the 3D image (world mm).
    void setMarker(const Vec3d& pointMm);
    // Where the marker is drawn (widget coordinates); nullopt when behind the camera or unset.
    std::optional<QPointF> markerWidgetPos() const;

    // The interactive camera offsets.
    double azimuthDeg() const { return azimuthDeg_; }
    double elevationDeg() const { return elevationDeg_; }
    double zoom() const { return zoom_; }
    void orbit(double dAzimuthDeg, double dElevationDeg, bool coarse);
    void resetView();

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
    // From the request (mouse event) to the frame on screen, milliseconds.
    double lastLatencyMs() const { return lastLatencyMs_; }
    const std::string& lastError() const { return lastError_; }

    // Called on the UI thread after each displayed frame (full: whether it was full quality).
    std::function<void(bool full)> onFrame;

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
        std::uint64_t sceneRevision = 0;  // same revision: only the camera and size changed
        std::int64_t requestedNs = 0;     // steady clock, for the latency figure
    };
    void request(bool full);
    void workerLoop();
    void deliver(std::uint64_t generation, bool full, QImage image, render::Camera camera,
                 double ms, std::int64_t requestedNs, std::string error);

    render::RenderOptions base_;
    std::shared_ptr<const Volume> volume_;
    double azimuthDeg_ = 0, elevationDeg_ = 0, zoom_ = 1;
    QPoint lastMouse_;
    bool dragging_ = false;
    QTimer refineTimer_;

    QImage image_;
    std::optional<Vec3d> marker_;
    render::Camera lastCamera_;
    bool shownFull_ = false;
    std::uint64_t shownGeneration_ = 0;
    int fullFramesShown_ = 0;
    int framesShown_ = 0;
    double lastFrameMs_ = 0;
    double lastLatencyMs_ = 0;
    std::uint64_t sceneRevision_ = 0;
    std::string lastError_;

    std::atomic<std::uint64_t> generation_{0};
    std::mutex mutex_;
    std::condition_variable wake_;
    std::optional<Request> pending_;
    bool quit_ = false;
    std::thread worker_;
};

}  // namespace lucent::viewer
