#include "slice_layers.h"

#include <lucent/overlay/slice_fusion.h>

namespace lucent::viewer {

SliceSamples sampleSlice(const Volume& volume,
                         const mpr::Plane& plane,
                         const segment::LabelMap* labels,
                         const Volume* overlay) {
    SliceSamples s;
    s.slice = mpr::reslice(volume, plane);
    if (!s.slice)
        return s;
    const mpr::SliceImage& image = *s.slice;
    if (labels)
        s.labels = segment::sliceLabels(*labels, image.geometry, image.width, image.height);
    if (overlay) {
        // Only a curved geometry is refused; the views' planes are planar.
        if (auto values =
                overlay::resampleOnSlice(*overlay, image.geometry, image.width, image.height)) {
            s.overlay = std::move(values).value();
        }
    }
    return s;
}

std::vector<std::uint8_t> composeLayers(const SliceSamples& samples,
                                        const std::vector<std::uint8_t>& gray,
                                        int width,
                                        int height,
                                        const SliceLayers& layers) {
    std::vector<std::uint8_t> rgb = segment::grayToRgb(gray);
    if (layers.overlay && samples.overlay.size() == gray.size())
        overlay::blendOverSlice(rgb, samples.overlay, layers.overlayStyle);
    // Labels on top, as `lucent slice` and Slicer draw a segmentation over the volumes.
    if (layers.labels && samples.labels.size() == gray.size()) {
        segment::drawLabels(rgb, width, height, samples.labels, layers.colors,
                            layers.segmentOptions);
    }
    return rgb;
}

}  // namespace lucent::viewer
