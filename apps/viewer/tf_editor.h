// TfEditor: the transfer-function editor of the appearance panel. Draws the volume's histogram
// (log-scaled counts) with the scalar-opacity function over it (points and lines) and the colour
// transfer function as a gradient strip underneath. The x axis is the volume's value range;
// function points outside it are kept (and still shape the curve) but are not handles.
//
// Mouse, opacity area: left click on empty space adds a point, left-drag moves a point (x =
// value, y = opacity, clamped, kept between its neighbours), right click or double click
// removes one (at least two stay). Colour strip: click adds a stop (the colour there), drag
// moves one, double click picks its colour (QColorDialog), right click removes one (at least one
// stays). onChanged(final) follows every change: final is false while a drag is in progress.
// The last handle pressed is the selected one (highlighted; TfEditorFrame edits it by number).
// Value ticks (round numbers) run along the axis and opacity lines across the plot; under the
// cursor the value, the opacity there and the curve's opacity at that value are shown.
#pragma once

#include <lucent/transfer/transfer_function.h>
#include <lucent/volume/volume.h>

#include <QColor>
#include <QPainter>
#include <QWidget>
#include <functional>
#include <optional>
#include <vector>

namespace lucent::viewer {

class TfEditor : public QWidget {
public:
    explicit TfEditor(QWidget* parent = nullptr);

    // The histogram to draw (nullopt: none yet, e.g. still being computed).
    void setHistogram(std::optional<Histogram> histogram);
    bool hasHistogram() const { return histogram_.has_value(); }
    // The value interval of the x axis (the volume's value range).
    void setDomain(double lower, double upper);
    double domainLower() const { return lower_; }
    double domainUpper() const { return upper_; }

    // Replaces both functions (no onChanged).
    void setFunctions(const transfer::PiecewiseFunction& opacity,
                      const transfer::ColorTransferFunction& color);
    const transfer::PiecewiseFunction& opacity() const { return opacity_; }
    const transfer::ColorTransferFunction& color() const { return color_; }

    // Where things are drawn, widget coordinates (for tests and hit testing).
    QRectF plotRect() const;
    QRectF stripRect() const;
    QPointF opacityPointPos(int index) const;
    QPointF colorStopPos(int index) const;
    // Handles inside the domain, i.e. the points the mouse can grab.
    bool opacityPointVisible(int index) const;

    // The selected handle: an opacity point or a colour stop (-1: none).
    int selectedOpacityPoint() const { return selectedStop_ ? -1 : selected_; }
    int selectedColorStop() const { return selectedStop_ ? selected_ : -1; }
    void selectOpacityPoint(int index);
    void selectColorStop(int index);
    // Numeric entry: moves a point (kept strictly between its neighbours, opacity clamped to
    // 0..1) or a colour stop, and calls onChanged(true). False for an unknown index.
    bool setOpacityPoint(int index, double value, double opacity);
    bool setColorStop(int index, double value, std::optional<QColor> color = std::nullopt);
    // "value 240  opacity 0.35  curve 0.12" for the cursor over the plot (empty elsewhere).
    QString hoverText() const;
    // The values labelled along the axis (about one per 70 pixels).
    std::vector<double> valueTicks() const;

    std::function<void(bool final)> onChanged;
    // The selection changed, or the selected handle moved (the frame's numbers follow).
    std::function<void()> onSelectionChanged;
    // Picks a colour for a stop (default: QColorDialog); nullopt = cancelled. Tests replace it.
    std::function<std::optional<QColor>(const QColor& initial)> pickColor;

    QSize sizeHint() const override { return {270, 190}; }
    QSize minimumSizeHint() const override { return {160, 120}; }

protected:
    void paintEvent(QPaintEvent* event) override;
    void mousePressEvent(QMouseEvent* event) override;
    void mouseMoveEvent(QMouseEvent* event) override;
    void mouseReleaseEvent(QMouseEvent* event) override;
    void mouseDoubleClickEvent(QMouseEvent* event) override;
    void leaveEvent(QEvent* event) override;

private:
    enum class Drag { None, OpacityPoint, ColorStop };
    double xOf(double value) const;
    double valueOf(double x) const;
    double yOf(double opacity) const;
    double opacityOf(double y) const;
    int opacityPointAt(QPointF pos) const;
    int colorStopAt(QPointF pos) const;
    void moveOpacityPoint(int index, QPointF pos);
    void moveColorStop(int index, double x);
    void changed(bool final);
    void select(int index, bool stop);
    void erased(int index, bool stop);  // keeps the selection on its handle
    void paintAxis(QPainter& p) const;
    void paintHover(QPainter& p) const;

    std::optional<Histogram> histogram_;
    double lower_ = 0, upper_ = 1;
    transfer::PiecewiseFunction opacity_;
    transfer::ColorTransferFunction color_;
    Drag drag_ = Drag::None;
    int dragIndex_ = -1;
    bool dragMoved_ = false;
    int selected_ = -1;
    bool selectedStop_ = false;
    std::optional<QPointF> hover_;
};

}  // namespace lucent::viewer
