// MeasurementOverlay: the measurements a slice view draws and the one being drawn. With a tool
// other than the crosshair, the view hands its left-button events here (in world mm): a ruler,
// rectangle or ellipse is a press, drag and release; an angle is three clicks (first point,
// vertex, last point). Escape drops the one being drawn. A finished one goes to onDone (the
// window measures it and gives the list back with setItems). Only measurements drawn in this
// view's orientation on the voxel layer shown are painted.
#pragma once

#include <lucent/core/math.h>
#include <lucent/mpr/plane.h>

#include <QColor>
#include <QPainter>
#include <QPointF>
#include <functional>
#include <vector>

#include "measurements.h"

namespace lucent::viewer {

class MeasurementOverlay {
public:
    static inline const QColor kColor{255, 90, 200};
    static inline const QColor kSelectedColor{255, 255, 90};

    void setTool(MeasureTool tool);
    MeasureTool tool() const { return tool_; }
    void setItems(std::vector<MeasuredItem> items, int selected);
    const std::vector<MeasuredItem>& items() const { return items_; }
    int selected() const { return selected_; }

    // The left button (press, move with or without it, release) at a world point of the slice.
    void press(const Vec3d& pointMm, mpr::Orientation orientation);
    void move(const Vec3d& pointMm);
    void release(const Vec3d& pointMm);
    void cancel() { draft_.clear(); }
    bool drafting() const { return !draft_.empty(); }

    std::function<void(scene::Measurement)> onDone;

    // Paints the measurements of `orientation` within halfLayerMm of the plane (the voxel layer
    // shown) and the draft; toWidget maps world mm to widget coordinates.
    void paint(QPainter& p,
               const std::function<QPointF(const Vec3d&)>& toWidget,
               mpr::Orientation orientation,
               const mpr::Plane& plane,
               double halfLayerMm) const;

private:
    void finish();
    void paintOne(QPainter& p,
                  const std::function<QPointF(const Vec3d&)>& toWidget,
                  const scene::Measurement& m,
                  const QString& label,
                  const QColor& color) const;

    MeasureTool tool_ = MeasureTool::Crosshair;
    std::vector<MeasuredItem> items_;
    int selected_ = -1;
    std::vector<Vec3d> draft_;  // the points so far, the last one following the mouse
    mpr::Orientation draftOrientation_ = mpr::Orientation::Axial;
};

}  // namespace lucent::viewer
