// PLUS device-set configuration files (PlusDeviceSet_*.xml): the calibration transforms of
// CoordinateDefinitions (e.g. ImageToProbe) and the VolumeReconstruction element, with every
// parameter PLUS's volume reconstructor takes.
#pragma once

#include <lucent/core/result.h>
#include <lucent/ultrasound/reconstruction.h>
#include <lucent/ultrasound/tracked_sequence.h>

#include <filesystem>
#include <string>
#include <vector>

namespace lucent::ultrasound {

struct PlusConfig {
    std::vector<FrameTransform> coordinateDefinitions;
    ReconstructionSettings reconstruction;
    bool hasVolumeReconstruction = false;
    std::vector<std::string> notes;  // e.g. FillHoles ON without a HoleFillingElement
};

// InvalidFormat naming the element and attribute for malformed XML, a bad matrix or an
// unknown value (e.g. CompoundingMode="SUM"); Unsupported for IMPORTANCE_MASK compounding.
Result<PlusConfig> readPlusConfig(const std::filesystem::path& path);

}  // namespace lucent::ultrasound
