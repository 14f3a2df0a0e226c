// `lucent info INPUT [--json] [--show-phi]`: geometry, type, value range and series of an input.
#include <lucent/io/dicom.h>
#include <lucent/io/open.h>
#include <lucent/render/memory.h>

#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "cli_common.h"
#include "info_sequence.h"

namespace lucent::cli {

namespace {

struct InfoOptions {
    InputOptions input;
    bool json = false;
    bool showPhi = false;
};

// Adding 0.0 turns -0.0 (from negating RAS zeros) into 0.0 so output does not show "-0".
Vec3d clean(const Vec3d& v) {
    return {v.x + 0.0, v.y + 0.0, v.z + 0.0};
}
nlohmann::json vec(const Vec3d& v) {
    const Vec3d c = clean(v);
    return {c.x, c.y, c.z};
}

nlohmann::json seriesJson(const std::vector<io::DicomSeriesSummary>& series) {
    nlohmann::json list = nlohmann::json::array();
    for (const auto& s : series) {
        list.push_back({{"uid", s.seriesInstanceUid},
                        {"description", s.description},
                        {"modality", s.modality},
                        {"images", s.imageCount},
                        {"rows", s.rows},
                        {"columns", s.columns}});
    }
    return list;
}

constexpr double kMiB = 1024.0 * 1024.0;

// What a render of v holds: measured against the memory available with v loaded (the
// renderer's own choice), the smoothed gradient priced apart (--gradient-smoothing, or a
// preset that sets gradientSmoothingMm).
render::RenderMemory renderMemoryOf(const Volume& v) {
    return render::renderMemory(v, 0, availableMemoryBytes());
}
std::uint64_t smoothedBytesOf(const Volume& v) {
    return render::renderMemory(v, 1, 0).smoothedBytes;
}

nlohmann::json renderMemoryJson(const Volume& v) {
    const render::RenderMemory m = renderMemoryOf(v);
    nlohmann::json j = {{"total_mib", double(m.total()) / kMiB},
                        {"volume_mib", double(m.volumeBytes) / kMiB},
                        {"bricked_copy_mib", double(m.bricksBytes) / kMiB},
                        {"min_max_grid_mib", double(m.gridBytes) / kMiB},
                        {"smoothed_gradient_mib", double(smoothedBytesOf(v)) / kMiB},
                        {"bricked", m.bricked}};
    if (!m.bricked)
        j["no_bricked_copy"] = m.noBricksReason;
    return j;
}

void printRenderMemory(const Volume& v) {
    const render::RenderMemory m = renderMemoryOf(v);
    char bricks[160];
    if (m.bricked) {
        std::snprintf(bricks, sizeof bricks, "bricked copy %.1f MiB (the SIMD kernels' layout)",
                      double(m.bricksBytes) / kMiB);
    } else {
        std::snprintf(bricks, sizeof bricks, "no bricked copy (%s)", m.noBricksReason);
    }
    std::printf(
        "render       %.1f MiB: volume %.1f + %s + min/max grid %.1f MiB; "
        "%.1f MiB more with a smoothed gradient (--gradient-smoothing)\n",
        double(m.total()) / kMiB, double(m.volumeBytes) / kMiB, bricks, double(m.gridBytes) / kMiB,
        double(smoothedBytesOf(v)) / kMiB);
}

nlohmann::json infoJson(const Volume& v,
                        const std::vector<io::DicomSeriesSummary>& series,
                        bool showPhi) {
    const ValueRange r = v.range();
    const auto& g = v.geometry();
    nlohmann::json j = {
        {"dims", {g.dims.x, g.dims.y, g.dims.z}},
        {"spacing", vec(g.spacingMm)},
        {"origin", vec(g.originMm)},
        {"direction", {vec(g.direction.col(0)), vec(g.direction.col(1)), vec(g.direction.col(2))}},
        {"orientation", g.orientationCode()},
        {"scalar_type", toString(v.type())},
        {"range", {r.min, r.max}},
        {"modality", v.info().modality},
        {"format", v.info().sourceFormat},
        {"series", seriesJson(series)},
        {"notes", v.info().notes},
        {"display_inverted", v.info().displayInverted},
        {"render_memory", renderMemoryJson(v)},
    };
    if (!v.info().photometric.empty())
        j["photometric"] = v.info().photometric;
    if (!v.info().seriesInstanceUid.empty())
        j["series_uid"] = v.info().seriesInstanceUid;
    if (!v.info().seriesDescription.empty())
        j["series_description"] = v.info().seriesDescription;
    if (showPhi) {
        nlohmann::json phi = nlohmann::json::object();
        for (const auto& [key, value] : v.info().patientFields) phi[key] = value;
        j["patient"] = phi;
    }
    return j;
}

void printText(const std::string& input,
               const Volume& v,
               const std::vector<io::DicomSeriesSummary>& series,
               bool showPhi) {
    const auto& g = v.geometry();
    const ValueRange r = v.range();
    const bool hu = v.info().modality == "CT";
    std::printf("input        %s\n", input.c_str());
    std::printf("format       %s\n", v.info().sourceFormat.c_str());
    std::printf("modality     %s\n",
                v.info().modality.empty() ? "(unknown)" : v.info().modality.c_str());
    if (!v.info().seriesDescription.empty())
        std::printf("description  %s\n", v.info().seriesDescription.c_str());
    std::printf("dims         %lld x %lld x %lld\n", (long long)g.dims.x, (long long)g.dims.y,
                (long long)g.dims.z);
    std::printf("spacing      %.6g x %.6g x %.6g mm\n", g.spacingMm.x, g.spacingMm.y,
                g.spacingMm.z);
    std::printf("origin       %.4f, %.4f, %.4f mm (LPS, centre of voxel 0,0,0)\n", g.originMm.x,
                g.originMm.y, g.originMm.z);
    const char* axes[3] = {"i", "j", "k"};
    for (int a = 0; a < 3; ++a) {
        const Vec3d d = clean(g.direction.col(a));
        std::printf("%s %s axis       %+.6f, %+.6f, %+.6f (LPS)\n",
                    a == 0 ? "direction" : "         ", axes[a], d.x, d.y, d.z);
    }
    std::printf("orientation  %s\n", g.orientationCode().c_str());
    std::printf("scalar type  %s\n", toString(v.type()));
    std::printf("range        %g .. %g%s\n", r.min, r.max, hu ? " HU" : "");
    if (!v.info().photometric.empty()) {
        std::printf("photometric  %s%s\n", v.info().photometric.c_str(),
                    v.info().displayInverted
                        ? " (values as rescaled; displayed inverted, lowest white)"
                        : "");
    }
    const double mib = double(v.bytes().size()) / (1024.0 * 1024.0);
    std::printf("memory       %.1f MiB\n", mib);
    printRenderMemory(v);
    for (const auto& note : v.info().notes) std::printf("note         %s\n", note.c_str());
    if (showPhi) {
        for (const auto& [key, value] : v.info().patientFields)
            std::printf("phi          %s = %s\n", key.c_str(), value.c_str());
    }
    if (!series.empty()) {
        std::printf("series       %zu found (the one read: %s)\n", series.size(),
                    v.info().seriesInstanceUid.c_str());
        for (const auto& s : series) {
            std::printf("  %s  %-3s %4d images %dx%d  %s\n", s.seriesInstanceUid.c_str(),
                        s.modality.c_str(), s.imageCount, s.columns, s.rows, s.description.c_str());
        }
    }
}

int runInfo(const InfoOptions& o) {
    auto readOptions = toReadOptions(o.input);
    if (!readOptions)
        return reportError(readOptions.error());
    readOptions->readPatientFields = o.showPhi;
    ProgressBar bar("loading");
    readOptions->progress = bar.callback();
    auto volume = openQuietly(o.input.input, *readOptions);
    if (!volume)
        return reportError(volume.error());
    std::vector<io::DicomSeriesSummary> series;
    if (volume->info().sourceFormat == "dicom" && std::filesystem::is_directory(o.input.input)) {
        auto listed = io::listDicomSeries(o.input.input, *readOptions);
        if (listed)
            series = std::move(listed).value();
    }
    std::optional<ultrasound::TrackedSequence> sequence;
    if (std::filesystem::is_regular_file(o.input.input) &&
        ultrasound::isTrackedSequence(o.input.input)) {
        auto read = ultrasound::readTrackedSequence(o.input.input, *readOptions);
        if (!read)
            return reportError(read.error());
        sequence = std::move(read).value();
    }
    if (o.json) {
        nlohmann::json j = infoJson(*volume, series, o.showPhi);
        if (sequence)
            j["sequence"] = sequenceJson(*sequence);
        std::printf("%s\n", j.dump(2).c_str());
    } else {
        printText(o.input.input, *volume, series, o.showPhi);
        if (sequence)
            printSequence(*sequence);
    }
    return 0;
}

}  // namespace

void registerInfo(CLI::App& app) {
    auto options = std::make_shared<InfoOptions>();
    auto* cmd =
        app.add_subcommand("info",
                           "Print dims, spacing, origin, direction, orientation, type, value "
                           "range, modality and (DICOM) every series found");
    addInputOptions(*cmd, options->input);
    cmd->add_flag(
        "--json", options->json,
        "Print one JSON object (keys: dims, spacing, origin, direction, orientation, scalar_type, "
        "range, modality, series, photometric, display_inverted, ...)");
    cmd->add_flag("--show-phi", options->showPhi,
                  "Also print patient-identifying DICOM fields (off by default)");
    cmd->callback([options] { exitCode() = runInfo(*options); });
}

}  // namespace lucent::cli
