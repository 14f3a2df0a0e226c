// SliceView: one axial, coronal or sagittal reformatted slice through the crosshair point
// (lucent::mpr::reslice + window/level), radiological convention, with orientation labels on
// the four sides and the crosshair drawn. Wheel, arrow and page keys scroll voxel layers, a left
// click moves the crosshair to the clicked point (or draws a measurement with a measuring
// tool: measurement_overlay.h), right-drag changes window/level, Ctrl+wheel zooms about the
// pointer, middle-drag or Shift+left-drag pans (as in the 3D view), R resets zoom and pan; the
// owner links the views through the callbacks. The view under the mouse takes the keyboard
// focus (arrow keys scroll it without a click that would move the crosshair). The corners
// show the slice number and position in mm, the slab, and the window/level with a colour bar.
// A thick slab (MIP, MinIP, mean over a thickness, lucent::mpr::reslice) replaces the thin
// slice; cine plays through the slices at a rate, looping.
#pragma once

#include <lucent/core/math.h>
#include <lucent/mpr/plane.h>
#include <lucent/mpr/reslice.h>
#include <lucent/mpr/window_level.h>
#include <lucent/volume/volume.h>

#include <QColor>
#include <QImage>
#include <QPainter>
#include <QRectF>
#include <QTimer>
#include <QWidget>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "measurement_overlay.h"
#include "reslice_worker.h"
#include "slice_layers.h"

namespace lucent::viewer {

class SliceView : public QWidget {
public:
    SliceView(mpr::Orientation orientation, QWidget* parent = nullptr);
    ~SliceView() override;

    // Volumes of at least this many voxels reslice on a worker thread, the newest request
    // winning (a 1 GiB volume's sagittal slice takes far longer than a frame); smaller ones
    // on the UI thread, where the image follows at once.
    static constexpr std::int64_t kDefaultAsyncVoxels = std::int64_t(16) << 20;
    void setAsyncResliceVoxels(std::int64_t voxels) { asyncVoxels_ = voxels; }
    // No reslice requested and not yet shown (tests, benchmarks).
    bool sliceReady() const { return shownGeneration_ == requestedGeneration_; }
    int reslicesDone() const { return worker_ ? worker_->completed() : 0; }
    const QImage& sliceImage() const { return gray_; }
    // What is drawn: the grey slice, or with layers the RGB composite (tests).
    const QImage& shownImage() const { return layers_.empty() ? gray_ : rgb_; }

    // The overlay and segmentation drawn over the slice (slice_layers.h). New sources are
    // resampled on the slice (on the worker for large volumes); a new style only recomposes.
    void setLayers(SliceLayers layers);
    const SliceLayers& layers() const { return layers_; }

    mpr::Orientation orientation() const { return orientation_; }
    void setVolume(std::shared_ptr<const Volume> volume, const mpr::WindowLevel& windowLevel);
    // New values on the same grid (a filtered copy): the crosshair and window stay, and the
    // slice shown stays until the new one is resliced.
    void replaceVolume(std::shared_ptr<const Volume> volume);
    const std::shared_ptr<const Volume>& volume() const { return volume_; }
    void setWindowLevel(const mpr::WindowLevel& windowLevel);
    const mpr::WindowLevel& windowLevel() const { return windowLevel_; }
    // Oblique MPR (oblique_mpr.h): the standard frame turned by a rotation about the crosshair
    // (identity: the standard view; a new volume resets it). Ctrl+left-drag reports the angle
    // swept about the crosshair (radians, clockwise on screen) to onRotate; the owner turns
    // all three views.
    void setRotation(const Mat3& rotation);
    const Mat3& rotation() const { return rotation_; }
    mpr::Plane plane() const;  // the plane shown, through the crosshair
    std::function<void(double screenAngleRad)> onRotate;
    // Moves the slice (and the crosshair lines) to pass through a world point.
    void setCrosshair(const Vec3d& pointMm);
    const Vec3d& crosshair() const { return crosshair_; }

    // The voxel layer the slice shows along its volume axis, and how many there are.
    int sliceIndex() const;
    int sliceCount() const;
    // Scrolls by whole voxel layers (clamped to the volume); calls onCrosshairChanged.
    void scrollSlices(int steps);

    // The world point under a widget position, if it falls on the slice image.
    std::optional<Vec3d> worldAt(const QPointF& widgetPos) const;
    // The widget position of a world point projected onto the slice.
    QPointF widgetPosOf(const Vec3d& pointMm) const;
    // The image pixel (column, row) a world point projects to (tests).
    QPoint imagePixelOf(const Vec3d& pointMm) const;
    // Where the crosshair lines are drawn (widget coordinates).
    QPointF crosshairWidgetPos() const { return widgetPosOf(crosshair_); }

    // Fly mode's eye: a small circle where it projects onto the slice and a tick along the
    // view direction's in-plane part, drawn only while the eye is within kEyeSlabVoxels voxel
    // spacings of the slice plane. nullopt hides it.
    struct EyeMarker {
        Vec3d eyeMm;
        Vec3d forward;  // unit
    };
    static constexpr double kEyeSlabVoxels = 2;
    static constexpr double kEyeMarkerRadius = 6;  // widget pixels
    static inline const QColor kEyeMarkerColor{40, 255, 120};
    void setEyeMarker(std::optional<EyeMarker> marker);
    const std::optional<EyeMarker>& eyeMarker() const { return eyeMarker_; }
    // Where the marker is drawn (widget coordinates); nullopt when hidden or off the slab.
    std::optional<QPointF> eyeMarkerWidgetPos() const;
    // A fly-through's path (LPS mm): a polyline of its points projected onto the slice, drawn
    // whole (the route at a glance), under the eye marker. Empty hides it.
    static inline const QColor kFlyPathColor{40, 200, 255};
    void setFlyPath(std::vector<Vec3d> pointsMm);
    const std::vector<Vec3d>& flyPath() const { return flyPath_; }

