// Appearance: how voxel values look (OSPRay's VolumetricModel without the volume): scalar
// opacity, colour and gradient-magnitude opacity transfer functions in physical units,
// Blinn-Phong shading coefficients (vtkVolumeProperty meaning), the grey window used by the
// projection modes and default isosurfaces. The JSON format is documented in
// docs/transfer-functions.md. Data is separate from appearance: nothing here knows a Volume.
#pragma once

#include <lucent/core/result.h>
#include <lucent/transfer/transfer_function.h>
#include <lucent/volume/volume.h>

#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace lucent::transfer {

// vtkVolumeProperty's shading terms: colour = ambient*c + diffuse*c*|n.l| + specular*|n.h|^p.
struct Shading {
    bool enabled = true;
    double ambient = 0.15;
    double diffuse = 0.75;
    double specular = 0.25;
    double specularPower = 20;
    bool operator==(const Shading&) const = default;
};

// One surface of the isosurface mode: where it is, its colour (sRGB 0..1) and its opacity.
struct IsoSurfaceStyle {
    double value = 0;
    std::array<double, 3> rgb{1, 1, 1};
    double opacity = 1;
    bool operator==(const IsoSurfaceStyle&) const = default;
};

inline constexpr double kMaxGradientSmoothingMm = 20;

struct Appearance {
    std::string name;
    std::string description;
    // The mode a preset is meant for ("composite", "mip", "minip", "average", "isosurface")
    // or "" for none; the renderer uses it when no mode is asked for.
    std::string defaultMode;
    // True when every x (transfer functions, window, iso values) is a fraction of the
    // volume's value range rather than a physical value; resolvedFor() converts.
    bool relativeToRange = false;

    PiecewiseFunction scalarOpacity;    // value -> opacity per referenceStepMm
    ColorTransferFunction color;        // value -> sRGB colour
    PiecewiseFunction gradientOpacity;  // |gradient| (value units per mm) -> factor; empty = 1
    Shading shading;
    double referenceStepMm = 1.0;  // the path length the opacities are defined for
    // Grey window [lower -> black, upper -> white] for MIP, MinIP and average; when absent,
    // projectionWindow() derives it from the scalar opacity.
    std::optional<ValueInterval> window;
    std::vector<IsoSurfaceStyle> isosurfaces;
    // Depth cueing (composite mode, perspective): a sample's colour is scaled by
    // 1 / (1 + (d / depthCueMm)^2), d its distance from the eye beyond the volume's box, so far
    // walls are darker as in clinical virtual endoscopy (a softened inverse-square fall-off of
    // the light at the eye). 0 = off.
    double depthCueMm = 0;
    // Shading and gradient opacity take the gradient of the volume smoothed by a Gaussian of
    // this sigma (mm), not of the volume itself, so speckle (ultrasound) does not pepper the
    // lit surfaces; the values classified stay unsmoothed. 0 = off; at most
    // kMaxGradientSmoothingMm, and at most 12 voxels along an axis (narrower on fine grids).
    double gradientSmoothingMm = 0;

    // Slides every value-axis position (functions, window, iso values) by dx (`--shift HU`).
    // For a relativeToRange appearance call it after resolvedFor().
    void shift(double dx);
    // Converts fractions of the value range to values (no-op when !relativeToRange).
    Appearance resolvedFor(const ValueRange& range) const;
    // The value intervals whose scalar opacity is > 0: the empty-space-skipping oracle.
    std::vector<ValueInterval> visibleValueRanges() const;
    // The window the projection modes use.
    ValueInterval projectionWindow() const;

    bool operator==(const Appearance&) const = default;
};

// Parses the JSON format; `source` names the file (or preset) in error messages.
Result<Appearance> appearanceFromJson(std::string_view text,
                                      const std::filesystem::path& source = {});
Result<Appearance> loadAppearanceFile(const std::filesystem::path& path);
// Writes the JSON format (round-trips through appearanceFromJson).
std::string appearanceToJson(const Appearance& appearance);

// sRGB transfer curve (IEC 61966-2-1) for colour components in [0, 1].
double srgbToLinear(double c);
double linearToSrgb(double c);
// The 8-bit sRGB code of a linear value: lround(linearToSrgb(c) * 255) (0 for NaN), without a
// pow (the renderer encodes every pixel with it).
std::uint8_t linearToSrgbByte(double c);

}  // namespace lucent::transfer
