// Options shared by every reader behind io::open().
#pragma once

#include <lucent/core/math.h>
#include <lucent/core/parallel.h>
#include <lucent/core/result.h>
#include <lucent/volume/volume.h>

#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>

namespace lucent::io {

enum class Endian { Little, Big };

// What to do with a DICOM series whose slices are not evenly spaced (or have gaps).
enum class UnevenSlicePolicy {
    Resample,  // resample onto a uniform grid and warn (the default)
    Refuse,    // fail with ErrorCode::Unsupported and say why
};

struct ReadOptions {
    // Image stacks and raw files: voxel spacing in mm (stacks default to 1,1,1 with a warning).
    std::optional<Vec3d> spacingMm;
    // DICOM directories: the SeriesInstanceUID to read (default: the series with most images).
    std::optional<std::string> seriesUid;
    // DICOM: one file of a series is read with the rest of its series from the same folder
    // (as Slicer and Horos do; a note says so); true reads only the file itself.
    bool singleFile = false;
    UnevenSlicePolicy unevenSlices = UnevenSlicePolicy::Resample;

    // Image stacks: the patient directions of the column, row and file axes, as three letters
    // naming where each axis points. The default "LPS" is the DICOM axial layout: column 0 at
    // the patient's right, row 0 anterior, files from inferior to superior.
    std::string stackOrientation = "LPS";
    // Image stacks: reverse the file order (files from superior to inferior).
    bool flipSlices = false;

    // Raw files: dimensions, voxel type, byte order and bytes to skip before the data.
    std::optional<Vec3i> rawDims;
    std::optional<VoxelType> rawType;
    Endian rawEndian = Endian::Little;
    std::uint64_t rawHeaderBytes = 0;

    // DICOM: copy patient-identifying fields (name, ID, birth date, ...) into
    // VolumeInfo::patientFields. Off by default: no PHI leaves the program unless asked.
    bool readPatientFields = false;

    // MetaImage / NRRD detached headers: read data files outside the header's folder
    // (absolute paths, "..", symbolic links leading out). Off by default: a header from an
    // untrusted source must not read arbitrary files.
    bool allowExternalData = false;

    // OME-Zarr: the pyramid level to read (0: full resolution; each next level is coarser).
    int omeZarrLevel = 0;

    // Refuse any volume whose voxel buffer would exceed this, before allocating.
    std::uint64_t maxBytes = kDefaultMaxVolumeBytes;
    int threads = 0;  // 0 = all cores
    ProgressFn progress;
    // Receives warnings (one line each, naming the file); the library never prints.
    std::function<void(const std::string&)> warn;

    void warning(const std::string& message) const {
        if (warn)
            warn(message);
    }
};

// The reader options a scene file records ("input": {"options": {...}}), as strings: "series",
// "singleFile", "spacing" ("x,y,z"), "stackOrientation", "flipSlices", "rawDims", "rawType",
// "endian", "rawHeaderBytes". Defaults are left out. Scene files (lucent/scene/scene_file.h)
// use it; front ends hold the typed ReadOptions.
std::map<std::string, std::string> readOptionsToMap(const ReadOptions& options);
// Sets the options named in the map (unknown keys are ignored, for newer files); errors name
// the key and its value.
Result<void> applyReadOptionsMap(const std::map<std::string, std::string>& map,
                                 ReadOptions& options);

}  // namespace lucent::io
