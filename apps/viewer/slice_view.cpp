#include "slice_view.h"

#include <lucent/mpr/labels.h>

#include <QAbstractSpinBox>
#include <QApplication>
#include <QKeyEvent>
#include <QLineEdit>
#include <QLinearGradient>
#include <QMouseEvent>
#include <QPainter>
#include <QPolygonF>
#include <QWheelEvent>
#include <algorithm>
#include <cmath>

#include "oblique_mpr.h"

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
// Text over the image with a dark outline, so it reads over bright bone as over air.
void drawOutlined(QPainter& p, const QRectF& r, int flags, const QString& text) {
    const QPen pen = p.pen();
    p.setPen(QColor(0, 0, 0, 200));
    for (const QPointF d : {QPointF(-1, 0), QPointF(1, 0), QPointF(0, -1), QPointF(0, 1)})
        p.drawText(r.translated(d), flags, text);
    p.setPen(pen);
    p.drawText(r, flags, text);
}
}  // namespace

SliceView::SliceView(mpr::Orientation orientation, QWidget* parent)
    : QWidget(parent), orientation_(orientation) {
    setMinimumSize(64, 64);
    setMouseTracking(true);
    setFocusPolicy(Qt::StrongFocus);
    setAttribute(Qt::WA_OpaquePaintEvent);
    QObject::connect(&cine_, &QTimer::timeout, this, [this] { cineStep(); });
    measure_.onDone = [this](scene::Measurement m) {
        if (onMeasurement)
            onMeasurement(std::move(m));
        update();
    };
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
    zoom_ = 1;  // the new volume's slice fits the view
    pan_ = {};
    cine_.stop();
    measure_.cancel();
    rotation_ = Mat3::identity();  // a new volume starts with the standard views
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

void SliceView::setRotation(const Mat3& rotation) {
    if (rotation == rotation_)
        return;
    rotation_ = rotation;
    sliceOffset_.reset();  // another plane through the same point
    reslice();
}

mpr::Plane SliceView::plane() const {
    return rotatedPlane(orientation_, crosshair_, rotation_);
}

void SliceView::scrollSlices(int steps) {
    if (!volume_ || steps == 0)
        return;
    const int axis = mpr::volumeAxisFor(orientation_, volume_->geometry());
    if (!isIdentity(rotation_)) {
        // Oblique: steps of the voxel spacing along the normal, staying inside the volume.
        const Vec3d next = crosshair_ + plane().normal * (steps * volume_->spacingMm()[axis]);
        const Vec3d index = volume_->indexFromWorld().apply(next);
        for (int a = 0; a < 3; ++a) {
            if (index[a] < -0.5 || index[a] > double(volume_->dims()[a]) - 0.5)
                return;
        }
        crosshair_ = next;
        reslice();
        if (onCrosshairChanged)
            onCrosshairChanged(crosshair_);
        return;
    }
    Vec3d p = volume_->indexFromWorld().apply(crosshair_);
    const double n = double(volume_->dims()[axis]);
    p[axis] = std::clamp(std::round(p[axis]) + steps, 0.0, n - 1);
    crosshair_ = volume_->worldFromIndex().apply(p);
    reslice();
    if (onCrosshairChanged)
        onCrosshairChanged(crosshair_);
}

mpr::ResliceOptions SliceView::resliceOptions() const {
    mpr::ResliceOptions o;
    o.slabThicknessMm = slabThicknessMm_;
    o.slabMode = slabMode_;
    return o;
}

bool SliceView::resliceAsync() const {
    // A slab samples about twice per voxel layer it spans: that many thin slices' work.
    double cost = double(volume_->voxelCount());
    if (slabThicknessMm_ > 0) {
        const int axis = mpr::volumeAxisFor(orientation_, volume_->geometry());
        cost *= std::max(1.0, slabThicknessMm_ / volume_->spacingMm()[axis] / 4);
    }
    return cost >= double(asyncVoxels_);
}

void SliceView::reslice() {
    if (!volume_) {
        update();
        return;
    }
    const mpr::Plane plane = this->plane();
    const double offset = dot(crosshair_, plane.normal);
    if (!sliceOffset_ || std::abs(*sliceOffset_ - offset) > 1e-6) {
        sliceOffset_ = offset;
        const std::uint64_t gen = ++requestedGeneration_;
        if (!resliceAsync()) {
            shownGeneration_ = gen;
            showSlice(sampleSlice(*volume_, plane, layers_.labelMaps(), layers_.overlay.get(),
                                  resliceOptions()));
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
        worker_->request(volume_, plane, gen, layers_.labelMaps(), layers_.overlay,
                         resliceOptions());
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
    const double s =
        zoom_ * std::min(double(width()) / gray_.width(), double(height()) / gray_.height());
    const double w = gray_.width() * s, h = gray_.height() * s;
    return {(width() - w) / 2 + pan_.x(), (height() - h) / 2 + pan_.y(), w, h};
}

void SliceView::setZoom(double zoom, const QPointF& about) {
    if (!std::isfinite(zoom))
        return;
    zoom = std::clamp(zoom, 1.0, kMaxZoom);
    // The point under `about` stays there: the image centre moves away from it by the ratio.
    const QPointF centre = QPointF(width() / 2.0, height() / 2.0) + pan_;
    const QPointF newCentre = about + (centre - about) * (zoom / zoom_);
    zoom_ = zoom;
    pan_ = zoom_ == 1 ? QPointF() : newCentre - QPointF(width() / 2.0, height() / 2.0);
    update();
}

void SliceView::panBy(const QPointF& delta) {
    pan_ += delta;
    update();
}

void SliceView::resetZoom() {
    zoom_ = 1;
    pan_ = {};
    update();
}

void SliceView::setSlab(double thicknessMm, mpr::SlabMode mode) {
    if (!std::isfinite(thicknessMm) || thicknessMm < 0)
        thicknessMm = 0;
    if (thicknessMm == slabThicknessMm_ && mode == slabMode_)
        return;
    slabThicknessMm_ = thicknessMm;
    slabMode_ = mode;
    volumeGeneration_ = requestedGeneration_ + 1;  // thin-slice results in flight are dropped
    sliceOffset_.reset();                          // the same plane again, as a slab
    reslice();
}

void SliceView::setCine(bool playing, double fps) {
    if (std::isfinite(fps) && fps > 0)
        cineFps_ = std::min(fps, kMaxCineFps);
    if (!playing || !volume_) {
        cine_.stop();
        return;
    }
    cine_.start(std::max(1, int(std::lround(1000 / cineFps_))));
}

void SliceView::cineStep() {
    if (!volume_)
        return cine_.stop();
    if (sliceIndex() >= sliceCount() - 1)
        scrollSlices(-(sliceCount() - 1));  // loops
    else
        scrollSlices(1);
}

void SliceView::setMeasureTool(MeasureTool tool) {
    measure_.setTool(tool);
    setCursor(tool == MeasureTool::Crosshair ? Qt::ArrowCursor : Qt::CrossCursor);
    update();
}

void SliceView::setMeasurements(std::vector<MeasuredItem> items, int selected) {
    measure_.setItems(std::move(items), selected);
    update();
}

QString SliceView::windowText() const {
    const int decimals = windowLevel_.window >= 100 ? 0 : windowLevel_.window >= 1 ? 1 : 3;
    return QString("W %1  L %2")
        .arg(windowLevel_.window, 0, 'f', decimals)
        .arg(windowLevel_.level, 0, 'f', decimals);
}

QString SliceView::positionText() const {
    // The position along the view's anatomical axis: axial z, coronal y, sagittal x (LPS).
    const int axis = orientation_ == mpr::Orientation::Axial     ? 2
                     : orientation_ == mpr::Orientation::Coronal ? 1
                                                                 : 0;
    return QString("%1 %2 mm").arg(QChar("xyz"[axis])).arg(crosshair_[axis], 0, 'f', 1);
}

QString SliceView::slabText() const {
    if (slabThicknessMm_ <= 0)
        return {};
    const char* mode = slabMode_ == mpr::SlabMode::Mip     ? "MIP"
                       : slabMode_ == mpr::SlabMode::MinIp ? "MinIP"
                                                           : "Mean";
    return QString("%1 %2 mm").arg(mode).arg(slabThicknessMm_, 0, 'g', 4);
}

QRectF SliceView::colourBarRect() const {
    const double h = std::max(20.0, height() * 0.3);
    return {width() - 16.0, height() - 24.0 - h, 10.0, h};
}

void SliceView::paintCorners(QPainter& p) const {
    const QRectF inner = rect().adjusted(6, 4, -6, -4);
    p.setPen(Qt::white);
    QString lower = windowText();
    if (!slabText().isEmpty())
        lower = slabText() + "\n" + lower;
    drawOutlined(p, inner, Qt::AlignLeft | Qt::AlignBottom, lower);
    // The colour bar: the window's grey ramp, its top and bottom values beside it (inverted
    // for MONOCHROME1, as the slice is).
    const QRectF bar = colourBarRect();
    const bool inverted = volume_ && volume_->info().displayInverted;
    QLinearGradient ramp(bar.topLeft(), bar.bottomLeft());
    ramp.setColorAt(0, inverted ? Qt::black : Qt::white);
    ramp.setColorAt(1, inverted ? Qt::white : Qt::black);
    p.fillRect(bar, ramp);
    p.setPen(QColor(160, 160, 160));
    p.drawRect(bar.adjusted(-0.5, -0.5, 0.5, 0.5));
    const double top = windowLevel_.level + windowLevel_.window / 2;
    const double bottom = windowLevel_.level - windowLevel_.window / 2;
    const int decimals = windowLevel_.window >= 100 ? 0 : windowLevel_.window >= 1 ? 1 : 3;
    p.setPen(Qt::white);
    const QRectF labels(0, bar.top() - 8, bar.left() - 4, bar.height() + 16);
    drawOutlined(p, labels, Qt::AlignRight | Qt::AlignTop, QString::number(top, 'f', decimals));
    drawOutlined(p, labels, Qt::AlignRight | Qt::AlignBottom,
                 QString::number(bottom, 'f', decimals));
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
        const int axis = mpr::volumeAxisFor(orientation_, volume_->geometry());
        measure_.paint(
            p, [this](const Vec3d& point) { return widgetPosOf(point); }, orientation_, plane(),
            volume_->spacingMm()[axis] / 2);
        const auto labels = mpr::edgeLabels(slice_->geometry.u, slice_->geometry.v);
        p.setPen(QColor(120, 220, 255));
        QFont f = p.font();
        f.setBold(true);
        p.setFont(f);
        const QRectF inner = rect().adjusted(6, 4, -6, -4);
        drawOutlined(p, inner, Qt::AlignLeft | Qt::AlignVCenter, QString(QChar(labels.left)));
        drawOutlined(p, inner, Qt::AlignRight | Qt::AlignVCenter, QString(QChar(labels.right)));
        drawOutlined(p, inner, Qt::AlignHCenter | Qt::AlignTop, QString(QChar(labels.top)));
        drawOutlined(p, inner, Qt::AlignHCenter | Qt::AlignBottom, QString(QChar(labels.bottom)));
        if (paintOverlay) {
            p.save();
            paintOverlay(p);
            p.restore();
        }
    } else if (!error_.empty()) {
        p.drawText(rect(), Qt::AlignCenter | Qt::TextWordWrap, QString::fromStdString(error_));
    }
    p.setPen(Qt::white);
    QString title = titleOf(orientation_);
    if (!isIdentity(rotation_))
        title += " (oblique)";
    if (volume_) {
        title += QString("  %1/%2\n%3").arg(sliceIndex() + 1).arg(sliceCount()).arg(positionText());
        paintCorners(p);
    }
    drawOutlined(p, rect().adjusted(6, 4, -6, -4), Qt::AlignLeft | Qt::AlignTop, title);
}

void SliceView::mousePressEvent(QMouseEvent* event) {
    if (event->button() == Qt::LeftButton && (event->modifiers() & Qt::ControlModifier)) {
        rotateDragLast_ = event->position();  // oblique MPR: turn the planes
        return;
    }
    if (event->button() == Qt::MiddleButton ||
        (event->button() == Qt::LeftButton && (event->modifiers() & Qt::ShiftModifier))) {
        panDragLast_ = event->position();
        return;
    }
    if (event->button() == Qt::LeftButton && measure_.tool() != MeasureTool::Crosshair) {
        if (!isIdentity(rotation_)) {
            // Measurements are kept on the standard planes (scenes, the ROI statistics).
            if (onHover)
                onHover("measuring needs the standard planes: View > Reset slice rotation");
            return;
        }
        if (auto w = worldAt(event->position()))
            measure_.press(*w, orientation_);
        update();
        return;
    }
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
    if (rotateDragLast_ && (event->buttons() & Qt::LeftButton)) {
        const double angle = sweptAngle(crosshairWidgetPos(), *rotateDragLast_, event->position());
        if (angle != 0) {
            rotateDragLast_ = event->position();
            if (onRotate)
                onRotate(angle);
        }
        return;
    }
    if (panDragLast_ && (event->buttons() & (Qt::MiddleButton | Qt::LeftButton))) {
        panBy(event->position() - *panDragLast_);
        panDragLast_ = event->position();
        return;
    }
    if (measure_.drafting()) {
        if (auto w = worldAt(event->position())) {
            measure_.move(*w);
            update();
        }
    } else if ((event->buttons() & Qt::LeftButton) && measure_.tool() == MeasureTool::Crosshair) {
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
    if (rotateDragLast_ && event->button() == Qt::LeftButton) {
        rotateDragLast_.reset();
        return;
    }
    if (event->button() == Qt::RightButton)
        windowDragStart_.reset();
    if (panDragLast_ &&
        (event->button() == Qt::MiddleButton || event->button() == Qt::LeftButton)) {
        panDragLast_.reset();
        return;
    }
    if (event->button() == Qt::LeftButton && measure_.drafting()) {
        if (auto w = worldAt(event->position()))
            measure_.release(*w);
        else
            measure_.cancel();  // released off the image
        update();
    }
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
        case Qt::Key_Escape:
            measure_.cancel();
            update();
            break;
        case Qt::Key_R:
            resetZoom();
            break;
        case Qt::Key_Space:
            setCine(!cinePlaying(), cineFps_);
            break;
        default:
            QWidget::keyPressEvent(event);
            return;
    }
    event->accept();
}

void SliceView::wheelEvent(QWheelEvent* event) {
    const int steps = event->angleDelta().y() / 120;
    if (event->modifiers() & Qt::ControlModifier) {
        // As the 3D view's wheel: each notch zooms by 1.25 (about the pointer).
        if (steps != 0)
            setZoom(zoom_ * std::pow(1.25, steps), event->position());
    } else if (steps != 0) {
        scrollSlices(steps);
    }
    event->accept();
}

}  // namespace lucent::viewer
