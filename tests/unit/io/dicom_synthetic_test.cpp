// Synthetic DICOM series written with writeDicomSeries and read back: geometry round trip,
// ordering by position (not file name), missing slices, several series, bad input.
#include <gtest/gtest.h>
#include <lucent/io/dicom.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <random>

#include "support/test_support.h"

namespace lucent::io {
namespace {

namespace fs = std::filesystem;

Mat3 obliqueDirection() {
    // Rotation about z by 30 deg, then about x by 20 deg (right-handed, orthonormal).
    const double a = 30 * M_PI / 180, b = 20 * M_PI / 180;
    Mat3 rz =
        Mat3::fromColumns({std::cos(a), std::sin(a), 0}, {-std::sin(a), std::cos(a), 0}, {0, 0, 1});
    Mat3 rx =
        Mat3::fromColumns({1, 0, 0}, {0, std::cos(b), std::sin(b)}, {0, -std::sin(b), std::cos(b)});
    return rx * rz;
}

// Values linear in k, so linear interpolation along k reproduces a missing slice exactly.
Volume makeVolume(Vec3i dims, const Mat3& direction, VoxelType type = VoxelType::Int16) {
    VolumeGeometry g;
    g.dims = dims;
    g.spacingMm = {0.7, 0.9, 1.25};
    g.originMm = {10.5, -20.25, 30.125};
    g.direction = direction;
    auto v = Volume::create(g, type);
    LUCENT_CHECK(v.has_value());
    for (std::int64_t k = 0; k < dims.z; ++k) {
        for (std::int64_t j = 0; j < dims.y; ++j) {
            for (std::int64_t i = 0; i < dims.x; ++i) {
                const double value = type == VoxelType::UInt8 ? double(i + 3 * j + 10 * k)
                                                              : double(i + 10 * j + 100 * k - 300);
                v->setValue(i, j, k, value);
            }
        }
    }
    v->info().modality = "CT";
    return std::move(v).value();
}

void expectSameGeometry(const Volume& a, const Volume& b) {
    EXPECT_EQ(a.dims(), b.dims());
    for (int c = 0; c < 3; ++c) {
        EXPECT_NEAR(a.spacingMm()[c], b.spacingMm()[c], 1e-4) << c;
        EXPECT_NEAR(a.originMm()[c], b.originMm()[c], 1e-4) << c;
        for (int r = 0; r < 3; ++r) EXPECT_NEAR(a.direction().m[r][c], b.direction().m[r][c], 1e-4);
    }
}

void expectSameValues(const Volume& a, const Volume& b) {
    ASSERT_EQ(a.dims(), b.dims());
    for (std::int64_t k = 0; k < a.dims().z; ++k)
        for (std::int64_t j = 0; j < a.dims().y; ++j)
            for (std::int64_t i = 0; i < a.dims().x; ++i)
                ASSERT_EQ(a.value(i, j, k), b.value(i, j, k)) << i << "," << j << "," << k;
}

std::vector<fs::path> filesIn(const fs::path& dir) {
    std::vector<fs::path> out;
    for (const auto& e : fs::directory_iterator(dir)) out.push_back(e.path());
    std::sort(out.begin(), out.end());
    return out;
}

TEST(DicomSynthetic, ObliqueRoundTrip) {
    test::TempDir tmp;
    const Volume original = makeVolume({5, 4, 6}, obliqueDirection());
    ASSERT_TRUE(writeDicomSeries(original, tmp.path()));
    EXPECT_EQ(filesIn(tmp.path()).size(), 6u);
    auto back = readDicom(tmp.path());
    ASSERT_TRUE(back) << back.error().describe();
    expectSameGeometry(original, *back);
    expectSameValues(original, *back);
    EXPECT_EQ(back->type(), VoxelType::Int16);
    EXPECT_EQ(back->info().modality, "CT");
    EXPECT_TRUE(back->info().notes.empty());
}

TEST(DicomSynthetic, RasLikeAndUnsignedTypesRoundTrip) {
    const Mat3 ras = Mat3::fromColumns({-1, 0, 0}, {0, -1, 0}, {0, 0, 1});
    for (VoxelType type : {VoxelType::UInt8, VoxelType::UInt16, VoxelType::Int16}) {
        test::TempDir tmp;
        Volume original =
            makeVolume({3, 4, 3}, ras, type == VoxelType::UInt16 ? VoxelType::UInt16 : type);
        if (type == VoxelType::UInt16)
            original.setValue(0, 0, 0, 60000);
        if (type == VoxelType::UInt16)
            original.setValue(1, 0, 0, 0);
        original.info().modality = "MR";
        ASSERT_TRUE(writeDicomSeries(original, tmp.path()));
        auto back = readDicom(tmp.path());
        ASSERT_TRUE(back) << back.error().describe();
        expectSameGeometry(original, *back);
        expectSameValues(original, *back);
        EXPECT_EQ(back->type(), type) << toString(type);
        EXPECT_EQ(back->info().modality, "MR");
    }
}

TEST(DicomSynthetic, FloatVolumeIsScaledIntoInt16) {
    test::TempDir tmp;
    Volume original = makeVolume({4, 4, 3}, Mat3::identity(), VoxelType::Float32);
    original.setValue(1, 1, 1, 0.123456);
    ASSERT_TRUE(writeDicomSeries(original, tmp.path()));
    auto back = readDicom(tmp.path());
    ASSERT_TRUE(back) << back.error().describe();
    expectSameGeometry(original, *back);
    const double step = (original.range().max - original.range().min) / 65534.0;
    for (std::int64_t k = 0; k < 3; ++k)
        for (std::int64_t j = 0; j < 4; ++j)
            for (std::int64_t i = 0; i < 4; ++i)
                EXPECT_NEAR(back->value(i, j, k), original.value(i, j, k), step);
}

TEST(DicomSynthetic, ShuffledNamesStillSortByPosition) {
    test::TempDir tmp;
    const Volume original = makeVolume({4, 3, 7}, obliqueDirection());
    const fs::path series = tmp / "series";
    ASSERT_TRUE(writeDicomSeries(original, series));
    // Rename to names whose order is a shuffle of the slice order, without extension; the
    // InstanceNumbers no longer match either order.
    std::vector<fs::path> files = filesIn(series);
    std::vector<int> perm(files.size());
    for (std::size_t i = 0; i < perm.size(); ++i) perm[i] = int(i);
    std::mt19937 rng(7);
    std::shuffle(perm.begin(), perm.end(), rng);
    const fs::path shuffled = tmp / "shuffled";
    fs::create_directories(shuffled / "sub");
    for (std::size_t i = 0; i < files.size(); ++i) {
        // Half of them in a sub-folder: the scan is recursive.
        fs::copy_file(files[i],
                      shuffled / (i % 2 ? "sub" : "") / ("img" + std::to_string(perm[i])));
    }
    std::ofstream(shuffled / "README.txt") << "not an image\n";
    auto back = readDicom(shuffled);
    ASSERT_TRUE(back) << back.error().describe();
    expectSameGeometry(original, *back);
    expectSameValues(original, *back);
}

TEST(DicomSynthetic, MissingSliceIsDetected) {
    test::TempDir tmp;
    const Volume original = makeVolume({4, 3, 6}, obliqueDirection());
    ASSERT_TRUE(writeDicomSeries(original, tmp.path()));
    fs::remove(filesIn(tmp.path())[3]);  // IM00004: slice k = 3
    std::vector<std::string> warnings;
    ReadOptions options;
    options.warn = [&](const std::string& w) { warnings.push_back(w); };
    auto back = readDicom(tmp.path(), options);
    ASSERT_TRUE(back) << back.error().describe();
    // Resampled onto the regular 1.25 mm grid: six slices again; values are linear in k, so
    // the interpolated slice equals the one removed.
    expectSameGeometry(original, *back);
    expectSameValues(original, *back);
    ASSERT_EQ(warnings.size(), 1u);
    EXPECT_NE(warnings[0].find(tmp.path().string()), std::string::npos) << warnings[0];
    EXPECT_NE(warnings[0].find("from 1.250 to 2.500 mm"), std::string::npos) << warnings[0];

    options.unevenSlices = UnevenSlicePolicy::Refuse;
    auto refused = readDicom(tmp.path(), options);
    ASSERT_FALSE(refused);
    EXPECT_EQ(refused.error().code, ErrorCode::Unsupported);
    EXPECT_NE(refused.error().message.find("uneven"), std::string::npos);
}

TEST(DicomSynthetic, TwoSeriesPickTheBiggerAndListBoth) {
    test::TempDir tmp;
    const Volume big = makeVolume({4, 3, 6}, Mat3::identity());
    const Volume small = makeVolume({3, 3, 3}, obliqueDirection());
    ASSERT_TRUE(writeDicomSeries(big, tmp / "a"));
    ASSERT_TRUE(writeDicomSeries(small, tmp / "b"));
    auto list = listDicomSeries(tmp.path());
    ASSERT_TRUE(list) << list.error().describe();
    ASSERT_EQ(list->size(), 2u);
    EXPECT_EQ((*list)[0].imageCount, 6);
    EXPECT_EQ((*list)[1].imageCount, 3);
    EXPECT_EQ((*list)[1].rows, 3);
    std::vector<std::string> warnings;
    ReadOptions options;
    options.warn = [&](const std::string& w) { warnings.push_back(w); };
    auto picked = readDicom(tmp.path(), options);
    ASSERT_TRUE(picked) << picked.error().describe();
    EXPECT_EQ(picked->dims(), big.dims());
    EXPECT_EQ(picked->info().seriesInstanceUid, (*list)[0].seriesInstanceUid);
    EXPECT_EQ(warnings.size(), 1u);

    options.seriesUid = (*list)[1].seriesInstanceUid;
    auto chosen = readDicom(tmp.path(), options);
    ASSERT_TRUE(chosen) << chosen.error().describe();
    expectSameValues(small, *chosen);

    options.seriesUid = "1.2.3.4.5";
    auto unknown = readDicom(tmp.path(), options);
    ASSERT_FALSE(unknown);
    EXPECT_EQ(unknown.error().code, ErrorCode::InvalidArgument);
    EXPECT_NE(unknown.error().message.find((*list)[0].seriesInstanceUid), std::string::npos);
    EXPECT_NE(unknown.error().message.find((*list)[1].seriesInstanceUid), std::string::npos);
}

TEST(DicomSynthetic, DuplicatePositionsAreAnError) {
    test::TempDir tmp;
    ASSERT_TRUE(writeDicomSeries(makeVolume({3, 3, 3}, Mat3::identity()), tmp.path()));
    fs::copy_file(filesIn(tmp.path())[1], tmp / "copy");
    auto r = readDicom(tmp.path());
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().code, ErrorCode::Unsupported);
    EXPECT_NE(r.error().message.find("same position"), std::string::npos) << r.error().describe();
}

TEST(DicomSynthetic, BadInputGivesClearErrors) {
    test::TempDir tmp;
    EXPECT_EQ(readDicom(tmp / "missing").error().code, ErrorCode::NotFound);
    auto empty = readDicom(tmp.path());
    ASSERT_FALSE(empty);
    EXPECT_EQ(empty.error().code, ErrorCode::InvalidFormat);

    // Every prefix of a valid file: no crash, an allowed code.
    ASSERT_TRUE(writeDicomSeries(makeVolume({8, 8, 1}, Mat3::identity()), tmp / "one"));
    std::ifstream in(filesIn(tmp / "one")[0], std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    auto whole = readDicomBuffer(std::as_bytes(std::span(bytes.data(), bytes.size())));
    ASSERT_TRUE(whole) << whole.error().describe();
    EXPECT_EQ(whole->dims(), (Vec3i{8, 8, 1}));
    for (std::size_t n = 0; n < bytes.size(); n += 7) {
        auto r = readDicomBuffer(std::as_bytes(std::span(bytes.data(), n)), {}, "prefix.dcm");
        if (r)
            continue;  // a prefix ending in trailing padding can still be complete
        EXPECT_TRUE(r.error().code == ErrorCode::InvalidFormat ||
                    r.error().code == ErrorCode::Truncated ||
                    r.error().code == ErrorCode::Unsupported)
            << n << ": " << r.error().describe();
    }
    // Absurd sizes are refused before allocating.
    ReadOptions tiny;
    tiny.maxBytes = 16;
    auto tooLarge = readDicomBuffer(std::as_bytes(std::span(bytes.data(), bytes.size())), tiny);
    ASSERT_FALSE(tooLarge);
    EXPECT_EQ(tooLarge.error().code, ErrorCode::TooLarge);
}

}  // namespace
}  // namespace lucent::io
