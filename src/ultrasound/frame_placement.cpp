#include <lucent/ultrasound/frame_placement.h>
#include <lucent/ultrasound/transform_repository.h>

namespace lucent::ultrasound {

Result<Placement> placeFrames(const TrackedSequence& sequence,
                              const std::vector<FrameTransform>& calibration,
                              const std::string& imageFrame,
                              const std::string& referenceFrame) {
    TransformRepository calibrated;
    LUCENT_TRY(calibrated.setAll(calibration));
    Placement placement;
    std::string lastProblem;
    std::int64_t skipped = 0;
    for (std::size_t k = 0; k < sequence.frames.size(); ++k) {
        const TrackedFrame& frame = sequence.frames[k];
        const std::string label = "frame " + std::to_string(k);
        if (!frame.imageOk) {
            placement.notes.push_back(label + " skipped: its ImageStatus is not OK");
            ++skipped;
            continue;
        }
        TransformRepository repository = calibrated;
        Result<void> stored = repository.setAll(frame.transforms);
        Result<Affine3> m =
            stored ? repository.get(imageFrame, referenceFrame) : Result<Affine3>(stored.error());
        if (!m) {
            lastProblem = m.error().message;
            std::string invalid;
            for (const std::string& name : frame.invalidTransforms)
                invalid += (invalid.empty() ? "" : ", ") + name;
            placement.notes.push_back(
                label + " skipped: " +
                (invalid.empty() ? lastProblem : "transform status not OK for " + invalid));
            ++skipped;
            continue;
        }
        placement.frames.push_back({std::int64_t(k), *m});
    }
    if (placement.frames.empty())
        return makeError(
            ErrorCode::InvalidFormat,
            "no frame can be placed: " +
                (lastProblem.empty() ? std::string("every frame was skipped") : lastProblem));
    return placement;
}

}  // namespace lucent::ultrasound
