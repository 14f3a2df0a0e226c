// Round trips through writeNrrd (.nrrd) and writeMetaImage (.mha, .mhd) for every voxel type
// with an oblique direction: same dims, geometry within 1e-6 mm, identical voxels, and no
// temporary files left behind.
#include <gtest/gtest.h>
#include <lucent/io/metaimage.h>
#include <lucent/io/nrrd.h>
#include <lucent/io/open.h>
#include <lucent/io/output_guard.h>
#include <support/test_support.h>

#include <cmath>
#include <set>
#include <string>

namespace lucent {
namespace {

namespace fs = std::filesystem;

// A rotation by three angles: oblique, orthonormal, determinant +1.
Mat3 obliqueDirection() {
    const double a = 0.3, b = -0.7, c = 1.1;
    const Mat3 rx =
        Mat3::fromColumns({1, 0, 0}, {0, std::cos(a), std::sin(a)}, {0, -std::sin(a), std::cos(a)});
    const Mat3 ry =
        Mat3::fromColumns({std::cos(b), 0, -std::sin(b)}, {0, 1, 0}, {std::sin(b), 0, std::cos(b)});
    const Mat3 rz =
        Mat3::fromColumns({std::cos(c), std::sin(c), 0}, {-std::sin(c), std::cos(c), 0}, {0, 0, 1});
    return rz * ry * rx;
}

Volume makeVolume(VoxelType type) {
    VolumeGeometry g;
    g.dims = {7, 5, 3};
    g.spacingMm = {0.7, 1.3, 2.1};
    g.originMm = {-12.25, 33.5, 101.125};
    g.direction = obliqueDirection();
    auto v = Volume::create(g, type);
    LUCENT_CHECK(v.has_value());
    Volume volume = std::move(v).value();
    // Values spread over the type's range, including negatives where the type has them.
    for (std::int64_t k = 0; k < 3; ++k) {
        for (std::int64_t j = 0; j < 5; ++j) {
            for (std::int64_t i = 0; i < 7; ++i) {
                const double n = static_cast<double>(volume.linearIndex(i, j, k));
                double value = 0;
                switch (type) {
                    case VoxelType::UInt8:
                        value = std::fmod(n * 37, 256);
                        break;
                    case VoxelType::Int16:
                        value = std::fmod(n * 2011, 65536) - 32768;
                        break;
                    case VoxelType::UInt16:
                        value = std::fmod(n * 4099, 65536);
                        break;
                    case VoxelType::Float32:
                        value = (n - 50) * 0.37 + 1e-3;
                        break;
                }
                volume.setValue(i, j, k, value);
            }
        }
    }
    volume.info().modality = "CT";
    return volume;
}

void expectSame(const Volume& a, const Volume& b, const std::string& what) {
    EXPECT_EQ(a.dims(), b.dims()) << what;
    EXPECT_EQ(a.type(), b.type()) << what;
    for (int c = 0; c < 3; ++c) {
        EXPECT_NEAR(a.spacingMm()[c], b.spacingMm()[c], 1e-9) << what;
        EXPECT_NEAR(a.originMm()[c], b.originMm()[c], 1e-9) << what;
        for (int r = 0; r < 3; ++r)
            EXPECT_NEAR(a.direction().m[r][c], b.direction().m[r][c], 1e-9) << what;
    }
    // Corners of the grid in world space agree within 1e-6 mm.
    for (const Vec3d& p : {Vec3d{0, 0, 0}, Vec3d{6, 4, 2}, Vec3d{6, 0, 2}}) {
        const Vec3d d = a.worldFromIndex().apply(p) - b.worldFromIndex().apply(p);
        EXPECT_LT(length(d), 1e-6) << what;
    }
    ASSERT_EQ(a.bytes().size(), b.bytes().size()) << what;
    EXPECT_TRUE(std::equal(a.bytes().begin(), a.bytes().end(), b.bytes().begin()))
        << what << ": voxels differ";
    EXPECT_EQ(b.info().modality, "CT") << what;
}

std::set<std::string> listing(const fs::path& dir) {
    std::set<std::string> names;
    for (const auto& e : fs::directory_iterator(dir)) names.insert(e.path().filename().string());
    return names;
}

class NrrdMetaImageRoundTrip : public ::testing::TestWithParam<VoxelType> {};

TEST_P(NrrdMetaImageRoundTrip, NrrdMhaMhd) {
    const Volume original = makeVolume(GetParam());
    test::TempDir dir;
    const std::string type = toString(GetParam());

    const fs::path nrrd = dir / ("v_" + type + ".nrrd");
    auto wrote = io::writeNrrd(original, nrrd);
    ASSERT_TRUE(wrote) << wrote.error().describe();
    auto back = io::open(nrrd);
    ASSERT_TRUE(back) << back.error().describe();
    EXPECT_EQ(back->info().sourceFormat, "nrrd");
    expectSame(original, *back, "nrrd " + type);

    const fs::path mha = dir / ("v_" + type + ".mha");
    wrote = io::writeMetaImage(original, mha);
    ASSERT_TRUE(wrote) << wrote.error().describe();
    back = io::open(mha);
    ASSERT_TRUE(back) << back.error().describe();
    EXPECT_EQ(back->info().sourceFormat, "metaimage");
    expectSame(original, *back, "mha " + type);

    const fs::path mhd = dir / ("v_" + type + ".mhd");
    wrote = io::writeVolume(original, mhd);
    ASSERT_TRUE(wrote) << wrote.error().describe();
    back = io::open(mhd);
    ASSERT_TRUE(back) << back.error().describe();
    expectSame(original, *back, "mhd " + type);
    // The data file has a name unique to the write ("v_int16.<16 hex>.raw"), named in the header.
    const auto data = io::detachedDataFiles(mhd);
    ASSERT_TRUE(data && data->size() == 1);
    EXPECT_TRUE(io::isMetaImageDataFileOf(mhd, data->front())) << data->front();
    EXPECT_EQ(fs::file_size(data->front()), original.bytes().size());

    const std::set<std::string> expected = {"v_" + type + ".nrrd", "v_" + type + ".mha",
                                            "v_" + type + ".mhd",
                                            data->front().filename().string()};
    EXPECT_EQ(listing(dir.path()), expected) << "temporary files left behind";
}

INSTANTIATE_TEST_SUITE_P(
    AllTypes,
    NrrdMetaImageRoundTrip,
    ::testing::Values(VoxelType::UInt8, VoxelType::Int16, VoxelType::UInt16, VoxelType::Float32),
    [](const auto& param) { return std::string(toString(param.param)); });

TEST(NrrdMetaImageWriteErrors, UnwritableFolderFailsCleanly) {
    const Volume v = makeVolume(VoxelType::UInt8);
    auto r = io::writeNrrd(v, "/nonexistent-folder/x.nrrd");
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().code, ErrorCode::Io);
    r = io::writeMetaImage(v, "/nonexistent-folder/x.mhd");
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().code, ErrorCode::Io);
}

}  // namespace
}  // namespace lucent
