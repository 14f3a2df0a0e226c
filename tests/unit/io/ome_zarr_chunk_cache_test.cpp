// io::ChunkCache, the decoded chunks kept across out-of-core reads: least recently used out
// first, never more bytes than its budget (counted), and reads through it give the same
// voxels as reads without it while reading each chunk from disk once.
#include <gtest/gtest.h>
#include <lucent/io/ome_zarr.h>
#include <lucent/volume/phantom.h>
#include <support/test_support.h>

#include <algorithm>
#include <filesystem>
#include <memory>
#include <vector>

namespace lucent::io {
namespace {

ChunkCache::Chunk bytesOf(std::size_t n) {
    return std::make_shared<const std::vector<std::byte>>(n);
}

TEST(ChunkCache, EvictsTheLeastRecentlyUsedAndNeverExceedsItsBudget) {
    ChunkCache cache(300);
    cache.insert(0, 1, bytesOf(100));
    cache.insert(0, 2, bytesOf(100));
    cache.insert(0, 3, bytesOf(100));
    EXPECT_EQ(cache.bytes(), 300u);
    EXPECT_TRUE(cache.find(0, 1));     // 1 is now the most recently used: 2 goes first
    cache.insert(1, 2, bytesOf(100));  // another level's chunk 2 is another entry
    EXPECT_FALSE(cache.find(0, 2));
    EXPECT_TRUE(cache.find(0, 1));
    EXPECT_TRUE(cache.find(0, 3));
    EXPECT_TRUE(cache.find(1, 2));
    EXPECT_EQ(cache.bytes(), 300u);
    // A large chunk evicts as many as it needs; one over the budget is not kept at all.
    cache.insert(0, 9, bytesOf(250));
    EXPECT_EQ(cache.bytes(), 250u);
    EXPECT_TRUE(cache.find(0, 9));
    cache.insert(0, 10, bytesOf(301));
    EXPECT_FALSE(cache.find(0, 10));
    EXPECT_TRUE(cache.find(0, 9));
    EXPECT_LE(cache.peakBytes(), 300u);
    EXPECT_EQ(cache.hits(), 6);
    EXPECT_EQ(cache.misses(), 2);
    // A zero budget keeps nothing.
    ChunkCache none(0);
    none.insert(0, 0, bytesOf(1));
    EXPECT_FALSE(none.find(0, 0));
    EXPECT_EQ(none.peakBytes(), 0u);
}

TEST(ChunkCache, ReadsThroughItEqualTheDiskAndReadEachChunkOnce) {
    test::TempDir dir;
    HeadPhantomOptions o;
    o.dims = {40, 36, 30};
    const Volume v = makeHeadPhantom(o).value();
    OmeZarrWriteOptions w;
    w.chunkSize = 8;  // 5 x 5 x 4 chunks of 1 KiB at level 0
    ASSERT_TRUE(writeOmeZarr(v, dir / "p.ome.zarr", w));
    const auto image = OmeZarrImage::open(dir / "p.ome.zarr").value();
    const std::uint64_t chunk = 8 * 8 * 8 * 2;
    const Vec3i lo{3, 0, 5}, hi{33, 36, 21};  // 5 x 5 x 3 chunks
    const auto plain = image.readRegion(0, lo, hi).value();
    for (const int threads : {1, 2}) {
        ChunkCache cache(1000 * chunk);
        ReadOptions ro;
        ro.threads = threads;
        std::int64_t stored = 0;  // chunks with a file (all-zero ones are left out)
        for (int pass = 0; pass < 3; ++pass) {
            const auto cached = image.readRegion(0, lo, hi, ro, &cache).value();
            ASSERT_EQ(cached.dims(), plain.dims());
            EXPECT_TRUE(
                std::equal(cached.bytes().begin(), cached.bytes().end(), plain.bytes().begin()));
            if (pass == 0)
                stored = std::int64_t(cache.bytes() / chunk);
        }
        EXPECT_GT(stored, 40);
        // Each stored chunk read from disk once and found twice after.
        EXPECT_EQ(cache.hits(), 2 * stored) << threads;
        EXPECT_EQ(cache.misses(), 75 + 2 * (75 - stored)) << threads;
        EXPECT_EQ(cache.bytes(), std::uint64_t(stored) * chunk);
    }
    // A budget of 10 chunks: reads still equal the disk's, the cache never holds more.
    ChunkCache small(10 * chunk);
    for (int pass = 0; pass < 2; ++pass) {
        const auto cached = image.readRegion(0, lo, hi, {}, &small).value();
        EXPECT_TRUE(
            std::equal(cached.bytes().begin(), cached.bytes().end(), plain.bytes().begin()));
    }
    EXPECT_LE(small.peakBytes(), 10 * chunk);
    EXPECT_EQ(small.bytes(), 10 * chunk);
    EXPECT_EQ(small.hits() + small.misses(), 150);
}

TEST(ChunkCache, ANeighbouringSlabFindsTheSharedFaceOnEitherSide) {
    test::TempDir dir;
    HeadPhantomOptions o;
    o.dims = {64, 80, 64};
    const Volume v = makeHeadPhantom(o).value();
    OmeZarrWriteOptions w;
    w.chunkSize = 8;  // 8 x 10 x 8 chunks; a layer across y is 64 of them
    ASSERT_TRUE(writeOmeZarr(v, dir / "p.ome.zarr", w));
    const auto image = OmeZarrImage::open(dir / "p.ome.zarr").value();
    const std::uint64_t chunk = 8 * 8 * 8 * 2;
    // Two slabs across y sharing chunk layer 5 (y 40..47), each 5 or 6 layers thick (thinner
    // than along x or z, as slabs are); the cache holds 4 layers, less than either slab.
    const Vec3i aLo{0, 0, 0}, aHi{64, 44, 64}, bLo{0, 40, 0}, bHi{64, 80, 64};
    int shared = 0;  // the layer's chunks with a file (all-zero ones are left out, never cached)
    for (int cz = 0; cz < 8; ++cz)
        for (int cx = 0; cx < 8; ++cx)
            shared += std::filesystem::exists(dir / "p.ome.zarr" / "0" / std::to_string(cz) / "5" /
                                              std::to_string(cx));
    ASSERT_GT(shared, 32);
    for (const bool nearFirst : {true, false}) {
        ChunkCache cache(256 * chunk);
        ASSERT_TRUE(image.readRegion(0, nearFirst ? aLo : bLo, nearFirst ? aHi : bHi, {}, &cache));
        EXPECT_EQ(cache.hits(), 0);
        const auto second =
            image.readRegion(0, nearFirst ? bLo : aLo, nearFirst ? bHi : aHi, {}, &cache);
        ASSERT_TRUE(second);
        EXPECT_EQ(cache.hits(), shared) << nearFirst;  // the whole shared layer
        EXPECT_LE(cache.peakBytes(), 256 * chunk);
        const Vec3i lo = nearFirst ? bLo : aLo;
        for (std::int64_t k = 0; k < 64; k += 7)
            for (std::int64_t j = 0; j < second->dims().y; j += 3)
                for (std::int64_t i = 0; i < 64; i += 5)
                    ASSERT_EQ(second->value(i, j, k), v.value(i, j + lo.y, k));
    }
}

}  // namespace
}  // namespace lucent::io
