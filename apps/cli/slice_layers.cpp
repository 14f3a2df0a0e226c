#include "slice_layers.h"

#include <lucent/overlay/slice_fusion.h>
#include <lucent/segment/slice_overlay.h>

namespace lucent::cli {

namespace {

Result<void> drawSegments(const SegmentDrawOptions& options,
                          const InputOptions& input,
                          const Volume& anatomy,
                          const mpr::SliceImage& image,
                          std::vector<std::uint8_t>& rgb) {
    LUCENT_ASSIGN_OR_RETURN(const auto shown,
                            parseLabelLists(options.shown, options.files.segmentations.size()));
    LUCENT_ASSIGN_OR_RETURN(const auto layers, loadSegmentations(options.files, input, anatomy));
    for (std::size_t i = 0; i < layers.size(); ++i) {
        segment::SliceOverlayOptions overlay;
        overlay.shown = shown[i];
        overlay.opacity = options.opacity;
        overlay.outline = options.outline;
        const auto labels = segment::sliceLabels(layers[i].labels, image.geometry, image.width,
                                                 image.height, input.threads);
        segment::drawLabels(rgb, image.width, image.height, labels, layers[i].colors, overlay);
    }
    return {};
}

}  // namespace

Result<void> checkSliceLayers(const SliceLayers& layers) {
    // CLI::Range lets NaN through (every comparison with it is false).
    const float opacity = layers.segments.opacity;
    if (!(opacity >= 0 && opacity <= 1)) {
        return makeError(ErrorCode::InvalidArgument, "--segment-opacity must be in 0..1");
    }
    LUCENT_TRY(parseLabelLists(layers.segments.shown, layers.segments.files.segmentations.size()));
    LUCENT_TRY(checkSegmentationCounts(layers.segments.files));
    return {};
}

Result<std::vector<std::uint8_t>> drawLayersOnSlice(const SliceLayers& layers,
                                                    const InputOptions& input,
                                                    const Volume& anatomy,
                                                    const mpr::SliceImage& image,
                                                    const std::vector<std::uint8_t>& gray) {
    if (!image.geometry.planar) {
        return makeError(ErrorCode::Unsupported,
                         "--overlay and --segmentation on a curved reformation (--curve) are not "
                         "supported yet");
    }
    std::vector<std::uint8_t> rgb = segment::grayToRgb(gray);
    if (layers.overlay.given()) {
        LUCENT_ASSIGN_OR_RETURN(const Overlay o, loadOverlay(layers.overlay, input, anatomy));
        LUCENT_ASSIGN_OR_RETURN(const auto values,
                                overlay::resampleOnSlice(o.volume, image.geometry, image.width,
                                                         image.height, input.threads));
        overlay::blendOverSlice(rgb, values, o.style);
    }
    // Labels on top, as a segmentation is shown over the volumes in Slicer.
    if (layers.segments.given()) {
        LUCENT_TRY(drawSegments(layers.segments, input, anatomy, image, rgb));
    }
    return rgb;
}

}  // namespace lucent::cli
