// Run-time dispatch of the kernels (src/render/kernels.h): RenderParams::simd = false forces the
// portable kernels, otherwise the AVX2 ones run where the CPU has them. Without SIMD kernels
// for the voxel type (8-bit, float) the two are the same scalar code compiled for two
// instruction sets, the AVX2 one contracting multiply-adds into FMAs (CMakeLists.txt): equal up
// to float rounding, which these renders' bytes do not show; for
// 16-bit voxels the AVX2 filter and shader agree with the portable kernels within the SIMD
// tolerance (Simd.KernelsMatchTheScalarOracle).
#include <gtest/gtest.h>
#include <lucent/render/render_options.h>
#include <lucent/render/renderer.h>
#include <lucent/volume/phantom.h>

#include <algorithm>
#include <cstdlib>
#include <memory>

#include "render/kernels.h"
#include "render_test_util.h"

namespace lucent::render {
namespace {

std::shared_ptr<const Volume> headAs(VoxelType type) {
    HeadPhantomOptions o;
    o.dims = {60, 70, 50};
    o.spacingMm = {3.0, 3.0, 3.5};
    const Volume head = makeHeadPhantom(o).value();
    auto v = Volume::create(head.geometry(), type).value();
    auto src = head.voxels<std::int16_t>();
    visitVoxels(v, [&](auto span) {
        using T = std::remove_const_t<typename decltype(span)::element_type>;
        auto* dst = const_cast<T*>(span.data());
        for (std::size_t i = 0; i < src.size(); ++i) {
            // 8 bits: -1000 .. 1550 HU scaled into 0 .. 255.
            dst[i] = sizeof(T) == 1 ? T(std::clamp((int(src[i]) + 1000) / 10, 0, 255)) : T(src[i]);
        }
    });
    return std::make_shared<const Volume>(std::move(v));
}

RenderOptions options(const char* preset, const char* mode, double azimuth) {
    RenderOptions o;
    o.preset = preset;
    o.mode = renderModeFromString(mode);
    o.width = o.height = 64;
    o.azimuthDeg = azimuth;
    o.elevationDeg = 20;
    return o;
}

int worstLevel(const Image& a, const Image& b) {
    int worst = 0;
    for (std::size_t i = 0; i < a.rgba.size(); ++i)
        worst = std::max(worst, std::abs(int(a.rgba[i]) - int(b.rgba[i])));
    return worst;
}

TEST(KernelDispatch, ReportsTheCpu) {
#if defined(__x86_64__)
    EXPECT_EQ(cpuHasAvx2(), __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma"));
#else
    EXPECT_FALSE(cpuHasAvx2());
#endif
    if (!cpuHasAvx2())
        GTEST_SKIP() << "no AVX2: both settings run the portable kernels";
}

TEST(KernelDispatch, ScalarKernelsAreByteIdenticalOnBothInstructionSets) {
    for (const VoxelType type : {VoxelType::UInt8, VoxelType::Float32}) {
        const auto volume = headAs(type);
        const char* preset = type == VoxelType::UInt8 ? "mr-default" : "ct-skin-bone";
        for (const char* mode : {"composite", "mip", "minip", "average", "isosurface"}) {
            auto setup = buildScene(volume, options(preset, mode, 30)).value();
            const auto dispatched = renderImage(setup.scene, setup.params).value();
            setup.params.simd = false;
            const auto portable = renderImage(setup.scene, setup.params).value();
            EXPECT_EQ(dispatched.image.rgba, portable.image.rgba)
                << mode << " voxel type " << int(type);
        }
    }
}

TEST(KernelDispatch, PortableKernelsMatchTheAvx2OnesWithinTolerance) {
    const auto volume = headAs(VoxelType::Int16);
    for (const char* preset : {"ct-bone", "ct-skin-bone"}) {
        for (const char* mode : {"composite", "mip", "isosurface"}) {
            for (double az : {0.0, 55.0}) {
                auto setup = buildScene(volume, options(preset, mode, az)).value();
                const auto dispatched = renderImage(setup.scene, setup.params).value();
                setup.params.simd = false;
                const auto portable = renderImage(setup.scene, setup.params).value();
                EXPECT_LE(worstLevel(dispatched.image, portable.image), 2)
                    << preset << " " << mode << " azimuth " << az;
                EXPECT_GE(testutil::psnr(dispatched.image, portable.image), 50.0)
                    << preset << " " << mode << " azimuth " << az;
            }
        }
    }
}

}  // namespace
}  // namespace lucent::render
