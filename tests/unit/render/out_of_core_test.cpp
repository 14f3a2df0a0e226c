// Out-of-core rendering (render/out_of_core.h) of a small OME-Zarr with a budget so small that
// it takes many slabs: the image equals the in-memory render's within float rounding, for
// each mode and view; no read asks for more than the budget; bad budgets and scenes fail.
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

struct Fixture {
    test::TempDir dir;
    std::shared_ptr<const Volume> volume;
    io::OmeZarrImage image;
};

Fixture& fixture() {
    static Fixture* f = [] {
        auto* fx = new Fixture;
        HeadPhantomOptions o;
        o.dims = {56, 64, 48};
        o.spacingMm = {3.2, 3.0, 4.0};
        fx->volume = std::make_shared<const Volume>(makeHeadPhantom(o).value());
        io::OmeZarrWriteOptions w;
        w.chunkSize = 8;
        w.coarsestSide = 16;
        EXPECT_TRUE(io::writeOmeZarr(*fx->volume, fx->dir / "p.ome.zarr", w));
        fx->image = io::OmeZarrImage::open(fx->dir / "p.ome.zarr").value();
        return fx;
    }();
    return *f;
}

struct Reads {
    std::uint64_t mostBytes = 0;
    int count = 0;
};

BlockSource sourceFor(const io::OmeZarrImage& image, Reads& reads) {
    BlockSource s;
    s.geometry = image.geometry(0);
    s.type = image.voxelType(0).value();
    s.alignment = image.chunkSize(0);
    s.readOverheadBytes = image.decodingBytes(0, 0);
    s.valueRange = image.valueRange();
    s.read = [&image, &reads](const Vec3i& lo, const Vec3i& hi, std::uint64_t maxBytes) {
        io::ReadOptions ro;
        ro.maxBytes = maxBytes;
        auto v = image.readRegion(0, lo, hi, ro);
        if (v) {
            reads.mostBytes = std::max<std::uint64_t>(reads.mostBytes, v->bytes().size());
            ++reads.count;
        }
        return v;
    };
    return s;
}

// Channels differing by more than 0, and the largest difference.
std::pair<int, int> compare(const Image& a, const Image& b) {
    int n = 0, most = 0;
    for (std::size_t i = 0; i < a.rgba.size(); ++i) {
        const int d = std::abs(int(a.rgba[i]) - int(b.rgba[i]));
        n += d > 0;
        most = std::max(most, d);
    }
    return {n, most};
}

struct Case {
    const char* name;
    RenderOptions options;
};

std::vector<Case> cases() {
    std::vector<Case> out;
    auto base = [] {
        RenderOptions o;
        o.width = 96;
        o.height = 80;
        o.preset = "ct-skin-bone";
        return o;
    };
    {
        auto o = base();
        out.push_back({"composite anterior", o});
    }
    {
        auto o = base();
        o.view = StandardView::Superior;
        o.azimuthDeg = 30;
        o.elevationDeg = 20;
        out.push_back({"composite oblique", o});
    }
    {
        auto o = base();
        o.mode = RenderMode::Mip;
        o.view = StandardView::Left;
        out.push_back({"mip left", o});
    }
    {
        auto o = base();
        o.mode = RenderMode::MinIp;
        o.parallel = true;
        o.view = StandardView::Posterior;
        out.push_back({"minip parallel", o});
    }
    {
        auto o = base();
        o.mode = RenderMode::Isosurface;
        o.isoValues = {300};
        o.view = StandardView::Inferior;
        out.push_back({"isosurface", o});
    }
    {
        auto o = base();
        o.mode = RenderMode::Isosurface;
        o.isoValues = {-300, 300};
        o.azimuthDeg = 40;
        out.push_back({"two isosurfaces", o});
    }
    {
        auto o = base();
        o.crop = CropBox{{4, 6, 3}, {50, 60, 40}};
        o.zoom = 1.4;
        out.push_back({"composite cropped", o});
    }
    return out;
}

TEST(OutOfCore, ManySlabsMatchTheInMemoryRender) {
    Fixture& f = fixture();
    // One slab of about six layers: the 64-voxel axes take 8 or more slabs.
    const std::uint64_t layer = 64 * 56 * 2;
    for (const Case& c : cases()) {
        SCOPED_TRACE(c.name);
        auto setup = buildScene(f.volume, c.options).value();
        const auto memory = renderImage(setup.scene, setup.params).value();
        Reads reads;
        const BlockSource source = sourceFor(f.image, reads);
        auto plan0 = planOutOfCore(source, setup.scene, setup.params, 1ull << 40).value();
        const std::uint64_t fixed = plan0.peakBytes - plan0.blockBytes;
        const std::uint64_t budget = fixed + layer * std::uint64_t(2 * plan0.overlap + 6) * 33 / 32;
        const auto plan = planOutOfCore(source, setup.scene, setup.params, budget).value();
        EXPECT_GE(plan.slabs.size(), 7u);
        EXPECT_LE(plan.peakBytes, budget);
        const auto ooc = renderOutOfCore(source, setup.scene, setup.params, budget).value();
        EXPECT_EQ(reads.count, int(plan.slabs.size()));
        EXPECT_LE(reads.mostBytes, plan.blockBytes);
        ASSERT_EQ(ooc.image.rgba.size(), memory.image.rgba.size());
        // Float rounding of the sample positions (each slab's own index origin) moves a few
        // pixels by one level; measured: at most 2 channels of 30720 here.
        const auto [n, most] = compare(memory.image, ooc.image);
        EXPECT_LE(most, 1);
        EXPECT_LE(n, int(ooc.image.rgba.size() / 500));
    }
}

TEST(OutOfCore, RefusesWhatItCannotDo) {
    Fixture& f = fixture();
    Reads reads;
    const BlockSource source = sourceFor(f.image, reads);
    RenderOptions o;
    o.width = 32;
    o.height = 32;
    o.preset = "ct-skin-bone";
    auto setup = buildScene(f.volume, o).value();
    // A budget below one slab one voxel thick.
    auto small = planOutOfCore(source, setup.scene, setup.params, 1 << 20);
    ASSERT_FALSE(small);
    EXPECT_EQ(small.error().code, ErrorCode::InvalidArgument);
    EXPECT_NE(small.error().message.find("less than the smallest slab"), std::string::npos);
    EXPECT_EQ(small.error().message.find('\n'), std::string::npos);
    EXPECT_EQ(reads.count, 0);
    // The eye inside the volume.
    auto inside = setup;
    inside.scene.camera.position = f.volume->worldFromIndex().apply(Vec3d{28, 32, 24});
    auto in = planOutOfCore(source, inside.scene, inside.params, 1ull << 30);
    ASSERT_FALSE(in);
    EXPECT_EQ(in.error().code, ErrorCode::InvalidArgument);
    // The average mode.
    auto average = setup;
    average.scene.mode = RenderMode::Average;
    auto avg = planOutOfCore(source, average.scene, average.params, 1ull << 30);
    ASSERT_FALSE(avg);
    EXPECT_EQ(avg.error().code, ErrorCode::Unsupported);
}

}  // namespace
}  // namespace lucent::render
