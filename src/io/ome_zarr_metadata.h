// Private to the OME-Zarr reader: the NGFF multiscales metadata of a .zattrs, and the
// geometry of one level from it and the level's array.
#pragma once

#include <lucent/core/result.h>
#include <lucent/volume/volume.h>

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "zarr_array.h"

namespace lucent::io::ome {

struct Axis {
    std::string name;
    std::string type;  // "space", "time", "channel" or other
    double mmPerUnit = 1;
};

// y = scale * x + translation, per array dimension.
struct Transform {
    std::vector<double> scale;
    std::vector<double> translation;
};

struct Dataset {
    std::string path;  // relative folder of the level's array, checked not to leave the group
    Transform transform;
};

struct Multiscale {
    std::string version;
    std::vector<Axis> axes;  // empty in NGFF 0.1/0.2: then derived from the array's rank
    std::vector<Dataset> datasets;
    std::optional<Mat3> direction;  // Lucent's own "lucent": {"direction"} attribute
};

// The first image of a .zattrs "multiscales" list.
Result<Multiscale> parseMultiscales(std::string_view zattrs, const std::filesystem::path& path);

// The geometry of one level: its space axes (the last three, z y x) give dims, spacing and
// origin in mm. Non-space axes must have size 1 (Unsupported otherwise). `spatial` receives
// the array dimensions of z, y and x.
Result<VolumeGeometry> levelGeometry(const Multiscale& multiscale,
                                     int level,
                                     const zarr::ArrayMeta& array,
                                     const std::filesystem::path& path);

// Level 0's value range from Lucent's own "lucent": {"valueRange": [min, max]} attribute, if
// present and valid.
std::optional<ValueRange> recordedValueRange(std::string_view zattrs);

}  // namespace lucent::io::ome
