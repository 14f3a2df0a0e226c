// DICOM series from /work/shared/data: the Philips head phantom (even 1 mm stack), the GE head
// with gantry tilt and uneven gaps, and the small MR forearm series. Oracles are SOURCES.md
// figures and the original slices read one file at a time.
#include <gtest/gtest.h>
#include <lucent/io/dicom.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "support/test_support.h"

namespace lucent::io {
namespace {

namespace fs = std::filesystem;

TEST(DicomSeries, PhilipsHeadPhantom) {
    LUCENT_REQUIRE_DATA(dir, "ct_head_phantom_philips_1mm_dicom");
    std::vector<std::string> warnings;
    ReadOptions options;
    options.warn = [&](const std::string& w) { warnings.push_back(w); };
    double lastProgress = 0;
    options.progress = [&](double f) {
        EXPECT_GE(f, lastProgress);
        lastProgress = f;
        return true;
    };
    auto vol = readDicom(dir, options);
    ASSERT_TRUE(vol) << vol.error().describe();
    // SOURCES.md: 512x512x140, 0.451171875 mm pixels, 1.000 mm steps, z 694.21 ... 833.21,
    // IOP 1\0\0\0\1\0, HU = v - 1024 -> -1024 ... 1033, int16.
    EXPECT_EQ(vol->dims(), (Vec3i{512, 512, 140}));
    EXPECT_NEAR(vol->spacingMm().x, 0.451171875, 1e-6);
    EXPECT_NEAR(vol->spacingMm().y, 0.451171875, 1e-6);
    EXPECT_NEAR(vol->spacingMm().z, 1.0, 1e-6);
    EXPECT_NEAR(vol->originMm().z, 694.21, 0.01);
    EXPECT_EQ(vol->direction(), Mat3::identity());
    EXPECT_EQ(vol->type(), VoxelType::Int16);
    const ValueRange r = vol->range();
    EXPECT_EQ(r.min, -1024);
    EXPECT_EQ(r.max, 1033);
    EXPECT_EQ(vol->info().modality, "CT");
    EXPECT_EQ(vol->info().sourceFormat, "dicom");
    EXPECT_FALSE(vol->info().seriesInstanceUid.empty());
    EXPECT_TRUE(vol->info().notes.empty());
    EXPECT_TRUE(warnings.empty()) << warnings.front();
    EXPECT_DOUBLE_EQ(lastProgress, 1.0);
    // Air in the corner, and the skull shell crossed by the middle row of the middle slice.
    EXPECT_LE(vol->value(0, 0, 70), -900);
    double rowMax = -2000;
    for (std::int64_t i = 0; i < 512; ++i) rowMax = std::max(rowMax, vol->value(i, 256, 70));
    EXPECT_GT(rowMax, 300);

    // DIRFILE, LICENSE and README are skipped: one series of 140 images.
    auto list = listDicomSeries(dir);
    ASSERT_TRUE(list) << list.error().describe();
    ASSERT_EQ(list->size(), 1u);
    EXPECT_EQ(list->front().imageCount, 140);
    EXPECT_EQ(list->front().modality, "CT");
}

TEST(DicomSeries, PhilipsHeadPhantomSameBytesOnOneAndTwoThreads) {
    LUCENT_REQUIRE_DATA(dir, "ct_head_phantom_philips_1mm_dicom");
    std::vector<std::vector<std::byte>> results;
    for (int threads : {1, 2}) {
        ReadOptions options;
        options.threads = threads;
        const auto t0 = std::chrono::steady_clock::now();
        auto vol = readDicom(dir, options);
        const double ms =
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
                .count();
        ASSERT_TRUE(vol) << vol.error().describe();
        std::printf("load 512x512x140 with %d thread(s): %.0f ms\n", threads, ms);
        results.emplace_back(vol->bytes().begin(), vol->bytes().end());
    }
    EXPECT_TRUE(results[0] == results[1]);
}

// Centroid (LPS mm) of voxels above `hu` whose position along `normal` is in [lo, hi].
struct Centroid {
    Vec3d sum{0, 0, 0};
    double n = 0;
    Vec3d mean() const { return sum / n; }
};

void accumulateBone(const Volume& v, const Vec3d& normal, double lo, double hi, Centroid& c) {
    const Affine3 w = v.worldFromIndex();
    for (std::int64_t k = 0; k < v.dims().z; ++k) {
        for (std::int64_t j = 0; j < v.dims().y; ++j) {
            for (std::int64_t i = 0; i < v.dims().x; ++i) {
                if (v.value(i, j, k) <= 300)
                    continue;
                const Vec3d p = w.apply({double(i), double(j), double(k)});
                const double a = dot(p, normal);
                if (a < lo || a > hi)
                    continue;
                c.sum += p;
                c.n += 1;
            }
        }
    }
}

TEST(DicomSeries, GeGantryTiltIsResampledNotSheared) {
    LUCENT_REQUIRE_DATA(dir, "ct_head_gantry_tilt_ge_dicom");
    std::vector<std::string> warnings;
    ReadOptions options;
    options.warn = [&](const std::string& w) { warnings.push_back(w); };
    auto vol = readDicom(dir, options);
    ASSERT_TRUE(vol) << vol.error().describe();
    EXPECT_EQ(vol->dims().x, 512);
    EXPECT_EQ(vol->dims().y, 512);
    EXPECT_EQ(vol->type(), VoxelType::Int16);
    EXPECT_EQ(vol->info().modality, "CT");
    bool tiltNote = false;
    for (const auto& n : vol->info().notes) {
        std::printf("note: %s\n", n.c_str());
        if (n.find("gantry tilt 18.5 deg") != std::string::npos)
            tiltNote = true;
    }
    EXPECT_TRUE(tiltNote);
    bool unevenWarning = false;
    for (const auto& w : warnings) {
        std::printf("warning: %s\n", w.c_str());
        if (w.find("uneven") != std::string::npos &&
            w.find("ct_head_gantry_tilt_ge_dicom") != std::string::npos) {
            unevenWarning = true;
        }
    }
    EXPECT_TRUE(unevenWarning);
    // The grid is orthogonal: i = row (1,0,0), j = column (0,0.94832,-0.31730), k = normal.
    const Vec3d normal = vol->direction().col(2);
    EXPECT_NEAR(dot(vol->direction().col(0), normal), 0.0, 1e-9);
    EXPECT_NEAR(dot(vol->direction().col(1), normal), 0.0, 1e-9);
    EXPECT_NEAR(vol->direction().col(1).y, 0.9483237, 1e-6);
    EXPECT_NEAR(normal.y, 0.3173047, 1e-6);

    // Oracle: the original slices, each read on its own (a single slice is never resampled)
    // and placed at its own ImagePositionPatient. Compare bone centroids in a low and a high
    // slab along the normal. Naive stacking would shift slice content along the column
    // direction by tan(18.5 deg) x height: at 100 mm up that is 33 mm, 32 mm in y.
    for (const auto& [lo, hi] : {std::pair{10.0, 50.0}, std::pair{90.0, 130.0}}) {
        Centroid truth, result;
        double base = 0;
        for (int n = 1; n <= 28; ++n) {
            char name[16];
            std::snprintf(name, sizeof(name), "%02d.dcm", n);
            auto slice = readDicom(dir / name);
            ASSERT_TRUE(slice) << slice.error().describe();
            if (n == 1)
                base = dot(slice->originMm(), normal);
            accumulateBone(*slice, normal, base + lo, base + hi, truth);
        }
        accumulateBone(*vol, normal, base + lo, base + hi, result);
        ASSERT_GT(truth.n, 1000);
        ASSERT_GT(result.n, 1000);
        const Vec3d t = truth.mean(), r = result.mean();
        std::printf(
            "slab %.0f..%.0f mm: bone centroid truth (%.1f, %.1f, %.1f), result (%.1f, %.1f, "
            "%.1f)\n",
            lo, hi, t.x, t.y, t.z, r.x, r.y, r.z);
        EXPECT_NEAR(r.x, t.x, 3.0);
        EXPECT_NEAR(r.y, t.y, 3.0);
        EXPECT_NEAR(r.z, t.z, 3.0);
    }
}

TEST(DicomSeries, GeUnevenSlicesRefusedWhenAsked) {
    LUCENT_REQUIRE_DATA(dir, "ct_head_gantry_tilt_ge_dicom");
    ReadOptions options;
    options.unevenSlices = UnevenSlicePolicy::Refuse;
    auto vol = readDicom(dir, options);
    ASSERT_FALSE(vol);
    EXPECT_EQ(vol.error().code, ErrorCode::Unsupported);
    EXPECT_NE(vol.error().message.find("uneven"), std::string::npos) << vol.error().describe();
}

TEST(DicomSeries, MrForearm) {
    LUCENT_REQUIRE_DATA(dir, "mr_dicom_forearm_cptac_sar_vtk");
    auto vol = readDicom(dir);
    ASSERT_TRUE(vol) << vol.error().describe();
    // SOURCES.md: 512x512x3, 0.9765625 mm pixels, 12 mm steps, uint16 0 ... 346, MR.
    EXPECT_EQ(vol->dims(), (Vec3i{512, 512, 3}));
    EXPECT_NEAR(vol->spacingMm().x, 0.9765625, 1e-6);
    EXPECT_NEAR(vol->spacingMm().y, 0.9765625, 1e-6);
    EXPECT_NEAR(vol->spacingMm().z, 12.0, 1e-3);
    EXPECT_EQ(vol->type(), VoxelType::UInt16);
    EXPECT_EQ(vol->range().min, 0);
    EXPECT_EQ(vol->range().max, 346);
    EXPECT_EQ(vol->info().modality, "MR");
}

}  // namespace
}  // namespace lucent::io
