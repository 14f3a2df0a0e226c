// `lucent slice ... --overlay F --segmentation SEG`: the layers drawn over the windowed slice,
// the overlay first, the labels on top.
#pragma once

#include <lucent/mpr/reslice.h>

#include <cstdint>
#include <vector>

#include "overlay_cli.h"
#include "segmentation_cli.h"

namespace lucent::cli {

struct SliceLayers {
    OverlayOptions overlay;
    SegmentDrawOptions segments;
    bool given() const { return overlay.given() || segments.given(); }
};

// The layer options that need no file (opacity, the label list), checked before loading.
Result<void> checkSliceLayers(const SliceLayers& layers);

// RGB pixels of `gray` (the windowed image) with the layers drawn over it.
Result<std::vector<std::uint8_t>> drawLayersOnSlice(const SliceLayers& layers,
                                                    const InputOptions& input,
                                                    const Volume& anatomy,
                                                    const mpr::SliceImage& image,
                                                    const std::vector<std::uint8_t>& gray);

}  // namespace lucent::cli
