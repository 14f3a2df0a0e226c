// The layers a slice view draws over its grey image, as `lucent slice` does: a fused overlay
// (a second volume in any grid, coloured by its map and range) blended first, the labels of a
// segmentation on top (filled at an opacity and/or outlined). The sources are shared (the
// three views and the reslice workers read the same volumes); the styles are values.
#pragma once

#include <lucent/mpr/reslice.h>
#include <lucent/overlay/colormap.h>
#include <lucent/segment/color_table.h>
#include <lucent/segment/label_map.h>
#include <lucent/segment/slice_overlay.h>
#include <lucent/volume/volume.h>

#include <cstdint>
#include <memory>
#include <vector>

namespace lucent::viewer {

struct SliceLayers {
    std::shared_ptr<const segment::LabelMap> labels;  // null: no segmentation
    segment::ColorTable colors;
    segment::SliceOverlayOptions segmentOptions;
    std::shared_ptr<const Volume> overlay;  // null: no overlay
    overlay::OverlayStyle overlayStyle;
    bool empty() const { return !labels && !overlay; }
};

// A resliced image with the layers' samples at its pixel centres (empty when a layer is absent),
// computed together so the worker thread does all the resampling.
struct SliceSamples {
    Result<mpr::SliceImage> slice = makeError(ErrorCode::InvalidArgument, "no slice");
    std::vector<std::uint16_t> labels;
    std::vector<float> overlay;
};

SliceSamples sampleSlice(const Volume& volume,
                         const mpr::Plane& plane,
                         const segment::LabelMap* labels,
                         const Volume* overlay);

// The RGB pixels (3 bytes each) of `gray` (width * height) with the layers' samples drawn:
// overlay, then labels. samples.slice is not read.
std::vector<std::uint8_t> composeLayers(const SliceSamples& samples,
                                        const std::vector<std::uint8_t>& gray,
                                        int width,
                                        int height,
                                        const SliceLayers& layers);

}  // namespace lucent::viewer
