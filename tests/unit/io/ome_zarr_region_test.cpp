// OmeZarrImage::readRegion (the out-of-core reads) against whole-level reads, its bad input
// (missing chunk, truncated chunk, a region outside), and OmeZarrStreamWriter writing the
// same files as writeOmeZarr from slabs.
#include <gtest/gtest.h>
#include <lucent/io/ome_zarr.h>
#include <lucent/volume/phantom.h>
#include <lucent/volume/phantom_slab.h>
#include <support/test_support.h>

#include <cstring>
#include <fstream>
#include <string>
#include <vector>

namespace lucent::io {
namespace {

namespace fs = std::filesystem;

Volume phantom(const Vec3i& dims) {
    HeadPhantomOptions o;
    o.dims = dims;
    o.spacingMm = {2.0, 2.5, 3.0};
    return makeHeadPhantom(o).value();
}

OmeZarrWriteOptions smallChunks() {
    OmeZarrWriteOptions w;
    w.chunkSize = 8;
    w.coarsestSide = 4;
    return w;
}

std::string slurp(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), {}};
}

// Every file under a and b, with the same bytes.
void expectSameTree(const fs::path& a, const fs::path& b) {
    std::vector<std::string> names;
    for (const auto& e : fs::recursive_directory_iterator(a)) {
        if (!e.is_regular_file())
            continue;
        const auto rel = fs::relative(e.path(), a);
        names.push_back(rel.string());
        ASSERT_TRUE(fs::exists(b / rel)) << rel;
        EXPECT_EQ(slurp(e.path()), slurp(b / rel)) << rel;
    }
    std::size_t nb = 0;
    for (const auto& e : fs::recursive_directory_iterator(b)) nb += e.is_regular_file();
    EXPECT_EQ(names.size(), nb);
    EXPECT_GT(names.size(), 10u);
}

TEST(OmeZarrRegion, EqualsThePartOfTheWholeLevel) {
    test::TempDir dir;
    const Volume v = phantom({37, 29, 21});
    ASSERT_TRUE(writeOmeZarr(v, dir / "p.ome.zarr", smallChunks()));
    auto image = OmeZarrImage::open(dir / "p.ome.zarr").value();
    EXPECT_GE(image.levelCount(), 3);
    ASSERT_TRUE(image.valueRange());
    EXPECT_EQ(image.valueRange()->min, v.range().min);
    EXPECT_EQ(image.valueRange()->max, v.range().max);
    const Vec3i lo{3, 9, 5}, hi{30, 17, 21};
    auto part = image.readRegion(0, lo, hi).value();
    ASSERT_EQ(part.dims(), hi - lo);
    for (std::int64_t k = lo.z; k < hi.z; ++k)
        for (std::int64_t j = lo.y; j < hi.y; ++j)
            for (std::int64_t i = lo.x; i < hi.x; ++i)
                ASSERT_EQ(part.value(i - lo.x, j - lo.y, k - lo.z), v.value(i, j, k));
    // Its voxel (0, 0, 0) is the level's voxel lo.
    const Vec3d a = part.worldFromIndex().apply(Vec3d{0, 0, 0});
    const Vec3d b = v.worldFromIndex().apply(toDouble(lo));
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(a[c], b[c], 1e-9);
    // Outside the level, or empty.
    EXPECT_FALSE(image.readRegion(0, {0, 0, 0}, {38, 29, 21}));
    EXPECT_FALSE(image.readRegion(0, {4, 0, 0}, {4, 29, 21}));
    EXPECT_FALSE(image.readRegion(7, {0, 0, 0}, {1, 1, 1}));
}

