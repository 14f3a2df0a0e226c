#include <lucent/volume/sampling.h>

namespace lucent {

double sampleVolume(const Volume& volume, const Vec3d& pIndex, Interpolation mode) {
    return visitVoxels(volume, [&](auto span) {
        using T = typename decltype(span)::element_type;
        const GridSampler<std::remove_const_t<T>, double> s(span.data(), volume.dims());
        return s.sample(pIndex.x, pIndex.y, pIndex.z, mode);
    });
}

Vec3d gradientWorld(const Volume& volume, const Vec3d& pIndex) {
    const Vec3d gIndex = visitVoxels(volume, [&](auto span) {
        using T = typename decltype(span)::element_type;
        const GridSampler<std::remove_const_t<T>, double> s(span.data(), volume.dims());
        return s.gradientIndex(pIndex.x, pIndex.y, pIndex.z);
    });
    return GradientTransform::forGeometry(volume.geometry()).apply(gIndex);
}

}  // namespace lucent
