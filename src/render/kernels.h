// Private to the render module: the ray kernels behind one interface, compiled once per
// instruction set (kernels_portable.cpp for any CPU, kernels_avx2.cpp with AVX2 and FMA) and
// chosen per frame: AVX2 where the CPU has it and RenderParams::simd is on, else portable.
#pragma once

#include <lucent/render/camera.h>
#include <lucent/volume/volume.h>

#include <cstdint>
#include <memory>

#include "render/classifiers.h"
#include "render/prepared.h"

namespace lucent::render {

// One frame's ray caster (RayCaster<Real, T, Cls> for the volume's voxel type).
class PixelTracer {
public:
    virtual ~PixelTracer() = default;
    // extremeHint (MIP / MinIP, may be null) and seed (out-of-core blocks): RayCaster::trace's.
    virtual PixelOut trace(const Ray& ray,
                           double offset,
                           std::int64_t& samples,
                           float* extremeHint,
                           const PixelOut* seed = nullptr) const = 0;
};

// Float renders (baked table) and the double reference (exact transfer functions).
#define LUCENT_DECLARE_TRACERS(isa)                                      \
    namespace isa {                                                      \
    std::unique_ptr<PixelTracer> makeTracer(const Prepared& prep,        \
                                            const Volume& volume,        \
                                            const LutClassifier& cls);   \
    std::unique_ptr<PixelTracer> makeTracer(const Prepared& prep,        \
                                            const Volume& volume,        \
                                            const ExactClassifier& cls); \
    }
LUCENT_DECLARE_TRACERS(portable)
#if defined(__x86_64__)
LUCENT_DECLARE_TRACERS(avx2)
#endif
#undef LUCENT_DECLARE_TRACERS

// The CPU runs the AVX2 kernels (AVX2 and FMA; checked once).
bool cpuHasAvx2();

// Whether the SIMD kernels address every volume per chunk of samples, as they must those of
// 2^32 voxels or more (simd_filter.h): for tests on small volumes. Set it between frames.
bool simdPerChunkAddressing();
void setSimdPerChunkAddressing(bool always);

// The AVX2 kernels when simd and the CPU has them, else the portable ones.
template <class Cls>
std::unique_ptr<PixelTracer> makeTracer(const Prepared& prep,
                                        const Volume& volume,
                                        const Cls& cls,
                                        bool simd) {
#if defined(__x86_64__)
    if (simd && cpuHasAvx2())
        return avx2::makeTracer(prep, volume, cls);
#endif
    return portable::makeTracer(prep, volume, cls);
}

}  // namespace lucent::render
