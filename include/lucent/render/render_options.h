// RenderOptions: how to render, as a plain struct, and the one function that turns it into a
// Scene + RenderParams. The CLI, `lucent bench` and the viewer all fill a RenderOptions (by
// hand, from command-line flags or from a scene file, lucent/scene/scene_file.h) and call
// buildScene(), so no front end carries rendering logic. Parsing command-line forms and
// naming flags in messages is the CLI's (apps/cli/render_flags.h).
//
// Appearance precedence: options.appearance (inline, e.g. from a scene file) > tfPath >
// preset > automatic pick (transfer::autoPresetName). Then, in order: fractions resolved for
// the volume's value range, shiftHu added, shading overrides applied.
#pragma once

#include <lucent/core/result.h>
#include <lucent/render/camera.h>
#include <lucent/render/scene.h>
#include <lucent/transfer/appearance.h>
#include <lucent/volume/volume.h>

#include <array>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace lucent::render {

struct RenderOptions {
    std::string preset;                              // "" = automatic
    std::string tfPath;                              // appearance JSON file
    std::optional<transfer::Appearance> appearance;  // inline appearance, wins over both
    std::optional<RenderMode> mode;  // none: the appearance's default mode, else composite
    // Isosurface values; the highest is opaque, lower ones get opacity 0.5 (outer surfaces
    // over inner ones), colours from the colour transfer function. Empty = the appearance's.
    std::vector<double> isoValues;

    int width = 512;
    int height = 512;
    StandardView view = StandardView::Anterior;
    double azimuthDeg = 0;
    double elevationDeg = 0;
    double rollDeg = 0;
    double zoom = 1;
    double dolly = 1;
    bool parallel = false;
    double viewAngleDeg = 30;
    std::optional<Camera> camera;  // explicit camera (scene files): overrides view..dolly
    bool fitForTurntable = false;

    double sampleDistanceMm = 0;  // 0 = half the smallest spacing
    Interpolation interpolation = Interpolation::Trilinear;
    bool jitter = true;
    double earlyTerminationOpacity = 0.99;
    bool reference = false;

    bool noShade = false;
    std::optional<double> ambient, diffuse, specular, specularPower;
    // Overrides the appearance's gradientSmoothingMm (sigma of the Gaussian the shading
    // gradient is taken through; 0 = the volume's own gradient).
    std::optional<double> gradientSmoothingMm;
    double shiftHu = 0;

    std::optional<CropBox> crop;
    std::vector<ClipPlane> clipPlanes;
    // `--planes`: the axial, coronal and sagittal planes through planesPointMm (default: the
    // centre of the volume) drawn inside the 3D view; planesWindow maps values to grey
    // (default: W400/L40 for CT, else the full value range); planesOnly hides the volume.
    bool planes = false;
    std::optional<Vec3d> planesPointMm;
    std::optional<transfer::ValueInterval> planesWindow;
    bool planesOnly = false;

    std::array<double, 3> background{0, 0, 0};  // sRGB 0..1
    bool transparent = false;
    int threads = 0;
};

struct SceneSetup {
    Scene scene;
    RenderParams params;
    std::string presetName;  // the preset used ("" for a file or inline appearance)
};

// Builds the scene; errors: unknown preset or mode (InvalidArgument, listing the choices), a
// transfer function file that cannot be read or parsed, invalid numbers.
Result<SceneSetup> buildScene(std::shared_ptr<const Volume> volume, const RenderOptions& options);

// The camera for `options` turned by extraAzimuthDeg about the view-up axis (turntables).
Camera cameraFor(const Volume& volume, const RenderOptions& options, double extraAzimuthDeg = 0);

// The render mode `options` ask for: options.mode, else the appearance's default mode, else
// composite. Fails (InvalidArgument) for an appearance naming an unknown mode.
Result<RenderMode> renderModeFor(const RenderOptions& options,
                                 const transfer::Appearance& appearance);
// The modes the planes in 3D (`planes`) combine with: composite and isosurface.
bool modeDrawsPlanes(RenderMode mode);

// The surfaces of an isosurface list (RenderOptions::isoValues): sorted by value, coloured by
// the colour transfer function at their value; the highest opaque, the others at opacity 0.5.
std::vector<transfer::IsoSurfaceStyle> isoSurfacesFor(std::vector<double> values,
                                                      const transfer::ColorTransferFunction& color);

// The ray step in mm a render of `options` takes on `volume` (effectiveSampleDistanceMm of
// the scene buildScene makes): the asked distance, else half the smallest spacing; 1/8 of it
// with `reference`. buildScene refuses a step longer than the volume's diagonal, or one that
// takes more than kMaxSamplesPerRay samples across it.
double sampleDistanceMm(const Volume& volume, const RenderOptions& options);

}  // namespace lucent::render
