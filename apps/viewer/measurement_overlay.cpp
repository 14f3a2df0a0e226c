#include "measurement_overlay.h"

#include <QFontMetricsF>
#include <QPainterPath>
#include <cmath>

namespace lucent::viewer {

void MeasurementOverlay::setTool(MeasureTool tool) {
    tool_ = tool;
    draft_.clear();
}

void MeasurementOverlay::setItems(std::vector<MeasuredItem> items, int selected) {
    items_ = std::move(items);
    selected_ = selected;
}

void MeasurementOverlay::press(const Vec3d& pointMm, mpr::Orientation orientation) {
    if (tool_ == MeasureTool::Crosshair)
        return;
    if (tool_ == MeasureTool::Angle && !draft_.empty()) {
        // The second click fixes the vertex, the third the last point.
        draft_.back() = pointMm;
        if (draft_.size() == 3)
            return finish();
        draft_.push_back(pointMm);
        return;
    }
    draftOrientation_ = orientation;
    draft_ = {pointMm, pointMm};
}

void MeasurementOverlay::move(const Vec3d& pointMm) {
    if (!draft_.empty())
        draft_.back() = pointMm;
}

void MeasurementOverlay::release(const Vec3d& pointMm) {
    if (draft_.empty() || tool_ == MeasureTool::Angle)
        return;
    draft_.back() = pointMm;
    // A click without a drag draws nothing.
    if (length(draft_[1] - draft_[0]) > 1e-9)
        finish();
    else
        draft_.clear();
}

void MeasurementOverlay::finish() {
    scene::Measurement m{toString(tool_), viewName(draftOrientation_), std::move(draft_)};
    draft_.clear();
    if (onDone)
        onDone(std::move(m));
}

void MeasurementOverlay::paint(QPainter& p,
                               const std::function<QPointF(const Vec3d&)>& toWidget,
                               mpr::Orientation orientation,
                               const mpr::Plane& plane,
                               double halfLayerMm) const {
    p.save();
    p.setRenderHint(QPainter::Antialiasing, false);  // the colours stay exact (tests)
    for (std::size_t i = 0; i < items_.size(); ++i) {
        const scene::Measurement& m = items_[i].measurement;
        if (m.view != viewName(orientation) || m.pointsMm.empty() ||
            !(std::abs(plane.distanceMm(m.pointsMm[0])) <= halfLayerMm))
            continue;
        const bool selected = int(i) == selected_;
        // ROIs: the mean and standard deviation on the slice, everything in the table.
        const auto& stats = items_[i].stats;
        const QString value =
            stats
                ? QString("mean %1 sd %2").arg(stats->mean, 0, 'g', 4).arg(stats->stdDev, 0, 'g', 4)
                : QString::fromStdString(valueText(items_[i]));
        paintOne(p, toWidget, m, QString("%1: %2").arg(i + 1).arg(value),
                 selected ? kSelectedColor : kColor);
    }
    if (!draft_.empty() && draftOrientation_ == orientation) {
        scene::Measurement m{toString(tool_), viewName(orientation), draft_};
        QString label;
        if (m.kind == "ruler")
            label = QString::fromStdString(valueText({m, std::nullopt, {}}));
        else if (m.kind == "angle" && draft_.size() == 3)
            label = QString::fromStdString(valueText({m, std::nullopt, {}}));
        else if (m.kind == "angle")
            m.kind = "ruler";  // the first arm
        paintOne(p, toWidget, m, label, kSelectedColor);
    }
    p.restore();
}

void MeasurementOverlay::paintOne(QPainter& p,
                                  const std::function<QPointF(const Vec3d&)>& toWidget,
                                  const scene::Measurement& m,
                                  const QString& label,
                                  const QColor& color) const {
    p.setPen(QPen(color, 2));
    p.setBrush(Qt::NoBrush);
    QPointF anchor;
    if (m.kind == "ruler" || m.kind == "angle") {
        QPolygonF line;
        for (const Vec3d& point : m.pointsMm) line << toWidget(point);
        p.drawPolyline(line);
        for (const QPointF& q : line) p.drawRect(QRectF(q - QPointF(2, 2), QSizeF(4, 4)));
        anchor = m.kind == "angle" ? line[1] : line.back();
    } else {
        const QRectF r = QRectF(toWidget(m.pointsMm[0]), toWidget(m.pointsMm[1])).normalized();
        if (m.kind == "ellipse")
            p.drawEllipse(r);
        else
            p.drawRect(r);
        anchor = r.bottomRight();
    }
    if (label.isEmpty())
        return;
    // The value beside the shape, on a dark box so it reads over bright tissue.
    const QFontMetricsF fm(p.font());
    const QRectF box(anchor + QPointF(6, 4), fm.size(0, label) + QSizeF(6, 2));
    p.fillRect(box, QColor(0, 0, 0, 170));
    p.setPen(color);
    p.drawText(box, Qt::AlignCenter, label);
}

}  // namespace lucent::viewer