    // Measuring (measurement_overlay.h): the left button's tool, the measurements to draw (the
    // window's list, all views), and a finished one (the window measures and adds it).
    void setMeasureTool(MeasureTool tool);
    MeasureTool measureTool() const { return measure_.tool(); }
    void setMeasurements(std::vector<MeasuredItem> items, int selected);
    const MeasurementOverlay& measurementOverlay() const { return measure_; }
    std::function<void(scene::Measurement)> onMeasurement;

    // Zoom (1 = the slice fits the view; 1..kMaxZoom) and pan (widget pixels).
    static constexpr double kMaxZoom = 32;
    void setZoom(double zoom, const QPointF& aboutWidgetPos);
    double zoom() const { return zoom_; }
    void panBy(const QPointF& deltaPixels);
    QPointF pan() const { return pan_; }
    void resetZoom();

    // A thick slab: thicknessMm 0 = a thin slice. The measurements' ROI statistics stay on the
    // voxels (not the slab's projection).
    void setSlab(double thicknessMm, mpr::SlabMode mode);
    double slabThicknessMm() const { return slabThicknessMm_; }
    mpr::SlabMode slabMode() const { return slabMode_; }

    // Cine: one slice forward every 1/fps seconds, back to the first after the last.
    static constexpr double kMaxCineFps = 60;
    void setCine(bool playing, double fps);
    bool cinePlaying() const { return cine_.isActive(); }
    double cineFps() const { return cineFps_; }

    // The corner texts (tests): "W 80  L 40", the slice's position ("z 12.5 mm") and the slab
    // ("MIP 10 mm", empty for a thin slice); and where the colour bar is drawn (the window's
    // top value at its top edge).
    QString windowText() const;
    QString positionText() const;
    QString slabText() const;
    QRectF colourBarRect() const;

    std::function<void(const Vec3d&)> onCrosshairChanged;
    std::function<void(const QString&)> onHover;
    std::function<void()> onDoubleClick;  // the owner maximises / restores the view
    // Called at the end of paintEvent while a slice is shown (the crop box's rectangle).
    std::function<void(QPainter&)> paintOverlay;
    // Right-drag changes window (horizontal) and level (vertical); the owner applies it to all.
    std::function<void(const mpr::WindowLevel&)> onWindowLevelChanged;

    QSize sizeHint() const override { return {300, 300}; }

protected:
    void paintEvent(QPaintEvent* event) override;
    void mousePressEvent(QMouseEvent* event) override;
    void mouseMoveEvent(QMouseEvent* event) override;
    void mouseReleaseEvent(QMouseEvent* event) override;
    void wheelEvent(QWheelEvent* event) override;
    void keyPressEvent(QKeyEvent* event) override;
    void mouseDoubleClickEvent(QMouseEvent* event) override;
    void enterEvent(QEnterEvent* event) override;

private:
    void reslice();
    void showSlice(SliceSamples samples);
    void rewindow();   // gray_ (and rgb_) from slice_ under the current window/level
    void recompose();  // rgb_ from gray_ and the layers' samples
    void takeFocusOnHover();
    void paintEyeMarker(QPainter& p) const;
    void paintFlyPath(QPainter& p) const;
    QString layerReadout(const Vec3d& pointMm) const;  // "  label 3 name  overlay 2.5"
    QRectF imageRect() const;
    mpr::ResliceOptions resliceOptions() const;
    bool resliceAsync() const;
    void paintCorners(QPainter& p) const;
    void cineStep();

    mpr::Orientation orientation_;
    std::shared_ptr<const Volume> volume_;
    mpr::WindowLevel windowLevel_;
    Vec3d crosshair_{0, 0, 0};
    Mat3 rotation_;                          // oblique MPR: identity = the standard view
    std::optional<QPointF> rotateDragLast_;  // a Ctrl+left-drag in progress
    std::optional<EyeMarker> eyeMarker_;
    std::vector<Vec3d> flyPath_;
    std::optional<mpr::SliceImage> slice_;
    std::optional<double> sliceOffset_;  // dot(crosshair, normal) of the resliced plane
    QImage gray_;
    std::vector<std::uint8_t> grayPixels_;  // gray_'s, the canvas the layers are drawn on
    SliceLayers layers_;
    SliceSamples samples_;  // the layers' samples on slice_ (its slice member is unused)
    QImage rgb_;
    std::string error_;
    std::optional<QPointF> windowDragStart_;
    mpr::WindowLevel windowDragBase_;
    std::int64_t asyncVoxels_ = kDefaultAsyncVoxels;
    std::uint64_t requestedGeneration_ = 0;  // the newest reslice asked for
    std::uint64_t shownGeneration_ = 0;      // the one shown
    std::uint64_t volumeGeneration_ = 0;     // the first request for the current volume
    MeasurementOverlay measure_;
    double zoom_ = 1;
    QPointF pan_{0, 0};
    std::optional<QPointF> panDragLast_;
    double slabThicknessMm_ = 0;
    mpr::SlabMode slabMode_ = mpr::SlabMode::Mip;
    QTimer cine_;
    double cineFps_ = 10;
    std::unique_ptr<ResliceWorker> worker_;  // created for the first large volume
};

}  // namespace lucent::viewer
