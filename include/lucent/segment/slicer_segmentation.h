// 3D Slicer's segmentation files (.seg.nrrd): a label volume in NRRD whose header names each
// segment in `Segment<N>_*:=` fields (Name, Color as "r g b" in 0..1, LabelValue, Layer).
// The voxels are read by io::open like any NRRD; this reads the segment table.
#pragma once

#include <lucent/core/result.h>
#include <lucent/segment/color_table.h>

#include <filesystem>

namespace lucent::segment {

// Whether the path names a Slicer segmentation (".seg.nrrd", any case).
bool isSlicerSegmentation(const std::filesystem::path& path);

// The segments of a .seg.nrrd header as a colour table (empty when it has no Segment fields).
// Segments on several layers (overlapping segments, a 4D file) are Unsupported; a field that
// does not parse is InvalidFormat naming the file and the field.
Result<ColorTable> readSlicerSegmentTable(const std::filesystem::path& path);

}  // namespace lucent::segment
