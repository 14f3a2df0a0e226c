// The kernels for CPUs with AVX2 and FMA (run only where cpuHasAvx2()). The unit is compiled
// for the baseline like the rest of the library; only the code after the pragma targets AVX2.
// Everything the portable units share with it (the standard library, the public headers, the
// render module's own) is included first, so that its inline functions and templates keep the
// baseline instruction set wherever the linker takes their one copy from. The unit contracts
// a * b + c into FMAs (-ffp-contract=fast, CMakeLists.txt), as before the dispatch.
#if defined(__x86_64__)
#include <immintrin.h>
#include <lucent/core/math.h>
#include <lucent/render/renderer.h>
#include <lucent/render/scene.h>
#include <lucent/transfer/appearance.h>
#include <lucent/transfer/lookup_table.h>
#include <lucent/volume/min_max_grid.h>
#include <lucent/volume/sampling.h>
#include <lucent/volume/volume.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <type_traits>
#include <utility>
#include <vector>

#include "render/appearance_tables.h"
#include "render/brick_walk.h"
#include "render/bricked_voxels.h"
#include "render/classifiers.h"
#include "render/kernels.h"
#include "render/prepared.h"

#pragma GCC push_options
#pragma GCC target("avx2,fma,f16c")
#define LUCENT_ISA avx2
#define LUCENT_ISA_AVX2 1
#include "render/kernels.inc"
#pragma GCC pop_options
#endif
