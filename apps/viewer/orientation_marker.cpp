#include "orientation_marker.h"

#include <algorithm>

namespace lucent::viewer {

QPointF OrientationMarker::centre(const QSize& size) {
    return {kMargin + kRadius, size.height() - kMargin - kRadius};
}

std::array<MarkerAxis, 6> OrientationMarker::axes(const render::Camera& camera, const QSize& size) {
    const Vec3d right = camera.right(), up = camera.up(), forward = camera.forward();
    const QPointF c = centre(size);
    // LPS: +x is patient left, +y posterior, +z superior.
    const struct {
        char letter;
        Vec3d dir;
        QColor color;
    } dirs[] = {
        {'L', {1, 0, 0}, QColor(255, 90, 90)},   {'R', {-1, 0, 0}, QColor(255, 90, 90)},
        {'P', {0, 1, 0}, QColor(90, 230, 90)},   {'A', {0, -1, 0}, QColor(90, 230, 90)},
        {'S', {0, 0, 1}, QColor(110, 160, 255)}, {'I', {0, 0, -1}, QColor(110, 160, 255)},
    };
    std::array<MarkerAxis, 6> out;
    for (std::size_t i = 0; i < 6; ++i) {
        const Vec3d& d = dirs[i].dir;
        out[i] = {dirs[i].letter, c + QPointF(dot(d, right), -dot(d, up)) * kRadius,
                  -dot(d, forward), dirs[i].color};
    }
    std::sort(out.begin(), out.end(),
              [](const MarkerAxis& a, const MarkerAxis& b) { return a.towards < b.towards; });
    return out;
}

void OrientationMarker::paint(QPainter& p, const render::Camera& camera, const QSize& size) {
    p.save();
    // No antialiasing: on the raster backend it made each frame's paint about 10 times
    // slower while orbiting (--bench-interact: UpdateRequest 650 ms against 35 ms in 4 s).
    p.setRenderHint(QPainter::Antialiasing, false);
    const QPointF c = centre(size);
    p.setPen(Qt::NoPen);
    p.setBrush(QColor(0, 0, 0, 110));
    p.drawEllipse(c, kRadius + 10, kRadius + 10);
    QFont f = p.font();
    f.setBold(true);
    p.setFont(f);
    for (const MarkerAxis& a : axes(camera, size)) {
        QColor color = a.color;
        if (a.towards < -0.05)
            color = color.darker(170);  // behind the centre
        p.setPen(QPen(color, 2));
        // The line stops short of the letter.
        const QPointF tip = c + (a.tip - c) * 0.62;
        p.drawLine(c, tip);
        const QRectF box(a.tip - QPointF(7, 7), QSizeF(14, 14));
        p.drawText(box, Qt::AlignCenter, QString(QChar(a.letter)));
    }
    p.restore();
}

}  // namespace lucent::viewer
