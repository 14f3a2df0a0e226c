// Private to the render module: the instruction set the kernels of this translation unit are
// compiled for. The kernel headers (ray_caster.h and what it includes, simd_*.h) put their
// templates in namespace lucent::render::LUCENT_ISA, so that the portable and the AVX2
// instantiations never share a name (the linker would keep one copy). They are included only
// through kernels_portable.cpp and kernels_avx2.cpp (and the SIMD tests), which define
// LUCENT_ISA and LUCENT_ISA_AVX2 (#pragma GCC target does not define __AVX2__ in C++).
#pragma once

#if !defined(LUCENT_ISA) || !defined(LUCENT_ISA_AVX2)
#error "kernel headers are included through src/render/kernels_*.cpp (LUCENT_ISA undefined)"
#endif
