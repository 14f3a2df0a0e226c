// renderOutOfCoreFrames (render/out_of_core.h): a turntable out of core draws neighbouring
// views that cut the volume into the same slabs in one pass, each slab read once for them
// all, every frame within float rounding of the in-memory render; through an io::ChunkCache
// the passes reuse chunks, within its budget, and give the same bytes.
#include <gtest/gtest.h>
#include <lucent/io/ome_zarr.h>
#include <lucent/render/out_of_core.h>
#include <lucent/render/render_options.h>
#include <lucent/render/renderer.h>
#include <lucent/volume/phantom.h>
#include <support/test_support.h>

#include <algorithm>
#include <cstdlib>
#include <memory>

namespace lucent::render {
namespace {

TEST(OutOfCoreFrames, NeighbouringViewsSharePassesAndTheCacheChangesNoPixel) {
    test::TempDir dir;
    HeadPhantomOptions o;
    o.dims = {56, 64, 48};
    o.spacingMm = {3.2, 3.0, 4.0};
    const auto volume = std::make_shared<const Volume>(makeHeadPhantom(o).value());
    io::OmeZarrWriteOptions w;
    w.chunkSize = 8;
    w.coarsestSide = 16;
    ASSERT_TRUE(io::writeOmeZarr(*volume, dir / "p.ome.zarr", w));
    const auto image = io::OmeZarrImage::open(dir / "p.ome.zarr").value();

    io::ChunkCache cache(250 * 1024);  // 250 of the level's 336 chunks of 1 KiB
    int reads = 0;
    bool cached = false;
    BlockSource source;
    source.geometry = image.geometry(0);
    source.type = image.voxelType(0).value();
    source.alignment = image.chunkSize(0);
    source.readOverheadBytes = image.decodingBytes(0, 0);
    source.valueRange = image.valueRange();
    source.read = [&](const Vec3i& lo, const Vec3i& hi, std::uint64_t maxBytes) {
        io::ReadOptions ro;
        ro.maxBytes = maxBytes;
        ++reads;
        return image.readRegion(0, lo, hi, ro, cached ? &cache : nullptr);
    };

    RenderOptions options;
    options.width = 32;
    options.height = 28;
    options.preset = "ct-skin-bone";
    options.fitForTurntable = true;
    auto setup = buildScene(volume, options).value();
    constexpr int kFrames = 12;
    std::vector<Scene> scenes(kFrames, setup.scene);
    std::vector<RenderParams> params(kFrames, setup.params);
    for (int f = 0; f < kFrames; ++f) {
        scenes[std::size_t(f)].camera = cameraFor(source.geometry, options, 360.0 * f / kFrames);
        params[std::size_t(f)].frameIndex = std::uint32_t(f);
    }
    // Room for slabs of a few layers besides the pixel states of all the frames.
    const auto plan0 = planOutOfCore(source, scenes[0], params[0], 1ull << 40).value();
    const std::uint64_t layer = 64 * 56 * 2;
    const std::uint64_t budget = plan0.peakBytes - plan0.blockBytes +
                                 layer * std::uint64_t(2 * plan0.overlap + 6) * 33 / 32 +
                                 (600 << 10);

    // Together, without and then with the cache: the same bytes.
    std::vector<std::vector<std::uint8_t>> first;
    for (const bool withCache : {false, true}) {
        cached = withCache;
        reads = 0;
        int passes = 0, slabReads = 0, done = 0, mostBlocks = 0;
        auto progress = [&](const OutOfCoreProgress& p) {
            passes += p.block == 0 && !p.rendering;
            slabReads += !p.rendering;
            mostBlocks = std::max(mostBlocks, p.blocks);
            return true;
        };
        ASSERT_TRUE(renderOutOfCoreFrames(
            source, scenes, params, budget,
            [&](int f, RenderResult&& r) -> Result<void> {
                EXPECT_EQ(f, done++);
                if (!withCache) {
                    // Within float rounding of the in-memory render.
                    const auto memory =
                        renderImage(scenes[std::size_t(f)], params[std::size_t(f)]).value().image;
                    int differing = 0, most = 0;
                    for (std::size_t i = 0; i < memory.rgba.size(); ++i) {
                        const int d = std::abs(int(memory.rgba[i]) - int(r.image.rgba[i]));
                        differing += d > 0;
                        most = std::max(most, d);
                    }
                    EXPECT_LE(most, 1) << "frame " << f;
                    EXPECT_LE(differing, std::max(2, int(memory.rgba.size() / 500))) << f;
                    first.push_back(r.image.rgba);
                } else {
                    EXPECT_TRUE(r.image.rgba == first[std::size_t(f)]) << "frame " << f;
                }
                return {};
            },
            progress));
        EXPECT_EQ(done, kFrames);
        EXPECT_LT(passes, kFrames / 2);  // neighbouring views shared passes
        EXPECT_EQ(reads, slabReads);     // each slab read once per pass
        EXPECT_GE(mostBlocks, 3);        // the first pass's slabs are thinner (all the states)
    }
    EXPECT_GT(cache.hits(), 0);
    EXPECT_LE(cache.peakBytes(), cache.budgetBytes());
    EXPECT_GT(cache.peakBytes(), cache.budgetBytes() / 2);

    // A failing frameDone stops the render with its error.
    auto stopped = renderOutOfCoreFrames(source, scenes, params, budget, [](int, RenderResult&&) {
        return Result<void>(makeError(ErrorCode::Io, "disk full"));
    });
    ASSERT_FALSE(stopped);
    EXPECT_EQ(stopped.error().code, ErrorCode::Io);
    // Mismatched inputs.
    EXPECT_FALSE(renderOutOfCoreFrames(source, scenes, {}, budget,
                                       [](int, RenderResult&&) -> Result<void> { return {}; }));
}

}  // namespace
}  // namespace lucent::render
