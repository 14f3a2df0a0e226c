#include "render_ome_zarr.h"

#include <lucent/io/atomic_folder.h>
#include <lucent/io/gif_writer.h>
#include <lucent/io/ome_zarr.h>
#include <lucent/io/png_writer.h>
#include <lucent/render/out_of_core.h>
#include <lucent/render/render_options.h>

#include <chrono>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace lucent::cli {

namespace {

constexpr std::uint64_t kMiB = 1ull << 20;
// Besides the voxels, an in-memory render holds its brick grid, tables and images; and the
// process itself.
constexpr std::uint64_t kRenderMarginBytes = 32 * kMiB;

std::string dimsText(const Vec3i& d) {
    return std::to_string(d.x) + "x" + std::to_string(d.y) + "x" + std::to_string(d.z);
}

// The memory an in-memory render of a level needs, or nothing for a dtype read in whole only.
std::uint64_t levelNeed(const io::OmeZarrImage& image, int level, int threads) {
    const auto type = image.voxelType(level);
    const std::uint64_t bpv = type ? bytesPerVoxel(*type) : 4;
    return std::uint64_t(image.geometry(level).voxelCount()) * bpv +
           image.decodingBytes(level, threads) + kRenderMarginBytes;
}

std::string mib(std::uint64_t bytes) {
    return std::to_string((bytes + kMiB - 1) / kMiB) + " MiB";
}

}  // namespace

Result<OmeZarrChoice> chooseOmeZarrLevel(const RenderCli& c) {
    LUCENT_ASSIGN_OR_RETURN(const io::ReadOptions options, toReadOptions(c.input));
    LUCENT_ASSIGN_OR_RETURN(const auto image, io::OmeZarrImage::open(c.input.input));
    const std::uint64_t budget = options.maxBytes;
    const int threads = c.input.threads;
    const std::uint64_t need0 = levelNeed(image, 0, threads);
    if (need0 <= budget)
        return OmeZarrChoice{};
    if (c.fullResolution)
        return OmeZarrChoice{true, 0};
    for (int l = 1; l < image.levelCount(); ++l) {
        if (levelNeed(image, l, threads) > budget)
            continue;
        std::fprintf(stderr,
                     "lucent: rendering OME-Zarr level %d of %d (%s, %s): level 0 (%s) needs %s, "
                     "more than --max-memory %s; --full-resolution renders level 0 out of core\n",
                     l, image.levelCount(), dimsText(image.geometry(l).dims).c_str(),
                     mib(levelNeed(image, l, threads)).c_str(),
                     dimsText(image.geometry(0).dims).c_str(), mib(need0).c_str(),
                     mib(budget).c_str());
        return OmeZarrChoice{false, l};
    }
    return makeError(ErrorCode::InvalidArgument,
                     "--max-memory " + mib(budget) + " holds no level of " + c.input.input +
                         " (the coarsest needs " +
                         mib(levelNeed(image, image.levelCount() - 1, threads)) +
                         "); raise it, or use --full-resolution to render level 0 out of core");
}

