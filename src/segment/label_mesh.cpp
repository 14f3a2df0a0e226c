#include <lucent/segment/label_mesh.h>
#include <lucent/surface/isosurface.h>
#include <lucent/surface/mesh_processing.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace lucent::segment {

namespace {

// Normalised Gaussian taps for sigma (in voxels), radius ceil(3 sigma).
std::vector<float> gaussianTaps(double sigma) {
    const int radius = static_cast<int>(std::ceil(3 * sigma));
    std::vector<float> taps(static_cast<std::size_t>(2 * radius + 1));
    double sum = 0;
    for (int t = -radius; t <= radius; ++t) {
        const double w = std::exp(-0.5 * t * t / (sigma * sigma));
        taps[static_cast<std::size_t>(t + radius)] = static_cast<float>(w);
        sum += w;
    }
    for (auto& w : taps) w = static_cast<float>(w / sum);
    return taps;
}

// Separable blur of `values` (dims d) along one axis, zero outside.
void blurAxis(std::vector<float>& values,
              const Vec3i& d,
              int axis,
              const std::vector<float>& taps,
              int threads) {
    const std::vector<float> source = values;
    const std::int64_t radius = static_cast<std::int64_t>(taps.size() / 2);
    const std::int64_t stride = axis == 0 ? 1 : (axis == 1 ? d.x : d.x * d.y);
    const std::int64_t length = d[axis];
    parallelFor(
        d.z,
        [&](std::int64_t k) {
            for (std::int64_t j = 0; j < d.y; ++j) {
                for (std::int64_t i = 0; i < d.x; ++i) {
                    const std::int64_t at = i + d.x * (j + d.y * k);
                    const std::int64_t pos = axis == 0 ? i : (axis == 1 ? j : k);
                    double sum = 0;
                    for (std::int64_t t = -radius; t <= radius; ++t) {
                        const std::int64_t p = pos + t;
                        if (p < 0 || p >= length)
                            continue;
                        sum += double(taps[static_cast<std::size_t>(t + radius)]) *
                               double(source[static_cast<std::size_t>(at + t * stride)]);
                    }
                    values[static_cast<std::size_t>(at)] = static_cast<float>(sum);
                }
            }
        },
        threads);
}

Result<void> checkOptions(const LabelMeshOptions& o) {
    if (!(o.blurVoxels >= 0 && o.blurVoxels <= 4)) {
        return makeError(ErrorCode::InvalidArgument, "label blur must be 0 to 4 voxels");
    }
    if (o.smoothIterations < 0 || o.smoothIterations > 10000) {
        return makeError(ErrorCode::InvalidArgument, "smoothing must be 0 to 10000 iterations");
    }
    return {};
}

}  // namespace

std::map<int, IndexBox> labelBoxes(const LabelMap& labels) {
    std::map<int, IndexBox> boxes;
    const auto& d = labels.geometry().dims;
    for (std::int64_t k = 0; k < d.z; ++k)
        for (std::int64_t j = 0; j < d.y; ++j)
            for (std::int64_t i = 0; i < d.x; ++i) {
                const int label = labels.labelAtIndex(i, j, k);
                if (label == 0)
                    continue;
                const Vec3i p{i, j, k};
                auto [it, inserted] = boxes.try_emplace(label, IndexBox{p, p});
                if (inserted)
                    continue;
                for (int a = 0; a < 3; ++a) {
                    it->second.lower[a] = std::min(it->second.lower[a], p[a]);
                    it->second.upper[a] = std::max(it->second.upper[a], p[a]);
                }
            }
    return boxes;
}

Result<surface::Mesh> extractLabelMesh(const LabelMap& labels,
                                       int label,
                                       const IndexBox& box,
                                       const LabelMeshOptions& options) {
    LUCENT_TRY(checkOptions(options));
    // A margin of empty voxels around the label closes the surface and holds the blur's tail.
    const std::int64_t margin = static_cast<std::int64_t>(std::ceil(3 * options.blurVoxels)) + 1;
    VolumeGeometry sub = labels.geometry();
    const Vec3i lower = box.lower - Vec3i{margin, margin, margin};
    sub.dims = box.upper - box.lower + Vec3i{2 * margin + 1, 2 * margin + 1, 2 * margin + 1};
    sub.originMm = labels.geometry().worldFromIndex().apply(toDouble(lower));
    const std::uint64_t gridBytes = static_cast<std::uint64_t>(sub.voxelCount()) * 4 * 2;
    if (options.maxBytes && gridBytes > options.maxBytes) {
        return makeError(ErrorCode::TooLarge, "label " + std::to_string(label) + " needs " +
                                                  std::to_string(gridBytes >> 20) +
                                                  " MiB for its surface, over the memory limit");
    }
    LUCENT_ASSIGN_OR_RETURN(Volume indicator, Volume::create(sub, VoxelType::Float32));
    auto values = indicator.voxels<float>();
    bool any = false;
    for (std::int64_t k = 0; k < sub.dims.z; ++k)
        for (std::int64_t j = 0; j < sub.dims.y; ++j)
            for (std::int64_t i = 0; i < sub.dims.x; ++i) {
                if (labels.labelAtIndex(i + lower.x, j + lower.y, k + lower.z) != label)
                    continue;
                values[static_cast<std::size_t>(indicator.linearIndex(i, j, k))] = 1.0f;
                any = true;
            }
    if (!any) {
        return makeError(ErrorCode::InvalidArgument,
                         "label " + std::to_string(label) + " is not in the segmentation");
    }
    if (options.blurVoxels > 0) {
        std::vector<float> blurred(values.begin(), values.end());
        const auto taps = gaussianTaps(options.blurVoxels);
        for (int axis = 0; axis < 3; ++axis)
            blurAxis(blurred, sub.dims, axis, taps, options.threads);
        // A label thinner than the blur (a voxel or a one-voxel line) would vanish below 0.5:
        // such labels keep their voxel surface.
        if (*std::max_element(blurred.begin(), blurred.end()) > 0.55f) {
            std::copy(blurred.begin(), blurred.end(), values.begin());
        }
    }
    surface::IsosurfaceOptions iso;
    iso.iso = 0.5;
    iso.threads = options.threads;
    iso.progress = options.progress;
    iso.maxBytes = options.maxBytes ? options.maxBytes - std::min(options.maxBytes, gridBytes) : 0;
    LUCENT_ASSIGN_OR_RETURN(surface::Mesh mesh, surface::extractIsosurface(indicator, iso));
    if (options.smoothIterations > 0) {
        surface::SmoothOptions smooth;
        smooth.iterations = options.smoothIterations;
        LUCENT_TRY(surface::smoothTaubin(mesh, smooth));
    }
    return mesh;
}

}  // namespace lucent::segment
