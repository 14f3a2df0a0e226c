// SceneFile: one study as a file records it, everything needed to reproduce an image: where
// the volume comes from (the input path and the reader settings, io::ReadOptions), how it is
// rendered (render::RenderOptions), and, as later features add them, segmentations, overlays
// and measurements (new members here, new keys in the JSON). `lucent render --scene` /
// `--save-scene` and the viewer's File > Load / Save scene all go through this type, and its
// JSON is read and written only here (docs/architecture.md, "Scene layer").
//
// JSON (version "lucentScene": 1): "input" {"path", "options" {reader settings as strings}},
// "preset", "size", "mode", "iso", "appearance", "camera", "quality", "crop", "clipPlanes",
// "background", "transparent", "planes", and the layers over the slices: "segmentations"
// [{"path", "colors", "opacity", "outline", "hidden" [labels], and in 3D "surfaceOpacity",
// "anatomyOpacity"}, ...] (drawn in order, later over earlier; older scenes' single
// "segmentation" object is read as the first) and "overlay" {"path", "colormap",
// "range" [low, high], "opacity"}, both optional (older scenes load without them), and
// "endoscopy" {"fly" {"points" [[x,y,z], ...], "frames", "lookAheadMm", "up"}} for a
// fly-through (optional too; a still endoscopy view is its camera and appearance), and
// "measurements" [{"kind", "view", "points" [[x,y,z], ...]}, ...] drawn in the viewer's slice
// views (optional), and "cinematic" {"spp", "bounces", "seed", "timeBudget", "exposure",
// "anisotropy", "densityScale", "surfaceGradient", "showEnvironment", "filterNoise",
// "keyLights" [{"direction", "color", "intensity", "radiusDeg"}], "environment" {"sky",
// "horizon", "ground", "intensity", "file"}} when the scene is path traced ("mode" then says
// how it classifies: composite). Unknown keys are ignored (newer files load).
#pragma once

#include <lucent/cinematic/cinematic.h>
#include <lucent/core/math.h>
#include <lucent/core/result.h>
#include <lucent/io/read_options.h>
#include <lucent/render/render_options.h>

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace lucent::scene {

// A segmentation drawn over the slices (the viewer's Layers group).
struct SegmentationLayer {
    std::string path;    // label map
    std::string colors;  // colour table, "" = none
    float opacity = 0.5f;
    bool outline = false;
    std::vector<int> hidden;  // labels not drawn, ascending
    // In 3D (render::SegmentLayer): the surfaces' opacity (times each label's own) and the
    // anatomy's weight under them.
    float surfaceOpacity = 1.0f;
    float anatomyOpacity = 0.5f;
    bool operator==(const SegmentationLayer&) const = default;
};

// A volume fused over the slices (the viewer) and in 3D (`lucent render --overlay`).
struct OverlayLayer {
    std::string path;
    std::string colormap;                            // overlay::toString's names; "" = default
    std::optional<std::pair<double, double>> range;  // low, high; none = the default range
    float opacity = 0.5f;
    bool operator==(const OverlayLayer&) const = default;
};

// A virtual-endoscopy fly-through (`lucent render --endoscopy --fly`): the path itself, so the
// scene does not depend on the path file, and how it is flown (endoscopy::FlyOptions).
struct EndoscopyFly {
    std::vector<Vec3d> points;  // LPS mm, as read (the fly-through smooths them)
    int frames = 1;
    double lookAheadMm = 10;
    std::optional<Vec3d> up;  // the first frame's; none = the default
    bool operator==(const EndoscopyFly&) const = default;
};

// Speckle reduction applied to the input before rendering (`render --denoise`).
struct Denoising {
    std::string method;  // lucent::toString(DenoiseMethod): "median", "bilateral", "diffusion"
    double strength = 1;
    bool operator==(const Denoising&) const = default;
};

// A measurement drawn on a slice view (the viewer's Measure group): a ruler (2 points), an
// angle (3 points, the vertex in the middle) or a rectangle / ellipse ROI (2 opposite corners),
// in world LPS mm, on the standard view `view` names. The values (length, angle, statistics)
// are not stored: they are measured again on the volume when the scene is loaded.
struct Measurement {
    std::string kind;  // "ruler", "angle", "rectangle", "ellipse"
    std::string view;  // "axial", "coronal", "sagittal"
    std::vector<Vec3d> pointsMm;
    bool operator==(const Measurement&) const = default;
};
// The number of points a measurement kind holds (0: not a kind).
int measurementPointCount(std::string_view kind);
// Measurements one scene holds at most; a bound, not a need.
inline constexpr std::size_t kMaxMeasurements = 10000;

// Path tracing (`lucent render --mode cinematic`): its settings, and the path of the
// environment image (read by the front end; "" = the settings' studio gradient). The
// settings' environment pixels stay empty here.
struct CinematicLayer {
    cinematic::CinematicSettings settings;
    std::string environmentFile;
};

// Label maps one scene draws at most (`--segmentation` is repeatable); a bound, not a need.
inline constexpr std::size_t kMaxSegmentations = 32;

struct SceneFile {
    std::string inputPath;  // "" = none recorded
    // The reader settings a scene records (series, single file, spacing, stack orientation
    // and file order, raw dimensions, type, byte order and header); the callbacks, memory
    // bound and threads are the caller's and are neither written nor read.
    io::ReadOptions readOptions;
    render::RenderOptions render;
    std::vector<SegmentationLayer> segmentations;  // at most kMaxSegmentations
    std::optional<OverlayLayer> overlay;
    std::optional<EndoscopyFly> endoscopyFly;  // JSON "endoscopy" {"fly"}
    std::optional<Denoising> denoise;          // JSON "denoise" {"method", "strength"}
    std::vector<Measurement> measurements;     // JSON "measurements"
    std::optional<CinematicLayer> cinematic;   // JSON "cinematic" (cinematic_json.h)
    // The viewer's oblique MPR: the rotation (row-major, orthonormal, det +1) of its three
    // slice planes; nullopt = the standard planes. JSON "sliceRotation"; the CLI ignores it.
    std::optional<Mat3> sliceRotation;
};

// The scene as rendered: the resolved appearance and the explicit camera of `setup` (what
// buildScene made of file.render), the input path made absolute, the reader settings.
std::string sceneToJson(const SceneFile& file, const render::SceneSetup& setup);
// Errors (InvalidFormat, naming `source`): not JSON, not a scene, a value of the wrong type
// or out of range (an unknown mode or reader setting included). A relative input path is
// taken relative to the scene file's folder.
Result<SceneFile> sceneFromJson(std::string_view text, const std::filesystem::path& source = {});
Result<SceneFile> loadSceneFile(const std::filesystem::path& path);
// Writes sceneToJson(file, setup) atomically (a temporary file, then a rename).
Result<void> saveSceneFile(const std::filesystem::path& path,
                           const SceneFile& file,
                           const render::SceneSetup& setup);

// Whether two reader settings read the same volume as far as a scene records them.
bool sameRecordedReadOptions(const io::ReadOptions& a, const io::ReadOptions& b);
// Sets the recorded reader settings of `from` that differ from the defaults in `into`
// (a scene's input settings over the command line's).
void applyRecordedReadOptions(const io::ReadOptions& from, io::ReadOptions& into);

}  // namespace lucent::scene
