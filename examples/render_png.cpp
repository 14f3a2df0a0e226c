// render_png FILE OUT.png [PRESET]: a shaded volume rendering, anterior view, 512 x 512, with
// the named preset or the one Lucent picks for the modality.
#include <lucent/lucent.h>

#include <cstdio>
#include <memory>

#include "example_util.h"

int main(int argc, char** argv) {
    if (argc < 3 || argc > 4) {
        std::fprintf(stderr, "usage: render_png FILE OUT.png [PRESET]\n");
        return 1;
    }
    auto volume = std::make_shared<const lucent::Volume>(orExit(lucent::io::open(argv[1])));
    lucent::render::RenderOptions options;
    if (argc == 4)
        options.preset = argv[3];
    const auto setup = orExit(lucent::render::buildScene(volume, options));
    const auto result = orExit(lucent::render::renderImage(setup.scene, setup.params));
    const auto& image = result.image;
    orExit(lucent::io::writePng(argv[2], image.width, image.height, 4, image.rgba));
    std::printf("wrote %s (%dx%d, preset %s)\n", argv[2], image.width, image.height,
                setup.presetName.c_str());
    return 0;
}
