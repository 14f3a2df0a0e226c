// `lucent surface INPUT --segmentation SEG -o FOLDER`: one mesh per label, named after it.
#pragma once

#include "segmentation_cli.h"
#include "surface_common.h"

namespace lucent::cli {

// Writes FOLDER/<label>_<name>.<ext> for every (shown) label and prints one line per mesh.
int runSegmentSurfaces(const SurfaceOptions& options);

}  // namespace lucent::cli
