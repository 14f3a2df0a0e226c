#include "crop_box.h"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace lucent::viewer {

render::CropBox fullCropBox(const Volume& volume) {
    render::CropBox box;
    const Vec3i& d = volume.dims();
    box.lower = {0, 0, 0};
    box.upper = {d.x - 1, d.y - 1, d.z - 1};
    return box;
}

render::CropBox effectiveCropBox(const Volume& volume, const std::optional<render::CropBox>& box) {
    render::CropBox b = fullCropBox(volume);
    if (!box)
        return b;
    for (int a = 0; a < 3; ++a) {
        const std::int64_t n = volume.dims()[a];
        b.lower[a] = std::clamp<std::int64_t>(box->lower[a], 0, n - 1);
        b.upper[a] = std::clamp<std::int64_t>(box->upper[a], b.lower[a], n - 1);
    }
    return b;
}

std::optional<render::CropBox> normalizedCrop(const Volume& volume, const render::CropBox& box) {
    const render::CropBox b = effectiveCropBox(volume, box);
    const render::CropBox full = fullCropBox(volume);
    if (b.lower == full.lower && b.upper == full.upper)
        return std::nullopt;
    return b;
}

double cropFaceIndex(const render::CropBox& box, int axis, bool upper) {
    return upper ? double(box.upper[axis]) + 0.5 : double(box.lower[axis]) - 0.5;
}

std::array<Vec3d, 8> cropCornersMm(const Volume& volume, const render::CropBox& box) {
    const Affine3 worldFromIndex = volume.worldFromIndex();
    std::array<Vec3d, 8> corners;
    for (int c = 0; c < 8; ++c) {
        Vec3d p;
        for (int a = 0; a < 3; ++a) p[a] = cropFaceIndex(box, a, (c >> a) & 1);
        corners[std::size_t(c)] = worldFromIndex.apply(p);
    }
    return corners;
}

Vec3d cropFaceCentreMm(const Volume& volume, const render::CropBox& box, int axis, bool upper) {
    Vec3d p;
    for (int a = 0; a < 3; ++a)
        p[a] = (cropFaceIndex(box, a, false) + cropFaceIndex(box, a, true)) / 2;
    p[axis] = cropFaceIndex(box, axis, upper);
    return volume.worldFromIndex().apply(p);
}

int worldAxisOf(const Volume& volume, int indexAxis) {
    const Vec3d dir = volume.direction().col(indexAxis);
    int k = 0;
    for (int c = 1; c < 3; ++c) {
        if (std::abs(dir[c]) > std::abs(dir[k]))
            k = c;
    }
    return k;
}

QString patientPosition(double mm, int worldAxis, bool unit) {
    static const char kNegative[] = {'R', 'A', 'I'};  // LPS: -x right, -y anterior, -z inferior
    static const char kPositive[] = {'L', 'P', 'S'};
    const double rounded = std::round(mm * 10) / 10;  // no "R -0.0"
    const char letter = rounded < 0 ? kNegative[worldAxis] : kPositive[worldAxis];
    return QString("%1 %2%3")
        .arg(QChar(letter))
        .arg(std::abs(rounded), 0, 'f', 1)
        .arg(unit ? " mm" : "");
}

QString cropFaceText(const Volume& volume, const render::CropBox& box, int axis, bool upper) {
    const int k = worldAxisOf(volume, axis);
    return patientPosition(cropFaceCentreMm(volume, box, axis, upper)[k], k);
}

QString cropAxisText(const Volume& volume, const render::CropBox& box, int axis) {
    const int k = worldAxisOf(volume, axis);
    double a = cropFaceCentreMm(volume, box, axis, false)[k];
    double b = cropFaceCentreMm(volume, box, axis, true)[k];
    if (a > b)
        std::swap(a, b);
    return QString("%1 \u2026 %2").arg(patientPosition(a, k), patientPosition(b, k));
}

Result<Volume> cropVolume(const Volume& volume,
                          const render::CropBox& box,
                          bool closeCut,
                          double fill) {
    const render::CropBox b = effectiveCropBox(volume, box);
    const Vec3i& d = volume.dims();
    // The border layers: one voxel before / after the box on each axis that it cuts.
    Vec3i before{0, 0, 0}, after{0, 0, 0};
    if (closeCut) {
        for (int a = 0; a < 3; ++a) {
            before[a] = b.lower[a] > 0 ? 1 : 0;
            after[a] = b.upper[a] < d[a] - 1 ? 1 : 0;
        }
    }
    VolumeGeometry g = volume.geometry();
    for (int a = 0; a < 3; ++a) g.dims[a] = b.upper[a] - b.lower[a] + 1 + before[a] + after[a];
    Vec3d first;
    for (int a = 0; a < 3; ++a) first[a] = double(b.lower[a] - before[a]);
    g.originMm = volume.worldFromIndex().apply(first);
    LUCENT_ASSIGN_OR_RETURN(Volume out, Volume::create(g, volume.type()));
    out.info() = volume.info();
    if (closeCut) {
        for (std::int64_t k = 0; k < g.dims.z; ++k)
            for (std::int64_t j = 0; j < g.dims.y; ++j)
                for (std::int64_t i = 0; i < g.dims.x; ++i) out.setValue(i, j, k, fill);
    }
    // Row by row: the kept runs along i are contiguous in both volumes.
    const std::size_t bpv = bytesPerVoxel(volume.type());
    const std::size_t run = std::size_t(b.upper.x - b.lower.x + 1) * bpv;
    const auto src = volume.bytes();
    const auto dst = out.bytes();
    for (std::int64_t k = b.lower.z; k <= b.upper.z; ++k) {
        for (std::int64_t j = b.lower.y; j <= b.upper.y; ++j) {
            const std::int64_t from = volume.linearIndex(b.lower.x, j, k);
            const std::int64_t to =
                out.linearIndex(before.x, j - b.lower.y + before.y, k - b.lower.z + before.z);
            std::memcpy(dst.data() + std::size_t(to) * bpv, src.data() + std::size_t(from) * bpv,
                        run);
        }
    }
    return out;
}

}  // namespace lucent::viewer
