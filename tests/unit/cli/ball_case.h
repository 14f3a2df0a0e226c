// A labelled ball over a linear anatomy, written as NIfTI files, for the segmentation CLI tests.
#pragma once

#include <gtest/gtest.h>
#include <lucent/io/nifti.h>
#include <support/label_fixtures.h>
#include <support/test_support.h>

namespace lucent::cli_test {

constexpr double kRadiusMm = 15.0;

// An anatomy whose value is 100 + world x (mm), and a ball of label 3 in a rotated,
// anisotropic grid around `centre`.
struct BallCase {
    ::lucent::test::TempDir dir;
    Vec3d centre{4, -6, 10};
    std::filesystem::path anatomy = dir / "anatomy.nii";
    std::filesystem::path labels = dir / "labels.nii";

    BallCase() {
        VolumeGeometry g;
        g.dims = {64, 64, 64};
        g.spacingMm = {0.8, 0.8, 0.8};
        g.originMm = centre - Vec3d{25, 25, 25};
        Volume v = Volume::create(g, VoxelType::Float32).value();
        const Affine3 w = g.worldFromIndex();
        for (std::int64_t k = 0; k < 64; ++k)
            for (std::int64_t j = 0; j < 64; ++j)
                for (std::int64_t i = 0; i < 64; ++i)
                    v.setValue(i, j, k, 100 + w.apply({double(i), double(j), double(k)}).x);
        EXPECT_TRUE(io::writeNifti(v, anatomy));
        const auto grid = ::lucent::test::rotatedGrid(centre, 18, {0.6, 0.9, 1.2}, 25);
        EXPECT_TRUE(io::writeNifti(::lucent::test::ballLabels(grid, centre, kRadiusMm, 3), labels));
    }
};

}  // namespace lucent::cli_test
