// isosurface_stl FILE ISO OUT.stl: the surface where the volume crosses ISO (HU for CT), as a
// binary STL in LPS millimetres.
#include <lucent/lucent.h>

#include <cstdio>
#include <cstdlib>

#include "example_util.h"

int main(int argc, char** argv) {
    char* end = nullptr;
    const double iso = argc == 4 ? std::strtod(argv[2], &end) : 0;
    if (argc != 4 || end == argv[2] || *end != '\0') {
        std::fprintf(stderr, "usage: isosurface_stl FILE ISO OUT.stl\n");
        return 1;
    }
    const lucent::Volume volume = orExit(lucent::io::open(argv[1]));
    lucent::surface::IsosurfaceOptions options;
    options.iso = iso;
    const auto mesh = orExit(lucent::surface::extractIsosurface(volume, options));
    orExit(lucent::surface::writeStl(mesh, argv[3]));
    std::printf("wrote %s (%zu triangles)\n", argv[3], mesh.triangleCount());
    return 0;
}
