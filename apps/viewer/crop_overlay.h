// CropOverlay: the crop box drawn and dragged in the views, as Slicer's ROI widget. In the 3D
// view: the box's twelve edges and a handle at the centre of each face (coloured by the patient
// axis: R/L red, A/P green, S/I blue, each labelled with its position, "L 80.5"); a left drag on
// a handle moves that face along its axis. On each slice: the box's outline (solid where the
// slice cuts the box, dashed where it lies outside), each edge labelled with its position; a left
// drag on an edge moves that face. Everything else (orbit, crosshair, measuring) passes through.
// It draws through the views' paintOverlay and takes the mouse through event filters, so the
// views know nothing of it. Drags call onCropChanged (final false while moving, true at release).
#pragma once

#include <lucent/render/scene.h>
#include <lucent/volume/volume.h>

#include <QCursor>
#include <QObject>
#include <QPainter>
#include <QPointF>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <utility>
#include <vector>

namespace lucent::viewer {

class RenderView;
class SliceView;

class CropOverlay : public QObject {
public:
    // crop: the box shown (the appearance panel's; nullopt: the whole volume), read at each
    // paint; the volume is the one the views show.
    using CropSource = std::function<std::optional<render::CropBox>()>;
    CropOverlay(RenderView* view3d,
                std::vector<SliceView*> slices,
                CropSource crop,
                QObject* parent = nullptr);

    void setVisible(bool visible);
    void repaint();  // after the crop changed elsewhere (the panel's sliders, a scene)
    bool visible() const { return visible_; }
    bool dragging() const { return drag_.has_value(); }

    // Where a face's handle is drawn in the 3D view (nullopt: hidden, behind the camera or no
    // frame yet), and the middle of a face's edge on a slice (nullopt: that face does not show
    // as an edge there). Widget coordinates (tests drag them).
    std::optional<QPointF> handlePos(int axis, bool upper) const;
    std::optional<QPointF> edgePos(const SliceView* slice, int axis, bool upper) const;
    // The slice's plane is not its standard one (oblique MPR tilted it): the outline and its
    // edges are neither drawn nor grabbed there (a tilted plane cuts the box in a polygon).
    static bool tilted(const SliceView* slice);

    std::function<void(const std::optional<render::CropBox>& crop, bool final)> onCropChanged;

    static constexpr double kGrabPixels = 8;

protected:
    bool eventFilter(QObject* watched, QEvent* event) override;

private:
    struct Drag {
        QObject* view = nullptr;
        int axis = 0;
        bool upper = false;
        std::int64_t startIndex = 0;
        QPointF pressPos;
        QPointF pixelsPerVoxel;  // the face's screen movement for one voxel along its axis
        bool moved = false;
    };
    render::CropBox box() const;
    std::optional<QPointF> project3d(const Vec3d& pointMm) const;
    QPointF projectSlice(const SliceView* slice, const Vec3d& pointMm) const;
    // The two ends of a face's edge on a slice (nullopt: the face's axis is the slice normal).
    std::optional<std::pair<QPointF, QPointF>> sliceEdge(const SliceView* slice,
                                                         int axis,
                                                         bool upper) const;
    bool sliceInsideBox(const SliceView* slice) const;
    void paint3d(QPainter& p) const;
    void paintSlice(const SliceView* slice, QPainter& p) const;
    std::optional<Drag> grab(QObject* view, const QPointF& pos) const;  // the face under pos
    bool press(QObject* view, const QPointF& pos);
    void hover(QWidget* view, const QPointF& pos);
    void move(const QPointF& pos);
    void release();
    const Volume* volume() const;

    RenderView* view3d_;
    std::vector<SliceView*> slices_;
    CropSource crop_;
    bool visible_ = false;
    std::optional<Drag> drag_;
    std::optional<std::pair<QWidget*, QCursor>> hoverCursor_;  // the view's cursor before
};

}  // namespace lucent::viewer
