// The body of kernels_portable.cpp and kernels_avx2.cpp: the tracers of one instruction set
// (LUCENT_ISA), over every voxel type.
#include "render/ray_caster.h"

namespace lucent::render::LUCENT_ISA {
namespace {

template <class Real, class T, class Cls>
class Tracer final : public PixelTracer {
public:
    Tracer(const Prepared& prep, const T* data, const Cls& cls) : caster_(prep, data, cls) {}
    PixelOut trace(const Ray& ray,
                   double offset,
                   std::int64_t& samples,
                   float* extremeHint,
                   const PixelOut* seed) const override {
        return caster_.trace(ray, offset, samples, extremeHint, seed);
    }

private:
    RayCaster<Real, T, Cls> caster_;
};

template <class Real, class Cls>
std::unique_ptr<PixelTracer> tracerFor(const Prepared& prep,
                                       const Volume& volume,
                                       const Cls& cls) {
    return visitVoxels(volume, [&](auto span) -> std::unique_ptr<PixelTracer> {
        using T = std::remove_const_t<typename decltype(span)::element_type>;
        return std::make_unique<Tracer<Real, T, Cls>>(prep, span.data(), cls);
    });
}

}  // namespace

std::unique_ptr<PixelTracer> makeTracer(const Prepared& prep,
                                        const Volume& volume,
                                        const LutClassifier& cls) {
    return tracerFor<float>(prep, volume, cls);
}

std::unique_ptr<PixelTracer> makeTracer(const Prepared& prep,
                                        const Volume& volume,
                                        const ExactClassifier& cls) {
    return tracerFor<double>(prep, volume, cls);
}

}  // namespace lucent::render::LUCENT_ISA
