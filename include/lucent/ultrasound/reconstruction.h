// Freehand 3D ultrasound reconstruction: every pixel of every tracked frame is placed in the
// output grid through its frame's ImageToReference transform and compounded there, then the
// gaps between frames are filled. The parameters are those of PLUS's VolumeReconstruction
// element (ultrasound/plus_config.h reads them from a device-set XML file).
#pragma once

#include <lucent/core/math.h>
#include <lucent/core/parallel.h>
#include <lucent/core/result.h>
#include <lucent/volume/volume.h>

#include <array>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace lucent::ultrasound {

enum class Interpolation { NearestNeighbor, Linear };
enum class Compounding { Mean, Maximum, Latest };

// The part of each frame used, in pixels: columns x .. x + width - 1, rows y .. y + height - 1.
struct ClipRectangle {
    int x = 0, y = 0, width = 0, height = 0;
};

// A sector (curvilinear or phased-array probe): a pixel is kept when its angle about
// originPixel, measured from the depth (+y) axis towards +x, is within anglesDeg and its
// distance from originPixel within [radiusStartPixel, radiusStopPixel].
struct FanMask {
    std::array<double, 2> anglesDeg{-30, 30};
    std::array<double, 2> originPixel{0, 0};
    double radiusStartPixel = 0;
    double radiusStopPixel = std::numeric_limits<double>::infinity();
};

// One way to fill a voxel no frame reached, from the filled voxels around it. A hole takes
// the value of the first element (in the order given) that can fill it.
struct HoleFillingElement {
    enum class Type {
        Stick,
        NearestNeighbor,
        Gaussian,
        GaussianAccumulation,
        DistanceWeightInverse
    };
    Type type = Type::Stick;
    int size = 3;                        // kernel width in voxels (odd), kernels only
    double stdevVoxels = 1;              // Gaussian kernels
    double minimumKnownVoxelsRatio = 0;  // kernels: fill only where this share is known
    int stickLengthLimit = 9;            // sticks: the farthest end, in voxels
    int numberOfSticksToUse = 1;         // sticks: average of the shortest this many
};

struct ReconstructionSettings {
    std::string imageFrame = "Image";
    std::string referenceFrame = "Reference";
    Vec3d spacingMm{1, 1, 1};
    // The output grid; default: the bounding box of every frame's clip rectangle.
    std::optional<Vec3d> originMm;
    std::optional<Vec3i> dims;
    std::optional<ClipRectangle> clip;
    std::optional<FanMask> fan;
    Interpolation interpolation = Interpolation::NearestNeighbor;
    Compounding compounding = Compounding::Mean;
    // Pixels below this value are not pasted (PLUS's PixelRejectionThreshold).
    std::optional<double> pixelRejectionThreshold;
    bool fillHoles = false;
    std::vector<HoleFillingElement> holeFilling;
};

// A frame placed in space: index k of the images and its pixel -> reference transform.
struct PlacedFrame {
    std::int64_t index = 0;
    Affine3 imageToReference;
};

struct ReconstructionOptions {
    std::uint64_t maxBytes = kDefaultMaxVolumeBytes;  // output plus working buffers
    int threads = 0;
    ProgressFn progress;
};

struct Reconstruction {
    Volume volume;  // the frames' voxel type, axes of the reference frame, 0 where unfilled
    std::int64_t filledVoxels = 0;  // reached by a frame
    std::int64_t holeFilledVoxels = 0;
};

// The output grid of `settings` for these frames: the given origin and dims, or the bounding
// box of the frames' clip rectangles (origin its minimum corner, dims round(extent/spacing)+1).
Result<VolumeGeometry> outputGeometry(const Volume& images,
                                      const std::vector<PlacedFrame>& frames,
                                      const ReconstructionSettings& settings);

// Reconstructs the volume. Deterministic for any thread count. InvalidArgument for settings
// out of range (spacing, clip rectangle, fan, kernel sizes), TooLarge over maxBytes (checked
// before allocating), Cancelled through progress.
Result<Reconstruction> reconstructVolume(const Volume& images,
                                         const std::vector<PlacedFrame>& frames,
                                         const ReconstructionSettings& settings,
                                         const ReconstructionOptions& options = {});

const char* toString(Interpolation interpolation);    // "NEAREST_NEIGHBOR", "LINEAR"
const char* toString(Compounding compounding);        // "MEAN", "MAXIMUM", "LATEST"
const char* toString(HoleFillingElement::Type type);  // "STICK", "GAUSSIAN", ...

}  // namespace lucent::ultrasound
