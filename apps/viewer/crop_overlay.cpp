#include "crop_overlay.h"

#include <lucent/mpr/plane.h>

#include <QEvent>
#include <QMouseEvent>
#include <algorithm>
#include <cmath>

#include "crop_box.h"
#include "render_view.h"
#include "slice_view.h"

namespace lucent::viewer {

namespace {
// Slicer's axis colours: R/L red, A/P green, S/I blue.
QColor axisColor(int worldAxis) {
    static const QColor kColors[] = {QColor(240, 80, 80), QColor(90, 220, 90),
                                     QColor(90, 140, 255)};
    return kColors[worldAxis];
}

double distanceToSegment(const QPointF& p, const QPointF& a, const QPointF& b) {
    const QPointF ab = b - a;
    const double len2 = QPointF::dotProduct(ab, ab);
    const double t = len2 > 0 ? std::clamp(QPointF::dotProduct(p - a, ab) / len2, 0.0, 1.0) : 0.0;
    const QPointF d = p - (a + ab * t);
    return std::hypot(d.x(), d.y());
}

void setLabelFont(QPainter& p) {
    QFont f = p.font();
    f.setBold(false);
    f.setPointSizeF(std::max(6.0, f.pointSizeF() * 0.85));
    p.setFont(f);
}

// Text over a dark backing, so that it reads over bone as over air.
void drawLabel(QPainter& p, const QPointF& at, const QString& text, const QColor& color) {
    const QRectF r = p.fontMetrics().boundingRect(text).toRectF().translated(at);
    p.fillRect(r.adjusted(-2, 0, 2, 0), QColor(0, 0, 0, 150));
    p.setPen(color);
    p.drawText(at, text);
}
}  // namespace

CropOverlay::CropOverlay(RenderView* view3d,
                         std::vector<SliceView*> slices,
                         CropSource crop,
                         QObject* parent)
    : QObject(parent), view3d_(view3d), slices_(std::move(slices)), crop_(std::move(crop)) {
    view3d_->installEventFilter(this);
    view3d_->paintOverlay = [this](QPainter& p) { paint3d(p); };
    for (SliceView* s : slices_) {
        s->installEventFilter(this);
        s->paintOverlay = [this, s](QPainter& p) { paintSlice(s, p); };
    }
}

void CropOverlay::setVisible(bool visible) {
    visible_ = visible;
    drag_.reset();
    repaint();
}

void CropOverlay::repaint() {
    view3d_->update();
    for (SliceView* s : slices_) s->update();
}

const Volume* CropOverlay::volume() const {
    return view3d_->volume().get();
}

render::CropBox CropOverlay::box() const {
    return effectiveCropBox(*volume(), crop_ ? crop_() : std::nullopt);
}

std::optional<QPointF> CropOverlay::project3d(const Vec3d& pointMm) const {
    const QImage& image = view3d_->image();
    if (image.isNull())
        return std::nullopt;
    // The inverse of Camera::generateRay, as the crosshair marker is placed.
    const render::Camera& c = view3d_->lastCamera();
    const double aspect = double(image.width()) / double(image.height());
    const Vec3d d = pointMm - c.position;
    double u = 0, v = 0;
    if (c.parallel) {
        u = dot(d, c.right()) / (c.parallelScale * aspect);
        v = dot(d, c.up()) / c.parallelScale;
    } else {
        const double z = dot(d, c.forward());
        if (z <= 1e-9)
            return std::nullopt;
        const double t = std::tan(c.viewAngleDeg * 3.14159265358979323846 / 360.0);
        u = dot(d, c.right()) / (z * t * aspect);
        v = dot(d, c.up()) / (z * t);
    }
    return QPointF((u + 1) / 2 * view3d_->width(), (1 - v) / 2 * view3d_->height());
}

QPointF CropOverlay::projectSlice(const SliceView* slice, const Vec3d& pointMm) const {
    return slice->widgetPosOf(pointMm);
}

std::optional<QPointF> CropOverlay::handlePos(int axis, bool upper) const {
    if (!visible_ || !volume())
        return std::nullopt;
    return project3d(cropFaceCentreMm(*volume(), box(), axis, upper));
}

bool CropOverlay::tilted(const SliceView* slice) {
    // Turned within its own plane (oblique MPR about this view's normal) the edges at the
    // slice's depth still lie in the plane; tilted, the plane cuts the box in another polygon.
    const Vec3d standard = mpr::Plane::standard(slice->orientation(), slice->crosshair()).normal;
    return std::abs(dot(slice->plane().normal, standard)) < 1 - 1e-9;
}

std::optional<std::pair<QPointF, QPointF>> CropOverlay::sliceEdge(const SliceView* slice,
                                                                  int axis,
                                                                  bool upper) const {
    const Volume* v = volume();
    if (!v || slice->sliceImage().isNull() || tilted(slice))
        return std::nullopt;
    const int normal = mpr::volumeAxisFor(slice->orientation(), v->geometry());
    if (axis == normal)
        return std::nullopt;
    const int other = 3 - axis - normal;
    const render::CropBox b = box();
    // The face's edge at the slice's own depth (its projection, when the slice is outside).
    Vec3d p0 = v->indexFromWorld().apply(slice->crosshair());
    p0[axis] = cropFaceIndex(b, axis, upper);
    Vec3d p1 = p0;
    p0[other] = cropFaceIndex(b, other, false);
    p1[other] = cropFaceIndex(b, other, true);
    const Affine3 worldFromIndex = v->worldFromIndex();
    return std::pair{projectSlice(slice, worldFromIndex.apply(p0)),
                     projectSlice(slice, worldFromIndex.apply(p1))};
}

std::optional<QPointF> CropOverlay::edgePos(const SliceView* slice, int axis, bool upper) const {
    if (!visible_)
        return std::nullopt;
    const auto edge = sliceEdge(slice, axis, upper);
    if (!edge)
        return std::nullopt;
    return (edge->first + edge->second) / 2;
}

bool CropOverlay::sliceInsideBox(const SliceView* slice) const {
    const Volume* v = volume();
    const int normal = mpr::volumeAxisFor(slice->orientation(), v->geometry());
    const double at = v->indexFromWorld().apply(slice->crosshair())[normal];
    const render::CropBox b = box();
    return at >= cropFaceIndex(b, normal, false) && at <= cropFaceIndex(b, normal, true);
}

void CropOverlay::paint3d(QPainter& p) const {
    if (!visible_ || !volume())
        return;
    const render::CropBox b = box();
    setLabelFont(p);
    const auto corners = cropCornersMm(*volume(), b);
    std::array<std::optional<QPointF>, 8> corner;
    for (std::size_t c = 0; c < 8; ++c) corner[c] = project3d(corners[c]);
    // Without antialiasing: a third of the paint time (docs/PERFORMANCE.md), as the marker.
    p.setRenderHint(QPainter::Antialiasing, false);
    p.setPen(QPen(QColor(255, 255, 255, 190), 1.2));
    for (int c = 0; c < 8; ++c) {
        for (int a = 0; a < 3; ++a) {
            const int d = c | (1 << a);
            if (d != c && corner[std::size_t(c)] && corner[std::size_t(d)])
                p.drawLine(*corner[std::size_t(c)], *corner[std::size_t(d)]);
        }
    }
    std::vector<QRectF> labels;  // drawn so far: a label over another is left out
    for (int a = 0; a < 3; ++a) {
        const QColor color = axisColor(worldAxisOf(*volume(), a));
        for (const bool upper : {false, true}) {
            const auto h = handlePos(a, upper);
            if (!h)
                continue;
            const QString text = cropFaceText(*volume(), b, a, upper);
            const QPointF at = *h + QPointF(8, -6);
            const QRectF r = QFontMetricsF(p.font()).boundingRect(text).translated(at);
            const bool hidden = std::any_of(labels.begin(), labels.end(),
                                            [&](const QRectF& o) { return o.intersects(r); });
            const bool active = drag_ && drag_->axis == a && drag_->upper == upper;
            p.setPen(QPen(Qt::black, 1));
            p.setBrush(active ? QColor(255, 255, 255) : color);
            p.drawEllipse(*h, active ? 7.0 : 5.5, active ? 7.0 : 5.5);
            if (!hidden || active) {
                drawLabel(p, at, text, color);
                labels.push_back(r);
            }
        }
    }
}

void CropOverlay::paintSlice(const SliceView* slice, QPainter& p) const {
    if (!visible_ || !volume() || tilted(slice))
        return;  // a tilted plane: no outline rather than a wrong one (the window says so)
    const render::CropBox b = box();
    const bool inside = sliceInsideBox(slice);
    setLabelFont(p);
    p.setRenderHint(QPainter::Antialiasing, false);
    for (int a = 0; a < 3; ++a) {
        const QColor color = axisColor(worldAxisOf(*volume(), a));
        for (const bool upper : {false, true}) {
            const auto edge = sliceEdge(slice, a, upper);
            if (!edge)
                continue;
            const bool active =
                drag_ && drag_->view == slice && drag_->axis == a && drag_->upper == upper;
            QPen pen(color, active ? 2.5 : 1.5);
            if (!inside)
                pen.setStyle(Qt::DashLine);  // the slice is outside the box: its projection
            p.setPen(pen);
            p.drawLine(edge->first, edge->second);
            // The label just inside the box, a quarter along the edge (clear of the side's
            // orientation letter and of the crosshair at the middle), kept on the widget.
            const QPointF mid = edge->first + (edge->second - edge->first) * 0.25;
            const auto opposite = sliceEdge(slice, a, !upper);
            QPointF out = opposite ? (edge->first + edge->second) / 2 -
                                         (opposite->first + opposite->second) / 2
                                   : QPointF();
            const double len = std::hypot(out.x(), out.y());
            out = len > 0 ? out / len : QPointF(0, -1);
            const QString text = cropFaceText(*volume(), b, a, upper);
            const QFontMetricsF fm(p.font());
            const double w = fm.horizontalAdvance(text);
            QPointF at = mid;
            if (std::abs(out.x()) >= std::abs(out.y()))
                at += QPointF(out.x() < 0 ? 4 : -w - 4, -4);  // beside a vertical edge
            else
                at += QPointF(-w / 2, out.y() < 0 ? fm.ascent() + 4 : -4);
            at.setX(std::clamp(at.x(), 2.0, std::max(2.0, slice->width() - w - 2)));
            at.setY(std::clamp(at.y(), fm.ascent() + 2,
                               std::max(fm.ascent() + 2, slice->height() - 4.0)));
            drawLabel(p, at, text, color);
        }
    }
}

bool CropOverlay::press(QObject* view, const QPointF& pos) {
    auto best = grab(view, pos);
    if (!best)
        return false;
    drag_ = best;
    repaint();
    return true;
}

std::optional<CropOverlay::Drag> CropOverlay::grab(QObject* view, const QPointF& pos) const {
    const Volume* v = volume();
    if (!v)
        return std::nullopt;
    const render::CropBox b = box();
    std::optional<Drag> best;
    double bestDistance = kGrabPixels;
    for (int a = 0; a < 3; ++a) {
        for (const bool upper : {false, true}) {
            const Vec3d centre = cropFaceCentreMm(*v, b, a, upper);
            const Vec3d step = v->direction().col(a) * v->spacingMm()[a];  // one voxel along a
            double distance = 0;
            QPointF at0, at1;
            if (view == view3d_) {
                const auto h = project3d(centre);
                const auto next = project3d(centre + step);
                if (!h || !next)
                    continue;
                distance = std::hypot(h->x() - pos.x(), h->y() - pos.y());
                at0 = *h;
                at1 = *next;
            } else {
                const auto* slice = static_cast<const SliceView*>(view);
                const auto edge = sliceEdge(slice, a, upper);
                if (!edge)
                    continue;
                distance = distanceToSegment(pos, edge->first, edge->second);
                at0 = projectSlice(slice, centre);
                at1 = projectSlice(slice, centre + step);
            }
            const QPointF perVoxel = at1 - at0;
            if (distance > bestDistance || QPointF::dotProduct(perVoxel, perVoxel) < 1e-4)
                continue;  // too far, or the axis points at the viewer (no way to drag along it)
            bestDistance = distance;
            best = Drag{view, a, upper, upper ? b.upper[a] : b.lower[a], pos, perVoxel, false};
        }
    }
    return best;
}

void CropOverlay::hover(QWidget* view, const QPointF& pos) {
    // Over an edge the cursor shows the way it drags (Slicer's ROI does the same).
    const auto over = grab(view, pos);
    if (over) {
        if (!hoverCursor_)
            hoverCursor_ = std::pair{view, view->cursor()};
        const bool across =
            std::abs(over->pixelsPerVoxel.x()) >= std::abs(over->pixelsPerVoxel.y());
        view->setCursor(across ? Qt::SizeHorCursor : Qt::SizeVerCursor);
    } else if (hoverCursor_ && hoverCursor_->first == view) {
        view->setCursor(hoverCursor_->second);
        hoverCursor_.reset();
    }
}

void CropOverlay::move(const QPointF& pos) {
    const Volume* v = volume();
    if (!drag_ || !v)
        return;
    const QPointF d = pos - drag_->pressPos;
    const double voxels = QPointF::dotProduct(d, drag_->pixelsPerVoxel) /
                          QPointF::dotProduct(drag_->pixelsPerVoxel, drag_->pixelsPerVoxel);
    render::CropBox b = box();
    const int a = drag_->axis;
    const std::int64_t target = drag_->startIndex + std::int64_t(std::lround(voxels));
    // The faces never cross: a face stops at the other one (one voxel is kept).
    if (drag_->upper)
        b.upper[a] = std::clamp<std::int64_t>(target, b.lower[a], v->dims()[a] - 1);
    else
        b.lower[a] = std::clamp<std::int64_t>(target, 0, b.upper[a]);
    const render::CropBox before = box();
    if (b.lower == before.lower && b.upper == before.upper)
        return;
    drag_->moved = true;
    if (onCropChanged)
        onCropChanged(normalizedCrop(*v, b), false);
    repaint();
}

void CropOverlay::release() {
    const bool moved = drag_ && drag_->moved;
    drag_.reset();
    if (moved && onCropChanged && volume())
        onCropChanged(crop_ ? crop_() : std::nullopt, true);
    repaint();
}

bool CropOverlay::eventFilter(QObject* watched, QEvent* event) {
    if (!visible_) {
        if (hoverCursor_ && hoverCursor_->first == watched) {
            hoverCursor_->first->setCursor(hoverCursor_->second);
            hoverCursor_.reset();
        }
        return false;
    }
    switch (event->type()) {
        case QEvent::MouseButtonPress: {
            auto* e = static_cast<QMouseEvent*>(event);
            if (e->button() != Qt::LeftButton || e->modifiers() != Qt::NoModifier || drag_)
                return drag_.has_value();
            return press(watched, e->position());
        }
        case QEvent::MouseMove:
            if (!drag_ && watched != view3d_) {
                auto* e = static_cast<QMouseEvent*>(event);
                if (e->buttons() == Qt::NoButton)
                    hover(static_cast<QWidget*>(watched), e->position());
            }
            if (!drag_ || drag_->view != watched)
                return false;
            move(static_cast<QMouseEvent*>(event)->position());
            return true;
        case QEvent::MouseButtonRelease:
            if (!drag_ || drag_->view != watched ||
                static_cast<QMouseEvent*>(event)->button() != Qt::LeftButton)
                return false;
            release();
            return true;
        case QEvent::MouseButtonDblClick:
            return drag_.has_value();
        default:
            return false;
    }
}

}  // namespace lucent::viewer
