#include <lucent/render/camera.h>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace lucent::render {

namespace {
constexpr double kDegToRad = std::numbers::pi / 180.0;

// Rotates v about the unit axis by deg (right-handed, Rodrigues).
Vec3d rotate(const Vec3d& v, const Vec3d& axis, double deg) {
    const double a = deg * kDegToRad;
    const double c = std::cos(a), s = std::sin(a);
    return v * c + cross(axis, v) * s + axis * (dot(axis, v) * (1 - c));
}
}  // namespace

const char* toString(StandardView view) {
    switch (view) {
        case StandardView::Anterior:
            return "anterior";
        case StandardView::Posterior:
            return "posterior";
        case StandardView::Left:
            return "left";
        case StandardView::Right:
            return "right";
        case StandardView::Superior:
            return "superior";
        case StandardView::Inferior:
            return "inferior";
    }
    return "anterior";
}

std::optional<StandardView> standardViewFromString(std::string_view name) {
    for (auto v : kStandardViews) {
        if (name == toString(v))
            return v;
    }
    return std::nullopt;
}

std::string standardViewNames(std::string_view separator) {
    std::string names;
    for (auto v : kStandardViews) {
        if (!names.empty())
            names += separator;
        names += toString(v);
    }
    return names;
}

Vec3d Camera::forward() const {
    return normalize(focalPoint - position);
}
Vec3d Camera::up() const {
    const Vec3d f = forward();
    return normalize(viewUp - f * dot(viewUp, f));
}
Vec3d Camera::right() const {
    return normalize(cross(forward(), up()));
}

void Camera::azimuth(double deg) {
    const Vec3d axis = up();
    position = focalPoint + rotate(position - focalPoint, axis, deg);
}

void Camera::elevation(double deg) {
    // Rotating about -right moves the camera towards view-up; view-up turns with it. Both come
    // from the camera before it moves: at 90 degrees the old view-up is parallel to the new
    // direction of view, so re-orthogonalising it afterwards would leave nothing (a blank image
    // and a scene with view-up [0, 0, 0]). Turned with the camera it stays perpendicular, as
    // VTK's Elevation followed by OrthogonalizeViewUp keeps it.
    const Vec3d axis = -right();
    const Vec3d upBefore = up();
    position = focalPoint + rotate(position - focalPoint, axis, deg);
    viewUp = rotate(upBefore, axis, deg);
}

void Camera::roll(double deg) {
    // Turning view-up towards screen right rotates the picture counter-clockwise.
    viewUp = rotate(up(), forward(), deg);
}

void Camera::zoom(double factor) {
    if (!(factor > 0))
        return;
    if (parallel) {
        parallelScale /= factor;
    } else {
        const double half = std::atan(std::tan(0.5 * viewAngleDeg * kDegToRad) / factor);
        viewAngleDeg = 2 * half / kDegToRad;
    }
}

void Camera::dolly(double factor) {
    if (!(factor > 0))
        return;
    position = focalPoint + (position - focalPoint) / factor;
}

Ray Camera::generateRay(double u, double v, double aspect) const {
    const Vec3d f = forward(), r = right(), w = up();
    if (parallel) {
        return {position + r * (u * parallelScale * aspect) + w * (v * parallelScale), f};
    }
    const double t = std::tan(0.5 * viewAngleDeg * kDegToRad);
    return {position, normalize(f + r * (u * t * aspect) + w * (v * t))};
}

RayGenerator::RayGenerator(const Camera& camera, double aspect)
    : position_(camera.position),
      f_(camera.forward()),
      r_(camera.right()),
      w_(camera.up()),
      scale_(camera.parallel ? camera.parallelScale
                             : std::tan(0.5 * camera.viewAngleDeg * kDegToRad)),
      aspect_(aspect),
      parallel_(camera.parallel) {}

