#include "slice_segments.h"

#include <lucent/segment/slice_overlay.h>

namespace lucent::cli {

Result<std::vector<std::uint8_t>> drawSegmentsOnSlice(const SegmentDrawOptions& options,
                                                      const InputOptions& input,
                                                      const Volume& anatomy,
                                                      const mpr::SliceImage& image,
                                                      const std::vector<std::uint8_t>& gray) {
    if (!image.geometry.planar) {
        return makeError(ErrorCode::Unsupported,
                         "--segmentation on a curved reformation (--curve) is not supported yet");
    }
    segment::SliceOverlayOptions overlay;
    LUCENT_ASSIGN_OR_RETURN(overlay.shown, parseLabelList(options.shown));
    overlay.opacity = options.opacity;
    overlay.outline = options.outline;
    LUCENT_ASSIGN_OR_RETURN(const Segmentation s, loadSegmentation(options.files, input, anatomy));
    const auto labels =
        segment::sliceLabels(s.labels, image.geometry, image.width, image.height, input.threads);
    return segment::drawLabels(gray, image.width, image.height, labels, s.colors, overlay);
}

}  // namespace lucent::cli
