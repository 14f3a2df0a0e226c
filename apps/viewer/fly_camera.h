// FlyCamera: the viewer's fly mode (virtual endoscopy) as plain state, no Qt. An eye point in
// LPS mm and a view direction given by yaw and pitch against a reference frame fixed when the
// mode is entered (the 3D view's forward and up at that moment): yaw turns about the reference
// up, pitch tilts towards it and is clamped to +-kMaxPitchDeg so the view never flips over.
// The camera is render::cameraLookingAt's 90 degree perspective camera at the eye.
#pragma once

#include <lucent/core/math.h>
#include <lucent/core/result.h>
#include <lucent/render/camera.h>
#include <lucent/volume/volume.h>

namespace lucent::viewer {

class FlyCamera {
public:
    static constexpr double kMaxPitchDeg = 89;
    static constexpr double kViewAngleDeg = 90;

    // At `eye`, looking along `forward` with `up` as the reference up (made orthogonal to
    // forward); InvalidArgument when forward is zero or parallel to up.
    static Result<FlyCamera> start(const Vec3d& eye, const Vec3d& forward, const Vec3d& up);

    const Vec3d& eye() const { return eye_; }
    double yawDeg() const { return yawDeg_; }
    double pitchDeg() const { return pitchDeg_; }
    const Vec3d& referenceUp() const { return up0_; }

    // Unit vectors of the current view: forward, screen up (orthogonal to forward, never
    // pointing away from the reference up) and screen right (forward x up).
    Vec3d forward() const;
    Vec3d up() const;
    Vec3d right() const;

    // Moves the eye by mm along the view's forward, right and up axes.
    void move(double forwardMm, double rightMm, double upMm);
    void setEye(const Vec3d& eye) { eye_ = eye; }
    // Turns the view: positive yaw to the right, positive pitch up (clamped).
    void turn(double dYawDeg, double dPitchDeg);

    // The focal point's distance in front of the eye (100 mm unless set): only its direction
    // matters to the image, but a fly-through's frames keep their look-ahead point exactly.
    // Ignored unless positive and finite.
    void setLookAheadMm(double mm);
    double lookAheadMm() const { return lookAheadMm_; }

    // The 90 degree perspective camera at the eye (cameraLookingAt).
    render::Camera camera() const;

private:
    Vec3d eye_{0, 0, 0};
    Vec3d forward0_{0, 1, 0}, up0_{0, 0, 1}, right0_{1, 0, 0};  // the reference frame
    double yawDeg_ = 0, pitchDeg_ = 0;
    double lookAheadMm_ = 100;
};

// The step of one key press: twice the smallest voxel spacing (about one voxel diagonal in
// fine CT), so a step always changes what the slices show.
double flyStepMm(const Volume& volume);

// The point clamped into the box of the voxel centres (where every slice view has a layer), in
// index space so oblique grids clamp to their own faces.
Vec3d clampToVolume(const Volume& volume, const Vec3d& pointMm);

}  // namespace lucent::viewer
