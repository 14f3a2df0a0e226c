// The 3D view's orientation marker: the six patient directions (L/R on x, P/A on y, S/I on
// z, LPS) drawn as axes from a point in the bottom-left corner, projected with the camera of
// the frame shown (parallel projection, so the marker does not depend on the perspective), so
// they turn with every orbit. Axes pointing away from the viewer are drawn first and dimmer.
#pragma once

#include <lucent/render/camera.h>

#include <QColor>
#include <QPainter>
#include <QPointF>
#include <QRectF>
#include <array>

namespace lucent::viewer {

struct MarkerAxis {
    char letter;     // 'L', 'R', 'P', 'A', 'S', 'I'
    QPointF tip;     // where the letter is drawn (widget coordinates)
    double towards;  // > 0: the direction points towards the viewer
    QColor color;
};

class OrientationMarker {
public:
    static constexpr double kRadius = 28;  // the axes' length on screen, pixels
    static constexpr double kMargin = 14;

    // The marker's centre in a widget of this size.
    static QPointF centre(const QSize& widgetSize);
    // The six axes for a camera, in drawing order (back to front).
    static std::array<MarkerAxis, 6> axes(const render::Camera& camera, const QSize& widgetSize);
    static void paint(QPainter& p, const render::Camera& camera, const QSize& widgetSize);
};

}  // namespace lucent::viewer
