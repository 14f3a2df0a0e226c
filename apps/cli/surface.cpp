// `lucent surface INPUT -o OUT.(stl|ply|obj) --iso HU [--smooth N] [--decimate F] [--largest]
// [--ras]`: isosurface mesh with its vertex and triangle counts, area, enclosed volume, time.
#include <lucent/surface/isosurface.h>
#include <lucent/surface/mesh_processing.h>
#include <lucent/surface/mesh_writers.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <memory>

#include "bench_common.h"
#include "surface_common.h"
#include "surface_segments.h"

namespace lucent::cli {

void addSurfaceOptions(CLI::App& cmd, SurfaceOptions& o) {
    addInputOptions(cmd, o.input);
    cmd.add_option("--iso", o.iso,
                   "Iso value in physical units (HU for CT); voxels >= iso are inside "
                   "(required unless --segmentation)");
    cmd.add_option("--smooth", o.smooth,
                   "Taubin smoothing iterations, 0..10000 (lambda 0.5, mu -0.53); default 0, "
                   "10 with --segmentation");
    cmd.add_option("--decimate", o.decimate, "Keep about this fraction (0, 1] of the triangles")
        ->default_val(1.0);
    cmd.add_flag("--largest", o.largest, "Keep only the largest connected component");
    cmd.add_flag("--ras", o.ras,
                 "Write RAS coordinates (x and y negated) for tools that expect RAS");
    cmd.footer(
        "--max-memory bounds the whole command: the volume plus the mesh (counted while it is "
        "extracted) and what --largest/--smooth/--decimate need; over it, surface says how many "
        "triangles the mesh would need.");
}

Result<void> validateSurfaceOptions(const SurfaceOptions& o) {
    const bool segments = o.segmentation.given();
    if (segments && o.iso.has_value()) {
        return makeError(ErrorCode::InvalidArgument,
                         "--iso and --segmentation exclude each other (a segmentation's "
                         "surfaces are its labels' boundaries)");
    }
    if (!segments && !o.iso.has_value()) {
        return makeError(ErrorCode::InvalidArgument,
                         "--iso is required (or --segmentation SEG for one mesh per label)");
    }
    if (!segments && !std::isfinite(*o.iso))
        return makeError(ErrorCode::InvalidArgument, "--iso must be a finite number");
    if (!(o.decimate > 0 && o.decimate <= 1)) {
        return makeError(
            ErrorCode::InvalidArgument,
            "--decimate must be a fraction in (0, 1], got " + std::to_string(o.decimate));
    }
    if (smoothIterations(o) < 0 || smoothIterations(o) > 10000) {
        return makeError(ErrorCode::InvalidArgument,
                         "--smooth must be between 0 and 10000 iterations");
    }
    if (!o.output.empty() && !o.segmentation.given() && !surface::meshFormatFromPath(o.output)) {
        return makeError(ErrorCode::InvalidArgument,
                         "unknown mesh extension (expected .stl, .ply or .obj)", o.output);
    }
    return {};
}

Result<surface::Mesh> buildSurface(const Volume& volume,
                                   const SurfaceOptions& o,
                                   const ProgressFn& progress) {
    // --max-memory bounds the whole command: the volume, then the mesh and its processing.
    const auto budget = std::uint64_t(o.input.maxMemoryMb * 1024.0 * 1024.0);
    const std::uint64_t volumeBytes = volume.bytes().size();
    const char* advice = " (raise --max-memory, or choose an --iso that gives a smaller surface)";
    if (volumeBytes >= budget) {
        return makeError(ErrorCode::TooLarge,
                         "no memory left for the mesh under --max-memory" + std::string(advice));
    }
    surface::IsosurfaceOptions iso;
    iso.iso = *o.iso;
    iso.threads = o.input.threads;
    iso.progress = progress;
    iso.maxBytes = budget - volumeBytes;
    auto mesh = surface::extractIsosurface(volume, iso);
    if (!mesh) {
        Error e = std::move(mesh).error();
        if (e.code == ErrorCode::TooLarge)
            e.message += advice;
        return e;
    }
    const std::uint64_t need =
        volumeBytes + surface::meshBytes(*mesh) +
        surface::processingBytes(*mesh, o.largest, smoothIterations(o) > 0, o.decimate < 1);
    if (need > budget) {
        char msg[300];
        std::snprintf(msg, sizeof msg,
                      "--largest/--smooth/--decimate on the mesh of %zu triangles would need about "
                      "%llu MiB, over "
                      "--max-memory %llu MiB (raise --max-memory, or leave them out)",
                      mesh->triangleCount(), (unsigned long long)(need >> 20),
                      (unsigned long long)(budget >> 20));
        return makeError(ErrorCode::TooLarge, msg);
    }
    if (o.largest)
        surface::keepLargestComponent(*mesh);
    if (smoothIterations(o) > 0) {
        surface::SmoothOptions s;
        s.iterations = smoothIterations(o);
        LUCENT_TRY(surface::smoothTaubin(*mesh, s));
    }
    if (o.decimate < 1)
        LUCENT_TRY(surface::decimate(*mesh, o.decimate));
    if (o.ras)
        surface::toRas(*mesh);
    return mesh;
}

namespace {

int runSurface(const SurfaceOptions& o) {
    if (auto ok = validateSurfaceOptions(o); !ok)
        return reportError(ok.error());
    if (o.segmentation.given())
        return runSegmentSurfaces(o);
    if (auto ok = checkOutputs({o.input.input}, {{o.output}}); !ok)
        return reportError(ok.error());
    auto volume = loadInput(o.input);
    if (!volume)
        return reportError(volume.error());
    Stopwatch watch;
    Result<surface::Mesh> mesh = [&] {
        ProgressBar bar("surface");
        return buildSurface(*volume, o, bar.callback());
    }();
    if (!mesh) {
        Error e = std::move(mesh).error();
        if (e.path.empty())
            e.path = o.input.input;
        return reportError(e);
    }
    const double buildMs = watch.elapsedMs();
    if (auto written = surface::writeMesh(*mesh, o.output); !written)
        return reportError(written.error());
    const double totalMs = watch.elapsedMs();
    const surface::MeshMetrics m = surface::measureMesh(*mesh);
    std::printf("vertices: %zu\n", mesh->vertexCount());
    std::printf("triangles: %zu\n", mesh->triangleCount());
    std::printf("surface area: %.1f mm^2\n", m.areaMm2);
    if (m.closed) {
        std::printf("enclosed volume: %.3f mL\n", std::fabs(m.volumeMm3) / 1000.0);
    } else {
        std::printf("enclosed volume: n/a (open mesh: %lld boundary, %lld non-manifold edges)\n",
                    static_cast<long long>(m.boundaryEdges),
                    static_cast<long long>(m.nonManifoldEdges));
    }
    std::printf("time: %.0f ms (surface %.0f ms, write %.0f ms)\n", totalMs, buildMs,
                totalMs - buildMs);
    std::printf("wrote %s\n", o.output.c_str());
    return 0;
}

}  // namespace

void registerSurface(CLI::App& app) {
    auto o = std::make_shared<SurfaceOptions>();
    auto* cmd =
        app.add_subcommand("surface", "Isosurface mesh (STL, PLY or OBJ) in LPS millimetres");
    cmd->add_option("-o,--output", o->output,
                    "Output mesh: .stl (binary), .ply (binary) or .obj; with --segmentation, a "
                    "folder of <label>_<name>.<format> meshes (<layer>-<label>_<name> with several "
                    "--segmentation, layers counted from 1)")
        ->required();
    addSurfaceOptions(*cmd, *o);
    addSegmentationOptions(*cmd, o->segmentation, false);
    cmd->add_option("--show-segments", o->showSegments,
                    "With --segmentation: only these labels (e.g. 1,4,7; default every label "
                    "the colour table does not hide); repeatable, the k-th list for the k-th "
                    "--segmentation")
        ->allow_extra_args(false);
    cmd->add_option("--mesh-format", o->meshFormat, "With --segmentation: stl, ply or obj")
        ->default_val("stl");
    cmd->callback([o] { exitCode() = runSurface(*o); });
}

}  // namespace lucent::cli
