// Lucent -> Lucent through OME-Zarr: identical voxels and geometry for every voxel type and
// compression, a deterministic writer (the same volume gives the same bytes), the pyramid's
// levels and label maps kept as labels.
#include <lucent/io/ome_zarr.h>
#include <lucent/io/open.h>
#include <support/test_support.h>

#include <fstream>
#include <map>
#include <sstream>

#include "ome_zarr_test_util.h"

namespace lucent {
namespace {

namespace fs = std::filesystem;

Volume makeVolume(VoxelType type, Vec3i dims) {
    VolumeGeometry g;
    g.dims = dims;
    g.spacingMm = {0.7, 1.1, 3.0};
    g.originMm = {-100.5, 12.25, 7};
    auto v = Volume::create(g, type);
    LUCENT_CHECK(v.has_value());
    for (std::int64_t k = 0; k < dims.z; ++k)
        for (std::int64_t j = 0; j < dims.y; ++j)
            for (std::int64_t i = 0; i < dims.x; ++i)
                v->setValue(i, j, k, double((i * 7 + j * 13 + k * 31) % 200) - (k > 3 ? 0 : 0));
    return std::move(*v);
}

std::map<std::string, std::string> filesUnder(const fs::path& root) {
    std::map<std::string, std::string> files;
    for (const auto& e : fs::recursive_directory_iterator(root)) {
        if (!e.is_regular_file())
            continue;
        std::ifstream in(e.path(), std::ios::binary);
        std::stringstream ss;
        ss << in.rdbuf();
        files[fs::relative(e.path(), root).string()] = ss.str();
    }
    return files;
}

TEST(OmeZarrRoundTrip, EveryTypeAndCompressionIsIdentical) {
    test::TempDir dir;
    for (auto type : {VoxelType::UInt8, VoxelType::Int16, VoxelType::UInt16, VoxelType::Float32}) {
        const Volume v = makeVolume(type, {130, 67, 9});
        for (auto c : {io::OmeZarrCompression::BloscZstd, io::OmeZarrCompression::Zlib,
                       io::OmeZarrCompression::None}) {
            const fs::path out =
                dir / (std::string(toString(type)) + "-" + io::toString(c) + ".ome.zarr");
            io::OmeZarrWriteOptions options;
            options.compression = c;
            ASSERT_TRUE(io::writeOmeZarr(v, out, options));
            auto back = io::open(out);
            ASSERT_TRUE(back) << back.error().describe();
            EXPECT_EQ(back->type(), type);
            EXPECT_EQ(back->dims(), v.dims());
            EXPECT_EQ(back->spacingMm(), v.spacingMm());
            EXPECT_EQ(back->originMm(), v.originMm());
            EXPECT_EQ(back->direction(), Mat3::identity());
            ASSERT_TRUE(std::equal(v.bytes().begin(), v.bytes().end(), back->bytes().begin()))
                << out;
            // Written again from what was read: the same files, byte for byte.
            const fs::path again = dir / "again.ome.zarr";
            ASSERT_TRUE(io::writeOmeZarr(*back, again, options));
            EXPECT_EQ(filesUnder(again), filesUnder(out)) << out;
            fs::remove_all(again);
        }
    }
}

TEST(OmeZarrRoundTrip, PyramidLevelsHalveUntilSmall) {
    test::TempDir dir;
    const Volume v = makeVolume(VoxelType::Int16, {300, 129, 20});
    const fs::path out = dir / "p.ome.zarr";
    ASSERT_TRUE(io::writeOmeZarr(v, out));
    const Vec3i expected[] = {{300, 129, 20}, {150, 65, 10}, {75, 33, 5}, {38, 17, 3}};
    for (int level = 0; level < 4; ++level) {
        io::ReadOptions options;
        options.omeZarrLevel = level;
        auto l = io::open(out, options);
        ASSERT_TRUE(l) << l.error().describe();
        EXPECT_EQ(l->dims(), expected[level]);
        const double f = double(1 << level);
        EXPECT_NEAR(l->spacingMm().x, 0.7 * f, 1e-12);
        // The centre of a level's voxel 0 is the centre of the 2^l^3 level-0 voxels it covers.
        EXPECT_NEAR(l->originMm().x, -100.5 + 0.35 * (f - 1), 1e-9);
        EXPECT_NEAR(l->originMm().z, 7 + 1.5 * (f - 1), 1e-9);
        if (level == 1) {
            double sum = 0;
            for (int k = 0; k < 2; ++k)
                for (int j = 0; j < 2; ++j)
                    for (int i = 0; i < 2; ++i) sum += v.value(2 + i, 4 + j, 6 + k);
            EXPECT_EQ(l->value(1, 2, 3), std::round(sum / 8));
        }
    }
    io::ReadOptions options;
    options.omeZarrLevel = 4;
    EXPECT_FALSE(io::open(out, options));
}

TEST(OmeZarrRoundTrip, LabelsTakeNearestAndDirectionIsKept) {
    test::TempDir dir;
    Volume v = makeVolume(VoxelType::UInt8, {90, 10, 10});
    auto g = v.geometry();
    g.direction = Mat3::fromColumns({-1, 0, 0}, {0, -1, 0}, {0, 0, 1});
    ASSERT_TRUE(v.setGeometry(g));
    const fs::path out = dir / "labels.ome.zarr";
    io::OmeZarrWriteOptions options;
    options.labels = true;
    std::string warned;
    options.warn = [&](const std::string& s) { warned = s; };
    ASSERT_TRUE(io::writeOmeZarr(v, out, options));
    EXPECT_NE(warned.find("\"lucent\" attribute"), std::string::npos);
    io::ReadOptions ro;
    ro.omeZarrLevel = 1;
    auto l = io::open(out, ro);
    ASSERT_TRUE(l) << l.error().describe();
    EXPECT_EQ(l->direction(), g.direction);
    for (int k = 0; k < 5; ++k)
        for (int j = 0; j < 5; ++j)
            for (int i = 0; i < 45; ++i) ASSERT_EQ(l->value(i, j, k), v.value(2 * i, 2 * j, 2 * k));
}

TEST(OmeZarrRoundTrip, NeverReplacesAFileOrAFolderOfOtherFiles) {
    test::TempDir dir;
    const Volume v = makeVolume(VoxelType::UInt8, {8, 8, 8});
    omz_test::writeText(dir / "file.ome.zarr", "precious");
    auto r = io::writeOmeZarr(v, dir / "file.ome.zarr");
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().code, ErrorCode::InvalidArgument);
    omz_test::writeText(dir / "full.ome.zarr" / "mine.txt", "precious");
    EXPECT_FALSE(io::writeOmeZarr(v, dir / "full.ome.zarr"));
    EXPECT_TRUE(fs::exists(dir / "full.ome.zarr" / "mine.txt"));
    // An earlier pyramid is not replaced either, and the message says why.
    ASSERT_TRUE(io::writeOmeZarr(v, dir / "old.ome.zarr"));
    r = io::writeOmeZarr(v, dir / "old.ome.zarr");
    ASSERT_FALSE(r);
    EXPECT_NE(r.error().message.find("never replaces"), std::string::npos) << r.error().message;
    // Nothing temporary is left beside the target.
    for (const auto& e : fs::directory_iterator(dir.path()))
        EXPECT_EQ(e.path().string().find(".tmp-"), std::string::npos) << e.path();
}

}  // namespace
}  // namespace lucent
