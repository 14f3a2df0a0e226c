// The crop box's geometry for the views (no widgets): the kept voxels' extent in patient
// space, its faces, patient-direction labels ("R 12.0 mm", as Slicer and Horos label
// positions: LPS x < 0 is right, y < 0 anterior, z < 0 inferior) and the cropped copy of a
// volume that mesh export extracts from. The box itself is render::CropBox (inclusive voxel
// indices, what `lucent render --crop` and scene files' "crop" hold); the renderer keeps the
// index interval [lower - 0.5, upper + 0.5] of each axis.
#pragma once

#include <lucent/core/result.h>
#include <lucent/render/scene.h>
#include <lucent/volume/volume.h>

#include <QString>
#include <array>
#include <optional>

namespace lucent::viewer {

// The whole volume as a box (what "no crop" means).
render::CropBox fullCropBox(const Volume& volume);
// box, or the whole volume when unset; clamped into the volume with lower <= upper.
render::CropBox effectiveCropBox(const Volume& volume, const std::optional<render::CropBox>& box);
// nullopt when the box keeps every voxel (the options then carry no crop).
std::optional<render::CropBox> normalizedCrop(const Volume& volume, const render::CropBox& box);

// The index coordinate of a face of the kept extent: lower - 0.5 or upper + 0.5.
double cropFaceIndex(const render::CropBox& box, int axis, bool upper);
// The eight corners of the kept extent (world mm), corner c has bit a set for axis a's upper.
std::array<Vec3d, 8> cropCornersMm(const Volume& volume, const render::CropBox& box);
// The centre of a face of the kept extent (world mm).
Vec3d cropFaceCentreMm(const Volume& volume, const render::CropBox& box, int axis, bool upper);

// The patient axis (0 x, 1 y, 2 z of LPS) an index axis runs closest to.
int worldAxisOf(const Volume& volume, int indexAxis);
// "R 12.0 mm" / "L 80.5 mm" for an LPS coordinate along a patient axis (no unit: "R 12.0").
QString patientPosition(double mm, int worldAxis, bool unit = true);
// A face's position along its patient axis ("L 80.5 mm").
QString cropFaceText(const Volume& volume, const render::CropBox& box, int axis, bool upper);
// One axis of the box as its two faces' patient positions, the right / anterior / inferior
// one first: "R 12.0 mm … L 80.5 mm".
QString cropAxisText(const Volume& volume, const render::CropBox& box, int axis);

// The voxels inside the box as a volume of their own, placed where they were (origin at the
// box's first voxel). closeCut: a one-voxel border of `fill` where the box cuts the volume
// (not at the volume's own border), so an isosurface of the copy is closed at the cut as the
// cropped render looks solid there.
Result<Volume> cropVolume(const Volume& volume,
                          const render::CropBox& box,
                          bool closeCut = false,
                          double fill = 0);

}  // namespace lucent::viewer
