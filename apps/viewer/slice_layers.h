// The layers a slice view draws over its grey image, as `lucent slice` does: a fused overlay
// (a second volume in any grid, coloured by its map and range) blended first, the labels of
// each segmentation on top, in order (later over earlier; filled at an opacity and/or
// outlined). The sources are shared (the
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
#include <string>
#include <vector>

namespace lucent::viewer {

// One label map with its look (the Layers panel edits the picked one).
struct SliceSegmentation {
    std::shared_ptr<const segment::LabelMap> labels;  // never null
    segment::ColorTable colors;
    segment::SliceOverlayOptions options;
    std::string name;  // the file's name, for the readout and the panel
};

struct SliceLayers {
    std::vector<SliceSegmentation> segmentations;  // drawn in order, later over earlier
    std::shared_ptr<const Volume> overlay;         // null: no overlay
    overlay::OverlayStyle overlayStyle;
    bool empty() const { return segmentations.empty() && !overlay; }
    // The label maps in drawing order (what the slices resample).
    std::vector<std::shared_ptr<const segment::LabelMap>> labelMaps() const;
};

// A resliced image with the layers' samples at its pixel centres (empty when a layer is absent),
// computed together so the worker thread does all the resampling.
struct SliceSamples {
    Result<mpr::SliceImage> slice = makeError(ErrorCode::InvalidArgument, "no slice");
    std::vector<std::vector<std::uint16_t>> labels;  // one per label map, in order
    std::vector<float> overlay;
};

// options: a thick slab's thickness and mode (the layers are sampled on its central plane).
SliceSamples sampleSlice(const Volume& volume,
                         const mpr::Plane& plane,
                         const std::vector<std::shared_ptr<const segment::LabelMap>>& labels,
                         const Volume* overlay,
                         const mpr::ResliceOptions& options = {});

// The RGB pixels (3 bytes each) of `gray` (width * height) with the layers' samples drawn:
// overlay, then labels. samples.slice is not read.
std::vector<std::uint8_t> composeLayers(const SliceSamples& samples,
                                        const std::vector<std::uint8_t>& gray,
                                        int width,
                                        int height,
                                        const SliceLayers& layers);

}  // namespace lucent::viewer
