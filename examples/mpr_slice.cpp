// mpr_slice FILE OUT.png [axial|coronal|sagittal]: the middle slice in radiological
// orientation, windowed as Lucent's CLI windows it for the modality.
#include <lucent/lucent.h>

#include <cstdio>

#include "example_util.h"

int main(int argc, char** argv) {
    if (argc < 3 || argc > 4) {
        std::fprintf(stderr, "usage: mpr_slice FILE OUT.png [axial|coronal|sagittal]\n");
        return 1;
    }
    const auto orientation = lucent::mpr::orientationFromString(argc == 4 ? argv[3] : "axial");
    if (!orientation) {
        std::fprintf(stderr, "mpr_slice: unknown orientation '%s'\n", argv[3]);
        return 1;
    }
    const lucent::Volume volume = orExit(lucent::io::open(argv[1]));
    const auto plane = orExit(lucent::mpr::planeAtFraction(*orientation, volume.geometry(), 0.5));
    const auto slice = orExit(lucent::mpr::reslice(volume, plane));
    const lucent::ValueRange range = volume.range();
    const auto window =
        lucent::mpr::defaultWindowLevel(lucent::guessModality(volume, range), range);
    const auto grey = lucent::mpr::windowImage(slice, window);
    orExit(lucent::io::writePng(argv[2], slice.width, slice.height, 1, grey));
    std::printf("wrote %s (%dx%d, %.3g mm pixels)\n", argv[2], slice.width, slice.height,
                slice.geometry.pixelSpacingMm);
    return 0;
}
