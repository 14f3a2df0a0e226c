// open_info FILE: reads any volume Lucent reads (DICOM folder or file, NIfTI, NRRD, MetaImage,
// OME-Zarr, image stack) and prints its grid, placement and value range.
#include <lucent/lucent.h>

#include <cstdio>

#include "example_util.h"

int main(int argc, char** argv) {
    if (argc != 2) {
        std::fprintf(stderr, "usage: open_info FILE\n");
        return 1;
    }
    const lucent::Volume volume = orExit(lucent::io::open(argv[1]));
    const auto& dims = volume.dims();
    const auto& spacing = volume.spacingMm();
    const auto& origin = volume.originMm();
    const lucent::ValueRange range = volume.range();
    std::printf("dims %d x %d x %d, %s\n", dims.x, dims.y, dims.z, lucent::toString(volume.type()));
    std::printf("spacing %.4g x %.4g x %.4g mm\n", spacing.x, spacing.y, spacing.z);
    std::printf("origin (LPS) %.4g, %.4g, %.4g mm\n", origin.x, origin.y, origin.z);
    std::printf("modality %s\n", lucent::guessModality(volume, range).describe().c_str());
    std::printf("values %g .. %g\n", range.min, range.max);
    return 0;
}