TEST(OmeZarrRegion, MissingChunkIsTheFillValueAndTruncatedChunkFails) {
    test::TempDir dir;
    const Volume v = phantom({24, 24, 24});
    ASSERT_TRUE(writeOmeZarr(v, dir / "p.ome.zarr", smallChunks()));
    const fs::path chunk = dir / "p.ome.zarr" / "0" / "1" / "1" / "1";
    ASSERT_TRUE(fs::exists(chunk));
    fs::remove(chunk);
    auto image = OmeZarrImage::open(dir / "p.ome.zarr").value();
    auto part = image.readRegion(0, {6, 6, 6}, {18, 18, 18}).value();
    EXPECT_EQ(part.value(4, 4, 4), 0.0);  // voxel (10, 10, 10): the missing chunk
    EXPECT_EQ(part.value(0, 0, 0), v.value(6, 6, 6));
    // A truncated chunk: one line naming it.
    const fs::path other = dir / "p.ome.zarr" / "0" / "0" / "0" / "0";
    std::string bytes = slurp(other);
    ASSERT_GT(bytes.size(), 20u);
    std::ofstream(other, std::ios::binary | std::ios::trunc) << bytes.substr(0, bytes.size() / 2);
    auto bad = image.readRegion(0, {0, 0, 0}, {10, 10, 10});
    ASSERT_FALSE(bad);
    EXPECT_TRUE(bad.error().code == ErrorCode::Truncated ||
                bad.error().code == ErrorCode::InvalidFormat);
    EXPECT_EQ(bad.error().message.find('\n'), std::string::npos);
    EXPECT_NE(bad.error().path.string().find("0/0/0/0"), std::string::npos);
    // A budget below the region: refused before reading.
    ReadOptions tight;
    tight.maxBytes = 1000;
    auto big = image.readRegion(0, {0, 0, 0}, {24, 24, 24}, tight);
    ASSERT_FALSE(big);
    EXPECT_EQ(big.error().code, ErrorCode::TooLarge);
}

TEST(OmeZarrStreamWriter, WritesTheFilesWriteOmeZarrWrites) {
    for (bool labels : {false, true}) {
        SCOPED_TRACE(labels ? "labels" : "mean");
        test::TempDir dir;
        const Vec3i dims{37, 29, 43};  // odd sides: partial chunks and unpaired slices
        const Volume v = phantom(dims);
        OmeZarrWriteOptions w = smallChunks();
        w.labels = labels;
        ASSERT_TRUE(writeOmeZarr(v, dir / "whole.ome.zarr", w));
        auto writer =
            OmeZarrStreamWriter::create(dir / "streamed.ome.zarr", v.geometry(), v.type(), w)
                .value();
        HeadPhantomOptions o;
        o.dims = dims;
        o.spacingMm = v.spacingMm();
        for (std::int64_t z0 = 0; z0 < dims.z; z0 += 5) {
            const auto slab = makeHeadPhantomSlab(o, z0, std::min(dims.z, z0 + 5)).value();
            ASSERT_TRUE(writer.append(slab));
        }
        EXPECT_EQ(writer.slicesAppended(), dims.z);
        ASSERT_TRUE(writer.finish());
        expectSameTree(dir / "whole.ome.zarr", dir / "streamed.ome.zarr");
    }
}

TEST(OmeZarrStreamWriter, RefusesWrongSlabsAndAnUnfinishedPyramid) {
    test::TempDir dir;
    const Volume v = phantom({16, 16, 16});
    auto writer =
        OmeZarrStreamWriter::create(dir / "s.ome.zarr", v.geometry(), v.type(), smallChunks())
            .value();
    const Volume other = phantom({16, 15, 4});
    EXPECT_FALSE(writer.append(other));
    HeadPhantomOptions o;
    o.dims = {16, 16, 16};
    o.spacingMm = v.spacingMm();
    ASSERT_TRUE(writer.append(makeHeadPhantomSlab(o, 0, 8).value()));
    auto unfinished = writer.finish();
    ASSERT_FALSE(unfinished);
    EXPECT_NE(unfinished.error().message.find("8 of 16 slices"), std::string::npos);
    EXPECT_FALSE(fs::exists(dir / "s.ome.zarr"));
    // Too many slices.
    ASSERT_TRUE(writer.append(makeHeadPhantomSlab(o, 8, 16).value()));
    EXPECT_FALSE(writer.append(makeHeadPhantomSlab(o, 0, 1).value()));
    ASSERT_TRUE(writer.finish());
    EXPECT_TRUE(fs::exists(dir / "s.ome.zarr" / ".zattrs"));
}

}  // namespace
}  // namespace lucent::io
