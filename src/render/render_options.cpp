#include <lucent/render/out_of_core.h>
#include <lucent/render/render_options.h>
#include <lucent/render/renderer.h>
#include <lucent/transfer/presets.h>
#include <lucent/volume/modality_guess.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace lucent::render {

namespace {
Error usage(std::string message) {
    return makeError(ErrorCode::InvalidArgument, std::move(message));
}

}  // namespace

std::string renderModeNames(std::string_view separator) {
    std::string names;
    for (auto m : kRenderModes) {
        if (!names.empty())
            names += separator;
        names += toString(m);
    }
    return names;
}

Result<RenderMode> renderModeFor(const RenderOptions& o, const transfer::Appearance& appearance) {
    if (o.mode)
        return *o.mode;
    if (appearance.defaultMode.empty())
        return RenderMode::Composite;
    if (const auto mode = renderModeFromString(appearance.defaultMode))
        return *mode;
    return usage("the appearance's default mode must be one of " + renderModeNames() + ", got '" +
                 appearance.defaultMode + "'");
}

bool modeDrawsPlanes(RenderMode mode) {
    return mode == RenderMode::Composite || mode == RenderMode::Isosurface;
}

std::vector<transfer::IsoSurfaceStyle> isoSurfacesFor(
    std::vector<double> values, const transfer::ColorTransferFunction& color) {
    std::sort(values.begin(), values.end());
    std::vector<transfer::IsoSurfaceStyle> surfaces;
    for (std::size_t i = 0; i < values.size(); ++i) {
        transfer::IsoSurfaceStyle iso;
        iso.value = values[i];
        iso.rgb = color.evaluate(iso.value);
        // Outer surfaces half transparent over the inner (highest) one.
        iso.opacity = i + 1 < values.size() ? 0.5 : 1.0;
        surfaces.push_back(iso);
    }
    return surfaces;
}

double sampleDistanceMm(const Volume& volume, const RenderOptions& o) {
    Scene scene;
    // A non-owning pointer: the scene lives only for this call.
    scene.volume = std::shared_ptr<const Volume>(std::shared_ptr<const Volume>(), &volume);
    scene.quality.sampleDistanceMm = o.sampleDistanceMm;
    RenderParams params;
    params.reference = o.reference;
    return effectiveSampleDistanceMm(scene, params);
}

namespace {

Result<transfer::Appearance> chooseAppearance(const Volume& volume,
                                              const ValueRange& range,
                                              const RenderOptions& o,
                                              std::string& presetName) {
    if (o.appearance)
        return *o.appearance;
    if (!o.tfPath.empty())
        return transfer::loadAppearanceFile(o.tfPath);
    presetName = o.preset.empty() ? transfer::autoPresetName(volume, range) : o.preset;
    return transfer::loadPreset(presetName);
}

Result<void> checkPositive(const std::optional<double>& v, const char* name) {
    if (v && (!(*v >= 0) || !std::isfinite(*v)))
        return usage(std::string(name) + " must be a non-negative number");
    return {};
}

}  // namespace

Camera cameraFor(const Volume& volume, const RenderOptions& o, double extraAzimuthDeg) {
    return cameraFor(volume.geometry(), o, extraAzimuthDeg);
}

Camera cameraFor(const VolumeGeometry& geometry, const RenderOptions& o, double extraAzimuthDeg) {
    const double aspect = double(o.width) / double(o.height);
    if (o.camera) {
        Camera cam = *o.camera;
        cam.azimuth(extraAzimuthDeg);
        return cam;
    }
    CameraSpec spec;
    spec.view = o.view;
    spec.azimuthDeg = o.azimuthDeg + extraAzimuthDeg;
    spec.elevationDeg = o.elevationDeg;
    spec.rollDeg = o.rollDeg;
    spec.zoom = o.zoom;
    spec.dolly = o.dolly;
    spec.parallel = o.parallel;
    spec.viewAngleDeg = o.viewAngleDeg;
    spec.fitForTurntable = o.fitForTurntable;
    return makeCamera(geometry.worldBounds(), spec, aspect);
}

