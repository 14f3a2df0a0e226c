// The reconstruction of the shared spine-phantom sequence against PLUS's own outputs: the same
// grid, and values that correlate with PLUS's over the voxels either fills.
#include <gtest/gtest.h>
#include <lucent/io/open.h>
#include <lucent/ultrasound/frame_placement.h>
#include <lucent/ultrasound/plus_config.h>
#include <lucent/ultrasound/reconstruction.h>
#include <lucent/ultrasound/tracked_sequence.h>

#include <cmath>

#include "support/test_support.h"

namespace lucent::ultrasound {
namespace {

Reconstruction reconstructWith(const std::filesystem::path& folder, const std::string& config) {
    auto seq = readTrackedSequence(folder / "SpinePhantomFreehand.igs.mha");
    EXPECT_TRUE(seq) << seq.error().message;
    auto plus =
        readPlusConfig(folder / ("PlusDeviceSet_VolumeReconstructionOnly_" + config + ".xml"));
    EXPECT_TRUE(plus) << plus.error().message;
    auto placed = placeFrames(*seq, plus->coordinateDefinitions, "Image", "Reference");
    EXPECT_TRUE(placed) << placed.error().message;
    EXPECT_EQ(placed->frames.size(), 21u);
    auto rec = reconstructVolume(*seq->images, placed->frames, plus->reconstruction);
    EXPECT_TRUE(rec) << rec.error().message;
    return std::move(*rec);
}

// Pearson correlation over the voxels non-zero in either volume, over the first `slices`.
double correlationWhereFilled(const Volume& a, const Volume& b, std::int64_t slices) {
    double n = 0, sa = 0, sb = 0, saa = 0, sbb = 0, sab = 0;
    for (std::int64_t k = 0; k < slices; ++k) {
        for (std::int64_t j = 0; j < a.dims().y; ++j) {
            for (std::int64_t i = 0; i < a.dims().x; ++i) {
                const double x = a.value(i, j, k), y = b.value(i, j, k);
                if (x == 0 && y == 0)
                    continue;
                n += 1;
                sa += x;
                sb += y;
                saa += x * x;
                sbb += y * y;
                sab += x * y;
            }
        }
    }
    const double cov = sab / n - sa / n * sb / n;
    return cov / std::sqrt((saa / n - sa / n * sa / n) * (sbb / n - sb / n * sb / n));
}

void expectSameGrid(const Volume& ours, const Volume& plus, std::int64_t sliceDifference = 0) {
    EXPECT_EQ(ours.dims().x, plus.dims().x);
    EXPECT_EQ(ours.dims().y, plus.dims().y);
    EXPECT_EQ(ours.dims().z, plus.dims().z + sliceDifference);
    for (int a = 0; a < 3; ++a) {
        EXPECT_NEAR(ours.originMm()[a], plus.originMm()[a], 0.5 * plus.spacingMm()[a]) << a;
        EXPECT_DOUBLE_EQ(ours.spacingMm()[a], plus.spacingMm()[a]);
    }
}

TEST(PlusBaseline, LinearMaximumMatchesLnmaxi) {
    LUCENT_REQUIRE_DATA(folder, "us_freehand_spine_plus");
    const Reconstruction rec = reconstructWith(folder, "SpinePhantom_LN_MAXI");
    auto plus = io::open(folder / "vtkVolumeReconstructorTestLNMAXIvolumeRef.mha");
    ASSERT_TRUE(plus) << plus.error().message;
    expectSameGrid(rec.volume, *plus);
    const double r = correlationWhereFilled(rec.volume, *plus, plus->dims().z);
    EXPECT_GE(r, 0.98);
    RecordProperty("correlation", std::to_string(r));
}

TEST(PlusBaseline, NearestMeanWithSticksMatchesNnmean) {
    LUCENT_REQUIRE_DATA(folder, "us_freehand_spine_plus");
    LUCENT_REQUIRE_DATA(older, "us_3d_spine_phantom_plus");
    const Reconstruction rec = reconstructWith(folder, "SpinePhantom_NN_MEAN");
    EXPECT_GT(rec.holeFilledVoxels, 0);
    auto plus = io::open(older / "vtkVolumeReconstructorTestNNMEANvolumeRef.mha");
    ASSERT_TRUE(plus) << plus.error().message;
    expectSameGrid(rec.volume, *plus);
    const double r = correlationWhereFilled(rec.volume, *plus, plus->dims().z);
    EXPECT_GE(r, 0.95);
    RecordProperty("correlation", std::to_string(r));
    // The 2013 reconstruction of the same sequence rounded the extent down: one slice fewer.
    auto old = io::open(older / "SpinePhantomFreehandReconstructed.mha");
    ASSERT_TRUE(old) << old.error().message;
    expectSameGrid(rec.volume, *old, 1);
    EXPECT_GE(correlationWhereFilled(rec.volume, *old, old->dims().z), 0.95);
}

}  // namespace
}  // namespace lucent::ultrasound
