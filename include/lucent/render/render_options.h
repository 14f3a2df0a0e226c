// RenderOptions: the `lucent render` option set as a plain struct, and the one function that
// turns it into a Scene + RenderParams. The CLI, `lucent bench` and the viewer all fill a
// RenderOptions (by hand, from command-line flags or from a scene file) and call
// buildScene(), so no front end carries rendering logic.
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
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace lucent::render {

struct RenderOptions {
    // Where the volume came from (recorded in scene files; the library does not read it).
    std::string inputPath;
    std::map<std::string, std::string> readerOptions;

    std::string preset;                              // "" = automatic
    std::string tfPath;                              // appearance JSON file
    std::optional<transfer::Appearance> appearance;  // inline appearance, wins over both
    std::string mode;  // "" = the appearance's default mode, else composite
    // Isosurface values; the highest is opaque, lower ones get opacity 0.5 (outer surfaces
    // over inner ones), colours from the colour transfer function. Empty = the appearance's.
    std::vector<double> isoValues;

    int width = 512;
    int height = 512;
    std::string view = "anterior";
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

// Parsers for the command-line forms; errors name the option.
Result<std::pair<int, int>> parseSize(std::string_view text);  // "WxH"
Result<std::vector<double>> parseNumberList(std::string_view text,
                                            std::string_view option);  // "a,b,..."
// "R,G,B": 0..1, or 0..255 when any component is above 1.
Result<std::array<double, 3>> parseBackground(std::string_view text);
Result<CropBox> parseCrop(std::string_view text);  // "x0,x1,y0,y1,z0,z1"
// "px,py,pz,nx,ny,nz": a point and the normal of the kept side, world mm.
Result<ClipPlane> parseClipPlane(std::string_view text);

// Scene files: everything needed to reproduce an image. sceneToJson records the setup as
// rendered (resolved appearance, explicit camera) plus the input path and reader options.
std::string sceneToJson(const RenderOptions& options, const SceneSetup& setup);
Result<RenderOptions> sceneFromJson(std::string_view text,
                                    const std::filesystem::path& source = {});
Result<RenderOptions> loadSceneFile(const std::filesystem::path& path);

}  // namespace lucent::render
