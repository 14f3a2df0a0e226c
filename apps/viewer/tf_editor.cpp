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

#include "tf_axis.h"

namespace lucent::viewer {

namespace {
constexpr double kMargin = 4;
constexpr double kStripHeight = 14;
constexpr double kLabelHeight = 13;
constexpr double kPixelsPerTick = 70;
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

TfEditor::TfEditor(QWidget* parent) : QWidget(parent) {
    setMouseTracking(true);  // the readout under the cursor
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
    const bool same = (selectedStop_ ? color_.points().size() == color.points().size()
                                     : opacity_.points().size() == opacity.points().size());
    opacity_ = opacity;
    color_ = color;
    drag_ = Drag::None;
    dragIndex_ = -1;
    if (!same)
        selected_ = -1;  // another curve: the old index means nothing
    update();
    if (onSelectionChanged)
        onSelectionChanged();
}

void TfEditor::select(int index, bool stop) {
    selected_ = index;
    selectedStop_ = stop;
    update();
    if (onSelectionChanged)
        onSelectionChanged();
}

void TfEditor::selectOpacityPoint(int index) {
    select(index >= 0 && std::size_t(index) < opacity_.points().size() ? index : -1, false);
}

void TfEditor::selectColorStop(int index) {
    select(index >= 0 && std::size_t(index) < color_.points().size() ? index : -1, true);
}

void TfEditor::erased(int index, bool stop) {
    if (stop != selectedStop_ || selected_ < 0)
        return;
    if (index == selected_)
        selected_ = -1;
    else if (index < selected_)
        --selected_;
}

bool TfEditor::setOpacityPoint(int index, double value, double opacity) {
    auto pts = opacity_.points();
    if (index < 0 || std::size_t(index) >= pts.size() || !std::isfinite(value) ||
        !std::isfinite(opacity))
        return false;
    const auto i = std::size_t(index);
    const double eps = (upper_ - lower_) * 1e-4;
    pts[i].x = clampBetween(pts, i, value, eps);
    pts[i].y = std::clamp(opacity, 0.0, 1.0);
    opacity_ = transfer::PiecewiseFunction(std::move(pts));
    changed(true);
    return true;
}

bool TfEditor::setColorStop(int index, double value, std::optional<QColor> color) {
    auto pts = color_.points();
    if (index < 0 || std::size_t(index) >= pts.size() || !std::isfinite(value))
        return false;
    const auto i = std::size_t(index);
    const double eps = (upper_ - lower_) * 1e-4;
    pts[i].x = clampBetween(pts, i, value, eps);
    if (color)
        pts[i].rgb = {color->redF(), color->greenF(), color->blueF()};
    color_ = transfer::ColorTransferFunction(std::move(pts));
    changed(true);
    return true;
}

std::vector<double> TfEditor::valueTicks() const {
    const int n = std::max(2, int(plotRect().width() / kPixelsPerTick));
    return niceTicks(lower_, upper_, n);
}

QString TfEditor::hoverText() const {
    if (!hover_ || !plotRect().contains(*hover_))
        return {};
    const double v = valueOf(hover_->x());
    return QString("value %1  opacity %2  curve %3")
        .arg(valueText(v))
        .arg(opacityOf(hover_->y()), 0, 'f', 2)
        .arg(opacity_.evaluate(v), 0, 'f', 2);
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
    if (onSelectionChanged)
        onSelectionChanged();
}

void TfEditor::leaveEvent(QEvent* event) {
    hover_.reset();
    update();
    QWidget::leaveEvent(event);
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
            select(i, false);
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
            select(i, true);
        }
    } else if (event->button() == Qt::RightButton) {
        if (inPlot) {
            const int i = opacityPointAt(pos);
            if (i >= 0 && opacity_.points().size() > kMinOpacityPoints) {
                auto pts = opacity_.points();
                pts.erase(pts.begin() + i);
                opacity_ = transfer::PiecewiseFunction(std::move(pts));
                erased(i, false);
                changed(true);
            }
        } else if (inStrip) {
            const int i = colorStopAt(pos);
            if (i >= 0 && color_.points().size() > kMinColorStops) {
                auto pts = color_.points();
                pts.erase(pts.begin() + i);
                color_ = transfer::ColorTransferFunction(std::move(pts));
                erased(i, true);
                changed(true);
            }
        }
    }
    event->accept();
}

