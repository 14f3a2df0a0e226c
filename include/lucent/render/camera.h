// Camera in LPS world millimetres: perspective (30 degree vertical view angle by default) or
// parallel projection, with the standard patient views and vtkCamera-like moves.
//
// Standard views show the patient upright: superior is up on screen for anterior, posterior,
// left and right; superior and inferior views put anterior up. "anterior" puts the camera in
// front of the face (at -y) looking towards +y, so the patient's left (+x) is on the image
// right, as when facing a person.
#pragma once

#include <lucent/core/math.h>
#include <lucent/core/result.h>

#include <optional>
#include <string>
#include <string_view>

namespace lucent::render {

enum class StandardView { Anterior, Posterior, Left, Right, Superior, Inferior };
// Every standard view, in the order front ends list them.
inline constexpr StandardView kStandardViews[] = {StandardView::Anterior, StandardView::Posterior,
                                                  StandardView::Left,     StandardView::Right,
                                                  StandardView::Superior, StandardView::Inferior};
const char* toString(StandardView view);  // "anterior", ..., "inferior"
std::optional<StandardView> standardViewFromString(std::string_view name);
// "anterior, posterior, left, right, superior, inferior": the names for messages.
std::string standardViewNames(std::string_view separator = ", ");

struct Ray {
    Vec3d origin;
    Vec3d direction;  // unit length, world mm
};

struct Camera {
    Vec3d position{0, -500, 0};
    Vec3d focalPoint{0, 0, 0};
    Vec3d viewUp{0, 0, 1};
    double viewAngleDeg = 30;  // vertical, perspective only
    bool parallel = false;
    double parallelScale = 100;  // half the view height in mm, parallel only

    Vec3d forward() const;  // unit, from the position towards the focal point
    Vec3d up() const;       // unit, view-up made orthogonal to forward()
    Vec3d right() const;    // unit, forward x up: screen right

    // Rotations about the focal point (degrees). azimuth turns the camera about the view-up
    // axis (positive: from anterior towards the patient's left); elevation about the screen
    // right axis (positive: the camera rises, looking down); roll about the view direction
    // (positive: the image turns counter-clockwise).
    void azimuth(double deg);
    void elevation(double deg);
    void roll(double deg);
    // zoom > 1 magnifies (narrower view angle or smaller parallel scale); dolly > 1 moves the
    // camera towards the focal point by that factor of the distance.
    void zoom(double factor);
    void dolly(double factor);

    // The ray through image position (u, v) in [-1, 1]^2 (u right, v up) for the given
    // width/height aspect ratio.
    Ray generateRay(double u, double v, double aspect) const;
};

// Camera::generateRay with the camera basis computed once (the renderer's per-pixel path):
// generate(u, v) returns exactly camera.generateRay(u, v, aspect).
class RayGenerator {
public:
    RayGenerator(const Camera& camera, double aspect);
    Ray generate(double u, double v) const {
        if (parallel_)
            return {position_ + r_ * (u * scale_ * aspect_) + w_ * (v * scale_), f_};
        return {position_, normalize(f_ + r_ * (u * scale_ * aspect_) + w_ * (v * scale_))};
    }

    // The image position (u, v) whose ray passes through world point p; false when p is not
    // in front of a perspective camera.
    bool project(const Vec3d& p, double& u, double& v) const {
        const Vec3d q = p - position_;
        double depth = 1;
        if (!parallel_) {
            depth = dot(q, f_);
            if (!(depth > 0))
                return false;
        }
        u = dot(q, r_) / (depth * scale_ * aspect_);
        v = dot(q, w_) / (depth * scale_);
        return true;
    }

private:
    Vec3d position_, f_, r_, w_;
    double scale_ = 1, aspect_ = 1;  // parallelScale, or tan(half view angle)
    bool parallel_ = false;
};

// How to place the camera relative to a volume: the inputs of makeCamera.
struct CameraSpec {
    StandardView view = StandardView::Anterior;
    double azimuthDeg = 0;
    double elevationDeg = 0;
    double rollDeg = 0;
    double zoom = 1;
    double dolly = 1;
    bool parallel = false;
    double viewAngleDeg = 30;
    // Fit the box for every azimuth of a turntable (constant framing across frames) instead
    // of only the requested view.
    bool fitForTurntable = false;
};

// A camera aimed at the centre of the box from the spec's direction, at the distance (or
// parallel scale) where the whole box just fits the view with a small margin, then zoomed
// and dollied.
Camera makeCamera(const Box3& worldBounds, const CameraSpec& spec, double aspect);

// A perspective camera at `eye` looking at `lookAt`, as virtual endoscopy and fly-throughs
// place it (the eye may be inside the volume: rays start at the eye). Without `up`, superior
// (+z) is up, or anterior (-y) when the view is within 10 degrees of vertical.
// InvalidArgument when eye and lookAt coincide, `up` is parallel to the view, or the view
// angle is outside (0, 170] degrees.
Result<Camera> cameraLookingAt(const Vec3d& eye,
                               const Vec3d& lookAt,
                               const std::optional<Vec3d>& up = std::nullopt,
                               double viewAngleDeg = 90);

}  // namespace lucent::render
