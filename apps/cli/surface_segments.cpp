#include "surface_segments.h"

#include <lucent/io/atomic_folder.h>
#include <lucent/segment/label_mesh.h>
#include <lucent/surface/mesh_processing.h>
#include <lucent/surface/mesh_writers.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>

namespace lucent::cli {

namespace {

bool isMeshName(const std::string& name) {
    for (const char* ext : {".stl", ".ply", ".obj"}) {
        const std::string e = ext;
        if (name.size() > e.size() && name.compare(name.size() - e.size(), e.size(), e) == 0) {
            return true;
        }
    }
    return false;
}

// "7_Precentral_L.stl": the label first (names repeat, labels do not), then the name with
// anything but letters, digits, '-' and '_' replaced, so it is a safe file name everywhere.
// With several label maps, their number first ("2-1_liver.stl"): labels repeat across maps.
std::string meshFileName(const std::string& layerPrefix,
                         int label,
                         const std::string& name,
                         const std::string& extension) {
    std::string safe;
    for (const char c : name.substr(0, 64)) {
        safe += std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' ? c : '_';
    }
    return layerPrefix + std::to_string(label) + (safe.empty() ? "" : "_" + safe) + "." + extension;
}

Result<void> writeLabelMesh(const Segmentation& s,
                            const std::string& layerPrefix,
                            int label,
                            const segment::IndexBox& box,
                            const SurfaceOptions& o,
                            const std::filesystem::path& folder) {
    segment::LabelMeshOptions options;
    options.smoothIterations = smoothIterations(o);
    options.threads = o.input.threads;
    options.maxBytes = std::uint64_t(o.input.maxMemoryMb * 1024.0 * 1024.0);
    LUCENT_ASSIGN_OR_RETURN(surface::Mesh mesh,
                            segment::extractLabelMesh(s.labels, label, box, options));
    if (o.decimate < 1)
        LUCENT_TRY(surface::decimate(mesh, o.decimate));
    if (o.ras)
        surface::toRas(mesh);
    const std::string name = s.colors.styleOf(label).name;
    const std::string file = meshFileName(layerPrefix, label, name, o.meshFormat);
    LUCENT_TRY(surface::writeMesh(mesh, folder / file));
    const auto m = surface::measureMesh(mesh);
    std::printf("%6d  %-24s %9zu triangles  %10.3f mL  %s\n", label, name.c_str(),
                mesh.triangleCount(), m.closed ? std::fabs(m.volumeMm3) / 1000.0 : NAN,
                file.c_str());
    return {};
}

Result<void> writeAll(const SurfaceOptions& o) {
    if (!isMeshName("x." + o.meshFormat)) {
        return makeError(ErrorCode::InvalidArgument, "--mesh-format must be stl, ply or obj");
    }
    LUCENT_ASSIGN_OR_RETURN(const auto shownPerLayer,
                            parseLabelLists(o.showSegments, o.segmentation.segmentations.size()));
    LUCENT_ASSIGN_OR_RETURN(const Volume anatomy, loadInput(o.input));
    LUCENT_ASSIGN_OR_RETURN(const auto layers, loadSegmentations(o.segmentation, o.input, anatomy));
    LUCENT_ASSIGN_OR_RETURN(auto folder, io::AtomicFolder::create(o.output, isMeshName));
    ProgressBar bar("surfaces");
    for (std::size_t n = 0; n < layers.size(); ++n) {
        const Segmentation& s = layers[n];
        const auto& shown = shownPerLayer[n];
        const std::string prefix = layers.size() > 1 ? std::to_string(n + 1) + "-" : "";
        const auto boxes = segment::labelBoxes(s.labels);
        std::size_t done = 0;
        for (const auto& [label, box] : boxes) {
            bar.update((double(n) + double(done++) / double(boxes.size())) / double(layers.size()));
            const bool wanted = shown.empty()
                                    ? s.colors.styleOf(label).visible
                                    : std::find(shown.begin(), shown.end(), label) != shown.end();
            if (wanted)
                LUCENT_TRY(writeLabelMesh(s, prefix, label, box, o, folder.path()));
        }
    }
    LUCENT_TRY(folder.commit());
    std::printf("wrote %s\n", o.output.c_str());
    return {};
}

}  // namespace

int runSegmentSurfaces(const SurfaceOptions& o) {
    std::vector<std::string> inputs{o.input.input};
    std::vector<std::string> textFiles;
    o.segmentation.appendFiles(inputs, textFiles);
    if (auto ok = checkOutputs(inputs, {{o.output, true}}, textFiles); !ok)
        return reportError(ok.error());
    if (auto ok = writeAll(o); !ok)
        return reportError(ok.error());
    return 0;
}

}  // namespace lucent::cli