void TfEditor::mouseMoveEvent(QMouseEvent* event) {
    hover_ = event->position();
    if (drag_ == Drag::None || !(event->buttons() & Qt::LeftButton)) {
        update();  // the readout
        return;
    }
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
            erased(i, false);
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
            const bool selected = i == selectedOpacityPoint();
            p.setBrush(i == dragIndex_ && drag_ == Drag::OpacityPoint ? QColor(255, 120, 60)
                       : selected                                     ? QColor(255, 170, 60)
                                                                      : QColor(255, 255, 255));
            const double r = selected ? kPointRadius + 1.5 : kPointRadius;
            p.drawEllipse(opacityPointPos(i), r, r);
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
        p.setPen(QPen(i == selectedColorStop() ? QColor(255, 170, 60) : QColor(Qt::black),
                      i == selectedColorStop() ? 2 : 1));
        p.setBrush(toQColor(c.rgb));
        p.drawRect(QRectF(x - 3, strip.top() - 2, 6, strip.height() + 4));
    }

    paintAxis(p);
    paintHover(p);
}

void TfEditor::paintAxis(QPainter& p) const {
    const QRectF plot = plotRect();
    const QRectF strip = stripRect();
    // Opacity lines at quarters across the plot, value ticks along its bottom, their labels
    // under the strip (the ends' values when there is room for no tick between).
    p.setRenderHint(QPainter::Antialiasing, false);
    p.setPen(QPen(QColor(255, 255, 255, 28), 1));
    for (const double o : {0.25, 0.5, 0.75})
        p.drawLine(QPointF(plot.left(), yOf(o)), QPointF(plot.right(), yOf(o)));
    const auto ticks = valueTicks();
    const double step = ticks.size() >= 2 ? ticks[1] - ticks[0] : (upper_ - lower_);
    p.setPen(QPen(QColor(255, 255, 255, 60), 1));
    for (const double t : ticks) {
        const double x = xOf(t);
        p.drawLine(QPointF(x, plot.bottom() - 5), QPointF(x, plot.bottom()));
    }
    p.setPen(palette().windowText().color());
    QFont f = font();
    f.setPointSizeF(std::max(6.0, f.pointSizeF() * 0.85));
    p.setFont(f);
    const QFontMetricsF fm(f);
    const double y = strip.bottom() + 1;
    double lastRight = -1e9;
    for (const double t : ticks) {
        const QString text = tickLabel(t, step);
        const double w = fm.horizontalAdvance(text);
        const double left = std::clamp(xOf(t) - w / 2, strip.left(), strip.right() - w);
        if (left < lastRight + 6)
            continue;  // no overlapping labels
        p.drawText(QRectF(left, y, w + 1, kLabelHeight), Qt::AlignLeft | Qt::AlignVCenter, text);
        lastRight = left + w;
    }
    if (plot.height() >= 200) {  // enlarged: the opacity scale at the left
        for (const double o : {0.5, 1.0}) {
            p.drawText(QRectF(plot.left() + 2, yOf(o), 40, kLabelHeight),
                       Qt::AlignLeft | Qt::AlignTop, QString::number(o, 'f', 1));
        }
    }
    p.setRenderHint(QPainter::Antialiasing);
}

void TfEditor::paintHover(QPainter& p) const {
    const QString text = hoverText();
    if (text.isEmpty())
        return;
    const QRectF plot = plotRect();
    p.setRenderHint(QPainter::Antialiasing, false);
    p.setPen(QPen(QColor(255, 255, 255, 90), 1, Qt::DotLine));
    p.drawLine(QPointF(hover_->x(), plot.top()), QPointF(hover_->x(), plot.bottom()));
    QFont f = font();
    f.setPointSizeF(std::max(6.0, f.pointSizeF() * 0.85));
    p.setFont(f);
    const QFontMetricsF fm(f);
    const QRectF box(plot.right() - fm.horizontalAdvance(text) - 8, plot.top() + 2,
                     fm.horizontalAdvance(text) + 6, fm.height() + 2);
    p.fillRect(box, QColor(0, 0, 0, 170));
    p.setPen(QColor(230, 230, 230));
    p.drawText(box, Qt::AlignCenter, text);
    p.setRenderHint(QPainter::Antialiasing);
}

}  // namespace lucent::viewer
