// Private to the render module: the kernels over Lanes (lucent/volume/lane_kernels.inc) again
// inside this unit's kernel namespace, so that under kernels_avx2.cpp's #pragma GCC target they
// are compiled for AVX2 (templates keep the target of their definition, not of their use).
#pragma once

#include <lucent/volume/sampling.h>

#include "render/isa.h"

namespace lucent::render::LUCENT_ISA {
#include <lucent/volume/lane_kernels.inc>
}  // namespace lucent::render::LUCENT_ISA