Result<void> renderOmeZarrOutOfCore(const CLI::App* cmd, RenderCli& c, scene::SceneFile& file) {
    const auto refuse = [](const std::string& what) {
        return makeError(ErrorCode::InvalidArgument,
                         what +
                             " cannot be combined with an out-of-core render (--full-resolution "
                             "of an OME-Zarr larger than --max-memory)");
    };
    if (c.endoscopy.flying)
        return refuse("--fly");
    if (c.segments.files.given())
        return refuse("--segmentation");
    if (!c.overlay.file.empty())
        return refuse("--overlay");
    if (file.denoise)
        return refuse("--denoise");
    if (!c.saveScene.empty())
        return refuse("--save-scene");
    (void)cmd;
    LUCENT_ASSIGN_OR_RETURN(io::ReadOptions options, toReadOptions(c.input));
    LUCENT_ASSIGN_OR_RETURN(const auto image, io::OmeZarrImage::open(c.input.input));
    const int coarsest = image.levelCount() - 1;
    LUCENT_ASSIGN_OR_RETURN(const VoxelType type, image.voxelType(0));

    // The appearance (automatic preset, fractions of the range) is resolved on the coarsest
    // level, which is small; the camera and lattice are level 0's.
    io::ReadOptions coarse = options;
    coarse.omeZarrLevel = coarsest;
    LUCENT_ASSIGN_OR_RETURN(Volume standIn, io::readOmeZarr(c.input.input, coarse));
    const std::uint64_t standInBytes = standIn.bytes().size();
    auto shared = std::make_shared<const Volume>(std::move(standIn));
    LUCENT_ASSIGN_OR_RETURN(auto setup, render::buildScene(shared, file.render));
    setup.scene.camera = render::cameraFor(image.geometry(0), file.render);

    render::BlockSource source;
    source.geometry = image.geometry(0);
    source.type = type;
    source.alignment = image.chunkSize(0);
    source.readOverheadBytes = image.decodingBytes(0, c.input.threads);
    source.valueRange = image.valueRange();
    // The budget covers the whole command: the stand-in and the process besides the slabs,
    // and with a turntable the cache of decoded chunks (half of what remains).
    const std::uint64_t held = standInBytes + 32 * kMiB;
    std::uint64_t budget = options.maxBytes > held ? options.maxBytes - held : 0;
    const std::uint64_t cacheBudget = c.turntable > 0 ? budget / 2 : 0;
    budget -= cacheBudget;
    auto cache = std::make_unique<io::ChunkCache>(cacheBudget);
    const int threads = c.input.threads;
    source.read = [&image, threads, &cache](const Vec3i& lo, const Vec3i& hi,
                                            std::uint64_t maxBytes) {
        io::ReadOptions ro;
        ro.maxBytes = maxBytes;
        ro.threads = threads;
        return image.readRegion(0, lo, hi, ro, cache->budgetBytes() > 0 ? cache.get() : nullptr);
    };
    auto planned = render::planOutOfCore(source, setup.scene, setup.params, budget);
    if (!planned) {
        Error e = planned.error();
        if (e.code == ErrorCode::InvalidArgument && e.message.find("budget") != std::string::npos)
            e.message = "--max-memory " + mib(options.maxBytes) + ": " + e.message;
        return e;
    }
    const auto& plan = *planned;
    static const char* kAxis[3] = {"x", "y", "z"};
    const bool turntable = c.turntable > 0;
    // A turntable's folder first, so that an output that cannot be one fails before any work.
    std::optional<io::AtomicFolder> folder;
    if (turntable) {
        LUCENT_ASSIGN_OR_RETURN(auto created, io::AtomicFolder::create(c.output, isFrameName));
        folder.emplace(std::move(created));
    }
    std::fprintf(
        stderr,
        "lucent: rendering OME-Zarr level 0 (%s) out of core: %zu slabs across %s, at "
        "most %s each in memory (--max-memory %s%s)\n",
        dimsText(source.geometry.dims).c_str(), plan.slabs.size(), kAxis[plan.axis],
        mib(plan.blockBytes).c_str(), mib(options.maxBytes).c_str(),
        turntable ? (", " + mib(cacheBudget) + " of it a cache of decoded chunks").c_str() : "");
    const auto start = std::chrono::steady_clock::now();
    auto seconds = [&] {
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    };
    if (!turntable) {
        auto progress = [&](const render::OutOfCoreProgress& p) {
            if (!p.rendering)
                std::fprintf(stderr, "lucent: slab %d of %d (%.1f s)\n", p.block + 1, p.blocks,
                             seconds());
            return true;
        };
        LUCENT_ASSIGN_OR_RETURN(
            const auto result,
            render::renderOutOfCore(source, setup.scene, setup.params, budget, progress));
        const auto& img = result.image;
        return io::writePng(c.output, img.width, img.height, 4, img.rgba);
    }
    // A turntable: frames that cut the volume into the same slabs are drawn together (each
    // slab read once for them all), and the chunks of earlier passes come from the cache.
    std::optional<io::GifAnimation> gif;
    if (!c.gif.empty())
        gif.emplace(setup.params.width, setup.params.height, 10);
    const int frames = c.turntable;
    std::vector<render::Scene> scenes(std::size_t(frames), setup.scene);
    std::vector<render::RenderParams> params(std::size_t(frames), setup.params);
    for (int f = 0; f < frames; ++f) {
        scenes[std::size_t(f)].camera =
            render::cameraFor(image.geometry(0), file.render, 360.0 * f / frames);
        params[std::size_t(f)].frameIndex = static_cast<std::uint32_t>(f);
    }
    int passes = 0;
    auto progress = [&](const render::OutOfCoreProgress& p) {
        passes += p.block == 0 && !p.rendering;
        return true;
    };
    auto frameDone = [&](int f, render::RenderResult&& result) -> Result<void> {
        std::fprintf(stderr, "lucent: frame %d of %d (%.1f s)\n", f + 1, frames, seconds());
        char name[32];
        std::snprintf(name, sizeof name, "frame_%03d.png", f);
        const auto& img = result.image;
        LUCENT_TRY(io::writePng(folder->path() / name, img.width, img.height, 4, img.rgba));
        if (gif)
            LUCENT_TRY(gif->addFrame(img.rgba));
        return {};
    };
    LUCENT_TRY(render::renderOutOfCoreFrames(source, scenes, params, budget, frameDone, progress));
    std::fprintf(stderr,
                 "lucent: %d frames in %d passes over the volume; %lld chunks not in the cache "
                 "(read), %lld found there (at most %s held)\n",
                 frames, passes, (long long)cache->misses(), (long long)cache->hits(),
                 mib(cache->peakBytes()).c_str());
    if (gif)
        LUCENT_TRY(gif->write(c.gif));
    return folder->commit();
}

}  // namespace lucent::cli