namespace {

// Direction of view (camera -> focal point) and view-up of each standard view, in LPS.
void standardAxes(StandardView view, Vec3d& forward, Vec3d& up) {
    up = {0, 0, 1};
    switch (view) {
        case StandardView::Anterior:
            forward = {0, 1, 0};
            break;  // camera at -y (anterior)
        case StandardView::Posterior:
            forward = {0, -1, 0};
            break;  // camera at +y
        case StandardView::Left:
            forward = {-1, 0, 0};
            break;  // camera at +x (patient left)
        case StandardView::Right:
            forward = {1, 0, 0};
            break;  // camera at -x
        case StandardView::Superior:
            forward = {0, 0, -1};
            up = {0, -1, 0};  // anterior up
            break;
        case StandardView::Inferior:
            forward = {0, 0, 1};
            up = {0, -1, 0};
            break;
    }
}

// Distance (perspective) or parallel scale at which all eight corners fit.
double fitExtent(const Box3& box, const Camera& cam, double aspect) {
    const Vec3d c = box.center();
    const Vec3d f = cam.forward(), r = cam.right(), w = cam.up();
    const double t = std::tan(0.5 * cam.viewAngleDeg * kDegToRad);
    constexpr double kMargin = 1.04;
    double need = 0;
    for (int i = 0; i < 8; ++i) {
        const Vec3d p{(i & 1) ? box.upper.x : box.lower.x, (i & 2) ? box.upper.y : box.lower.y,
                      (i & 4) ? box.upper.z : box.lower.z};
        const Vec3d d = p - c;
        const double x = std::abs(dot(d, r)) * kMargin, y = std::abs(dot(d, w)) * kMargin,
                     z = dot(d, f);
        if (cam.parallel) {
            need = std::max({need, y, x / aspect});
        } else {
            // The corner at depth (distance + z) must project inside the frustum.
            need = std::max({need, y / t - z, x / (t * aspect) - z});
        }
    }
    return need;
}

Camera orient(const Box3& box, const CameraSpec& spec, double azimuthDeg) {
    Camera cam;
    cam.parallel = spec.parallel;
    cam.viewAngleDeg = spec.viewAngleDeg;
    Vec3d f, up;
    standardAxes(spec.view, f, up);
    cam.focalPoint = box.center();
    cam.position = cam.focalPoint - f * 1000.0;
    cam.viewUp = up;
    cam.azimuth(azimuthDeg);
    cam.elevation(spec.elevationDeg);
    cam.roll(spec.rollDeg);
    return cam;
}

}  // namespace

Camera makeCamera(const Box3& box, const CameraSpec& spec, double aspect) {
    if (!(aspect > 0))
        aspect = 1;
    Camera cam = orient(box, spec, spec.azimuthDeg);
    double need = fitExtent(box, cam, aspect);
    if (spec.fitForTurntable) {
        for (int i = 0; i < 36; ++i) {
            need = std::max(need,
                            fitExtent(box, orient(box, spec, spec.azimuthDeg + 10.0 * i), aspect));
        }
    }
    const double radius = 0.5 * length(box.extent());
    if (cam.parallel) {
        cam.parallelScale = std::max(need, 1e-6);
        // Parallel rays start outside the box: put the camera beyond the bounding sphere.
        cam.position = cam.focalPoint - cam.forward() * (radius * 2 + 1);
    } else {
        // Never inside the box: at least the bounding-sphere radius away.
        const double dist = std::max(need, radius * 1.01 + 1e-6);
        cam.position = cam.focalPoint - cam.forward() * dist;
    }
    cam.zoom(spec.zoom);
    cam.dolly(spec.dolly);
    return cam;
}

Result<Camera> cameraLookingAt(const Vec3d& eye,
                               const Vec3d& lookAt,
                               const std::optional<Vec3d>& up,
                               double viewAngleDeg) {
    const Vec3d view = lookAt - eye;
    const double distance = length(view);
    if (!(distance > 1e-9) || !std::isfinite(distance))
        return makeError(ErrorCode::InvalidArgument,
                         "the eye and the look-at point must be distinct finite points");
    if (!(viewAngleDeg > 0 && viewAngleDeg <= 170))
        return makeError(ErrorCode::InvalidArgument, "the view angle must be in (0, 170] degrees");
    const Vec3d f = view / distance;
    Vec3d chosenUp = up.value_or(Vec3d{0, 0, 1});
    if (!up && std::abs(f.z) > std::cos(10 * kDegToRad))
        chosenUp = Vec3d{0, -1, 0};
    const double upLength = length(chosenUp);
    if (!(upLength > 0) || !std::isfinite(upLength) || length(cross(f, chosenUp / upLength)) < 1e-6)
        return makeError(ErrorCode::InvalidArgument,
                         "the up direction must not be parallel to the view");
    Camera camera;
    camera.position = eye;
    camera.focalPoint = lookAt;
    camera.viewUp = chosenUp / upLength;
    camera.viewAngleDeg = viewAngleDeg;
    camera.parallel = false;
    return camera;
}

}  // namespace lucent::render
