#include "endoscopy_cli.h"

#include <lucent/endoscopy/fly_through.h>
#include <lucent/volume/sampling.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>

#include "cli_common.h"
#include "curve_file.h"

namespace lucent::cli {

namespace {

// Whether the flag was given; false for a flag the command does not have (bench render has
// no --turntable).
bool given(const CLI::App* cmd, const char* name) {
    const CLI::Option* option = cmd->get_option_no_throw(name);
    return option && option->count() > 0;
}

Error usage(std::string message) {
    return makeError(ErrorCode::InvalidArgument, std::move(message));
}

void printWarning(const std::string& message) {
    ::dprintf(diagnosticFd(), "lucent: warning: %s\n", message.c_str());
}

// The flags that only mean something with --endoscopy, and which exclude each other.
Result<void> checkCombination(const CLI::App* cmd, const EndoscopyCli& e, bool fly, int frames) {
    const bool eyeFlags = given(cmd, "--eye") || given(cmd, "--look-at");
    const bool flyFlags = given(cmd, "--fly") || given(cmd, "--look-ahead");
    if (!e.enabled) {
        if (eyeFlags || flyFlags || given(cmd, "--up"))
            return usage("--eye, --look-at, --up, --fly and --look-ahead need --endoscopy");
        if (e.ownFrames && given(cmd, "--frames"))
            return usage("--frames needs --endoscopy --fly PATH.json");
        return {};
    }
    if (given(cmd, "--turntable"))
        return usage("--endoscopy does not combine with --turntable (use --fly for frames)");
    if (given(cmd, "--parallel"))
        return usage("--endoscopy is a perspective view: --parallel does not apply");
    for (const char* flag : {"--view", "--azimuth", "--elevation", "--roll", "--zoom", "--dolly"}) {
        if (given(cmd, flag)) {
            return usage(std::string("--endoscopy places the camera at --eye (or along --fly): ") +
                         flag + " does not apply");
        }
    }
    if (fly) {
        if (eyeFlags)
            return usage("--fly places the eye along the path: drop --eye and --look-at");
        if (frames < 1 || frames > endoscopy::kMaxFlyFrames)
            return usage("--fly needs --frames N with N in 1..3600");
        if (!(e.lookAheadMm > 0) || !std::isfinite(e.lookAheadMm) || e.lookAheadMm > 1e6)
            return usage("--look-ahead must be a positive number of mm (at most 1e6)");
        return {};
    }
    if (given(cmd, "--look-ahead"))
        return usage("--look-ahead needs --fly PATH.json");
    if (e.eye.empty() || e.lookAt.empty())
        return usage("--endoscopy needs --eye X,Y,Z and --look-at X,Y,Z (or --fly PATH.json)");
    if (e.ownFrames && given(cmd, "--frames"))
        return usage("--frames needs --fly PATH.json");
    return {};
}

Result<std::optional<Vec3d>> parseUp(const EndoscopyCli& e) {
    if (e.up.empty())
        return std::optional<Vec3d>{};
    LUCENT_ASSIGN_OR_RETURN(const Vec3d up, parseTriple(e.up, "--up"));
    if (!(length(up) > 0))
        return usage("--up must not be zero");
    return std::optional<Vec3d>{up};
}

// The cameras of the fly-through along `fly.points` (read from `source`, which errors name).
Result<std::vector<render::Camera>> flyCameras(const scene::EndoscopyFly& fly,
                                               const std::string& source,
                                               double viewAngleDeg) {
    const auto& points = fly.points;
    const std::optional<Vec3d>& up = fly.up;
    endoscopy::FlyOptions options;
    options.frames = fly.frames;
    options.lookAheadMm = fly.lookAheadMm;
    // The frame count and look-ahead are checked: without --up only the path can be wrong
    // (invalid input, naming the file), then only --up (a usage error).
    auto placed = endoscopy::flyThrough(points, options);
    if (!placed) {
        Error error = std::move(placed).error();
        return makeError(ErrorCode::InvalidFormat, error.message, source);
    }
    if (up) {
        options.up = up;
        placed = endoscopy::flyThrough(points, options);
        if (!placed)
            return usage("--up must not be parallel to the path's start");
    }
    std::vector<render::Camera> cameras;
    cameras.reserve(placed->size());
    for (const auto& f : *placed) {
        LUCENT_ASSIGN_OR_RETURN(auto camera,
                                render::cameraLookingAt(f.eye, f.lookAt, f.up, viewAngleDeg));
        cameras.push_back(camera);
    }
    return cameras;
}

// The --scene file's fly-through, unless the command line asks for another camera (then it is
// dropped, as a saved camera is). Keeping it turns --endoscopy on.
void takeSceneFly(const CLI::App* cmd, EndoscopyCli& e, scene::SceneFile& file) {
    if (!file.endoscopyFly)
        return;
    for (const char* flag : {"--eye", "--look-at", "--turntable", "--view", "--azimuth",
                             "--elevation", "--roll", "--zoom", "--dolly", "--parallel"}) {
        if (given(cmd, flag)) {
            file.endoscopyFly.reset();
            return;
        }
    }
    e.enabled = true;
}

// The fly-through to fly: the --fly path or the scene's, the flags given over the scene's values.
Result<scene::EndoscopyFly> flyToFly(const CLI::App* cmd,
                                     const EndoscopyCli& e,
                                     int frames,
                                     const std::optional<scene::EndoscopyFly>& saved,
                                     const std::optional<Vec3d>& up) {
    scene::EndoscopyFly fly;
    if (!e.fly.empty()) {
        LUCENT_ASSIGN_OR_RETURN(fly.points, readCurve(e.fly, "fly-through path"));
    } else {
        fly.points = saved->points;
    }
    fly.frames = frames;
    fly.lookAheadMm = saved && !given(cmd, "--look-ahead") ? saved->lookAheadMm : e.lookAheadMm;
    fly.up = saved && !given(cmd, "--up") ? saved->up : up;
    return fly;
}

}  // namespace

void addEndoscopyFlags(CLI::App& cmd, EndoscopyCli& e, bool withFrames) {
    cmd.add_flag("--endoscopy", e.enabled,
                 "Virtual endoscopy: a perspective camera at --eye looking at --look-at (or "
                 "flying along --fly), 90 degree view angle, preset ct-endoscopy (the wall of an "
                 "air-filled lumen, lit from the eye, darker with distance)");
    cmd.add_option("--eye", e.eye,
                   "Endoscopy: the eye X,Y,Z in LPS mm (inside a lumen; outside the volume it is "
                   "an ordinary perspective view)");
    cmd.add_option("--look-at", e.lookAt, "Endoscopy: the point looked at, X,Y,Z in LPS mm");
    cmd.add_option("--up", e.up,
                   "Endoscopy: the screen's up direction X,Y,Z (default: superior, or anterior "
                   "when looking up or down; with --fly the first frame's)");
    cmd.add_option("--fly", e.fly,
                   "Endoscopy fly-through along this path ({\"points\": [[x,y,z], ...]} in LPS "
                   "mm, as `lucent centerline` writes): smoothed, --frames N eyes at even arc "
                   "length, each looking --look-ahead mm ahead, the up vector carried along "
                   "without flips; the frames go into the folder -o");
    cmd.add_option("--look-ahead", e.lookAheadMm,
                   "Fly-through: the point looked at, this many mm ahead along the path")
        ->default_val(10);
    e.ownFrames = withFrames;
    if (withFrames) {
        cmd.add_option("--frames", e.frames, "Fly-through: the number of frames, 1..3600");
    }
}

Result<void> applyEndoscopyFlags(const CLI::App* cmd,
                                 EndoscopyCli& e,
                                 int frames,
                                 scene::SceneFile& file) {
    render::RenderOptions& o = file.render;
    takeSceneFly(cmd, e, file);
    const std::optional<scene::EndoscopyFly> saved = std::move(file.endoscopyFly);
    file.endoscopyFly.reset();
    if (saved && e.ownFrames && !given(cmd, "--frames"))
        frames = saved->frames;  // bench render's --frames is its own and stays
    e.flying = !e.fly.empty() || saved;
    LUCENT_TRY(checkCombination(cmd, e, e.flying, frames));
    if (!e.enabled)
        return {};
    if (!given(cmd, "--preset") && !given(cmd, "--tf") && !o.appearance)
        o.preset = kEndoscopyPreset;
    if (!given(cmd, "--view-angle"))
        o.viewAngleDeg = saved && o.camera ? o.camera->viewAngleDeg : 90;
    if (!(o.viewAngleDeg > 0 && o.viewAngleDeg <= 170))
        return usage("--view-angle must be in (0, 170] degrees with --endoscopy");
    o.parallel = false;
    LUCENT_ASSIGN_OR_RETURN(const auto up, parseUp(e));
    if (e.flying) {
        LUCENT_ASSIGN_OR_RETURN(auto fly, flyToFly(cmd, e, frames, saved, up));
        const std::string source = e.fly.empty() ? std::string("the scene's fly-through") : e.fly;
        LUCENT_ASSIGN_OR_RETURN(e.cameras, flyCameras(fly, source, o.viewAngleDeg));
        file.endoscopyFly = std::move(fly);
    } else {
        LUCENT_ASSIGN_OR_RETURN(const Vec3d eye, parseTriple(e.eye, "--eye"));
        LUCENT_ASSIGN_OR_RETURN(const Vec3d lookAt, parseTriple(e.lookAt, "--look-at"));
        const double distanceMm = length(lookAt - eye);
        if (!(distanceMm > 1e-9) || !std::isfinite(distanceMm))
            return usage("--eye and --look-at must be different points a finite distance apart");
        auto camera = render::cameraLookingAt(eye, lookAt, up, o.viewAngleDeg);
        if (!camera)
            return usage("--up must not be parallel to the view from --eye to --look-at");
        e.cameras = {*camera};
    }
    o.camera = e.cameras.front();
    return {};
}

void warnAboutEyes(const EndoscopyCli& e,
                   const Volume& volume,
                   const transfer::Appearance& appearance) {
    if (!e.enabled)
        return;
    const Vec3i dims = volume.dims();
    const Affine3 indexFromWorld = volume.indexFromWorld();
    const bool fly = e.flying;
    bool warnedOutside = false, warnedTissue = false;
    for (std::size_t f = 0; f < e.cameras.size(); ++f) {
        const Vec3d eye = e.cameras[f].position;
        const Vec3d pI = indexFromWorld.apply(eye);
        bool inside = true;
        for (int a = 0; a < 3; ++a)
            inside = inside && pI[a] >= -0.5 && pI[a] <= double(dims[a]) - 0.5;
        char where[160];
        if (fly) {
            std::snprintf(
                where, sizeof where,
                "the fly-through eye of frame %zu of %zu (frame_%03zu.png, at %.1f, %.1f, "
                "%.1f)",
                f, e.cameras.size(), f, eye.x, eye.y, eye.z);
        } else {
            std::snprintf(where, sizeof where, "--eye %.1f,%.1f,%.1f", eye.x, eye.y, eye.z);
        }
        if (!inside) {
            if (!warnedOutside) {
                printWarning(std::string(where) +
                             (fly ? " is outside the volume (the path leaves it)"
                                  : " is outside the volume: an ordinary perspective view"));
            }
            warnedOutside = true;
            continue;
        }
        Vec3d clamped;
        for (int a = 0; a < 3; ++a) clamped[a] = std::clamp(pI[a], 0.0, double(dims[a] - 1));
        const double value = sampleVolume(volume, clamped, Interpolation::Trilinear);
        // Opaque at the eye: every ray starts in the wall and the image shows nothing else.
        if (!warnedTissue && appearance.scalarOpacity.evaluate(value) >= 0.5) {
            char msg[120];
            std::snprintf(msg, sizeof msg, " is inside tissue (value %.0f, drawn opaque)%s", value,
                          fly ? ": the path leaves the lumen" : ": move it into the lumen");
            printWarning(std::string(where) + msg);
            warnedTissue = true;
        }
    }
}

}  // namespace lucent::cli
