// The shared rotation of the slice views, and ViewerWindow's part: the views' Ctrl+drag turns
// all three, the reset action.
#include "oblique_mpr.h"

#include <QMenu>
#include <QStatusBar>
#include <cmath>
#include <numbers>

#include "viewer_window.h"

namespace lucent::viewer {

namespace {

double snap(double x) {
    for (const double target : {-1.0, 0.0, 1.0}) {
        if (std::abs(x - target) < 1e-12)
            return target;
    }
    return x;
}

}  // namespace

Mat3 rotationAbout(const Vec3d& axis, double angleRad) {
    // Rodrigues: R = cos I + sin [a]x + (1 - cos) a a^T.
    const Vec3d a = normalize(axis);
    const double c = std::cos(angleRad);
    const double s = std::sin(angleRad);
    const double t = 1 - c;
    Mat3 r;
    r.m = {{{c + t * a.x * a.x, t * a.x * a.y - s * a.z, t * a.x * a.z + s * a.y},
            {t * a.y * a.x + s * a.z, c + t * a.y * a.y, t * a.y * a.z - s * a.x},
            {t * a.z * a.x - s * a.y, t * a.z * a.y + s * a.x, c + t * a.z * a.z}}};
    for (auto& row : r.m) {
        for (double& x : row) x = snap(x);
    }
    return r;
}

mpr::Plane rotatedPlane(mpr::Orientation orientation, const Vec3d& pointMm, const Mat3& rotation) {
    mpr::Plane p = mpr::Plane::standard(orientation, pointMm);
    p.u = rotation * p.u;
    p.v = rotation * p.v;
    p.normal = rotation * p.normal;
    return p;
}

double sweptAngle(const QPointF& centre, const QPointF& from, const QPointF& to) {
    const QPointF a = from - centre;
    const QPointF b = to - centre;
    constexpr double kMinRadius = 3;  // pixels: nearer the centre the direction is noise
    if (std::hypot(a.x(), a.y()) < kMinRadius || std::hypot(b.x(), b.y()) < kMinRadius)
        return 0;
    double d = std::atan2(b.y(), b.x()) - std::atan2(a.y(), a.x());
    if (d > std::numbers::pi)
        d -= 2 * std::numbers::pi;
    if (d < -std::numbers::pi)
        d += 2 * std::numbers::pi;
    return d;
}

bool isIdentity(const Mat3& rotation) {
    for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) {
            if (std::abs(rotation.m[r][c] - (r == c ? 1.0 : 0.0)) > 1e-12)
                return false;
        }
    }
    return true;
}

void ViewerWindow::rotateSlices(SliceView* view, double angleRad) {
    if (!volume_ || !view || angleRad == 0)
        return;
    // About the dragged view's normal through the crosshair: that plane stays, the other two
    // turn about their intersection line with it.
    const Mat3 turn = rotationAbout(view->plane().normal, angleRad);
    const Mat3 rotation = turn * view->rotation();
    const bool wasTilted = CropOverlay::tilted(axial_) || CropOverlay::tilted(coronal_) ||
                           CropOverlay::tilted(sagittal_);
    for (auto* v : {axial_, coronal_, sagittal_}) v->setRotation(rotation);
    if (!wasTilted)  // once per tilt, not at every move of the drag
        noteCropOnTiltedSlices();
}

void ViewerWindow::resetSliceRotation() {
    for (auto* v : {axial_, coronal_, sagittal_}) v->setRotation(Mat3::identity());
}

void ViewerWindow::buildObliqueMpr(QMenu* view) {
    for (auto* v : {axial_, coronal_, sagittal_}) {
        // The content follows the pointer: a clockwise drag turns the image clockwise, which
        // is the frame turned the other way.
        v->onRotate = [this, v](double screenAngleRad) { rotateSlices(v, -screenAngleRad); };
    }
    resetRotationAction_ = view->addAction("Reset slice &rotation (oblique MPR)", this,
                                           [this] { resetSliceRotation(); });
    resetRotationAction_->setToolTip(
        "Ctrl+drag in a slice view turns the three planes about the crosshair; this brings "
        "back axial, coronal and sagittal");
}

}  // namespace lucent::viewer
