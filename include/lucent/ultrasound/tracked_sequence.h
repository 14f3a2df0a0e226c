// Tracked 2D ultrasound frames as PLUS and IGSIO save them: a sequence metafile (.igs.mha,
// .igs.mhd + data, .igs.nrrd) whose images are the frames (third axis = frame index) and whose
// header holds, for every frame, its tracker transforms (Seq_FrameNNNN_<From>To<To>Transform
// with ...TransformStatus), Timestamp and ImageStatus.
#pragma once

#include <lucent/core/math.h>
#include <lucent/core/result.h>
#include <lucent/io/read_options.h>
#include <lucent/volume/volume.h>

#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace lucent::ultrasound {

// A transform between two named coordinate frames: p_to = matrix * p_from (mm; the Image
// frame is in pixels). Only the affine part of PLUS's 4x4 is kept (its last row must be
// 0 0 0 1).
struct FrameTransform {
    std::string from, to;
    Affine3 matrix;
};

struct TrackedFrame {
    double timestampS = 0;
    bool imageOk = true;
    // The transforms whose status is OK; the names of those that were not, for notes.
    std::vector<FrameTransform> transforms;
    std::vector<std::string> invalidTransforms;  // "ProbeToTracker"
};

struct TrackedSequence {
    // The frames, one per k, as MF images (x = marked transducer side, y = far, i.e. depth):
    // frames stored in another UltrasoundImageOrientation are flipped into MF on reading.
    std::shared_ptr<const Volume> images;
    std::string storedOrientation;  // UltrasoundImageOrientation as stored ("MF", "MFA", "UN", ...)
    std::vector<TrackedFrame> frames;
    // Every transform name the header mentions ("ProbeToTracker", ...), sorted.
    std::vector<std::string> transformNames() const;
};

// "ProbeToTracker" -> {"Probe", "Tracker"}: split before the "To" that starts an upper-case
// word. nullopt for a name without one.
std::optional<std::pair<std::string, std::string>> splitTransformName(const std::string& name);

// True when the header of a MetaImage or NRRD file carries per-frame Seq_Frame fields.
bool isTrackedSequence(const std::filesystem::path& path);

// Reads the frames and their tracking. InvalidFormat (naming the field) for a malformed
// matrix or timestamp, frame fields past the frame count, or a sequence without frames.
Result<TrackedSequence> readTrackedSequence(const std::filesystem::path& path,
                                            const io::ReadOptions& options = {});

}  // namespace lucent::ultrasound
