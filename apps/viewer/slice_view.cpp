#include "slice_view.h"

#include <lucent/mpr/labels.h>

#include <QAbstractSpinBox>
#include <QApplication>
#include <QKeyEvent>
#include <QLineEdit>
#include <QMouseEvent>
#include <QPainter>
#include <QPolygonF>
#include <QWheelEvent>
#include <algorithm>
#include <cmath>

namespace lucent::viewer {

namespace {
const char* titleOf(mpr::Orientation o) {
    switch (o) {
        case mpr::Orientation::Axial:
            return "Axial";
        case mpr::Orientation::Coronal:
            return "Coronal";
        case mpr::Orientation::Sagittal:
            return "Sagittal";
        default:
            return "Oblique";
    }
}
}  // namespace

SliceView::SliceView(mpr::Orientation orientation, QWidget* parent)
    : QWidget(parent), orientation_(orientation) {
    setMinimumSize(64, 64);
    setMouseTracking(true);
    setFocusPolicy(Qt::StrongFocus);
    setAttribute(Qt::WA_OpaquePaintEvent);
}

SliceView::~SliceView() = default;  // the worker finishes its reslice; its queued result is dropped

void SliceView::setVolume(std::shared_ptr<const Volume> volume,
                          const mpr::WindowLevel& windowLevel) {
    volume_ = std::move(volume);
    volumeGeneration_ = requestedGeneration_ + 1;  // results for the previous volume are dropped
    windowLevel_ = windowLevel;
    slice_.reset();
    sliceOffset_.reset();
    gray_ = QImage();
    if (volume_) {
        // Start at the centre voxel (a voxel centre, so whole-layer scrolling stays on layers).
        const auto& d = volume_->dims();
        crosshair_ =
            volume_->worldFromIndex().apply({double(d.x / 2), double(d.y / 2), double(d.z / 2)});
    }
    reslice();
}

void SliceView::replaceVolume(std::shared_ptr<const Volume> volume) {
    volume_ = std::move(volume);
    volumeGeneration_ = requestedGeneration_ + 1;  // samples of the previous values are dropped
    sliceOffset_.reset();                          // the same plane again, new values
    reslice();
}

void SliceView::setLayers(SliceLayers layers) {
    // A label map added, removed or moved, or a new overlay: the samples are recomputed.
    const bool resample =
        layers.labelMaps() != layers_.labelMaps() || layers.overlay != layers_.overlay;
    layers_ = std::move(layers);
    if (resample) {
        volumeGeneration_ = requestedGeneration_ + 1;  // samples of the old sources are dropped
        sliceOffset_.reset();                          // the same plane again, new sources
        reslice();
        return;
    }
    if (slice_)
        recompose();
    update();
}

void SliceView::setWindowLevel(const mpr::WindowLevel& windowLevel) {
    windowLevel_ = windowLevel;
    if (slice_)
        rewindow();  // the slice itself is unchanged
    update();
}

void SliceView::setCrosshair(const Vec3d& pointMm) {
    crosshair_ = pointMm;
    reslice();
}

int SliceView::sliceIndex() const {
    if (!volume_)
        return -1;
    const int axis = mpr::volumeAxisFor(orientation_, volume_->geometry());
    const Vec3d p = volume_->indexFromWorld().apply(crosshair_);
    return static_cast<int>(std::lround(p[axis]));
}

int SliceView::sliceCount() const {
    if (!volume_)
        return 0;
    const int axis = mpr::volumeAxisFor(orientation_, volume_->geometry());
    return static_cast<int>(volume_->dims()[axis]);
}

void SliceView::scrollSlices(int steps) {
    if (!volume_ || steps == 0)
        return;
    const int axis = mpr::volumeAxisFor(orientation_, volume_->geometry());
    Vec3d p = volume_->indexFromWorld().apply(crosshair_);
    const double n = double(volume_->dims()[axis]);
    p[axis] = std::clamp(std::round(p[axis]) + steps, 0.0, n - 1);
    crosshair_ = volume_->worldFromIndex().apply(p);
    reslice();
    if (onCrosshairChanged)
        onCrosshairChanged(crosshair_);
}

void SliceView::reslice() {
    if (!volume_) {
        update();
        return;
    }
    const mpr::Plane plane = mpr::Plane::standard(orientation_, crosshair_);
    const double offset = dot(crosshair_, plane.normal);
    if (!sliceOffset_ || std::abs(*sliceOffset_ - offset) > 1e-6) {
        sliceOffset_ = offset;
        const std::uint64_t gen = ++requestedGeneration_;
        if (volume_->voxelCount() < asyncVoxels_) {
            shownGeneration_ = gen;
            showSlice(sampleSlice(*volume_, plane, layers_.labelMaps(), layers_.overlay.get()));
            return;
        }
        if (!worker_) {
            worker_ =
                std::make_unique<ResliceWorker>([this](std::uint64_t g, SliceSamples samples) {
                    auto shared = std::make_shared<SliceSamples>(std::move(samples));
                    QMetaObject::invokeMethod(
                        this,
                        [this, g, shared] {
                            // An older result than the one shown, or one for the previous volume:
                            // dropped.
                            if (g <= shownGeneration_ || g < volumeGeneration_)
                                return;
                            shownGeneration_ = g;
                            showSlice(std::move(*shared));
                        },
                        Qt::QueuedConnection);
                });
        }
        // The old image stays until this one arrives.
        worker_->request(volume_, plane, gen, layers_.labelMaps(), layers_.overlay);
    }
    update();
}

void SliceView::showSlice(SliceSamples samples) {
    if (samples.slice) {
        slice_ = std::move(samples.slice).value();
        samples_ = std::move(samples);
        error_.clear();
        rewindow();
    } else {
        slice_.reset();
        samples_ = {};
        gray_ = QImage();
        rgb_ = QImage();
        error_ = samples.slice.error().describe();
    }
    update();
}

void SliceView::rewindow() {
    auto gray = mpr::windowImage(*slice_, windowLevel_);
    // DICOM MONOCHROME1: the lowest value is shown white; the values themselves are unchanged.
    if (volume_ && volume_->info().displayInverted) {
        for (std::uint8_t& g : gray) g = std::uint8_t(255 - g);
    }
    gray_ =
        QImage(gray.data(), slice_->width, slice_->height, slice_->width, QImage::Format_Grayscale8)
            .copy();
    grayPixels_ = std::move(gray);
    recompose();
}

void SliceView::recompose() {
    if (layers_.empty() || !slice_) {
        rgb_ = QImage();
        return;
    }
    const auto rgb = composeLayers(samples_, grayPixels_, slice_->width, slice_->height, layers_);
    rgb_ =
        QImage(rgb.data(), slice_->width, slice_->height, slice_->width * 3, QImage::Format_RGB888)
            .copy();
}

QRectF SliceView::imageRect() const {
    if (gray_.isNull())
        return {};
    const double s = std::min(double(width()) / gray_.width(), double(height()) / gray_.height());
    const double w = gray_.width() * s, h = gray_.height() * s;
    return {(width() - w) / 2, (height() - h) / 2, w, h};
}

std::optional<Vec3d> SliceView::worldAt(const QPointF& pos) const {
    if (!slice_ || gray_.isNull())
        return std::nullopt;
    const QRectF r = imageRect();
    if (!r.contains(pos))
        return std::nullopt;
    const double scale = r.width() / gray_.width();
    // Pixel centres are at integer pixel coordinates.
    const double px = (pos.x() - r.left()) / scale - 0.5;
    const double py = (pos.y() - r.top()) / scale - 0.5;
    const auto& g = slice_->geometry;
    return g.originMm + g.u * (px * g.pixelSpacingMm) + g.v * (py * g.pixelSpacingMm);
}

QPointF SliceView::widgetPosOf(const Vec3d& pointMm) const {
    if (!slice_ || gray_.isNull())
        return {};
    const QRectF r = imageRect();
    const double scale = r.width() / gray_.width();
    const auto& g = slice_->geometry;
    const double px = dot(pointMm - g.originMm, g.u) / g.pixelSpacingMm;
    const double py = dot(pointMm - g.originMm, g.v) / g.pixelSpacingMm;
    return {r.left() + (px + 0.5) * scale, r.top() + (py + 0.5) * scale};
}

QPoint SliceView::imagePixelOf(const Vec3d& pointMm) const {
    if (!slice_)
        return {-1, -1};
    const auto& g = slice_->geometry;
    return {static_cast<int>(std::lround(dot(pointMm - g.originMm, g.u) / g.pixelSpacingMm)),
            static_cast<int>(std::lround(dot(pointMm - g.originMm, g.v) / g.pixelSpacingMm))};
}

void SliceView::setEyeMarker(std::optional<EyeMarker> marker) {
    eyeMarker_ = marker;
    update();
}

std::optional<QPointF> SliceView::eyeMarkerWidgetPos() const {
    if (!eyeMarker_ || !slice_ || gray_.isNull() || !volume_)
        return std::nullopt;
    const auto& g = slice_->geometry;
    const Vec3d normal = normalize(cross(g.u, g.v));
    const Vec3d& s = volume_->spacingMm();
    const double slabMm = kEyeSlabVoxels * std::max({s.x, s.y, s.z});
    if (!(std::abs(dot(eyeMarker_->eyeMm - g.originMm, normal)) <= slabMm))
        return std::nullopt;
    return widgetPosOf(eyeMarker_->eyeMm);
}

void SliceView::paintEyeMarker(QPainter& p) const {
    const auto pos = eyeMarkerWidgetPos();
    if (!pos)
        return;
    const auto& g = slice_->geometry;
    p.setPen(QPen(kEyeMarkerColor, 2));
    p.setBrush(Qt::NoBrush);
    p.drawEllipse(*pos, kEyeMarkerRadius, kEyeMarkerRadius);
    // The tick: the view direction's part in the slice plane (short when looking through it).
    const QPointF inPlane(dot(eyeMarker_->forward, g.u), dot(eyeMarker_->forward, g.v));
    const double tickLength = 3 * kEyeMarkerRadius;
    p.drawLine(*pos + inPlane * kEyeMarkerRadius, *pos + inPlane * tickLength);
}

void SliceView::setFlyPath(std::vector<Vec3d> pointsMm) {
    flyPath_ = std::move(pointsMm);
    update();
}

void SliceView::paintFlyPath(QPainter& p) const {
    if (flyPath_.size() < 2)
        return;
    QPolygonF line;
    line.reserve(static_cast<qsizetype>(flyPath_.size()));
    for (const Vec3d& point : flyPath_) line << widgetPosOf(point);
    QColor c = kFlyPathColor;
    c.setAlpha(200);
    p.setPen(QPen(c, 1.5));
    p.setBrush(Qt::NoBrush);
    p.drawPolyline(line);
}

void SliceView::paintEvent(QPaintEvent*) {
    QPainter p(this);
    p.fillRect(rect(), Qt::black);
    p.setPen(Qt::white);
    const QRectF r = imageRect();
    if (!gray_.isNull()) {
        p.drawImage(r, shownImage());
        const QPointF c = crosshairWidgetPos();
        p.setPen(QPen(QColor(255, 200, 0, 180), 1));
        p.drawLine(QPointF(r.left(), c.y()), QPointF(r.right(), c.y()));
        p.drawLine(QPointF(c.x(), r.top()), QPointF(c.x(), r.bottom()));
        paintFlyPath(p);
        paintEyeMarker(p);
        const auto labels = mpr::edgeLabels(slice_->geometry.u, slice_->geometry.v);
        p.setPen(QColor(120, 220, 255));
        QFont f = p.font();
        f.setBold(true);
        p.setFont(f);
        const QRectF inner = rect().adjusted(6, 4, -6, -4);
        p.drawText(inner, Qt::AlignLeft | Qt::AlignVCenter, QString(QChar(labels.left)));
        p.drawText(inner, Qt::AlignRight | Qt::AlignVCenter, QString(QChar(labels.right)));
        p.drawText(inner, Qt::AlignHCenter | Qt::AlignTop, QString(QChar(labels.top)));
        p.drawText(inner, Qt::AlignHCenter | Qt::AlignBottom, QString(QChar(labels.bottom)));
    } else if (!error_.empty()) {
        p.drawText(rect(), Qt::AlignCenter | Qt::TextWordWrap, QString::fromStdString(error_));
    }
    p.setPen(Qt::white);
    QString title = titleOf(orientation_);
    if (volume_)
        title += QString("  %1/%2").arg(sliceIndex() + 1).arg(sliceCount());
    p.drawText(rect().adjusted(6, 4, -6, -4), Qt::AlignLeft | Qt::AlignTop, title);
}

void SliceView::mousePressEvent(QMouseEvent* event) {
    if (event->button() == Qt::RightButton) {
        windowDragStart_ = event->position();
        windowDragBase_ = windowLevel_;
        return;
    }
    if (event->button() != Qt::LeftButton)
        return;
    if (auto w = worldAt(event->position())) {
        crosshair_ = *w;
        update();
        if (onCrosshairChanged)
            onCrosshairChanged(crosshair_);
    }
}

void SliceView::takeFocusOnHover() {
    if (hasFocus())
        return;
    // Not while text is being typed elsewhere (a W/L number, a spin box in the panel).
    const QWidget* focus = QApplication::focusWidget();
    if (focus &&
        (qobject_cast<const QLineEdit*>(focus) || qobject_cast<const QAbstractSpinBox*>(focus)))
        return;
    setFocus(Qt::MouseFocusReason);
}

void SliceView::enterEvent(QEnterEvent* event) {
    takeFocusOnHover();
    QWidget::enterEvent(event);
}

void SliceView::mouseMoveEvent(QMouseEvent* event) {
    if (event->buttons() == Qt::NoButton)
        takeFocusOnHover();
    if ((event->buttons() & Qt::LeftButton)) {
        if (auto w = worldAt(event->position())) {
            crosshair_ = *w;
            update();
            if (onCrosshairChanged)
                onCrosshairChanged(crosshair_);
        }
    }
    if ((event->buttons() & Qt::RightButton) && windowDragStart_) {
        // One view height of drag scales the window by e^2 or moves the level by one window.
        const QPointF d = event->position() - *windowDragStart_;
        const double h = std::max(1, height());
        mpr::WindowLevel wl;
        wl.window = std::max(1e-3, windowDragBase_.window * std::exp(2.0 * d.x() / h));
        wl.level = windowDragBase_.level - d.y() / h * windowDragBase_.window;
        setWindowLevel(wl);
        if (onWindowLevelChanged)
            onWindowLevelChanged(wl);
    }
    if (!onHover || !volume_)
        return;
    const auto w = worldAt(event->position());
    if (!w) {
        onHover({});
        return;
    }
    const Vec3d idx = volume_->indexFromWorld().apply(*w);
    const auto& d = volume_->dims();
    const std::int64_t i = std::llround(idx.x), j = std::llround(idx.y), k = std::llround(idx.z);
    QString text = QString("%1  (%2, %3, %4) mm")
                       .arg(titleOf(orientation_))
                       .arg(w->x, 0, 'f', 1)
                       .arg(w->y, 0, 'f', 1)
                       .arg(w->z, 0, 'f', 1);
    if (i >= 0 && j >= 0 && k >= 0 && i < d.x && j < d.y && k < d.z) {
        const bool ct = volume_->info().modality == "CT";
        text += QString("  voxel [%1, %2, %3]  value %4%5")
                    .arg(i)
                    .arg(j)
                    .arg(k)
                    .arg(volume_->value(i, j, k), 0, 'g', 6)
                    .arg(ct ? " HU" : "");
    }
    text += layerReadout(*w);
    onHover(text);
}

QString SliceView::layerReadout(const Vec3d& pointMm) const {
    if (layers_.empty() || !slice_)
        return {};
    // The pixel under the cursor: the readout names what is drawn there.
    const QPoint pixel = imagePixelOf(pointMm);
    const int px = pixel.x(), py = pixel.y();
    if (px < 0 || py < 0 || px >= slice_->width || py >= slice_->height)
        return {};
    const auto n = static_cast<std::size_t>(py * slice_->width + px);
    QString text;
    // Every layer's label there, in drawing order; with several, each names its file.
    const auto& segmentations = layers_.segmentations;
    for (std::size_t i = 0; i < segmentations.size() && i < samples_.labels.size(); ++i) {
        const auto& labels = samples_.labels[i];
        if (n >= labels.size() || labels[n] == 0)
            continue;
        const int label = labels[n];
        text += QString("  label %1 %2")
                    .arg(label)
                    .arg(QString::fromStdString(segmentations[i].colors.styleOf(label).name));
        if (segmentations.size() > 1)
            text += QString(" (%1)").arg(QString::fromStdString(segmentations[i].name));
    }
    if (layers_.overlay && n < samples_.overlay.size() && !std::isnan(samples_.overlay[n]))
        text += QString("  overlay %1").arg(double(samples_.overlay[n]), 0, 'g', 6);
    return text;
}

void SliceView::mouseReleaseEvent(QMouseEvent* event) {
    if (event->button() == Qt::RightButton)
        windowDragStart_.reset();
}

void SliceView::mouseDoubleClickEvent(QMouseEvent* event) {
    if (event->button() == Qt::LeftButton && onDoubleClick)
        onDoubleClick();
}

void SliceView::keyPressEvent(QKeyEvent* event) {
    switch (event->key()) {
        case Qt::Key_Up:
        case Qt::Key_Right:
            scrollSlices(1);
            break;
        case Qt::Key_Down:
        case Qt::Key_Left:
            scrollSlices(-1);
            break;
        case Qt::Key_PageUp:
            scrollSlices(10);
            break;
        case Qt::Key_PageDown:
            scrollSlices(-10);
            break;
        default:
            QWidget::keyPressEvent(event);
            return;
    }
    event->accept();
}

void SliceView::wheelEvent(QWheelEvent* event) {
    const int steps = event->angleDelta().y() / 120;
    if (steps != 0)
        scrollSlices(steps);
    event->accept();
}

}  // namespace lucent::viewer