Result<SceneSetup> buildScene(std::shared_ptr<const Volume> volume, const RenderOptions& o) {
    if (!volume)
        return usage("no volume to render");
    if (o.width < 1 || o.height < 1 || o.width > 16384 || o.height > 16384) {
        return usage("image size must be 1..16384 pixels per side");
    }
    if (!(o.zoom > 0) || !std::isfinite(o.zoom))
        return usage("the zoom must be a positive number");
    if (!(o.dolly > 0) || !std::isfinite(o.dolly))
        return usage("the dolly must be a positive number");
    if (!(o.viewAngleDeg > 0 && o.viewAngleDeg < 180))
        return usage("the view angle must be in (0, 180) degrees");
    for (double a : {o.azimuthDeg, o.elevationDeg, o.rollDeg, o.shiftHu}) {
        if (!std::isfinite(a))
            return usage("the camera angles and the shift must be finite numbers");
    }
    if (o.sampleDistanceMm < 0 || !std::isfinite(o.sampleDistanceMm)) {
        return usage("the sample distance must be a positive number of mm");
    }
    LUCENT_TRY(checkPositive(o.ambient, "the ambient coefficient"));
    LUCENT_TRY(checkPositive(o.diffuse, "the diffuse coefficient"));
    LUCENT_TRY(checkPositive(o.specular, "the specular coefficient"));
    LUCENT_TRY(checkPositive(o.specularPower, "the specular power"));
    if (o.gradientSmoothingMm && !(*o.gradientSmoothingMm >= 0 &&
                                   *o.gradientSmoothingMm <= transfer::kMaxGradientSmoothingMm)) {
        return usage("the gradient smoothing must be from 0 to 20 mm");
    }

    SceneSetup setup;
    // One pass over the voxels serves the preset pick, fractions of the range and the planes.
    const ValueRange range = volume->range();
    LUCENT_ASSIGN_OR_RETURN(const transfer::Appearance chosen,
                            chooseAppearance(*volume, range, o, setup.presetName));
    transfer::Appearance app = chosen.resolvedFor(range);
    app.shift(o.shiftHu);
    if (o.noShade)
        app.shading.enabled = false;
    if (o.ambient)
        app.shading.ambient = *o.ambient;
    if (o.diffuse)
        app.shading.diffuse = *o.diffuse;
    if (o.specular)
        app.shading.specular = *o.specular;
    if (o.specularPower)
        app.shading.specularPower = *o.specularPower;
    if (o.gradientSmoothingMm)
        app.gradientSmoothingMm = *o.gradientSmoothingMm;

    Scene& s = setup.scene;
    LUCENT_ASSIGN_OR_RETURN(s.mode, renderModeFor(o, app));
    s.isosurfaces = isoSurfacesFor(o.isoValues, app.color);
    if (s.mode == RenderMode::Isosurface && s.isosurfaces.empty() && app.isosurfaces.empty()) {
        return usage("the isosurface mode needs iso values (this appearance defines none)");
    }
    s.appearance = std::move(app);
    s.volume = std::move(volume);
    s.camera = cameraFor(*s.volume, o);
    s.quality.sampleDistanceMm = o.sampleDistanceMm;
    s.quality.interpolation = o.interpolation;
    s.quality.jitter = o.jitter;
    s.quality.earlyTerminationOpacity = o.earlyTerminationOpacity;
    s.crop = o.crop;
    s.clipPlanes = o.clipPlanes;
    s.background = o.background;
    s.transparentBackground = o.transparent;
    if (o.planes) {
        if (!modeDrawsPlanes(s.mode))
            return usage("the planes in 3D work with the composite and isosurface modes");
        OrthogonalPlanes planes;
        planes.pointMm = o.planesPointMm.value_or(s.volume->geometry().worldBounds().center());
        if (o.planesWindow) {
            planes.window = *o.planesWindow;
        } else {
            const bool ct = guessModality(*s.volume, range).modality == "CT";
            planes.window = ct ? transfer::ValueInterval{40 - 200, 40 + 200}
                               : transfer::ValueInterval{range.min, range.max};
        }
        planes.volume = !o.planesOnly;
        s.planes = planes;
    }

    setup.params.width = o.width;
    setup.params.height = o.height;
    setup.params.threads = o.threads;
    setup.params.reference = o.reference;
    // The renderer refuses this too; here the message can say what to ask for instead (the
    // CLI checks first, naming its flag).
    const double stepMm = effectiveSampleDistanceMm(s, setup.params);
    const double diagonalMm = length(s.volume->geometry().worldBounds().extent());
    if (!(diagonalMm / stepMm <= double(kMaxSamplesPerRay))) {
        char msg[300];
        std::snprintf(
            msg, sizeof msg,
            "a sample distance of %g mm%s would take %.3g samples per ray across the volume's "
            "%.4g mm diagonal; the limit is %lld (use at least %.3g mm)",
            stepMm, o.reference ? " (1/8 of the step, reference quality)" : "", diagonalMm / stepMm,
            diagonalMm, (long long)kMaxSamplesPerRay,
            diagonalMm / double(kMaxSamplesPerRay) * (o.reference ? 8 : 1));
        return usage(msg);
    }
    // A step longer than the whole volume samples it at most once per ray: not an image.
    if (stepMm > diagonalMm) {
        char msg[200];
        std::snprintf(
            msg, sizeof msg,
            "a sample distance of %g mm is longer than the volume's %.4g mm diagonal; use a "
            "step below it",
            stepMm, diagonalMm);
        return usage(msg);
    }
    return setup;
}

}  // namespace lucent::render
