#include "tf_editor.h"

#include <QColorDialog>
#include <QMouseEvent>
#include <QPainter>
#include <QPainterPath>
#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>
#include <vector>

namespace lucent::viewer {

namespace {
constexpr double kMargin = 4;
constexpr double kStripHeight = 14;
constexpr double kLabelHeight = 13;
constexpr double kPointRadius = 4;
constexpr double kGrabRadius = 7;
constexpr std::size_t kMinOpacityPoints = 2;
constexpr std::size_t kMinColorStops = 1;

// Adds a point to a piecewise function (its constructor keeps the points sorted): the new
// point's index, or -1 when a point already sits at that value.
template <class Function>
int insertPoint(Function& function,
                typename std::decay_t<decltype(function.points())>::value_type point) {
    auto points = function.points();
    auto at = [&](const auto& p) { return p.x == point.x; };
    if (std::any_of(points.begin(), points.end(), at))
        return -1;
    points.push_back(point);
    function = Function(std::move(points));
    const auto& sorted = function.points();
    return int(std::find_if(sorted.begin(), sorted.end(), at) - sorted.begin());
}

QColor toQColor(const std::array<double, 3>& rgb) {
    return QColor::fromRgbF(float(std::clamp(rgb[0], 0.0, 1.0)),
                            float(std::clamp(rgb[1], 0.0, 1.0)),
                            float(std::clamp(rgb[2], 0.0, 1.0)));
}

QString valueText(double v) {
    return QString::number(v, 'g', 5);
}
}  // namespace

TfEditor::TfEditor(QWidget* parent) : QWidget(parent) {
    setMouseTracking(false);
    setToolTip(
        "Opacity curve over the histogram; colour strip below.\n"
        "Click: add a point; drag: move it; right or double click: remove it.\n"
        "Strip: click adds a colour stop, drag moves it, double click picks its colour, "
        "right click removes it.");
    pickColor = [this](const QColor& initial) -> std::optional<QColor> {
        const QColor c = QColorDialog::getColor(initial, this, "Colour stop");
        if (!c.isValid())
            return std::nullopt;
        return c;
    };
}

void TfEditor::setHistogram(std::optional<Histogram> histogram) {
    histogram_ = std::move(histogram);
    update();
}

void TfEditor::setDomain(double lower, double upper) {
    lower_ = lower;
    upper_ = upper > lower ? upper : lower + 1;
    update();
}

void TfEditor::setFunctions(const transfer::PiecewiseFunction& opacity,
                            const transfer::ColorTransferFunction& color) {
    opacity_ = opacity;
    color_ = color;
    drag_ = Drag::None;
    dragIndex_ = -1;
    update();
}

QRectF TfEditor::plotRect() const {
    const double h = height() - 2 * kMargin - kStripHeight - kMargin - kLabelHeight;
    return {kMargin, kMargin, std::max(1.0, width() - 2 * kMargin), std::max(1.0, h)};
}

QRectF TfEditor::stripRect() const {
    const QRectF p = plotRect();
    return {p.left(), p.bottom() + kMargin, p.width(), kStripHeight};
}

double TfEditor::xOf(double value) const {
    const QRectF p = plotRect();
    return p.left() + (value - lower_) / (upper_ - lower_) * p.width();
}

double TfEditor::valueOf(double x) const {
    const QRectF p = plotRect();
    const double t = std::clamp((x - p.left()) / p.width(), 0.0, 1.0);
    return lower_ + t * (upper_ - lower_);
}

double TfEditor::yOf(double opacity) const {
    const QRectF p = plotRect();
    return p.bottom() - std::clamp(opacity, 0.0, 1.0) * p.height();
}

double TfEditor::opacityOf(double y) const {
    const QRectF p = plotRect();
    return std::clamp((p.bottom() - y) / p.height(), 0.0, 1.0);
}

QPointF TfEditor::opacityPointPos(int index) const {
    const auto& pts = opacity_.points();
    if (index < 0 || std::size_t(index) >= pts.size())
        return {};
    return {xOf(pts[std::size_t(index)].x), yOf(pts[std::size_t(index)].y)};
}

QPointF TfEditor::colorStopPos(int index) const {
    const auto& pts = color_.points();
    if (index < 0 || std::size_t(index) >= pts.size())
        return {};
    return {xOf(pts[std::size_t(index)].x), stripRect().center().y()};
}

bool TfEditor::opacityPointVisible(int index) const {
    const auto& pts = opacity_.points();
    if (index < 0 || std::size_t(index) >= pts.size())
        return false;
    const double x = pts[std::size_t(index)].x;
    return x >= lower_ && x <= upper_;
}

int TfEditor::opacityPointAt(QPointF pos) const {
    int best = -1;
    double bestD = kGrabRadius;
    for (int i = 0; i < int(opacity_.points().size()); ++i) {
        if (!opacityPointVisible(i))
            continue;
        const QPointF d = opacityPointPos(i) - pos;
        const double dist = std::hypot(d.x(), d.y());
        if (dist <= bestD) {
            bestD = dist;
            best = i;
        }
    }
    return best;
}

int TfEditor::colorStopAt(QPointF pos) const {
    const QRectF s = stripRect().adjusted(0, -3, 0, 3);
    if (!s.contains(pos))
        return -1;
    int best = -1;
    double bestD = kGrabRadius;
    for (int i = 0; i < int(color_.points().size()); ++i) {
        const double x = color_.points()[std::size_t(i)].x;
        if (x < lower_ || x > upper_)
            continue;
        const double dist = std::abs(xOf(x) - pos.x());
        if (dist <= bestD) {
            bestD = dist;
            best = i;
        }
    }
    return best;
}

namespace {
// Keeps a moved point strictly between its neighbours (the functions' order never changes).
template <class P>
double clampBetween(const std::vector<P>& pts, std::size_t i, double x, double eps) {
    double lo = -std::numeric_limits<double>::infinity();
    double hi = std::numeric_limits<double>::infinity();
    if (i > 0)
        lo = pts[i - 1].x + eps;
    if (i + 1 < pts.size())
        hi = pts[i + 1].x - eps;
    if (lo > hi)
        return pts[i].x;  // no room: stays
    return std::clamp(x, lo, hi);
}
}  // namespace

void TfEditor::moveOpacityPoint(int index, QPointF pos) {
    auto pts = opacity_.points();
    const auto i = std::size_t(index);
    const double eps = (upper_ - lower_) * 1e-4;
    pts[i].x = clampBetween(pts, i, valueOf(pos.x()), eps);
    pts[i].y = opacityOf(pos.y());
    opacity_ = transfer::PiecewiseFunction(std::move(pts));
}

void TfEditor::moveColorStop(int index, double x) {
    auto pts = color_.points();
    const auto i = std::size_t(index);
    const double eps = (upper_ - lower_) * 1e-4;
    pts[i].x = clampBetween(pts, i, valueOf(x), eps);
    color_ = transfer::ColorTransferFunction(std::move(pts));
}

void TfEditor::changed(bool final) {
    update();
    if (onChanged)
        onChanged(final);
}

void TfEditor::mousePressEvent(QMouseEvent* event) {
    const QPointF pos = event->position();
    const bool inPlot =
        plotRect().adjusted(-kGrabRadius, -kGrabRadius, kGrabRadius, 0).contains(pos);
    const bool inStrip = stripRect().adjusted(-kGrabRadius, -3, kGrabRadius, 3).contains(pos);
    drag_ = Drag::None;
    dragMoved_ = false;
    if (event->button() == Qt::LeftButton) {
        if (inPlot) {
            int i = opacityPointAt(pos);
            if (i < 0) {  // a new point where the click is, grabbed at once
                const double x = valueOf(pos.x());
                i = insertPoint(opacity_, {x, opacityOf(pos.y())});
                if (i < 0)
                    return;
                dragMoved_ = true;
                changed(false);
            }
            drag_ = Drag::OpacityPoint;
            dragIndex_ = i;
        } else if (inStrip) {
            int i = colorStopAt(pos);
            if (i < 0) {
                const double x = valueOf(pos.x());
                i = insertPoint(color_, {x, color_.evaluate(x)});
                if (i < 0)
                    return;
                dragMoved_ = true;
                changed(false);
            }
            drag_ = Drag::ColorStop;
            dragIndex_ = i;
        }
    } else if (event->button() == Qt::RightButton) {
        if (inPlot) {
            const int i = opacityPointAt(pos);
            if (i >= 0 && opacity_.points().size() > kMinOpacityPoints) {
                auto pts = opacity_.points();
                pts.erase(pts.begin() + i);
                opacity_ = transfer::PiecewiseFunction(std::move(pts));
                changed(true);
            }
        } else if (inStrip) {
            const int i = colorStopAt(pos);
            if (i >= 0 && color_.points().size() > kMinColorStops) {
                auto pts = color_.points();
                pts.erase(pts.begin() + i);
                color_ = transfer::ColorTransferFunction(std::move(pts));
                changed(true);
            }
        }
    }
    event->accept();
}

void TfEditor::mouseMoveEvent(QMouseEvent* event) {
    if (drag_ == Drag::None || !(event->buttons() & Qt::LeftButton))
        return;
    if (drag_ == Drag::OpacityPoint) {
        moveOpacityPoint(dragIndex_, event->position());
    } else {
        moveColorStop(dragIndex_, event->position().x());
    }
    dragMoved_ = true;
    changed(false);
}

void TfEditor::mouseReleaseEvent(QMouseEvent* event) {
    if (event->button() != Qt::LeftButton || drag_ == Drag::None)
        return;
    drag_ = Drag::None;
    dragIndex_ = -1;
    if (dragMoved_)
        changed(true);
    dragMoved_ = false;
}

void TfEditor::mouseDoubleClickEvent(QMouseEvent* event) {
    const QPointF pos = event->position();
    drag_ = Drag::None;
    dragMoved_ = false;
    if (const int i = opacityPointAt(pos);
        i >= 0 && plotRect().adjusted(-kGrabRadius, -kGrabRadius, kGrabRadius, 0).contains(pos)) {
        if (opacity_.points().size() > kMinOpacityPoints) {
            auto pts = opacity_.points();
            pts.erase(pts.begin() + i);
            opacity_ = transfer::PiecewiseFunction(std::move(pts));
            changed(true);
        }
    } else if (const int s = colorStopAt(pos); s >= 0 && pickColor) {
        const auto rgb = color_.points()[std::size_t(s)].rgb;
        if (auto c = pickColor(toQColor(rgb))) {
            auto pts = color_.points();
            pts[std::size_t(s)].rgb = {c->redF(), c->greenF(), c->blueF()};
            color_ = transfer::ColorTransferFunction(std::move(pts));
            changed(true);
        }
    }
    event->accept();
}

void TfEditor::paintEvent(QPaintEvent*) {
    QPainter p(this);
    p.setRenderHint(QPainter::Antialiasing);
    p.fillRect(rect(), palette().window());
    const QRectF plot = plotRect();
    p.fillRect(plot, QColor(28, 28, 32));

    // Histogram: log(1 + count), scaled to the tallest bin.
    if (histogram_ && !histogram_->counts.empty()) {
        const auto& counts = histogram_->counts;
        const double top = std::log1p(double(*std::max_element(counts.begin(), counts.end())));
        if (top > 0) {
            QPainterPath path;
            path.moveTo(xOf(histogram_->min), plot.bottom());
            const double bw = histogram_->binWidth();
            for (std::size_t i = 0; i < counts.size(); ++i) {
                const double y =
                    plot.bottom() - std::log1p(double(counts[i])) / top * plot.height();
                path.lineTo(xOf(histogram_->min + double(i) * bw), y);
                path.lineTo(xOf(histogram_->min + double(i + 1) * bw), y);
            }
            path.lineTo(xOf(histogram_->max), plot.bottom());
            path.closeSubpath();
            p.save();
            p.setClipRect(plot);
            p.fillPath(path, QColor(90, 90, 100));
            p.restore();
        }
    } else {
        p.setPen(QColor(150, 150, 150));
        p.drawText(plot, Qt::AlignCenter, "no histogram yet");
    }

    // The opacity curve: the function at the domain's ends and at every handle in between.
    const auto& pts = opacity_.points();
    if (!pts.empty()) {
        QPainterPath curve;
        curve.moveTo(xOf(lower_), yOf(opacity_.evaluate(lower_)));
        for (int i = 0; i < int(pts.size()); ++i) {
            if (opacityPointVisible(i))
                curve.lineTo(opacityPointPos(i));
        }
        curve.lineTo(xOf(upper_), yOf(opacity_.evaluate(upper_)));
        p.setPen(QPen(QColor(255, 210, 90), 1.5));
        p.drawPath(curve);
        p.setPen(QPen(Qt::black, 1));
        for (int i = 0; i < int(pts.size()); ++i) {
            if (!opacityPointVisible(i))
                continue;
            p.setBrush(i == dragIndex_ && drag_ == Drag::OpacityPoint ? QColor(255, 120, 60)
                                                                      : QColor(255, 255, 255));
            p.drawEllipse(opacityPointPos(i), kPointRadius, kPointRadius);
        }
    }

    // The colour strip (sRGB colours as stored), one column per pixel, and its stops.
    const QRectF strip = stripRect();
    p.setRenderHint(QPainter::Antialiasing, false);
    for (int x = int(strip.left()); x < int(strip.right()); ++x) {
        p.fillRect(QRectF(x, strip.top(), 1, strip.height()),
                   toQColor(color_.evaluate(valueOf(x + 0.5))));
    }
    p.setRenderHint(QPainter::Antialiasing);
    for (int i = 0; i < int(color_.points().size()); ++i) {
        const auto& c = color_.points()[std::size_t(i)];
        if (c.x < lower_ || c.x > upper_)
            continue;
        const double x = xOf(c.x);
        p.setPen(QPen(Qt::black, 1));
        p.setBrush(toQColor(c.rgb));
        p.drawRect(QRectF(x - 3, strip.top() - 2, 6, strip.height() + 4));
    }

    // The value axis' ends.
    p.setPen(palette().windowText().color());
    QFont f = font();
    f.setPointSizeF(std::max(6.0, f.pointSizeF() * 0.85));
    p.setFont(f);
    const QRectF labels(strip.left(), strip.bottom() + 1, strip.width(), kLabelHeight);
    p.drawText(labels, Qt::AlignLeft | Qt::AlignVCenter, valueText(lower_));
    p.drawText(labels, Qt::AlignRight | Qt::AlignVCenter, valueText(upper_));
    p.drawText(labels, Qt::AlignHCenter | Qt::AlignVCenter, "value  /  opacity 0..1");
}

}  // namespace lucent::viewer
