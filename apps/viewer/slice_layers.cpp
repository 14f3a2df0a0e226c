#include "slice_layers.h"

#include <lucent/overlay/slice_fusion.h>

namespace lucent::viewer {

std::vector<std::shared_ptr<const segment::LabelMap>> SliceLayers::labelMaps() const {
    std::vector<std::shared_ptr<const segment::LabelMap>> maps;
    maps.reserve(segmentations.size());
    for (const auto& s : segmentations) maps.push_back(s.labels);
    return maps;
}

SliceSamples sampleSlice(const Volume& volume,
                         const mpr::Plane& plane,
                         const std::vector<std::shared_ptr<const segment::LabelMap>>& labels,
                         const Volume* overlay,
                         const mpr::ResliceOptions& options) {
    SliceSamples s;
    s.slice = mpr::reslice(volume, plane, options);
    if (!s.slice)
        return s;
    const mpr::SliceImage& image = *s.slice;
    for (const auto& map : labels)
        s.labels.push_back(segment::sliceLabels(*map, image.geometry, image.width, image.height));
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
    // Labels on top, as `lucent slice` and Slicer draw segmentations over the volumes; each
    // layer over the earlier ones.
    for (std::size_t i = 0; i < layers.segmentations.size() && i < samples.labels.size(); ++i) {
        if (samples.labels[i].size() != gray.size())
            continue;
        const SliceSegmentation& s = layers.segmentations[i];
        segment::drawLabels(rgb, width, height, samples.labels[i], s.colors, s.options);
    }
    return rgb;
}

}  // namespace lucent::viewer
