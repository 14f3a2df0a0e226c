// `lucent slice ... --segmentation SEG`: the labels drawn over the windowed slice.
#pragma once

#include <lucent/mpr/reslice.h>

#include <cstdint>
#include <vector>

#include "segmentation_cli.h"

namespace lucent::cli {

// RGB pixels of `gray` (the windowed image) with the segmentation's labels drawn over it.
Result<std::vector<std::uint8_t>> drawSegmentsOnSlice(const SegmentDrawOptions& options,
                                                      const InputOptions& input,
                                                      const Volume& anatomy,
                                                      const mpr::SliceImage& image,
                                                      const std::vector<std::uint8_t>& gray);

}  // namespace lucent::cli
