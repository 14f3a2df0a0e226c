#include "render_cli.h"

#include <lucent/volume/denoise.h>

#include "render_flags.h"

namespace lucent::cli {

namespace {

bool given(const CLI::App* cmd, const char* name) {
    return cmd->count(name) > 0;
}

// Flags apply over the base: without a scene every flag (defaults included), with one only
// those given.
struct FlagUse {
    const CLI::App* cmd;
    bool base;
    bool operator()(const char* name) const { return base || given(cmd, name); }
};

// The --scene file, with what the command line replaces dropped: a different appearance or
// camera asked for on the command line replaces the saved one.
Result<scene::SceneFile> loadBaseScene(const CLI::App* cmd, RenderCli& c) {
    if (c.scene.empty())
        return scene::SceneFile{};
    LUCENT_ASSIGN_OR_RETURN(scene::SceneFile file, scene::loadSceneFile(c.scene));
    if (c.input.input.empty()) {
        c.input.input = file.inputPath;
        c.inputFromScene = true;
    }
    render::RenderOptions& o = file.render;
    if (given(cmd, "--preset") || given(cmd, "--tf"))
        o.appearance.reset();
    if (given(cmd, "--view") || given(cmd, "--azimuth") || given(cmd, "--elevation") ||
        given(cmd, "--roll") || given(cmd, "--zoom") || given(cmd, "--dolly") ||
        given(cmd, "--parallel")) {
        o.camera.reset();
    }
    return file;
}

Result<void> applyAppearanceFlags(const CLI::App* cmd,
                                  const RenderCli& c,
                                  FlagUse use,
                                  render::RenderOptions& o) {
    if (use("--preset"))
        o.preset = c.preset;
    if (use("--tf"))
        o.tfPath = c.tf;
    if (use("--mode")) {
        o.mode.reset();
        // The path tracer classifies as composite does (cinematic_cli.h renders it).
        if (c.isCinematic()) {
            o.mode = render::RenderMode::Composite;
        } else if (!c.mode.empty()) {
            LUCENT_ASSIGN_OR_RETURN(o.mode, parseMode(c.mode));
        }
    }
    if (given(cmd, "--iso")) {
        LUCENT_ASSIGN_OR_RETURN(o.isoValues, parseNumberList(c.iso, "--iso"));
    }
    if (use("--no-shade"))
        o.noShade = c.noShade;
    if (given(cmd, "--ambient"))
        o.ambient = c.ambient;
    if (given(cmd, "--diffuse"))
        o.diffuse = c.diffuse;
    if (given(cmd, "--specular"))
        o.specular = c.specular;
    if (given(cmd, "--specular-power"))
        o.specularPower = c.specularPower;
    if (given(cmd, "--gradient-smoothing"))
        o.gradientSmoothingMm = c.gradientSmoothing;
    if (use("--shift"))
        o.shiftHu = c.shift;
    return {};
}

Result<void> applyCameraFlags(const RenderCli& c, FlagUse use, render::RenderOptions& o) {
    if (use("--size")) {
        LUCENT_ASSIGN_OR_RETURN(const auto size, parseSize(c.size));
        o.width = size.first;
        o.height = size.second;
    }
    if (use("--view")) {
        LUCENT_ASSIGN_OR_RETURN(o.view, parseView(c.view));
    }
    if (use("--azimuth"))
        o.azimuthDeg = c.azimuth;
    if (use("--elevation"))
        o.elevationDeg = c.elevation;
    if (use("--roll"))
        o.rollDeg = c.roll;
    if (use("--zoom"))
        o.zoom = c.zoom;
    if (use("--dolly"))
        o.dolly = c.dolly;
    if (use("--view-angle"))
        o.viewAngleDeg = c.viewAngle;
    if (use("--parallel"))
        o.parallel = c.parallel;
    return {};
}

Result<void> applyQualityFlags(const CLI::App* cmd,
                               const RenderCli& c,
                               FlagUse use,
                               render::RenderOptions& o) {
    if (use("--sample-distance")) {
        if (given(cmd, "--sample-distance") && !(c.sampleDistance > 0)) {
            return makeError(ErrorCode::InvalidArgument,
                             "--sample-distance must be a positive number of mm");
        }
        o.sampleDistanceMm = c.sampleDistance;
    }
    if (use("--interpolation")) {
        if (c.interpolation != "trilinear" && c.interpolation != "nearest") {
            return makeError(ErrorCode::InvalidArgument,
                             "--interpolation must be trilinear or nearest");
        }
        o.interpolation =
            c.interpolation == "nearest" ? Interpolation::Nearest : Interpolation::Trilinear;
    }
    if (use("--no-jitter"))
        o.jitter = !c.noJitter;
    if (use("--early-termination")) {
        if (!(c.earlyTermination > 0 && c.earlyTermination <= 1)) {
            return makeError(ErrorCode::InvalidArgument, "--early-termination must be in (0, 1]");
        }
        o.earlyTerminationOpacity = c.earlyTermination;
    }
    if (use("--reference"))
        o.reference = c.reference;
    return {};
}

// --planes, --planes-only, --planes-point, --planes-window: any of them shows the planes.
Result<void> applyPlanesFlags(const CLI::App* cmd, const RenderCli& c, render::RenderOptions& o) {
    if (!given(cmd, "--planes") && !given(cmd, "--planes-only") && !given(cmd, "--planes-point") &&
        !given(cmd, "--planes-window")) {
        return {};
    }
    o.planes = true;
    o.planesOnly = c.planesOnly;
    if (!c.planesPoint.empty()) {
        LUCENT_ASSIGN_OR_RETURN(o.planesPointMm, parseTriple(c.planesPoint, "--planes-point"));
    }
    if (!c.planesWindow.empty()) {
        LUCENT_ASSIGN_OR_RETURN(const auto wl, parseNumberList(c.planesWindow, "--planes-window"));
        if (wl.size() != 2 || !(wl[0] > 0)) {
            return makeError(ErrorCode::InvalidArgument,
                             "--planes-window expects WIDTH,LEVEL with WIDTH > 0");
        }
        o.planesWindow = transfer::ValueInterval{wl[1] - wl[0] / 2, wl[1] + wl[0] / 2};
    }
    return {};
}

// Crop, clipping planes, background and the planes in 3D.
Result<void> applyGeometryFlags(const CLI::App* cmd,
                                const RenderCli& c,
                                FlagUse use,
                                render::RenderOptions& o) {
    if (given(cmd, "--crop")) {
        LUCENT_ASSIGN_OR_RETURN(o.crop, parseCrop(c.crop));
    }
    if (given(cmd, "--clip")) {
        o.clipPlanes.clear();
        for (const auto& text : c.clip) {
            LUCENT_ASSIGN_OR_RETURN(const auto plane, parseClipPlane(text));
            o.clipPlanes.push_back(plane);
        }
    }
    if (given(cmd, "--background")) {
        LUCENT_ASSIGN_OR_RETURN(o.background, parseBackground(c.background));
    }
    if (use("--transparent"))
        o.transparent = c.transparent;
    return applyPlanesFlags(cmd, c, o);
}

// --overlay FILE and its style flags; without --overlay, the style flags restyle the --scene
// file's overlay.
Result<void> applyOverlayFlags(const CLI::App* cmd, const RenderCli& c, scene::SceneFile& file) {
    const bool styled = given(cmd, "--overlay-range") || given(cmd, "--overlay-window") ||
                        given(cmd, "--overlay-colormap") || given(cmd, "--overlay-opacity");
    if (c.overlay.given()) {
        LUCENT_ASSIGN_OR_RETURN(file.overlay, toOverlayLayer(c.overlay));
        return {};
    }
    if (!styled)
        return {};
    if (!file.overlay) {
        return makeError(ErrorCode::InvalidArgument,
                         "--overlay-range, --overlay-window, --overlay-colormap and "
                         "--overlay-opacity need --overlay FILE");
    }
    OverlayOptions o = c.overlay;
    o.file = file.overlay->path;
    if (!given(cmd, "--overlay-colormap"))
        o.colormap = file.overlay->colormap;
    if (!given(cmd, "--overlay-opacity"))
        o.opacity = file.overlay->opacity;
    const bool newRange = given(cmd, "--overlay-range") || given(cmd, "--overlay-window");
    const auto savedRange = file.overlay->range;
    LUCENT_ASSIGN_OR_RETURN(file.overlay, toOverlayLayer(o));
    if (!newRange)
        file.overlay->range = savedRange;
    return {};
}

}  // namespace

Result<void> attachOverlay(const RenderCli& c,
                           const scene::SceneFile& file,
                           const Volume& anatomy,
                           render::SceneSetup& setup) {
    if (!file.overlay)
        return {};
    if (setup.scene.mode != render::RenderMode::Composite) {
        return makeError(ErrorCode::InvalidArgument,
                         std::string("--overlay is fused in composite mode only, not --mode ") +
                             render::toString(setup.scene.mode));
    }
    LUCENT_ASSIGN_OR_RETURN(Overlay o, loadOverlayLayer(*file.overlay, c.input, anatomy));
    if (o.overlaps) {
        setup.scene.overlay =
            render::OverlayVolume{std::make_shared<const Volume>(std::move(o.volume)), o.style};
    }
    return {};
}

Result<scene::SceneFile> toSceneFile(const CLI::App* cmd, RenderCli& c) {
    LUCENT_ASSIGN_OR_RETURN(scene::SceneFile file, loadBaseScene(cmd, c));
    if (c.input.input.empty())
        return makeError(ErrorCode::InvalidArgument, "INPUT is required (or --scene FILE)");
    file.inputPath = c.input.input;
    render::RenderOptions& o = file.render;
    const FlagUse use{cmd, c.scene.empty()};
    LUCENT_TRY(applyAppearanceFlags(cmd, c, use, o));
    LUCENT_TRY(applyCameraFlags(c, use, o));
    LUCENT_TRY(applyQualityFlags(cmd, c, use, o));
    LUCENT_TRY(applyGeometryFlags(cmd, c, use, o));
    LUCENT_TRY(applyEndoscopyFlags(cmd, c.endoscopy, c.endoscopy.frames, file));
    LUCENT_TRY(applyOverlayFlags(cmd, c, file));
    LUCENT_TRY(checkRenderFlags(o));
    LUCENT_TRY(applyRenderSegmentFlags(cmd, c.segments, file));
    if (!c.denoise.empty()) {
        file.denoise = scene::Denoising{c.denoise, c.denoiseStrength};
    } else if (given(cmd, "--strength") && file.denoise) {
        file.denoise->strength = c.denoiseStrength;
    }
    // --mode cinematic, or a path-traced scene rendered again unless --mode says otherwise.
    if (given(cmd, "--mode") && !c.isCinematic())
        file.cinematic.reset();
    if (const char* flag = givenCinematicFlag(cmd); flag && !c.isCinematic() && !file.cinematic) {
        return makeError(ErrorCode::InvalidArgument,
                         std::string(flag) + " needs --mode cinematic (the path tracer)");
    }
    if (c.isCinematic() || file.cinematic) {
        const bool fromScene = file.cinematic.has_value();
        scene::CinematicLayer layer = file.cinematic.value_or(scene::CinematicLayer{});
        LUCENT_TRY(applyCinematicFlags(cmd, c.cinematic, fromScene, layer));
        file.cinematic = std::move(layer);
    }
    o.threads = c.input.threads;
    o.fitForTurntable = c.turntable > 0;
    return file;
}

Result<std::shared_ptr<const Volume>> loadSceneInput(RenderCli& c, scene::SceneFile& file) {
    LUCENT_ASSIGN_OR_RETURN(io::ReadOptions options, toReadOptions(c.input));
    if (c.inputFromScene)
        scene::applyRecordedReadOptions(file.readOptions, options);
    options.omeZarrLevel = c.omeZarrLevel;
    file.readOptions = options;
    LUCENT_ASSIGN_OR_RETURN(Volume volume, loadInput(c.input.input, options));
    if (file.denoise) {  // --denoise, or the scene's
        DenoiseOptions denoising{*denoiseMethodFromString(file.denoise->method),
                                 file.denoise->strength,
                                 options.maxBytes,
                                 c.input.threads,
                                 {}};
        ProgressBar bar("denoising");
        denoising.progress = bar.callback();
        LUCENT_ASSIGN_OR_RETURN(volume, denoise(volume, denoising));
    }
    auto shared = std::make_shared<const Volume>(std::move(volume));
    LUCENT_TRY(checkSampleDistance(*shared, file.render));
    return shared;
}

namespace {

void addAppearanceFlags(CLI::App& cmd, RenderCli& c) {
    cmd.add_option("--preset", c.preset,
                   "Appearance preset (see `lucent presets`; default: picked from the modality)");
    cmd.add_option(
           "--tf", c.tf,
           "Appearance JSON file (docs/transfer-functions.md; a regular file of at most 16 MiB)")
        ->excludes("--preset");
    cmd.add_option("--mode", c.mode,
                   "composite|mip|minip|average|isosurface|cinematic (default: the preset's, else "
                   "composite; cinematic: Monte-Carlo path tracing, see --spp)");
    cmd.add_option(
        "--iso", c.iso,
        "Isosurface values HU[,HU...]; the highest is opaque, lower ones half transparent");
}

void addCameraFlags(CLI::App& cmd, RenderCli& c) {
    cmd.add_option("--size", c.size, "Image size WxH, 1..16384 pixels per side")
        ->default_val("512x512");
    cmd.add_option("--view", c.view, "anterior|posterior|left|right|superior|inferior")
        ->default_val("anterior");
    cmd.add_option("--azimuth", c.azimuth,
                   "Degrees about the vertical axis (+: towards the patient's left)");
    cmd.add_option(
        "--elevation", c.elevation,
        "Degrees up (+: camera rises; view-up turns with the camera, so 90 is the superior view "
        "rolled 180 degrees, -90 the inferior view)");
    cmd.add_option("--roll", c.roll,
                   "Degrees about the view direction (+: image turns counter-clockwise)");
    cmd.add_option("--zoom", c.zoom, "Magnification (> 1 enlarges)");
    cmd.add_option("--dolly", c.dolly, "Move the camera closer by this factor");
    cmd.add_option("--view-angle", c.viewAngle,
                   "Perspective vertical view angle in degrees (90 with --endoscopy)")
        ->default_val(30);
    cmd.add_flag("--parallel", c.parallel, "Parallel (orthographic) projection");
}

// Quality, shading, crop and clipping, background, planes, --scene and --reference.
void addQualityAndGeometryFlags(CLI::App& cmd, RenderCli& c) {
    cmd.add_option(
        "--sample-distance", c.sampleDistance,
        "Ray step in mm, > 0 (default: half the smallest spacing); refused when a ray would "
        "take more than 100000 samples across the volume diagonal");
    cmd.add_option("--interpolation", c.interpolation, "trilinear|nearest")
        ->default_val("trilinear");
    cmd.add_flag("--no-jitter", c.noJitter, "Do not jitter ray starts");
    cmd.add_option("--early-termination", c.earlyTermination, "Stop a ray at this opacity")
        ->default_val(0.99);
    cmd.add_flag("--no-shade", c.noShade, "Turn shading off");
    cmd.add_option("--ambient", c.ambient, "Ambient coefficient");
    cmd.add_option("--diffuse", c.diffuse, "Diffuse coefficient");
    cmd.add_option("--specular", c.specular, "Specular coefficient");
    cmd.add_option("--specular-power", c.specularPower, "Specular exponent");
    cmd.add_option("--gradient-smoothing", c.gradientSmoothing,
                   "Take the shading gradient from the volume smoothed by a Gaussian of this "
                   "sigma in mm, 0..20 (0 = off; ultrasound presets set one): speckle-robust "
                   "surfaces, the classified values unchanged");
    cmd.add_option("--shift", c.shift, "Slide the transfer function along the value axis (HU)");
    cmd.add_option("--denoise", c.denoise,
                   "Speckle reduction before classification: median, bilateral or diffusion "
                   "(ultrasound)")
        ->check(CLI::IsMember({"median", "bilateral", "diffusion"}));
    cmd.add_option(
           "--strength", c.denoiseStrength,
           "Denoising strength 0.1..10 (median: radius; bilateral: sigmas; diffusion: steps)")
        ->default_val(1)
        ->check(CLI::Range(0.1, 10.0));
    cmd.add_option("--crop", c.crop, "Keep voxel index ranges x0,x1,y0,y1,z0,z1 (inclusive)");
    cmd.add_option(
        "--clip", c.clip,
        "Clipping plane px,py,pz,nx,ny,nz in LPS mm keeping the normal's side (up to 6)");
    cmd.add_option("--background", c.background,
                   "Background R,G,B in 0..1, or 0..255 if any value is above 1");
    cmd.add_flag("--transparent", c.transparent, "Transparent background (straight alpha)");
    cmd.add_flag("--planes")
        ->description("Draw the axial, coronal and sagittal planes through --planes-point in 3D");
    cmd.add_option("--planes-point", c.planesPoint,
                   "Where the planes cross, X,Y,Z in LPS mm (default: volume centre)");
    cmd.add_option("--planes-window", c.planesWindow,
                   "Grey window of the planes WIDTH,LEVEL (default: 400,40 for CT)");
    cmd.add_flag("--planes-only", c.planesOnly, "Draw the planes without the volume rendering");
    cmd.add_option("--scene", c.scene,
                   "Load a scene file (a regular JSON file of at most 16 MiB); options given here "
                   "override it");
    cmd.add_flag("--reference", c.reference,
                 "Reference quality: double precision, 1/8 step, no jitter (slow)");
}

}  // namespace

void addRenderFlags(CLI::App& cmd, RenderCli& c, bool withOutput) {
    addInputOptions(cmd, c.input);
    cmd.get_option("INPUT")->required(false);
    addAppearanceFlags(cmd, c);
    addCameraFlags(cmd, c);
    addQualityAndGeometryFlags(cmd, c);
    addRenderSegmentFlags(cmd, c.segments);
    addEndoscopyFlags(cmd, c.endoscopy, withOutput);
    addOverlayOptions(cmd, c.overlay);
    addCinematicFlags(cmd, c.cinematic);
    if (withOutput) {
        cmd.add_option("-o,--output", c.output, "Output PNG (a folder with --turntable or --fly)")
            ->required();
        cmd.add_option("--save-scene", c.saveScene,
                       "Save everything needed to reproduce the image as JSON");
        cmd.add_option(
            "--turntable", c.turntable,
            "Render N (1..3600) frames around the vertical axis into the folder -o (new, empty or "
            "an earlier turntable, which is replaced)");
        cmd.add_flag("--full-resolution", c.fullResolution,
                     "OME-Zarr larger than --max-memory: render level 0 out of core in slabs "
                     "within the budget (default: the finest level that fits)");
        cmd.add_option(
            "--gif", c.gif,
            "With --turntable or --fly: also write the frames as a looping animated GIF (10 "
            "frames a second, 256 colours per frame, flattened over black)");
    }
}

}  // namespace lucent::cli
