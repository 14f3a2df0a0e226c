// What the front ends need from the readers to load without blocking or guessing: one DICOM
// file reads its series (or only itself), series listing reports progress and can be
// cancelled, a .nii.gz reports progress while it inflates, and reader options survive the
// string map scene files record.
#include <gtest/gtest.h>
#include <lucent/io/dicom.h>
#include <lucent/io/nifti.h>
#include <lucent/io/open.h>
#include <lucent/volume/phantom.h>

#include <algorithm>
#include <atomic>

#include "support/test_support.h"

namespace lucent::io {
namespace {

Volume phantom(Vec3i dims, double spacing) {
    HeadPhantomOptions o;
    o.dims = dims;
    o.spacingMm = {spacing, spacing, spacing};
    auto v = makeHeadPhantom(o);
    LUCENT_CHECK(v.has_value());
    return std::move(v).value();
}

TEST(SeriesOfAFile, OneFileReadsItsSeriesFromItsFolder) {
    test::TempDir tmp;
    ASSERT_TRUE(writeDicomSeries(phantom({20, 18, 9}, 2.0), tmp / "s").has_value());
    ASSERT_TRUE(
        writeDicomSeries(phantom({20, 18, 5}, 2.0), tmp / "s" / "below").has_value());  // not read
    auto v = readDicom(tmp / "s" / "IM00004.dcm");
    ASSERT_TRUE(v.has_value()) << v.error().describe();
    EXPECT_EQ(v->dims(), (Vec3i{20, 18, 9}));
    ASSERT_FALSE(v->info().notes.empty());
    EXPECT_NE(v->info().notes.back().find("series of 9 files"), std::string::npos)
        << v->info().notes.back();
    // The same through io::open, and the file alone with singleFile.
    ReadOptions single;
    single.singleFile = true;
    auto one = open(tmp / "s" / "IM00004.dcm", single);
    ASSERT_TRUE(one.has_value()) << one.error().describe();
    EXPECT_EQ(one->dims(), (Vec3i{20, 18, 1}));
    EXPECT_EQ(open(tmp / "s" / "IM00004.dcm")->dims().z, 9);
}

TEST(SeriesListing, ReportsProgressAndIsCancelled) {
    test::TempDir tmp;
    ASSERT_TRUE(writeDicomSeries(phantom({16, 16, 12}, 2.0), tmp / "a").has_value());
    ASSERT_TRUE(writeDicomSeries(phantom({16, 16, 6}, 2.0), tmp / "b").has_value());
    std::vector<double> seen;
    ReadOptions o;
    o.threads = 1;
    o.progress = [&](double f) {
        seen.push_back(f);
        return true;
    };
    auto listed = listDicomSeries(tmp.path(), o);
    ASSERT_TRUE(listed.has_value());
    EXPECT_EQ(listed->size(), 2u);
    ASSERT_EQ(seen.size(), 18u);  // one call per file
    EXPECT_DOUBLE_EQ(seen.back(), 1.0);
    std::atomic<int> calls{0};
    o.progress = [&](double) { return ++calls < 3; };  // cancel at the third file
    auto cancelled = listDicomSeries(tmp.path(), o);
    ASSERT_FALSE(cancelled.has_value());
    EXPECT_EQ(cancelled.error().code, ErrorCode::Cancelled);
    EXPECT_NE(cancelled.error().message.find("cancelled"), std::string::npos);
    EXPECT_LT(calls.load(), 18);
    // Reading a folder is cancelled during the scan too.
    o.progress = [](double) { return false; };
    auto read = readDicom(tmp.path(), o);
    ASSERT_FALSE(read.has_value());
    EXPECT_EQ(read.error().code, ErrorCode::Cancelled);
}

TEST(NiftiProgress, GzipInflateReportsProgressAndCancels) {
    test::TempDir tmp;
    const auto path = tmp / "v.nii.gz";
    ASSERT_TRUE(writeVolume(phantom({128, 128, 160}, 1.0), path).has_value());  // 5 MiB of int16
    std::vector<double> seen;
    ReadOptions o;
    o.progress = [&](double f) {
        seen.push_back(f);
        return true;
    };
    auto v = readNifti(path, o);
    ASSERT_TRUE(v.has_value()) << v.error().describe();
    ASSERT_GE(seen.size(), 2u);
    EXPECT_TRUE(std::any_of(seen.begin(), seen.end(), [](double f) { return f > 0 && f < 1; }));
    EXPECT_TRUE(std::is_sorted(seen.begin(), seen.end()));
    EXPECT_DOUBLE_EQ(seen.back(), 1.0);
    o.progress = [](double) { return false; };
    auto cancelled = readNifti(path, o);
    ASSERT_FALSE(cancelled.has_value());
    EXPECT_EQ(cancelled.error().code, ErrorCode::Cancelled);
}

TEST(NiftiProgress, UncompressedReadReportsProgress) {
    test::TempDir tmp;
    const auto path = tmp / "v.nii";
    ASSERT_TRUE(writeVolume(phantom({16, 16, 16}, 1.0), path).has_value());
    int calls = 0;
    ReadOptions o;
    o.progress = [&](double f) {
        ++calls;
        EXPECT_GT(f, 0);
        return true;
    };
    ASSERT_TRUE(readNifti(path, o).has_value());
    EXPECT_GE(calls, 1);
}

TEST(ReadOptionsMap, RoundTripsWhatScenesRecord) {
    ReadOptions o;
    o.seriesUid = "1.2.3.4";
    o.singleFile = true;
    o.spacingMm = Vec3d{0.5, 0.75, 2.5};
    o.stackOrientation = "PIL";
    o.flipSlices = true;
    o.rawDims = Vec3i{10, 20, 30};
    o.rawType = VoxelType::UInt16;
    o.rawEndian = Endian::Big;
    o.rawHeaderBytes = 352;
    const auto m = readOptionsToMap(o);
    EXPECT_EQ(m.at("series"), "1.2.3.4");
    EXPECT_EQ(m.at("spacing"), "0.5,0.75,2.5");
    EXPECT_EQ(m.at("rawDims"), "10,20,30");
    ReadOptions back;
    ASSERT_TRUE(applyReadOptionsMap(m, back).has_value());
    EXPECT_EQ(readOptionsToMap(back), m);
    EXPECT_EQ(*back.spacingMm, (Vec3d{0.5, 0.75, 2.5}));
    EXPECT_TRUE(readOptionsToMap(ReadOptions{}).empty());  // defaults are left out
    // The CLI's keys (`lucent render --save-scene`) read the same.
    ReadOptions cli;
    ASSERT_TRUE(
        applyReadOptionsMap({{"spacing", "1,1,2"}, {"flipSlices", "true"}, {"unknown", "x"}}, cli)
            .has_value());
    EXPECT_EQ(cli.spacingMm->z, 2);
    EXPECT_TRUE(cli.flipSlices);
    for (const auto& [k, v] : std::map<std::string, std::string>{{"spacing", "1,0,1"},
                                                                 {"spacing", "1,1"},
                                                                 {"rawDims", "1,2.5,3"},
                                                                 {"rawType", "int64"},
                                                                 {"endian", "middle"},
                                                                 {"singleFile", "yes"},
                                                                 {"rawHeaderBytes", "-1"}}) {
        ReadOptions bad;
        auto r = applyReadOptionsMap({{k, v}}, bad);
        ASSERT_FALSE(r.has_value()) << k << "=" << v;
        EXPECT_NE(r.error().message.find(k), std::string::npos);
    }
}

}  // namespace
}  // namespace lucent::io
