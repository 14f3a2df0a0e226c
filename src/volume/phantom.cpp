#include <lucent/core/parallel.h>
#include <lucent/volume/phantom.h>
#include <lucent/volume/phantom_slab.h>

#include <algorithm>
#include <cmath>

namespace lucent {

namespace {

// Tissue values (HU), after typical CT numbers.
constexpr double kAirHu = -1000;
constexpr double kSoftTissueHu = 40;
constexpr double kBoneHu = 1000;
constexpr double kGreyMatterHu = 38;
constexpr double kWhiteMatterHu = 28;
constexpr double kCsfHu = 8;
constexpr double kEyeHu = 12;

// Head extent as a fraction of the field of view, so the phantom scales with its dims.
struct HeadShape {
    Vec3d centre;      // mm
    Vec3d semiAxesMm;  // skin ellipsoid
};

HeadShape headShape(const HeadPhantomOptions& o) {
    const Vec3d fov = cwiseMul(toDouble(o.dims), o.spacingMm);
    // Shift the head down a little so the neck leaves the bottom and the crown has room.
    return {{0, 0, -0.04 * fov.z}, {0.36 * fov.x, 0.40 * fov.y, 0.42 * fov.z}};
}

double ellipsoidRadius(const Vec3d& p, const Vec3d& c, const Vec3d& a) {
    const Vec3d d = p - c;
    return std::sqrt((d.x / a.x) * (d.x / a.x) + (d.y / a.y) * (d.y / a.y) +
                     (d.z / a.z) * (d.z / a.z));
}

// Smooth blend across a boundary about two voxels wide (partial volume): with one voxel the
// shaded surfaces showed the voxel layers as rings.
double blend(double inside, double outside, double signedDistMm, double widthMm) {
    const double t = std::clamp(0.5 - signedDistMm / (2.0 * widthMm), 0.0, 1.0);
    return outside + (inside - outside) * (t * t * (3 - 2 * t));
}

double headValue(const Vec3d& p, const HeadShape& h, double voxelMm) {
    const Vec3d& a = h.semiAxesMm;
    const double minAxis = std::min({a.x, a.y, a.z});
    // Nose: a soft-tissue ellipsoid on the anterior face (anterior is -y in LPS).
    const Vec3d noseCentre = h.centre + Vec3d{0, -0.92 * a.y, -0.15 * a.z};
    const Vec3d noseAxes{0.12 * a.x, 0.18 * a.y, 0.22 * a.z};
    const double rNose = ellipsoidRadius(p, noseCentre, noseAxes);
    const double rSkin = ellipsoidRadius(p, h.centre, a);
    // Neck: a cylinder below the head centre.
    const Vec3d d = p - h.centre;
    const double neckR = std::sqrt((d.x / (0.55 * a.x)) * (d.x / (0.55 * a.x)) +
                                   (d.y / (0.6 * a.y)) * (d.y / (0.6 * a.y)));
    const bool belowCentre = d.z < -0.5 * a.z;

    double skinDist = (rSkin - 1) * minAxis;
    skinDist = std::min(skinDist, (rNose - 1) * std::min({noseAxes.x, noseAxes.y, noseAxes.z}));
    if (belowCentre)
        skinDist = std::min(skinDist, (neckR - 1) * 0.55 * a.x);
    double v = blend(kSoftTissueHu, kAirHu, skinDist, voxelMm);
    if (skinDist > voxelMm)
        return v;

    // Skull: a shell between 0.86 and 0.94 of the skin radius, open below the neck line.
    const double skullOuter = (rSkin - 0.94) * minAxis;
    const double skullInner = (rSkin - 0.86) * minAxis;
    if (d.z > -0.55 * a.z) {
        const double bone = blend(kBoneHu, v, skullOuter, voxelMm);
        v = blend(v, bone, skullInner, voxelMm);
        // Brain inside the skull: grey matter rim, white matter core.
        if (skullInner < 0) {
            const double grey = blend(kGreyMatterHu, v, skullInner + 1.5 * voxelMm, voxelMm);
            const double white = blend(kWhiteMatterHu, grey, (rSkin - 0.72) * minAxis, voxelMm);
            v = white;
            // Two lateral ventricles (asymmetric in size would break left/right symmetry tests;
            // they are symmetric, the markers carry the asymmetry).
            for (double side : {-1.0, 1.0}) {
                const Vec3d vc = h.centre + Vec3d{side * 0.14 * a.x, -0.05 * a.y, 0.08 * a.z};
                const double rv = ellipsoidRadius(p, vc, {0.08 * a.x, 0.30 * a.y, 0.12 * a.z});
                v = blend(kCsfHu, v, (rv - 1) * 0.08 * a.x, voxelMm);
            }
        }
    }
    // Eyes: two spheres in the anterior soft tissue.
    for (double side : {-1.0, 1.0}) {
        const Vec3d ec = h.centre + Vec3d{side * 0.38 * a.x, -0.78 * a.y, 0.02 * a.z};
        const double re = length(p - ec) / (0.13 * a.x);
        v = blend(kEyeHu, v, (re - 1) * 0.13 * a.x, voxelMm);
    }
    return v;
}

struct Marker {
    Vec3d centreMm;
    double halfSizeMm;
    double value;
};

std::array<Marker, 3> markers(const HeadPhantomOptions& o) {
    const PhantomMarkers m = headPhantomMarkers(o);
    const double s = 2.5 * std::max({o.spacingMm.x, o.spacingMm.y, o.spacingMm.z});
    return {Marker{m.leftMm, s, kPhantomLeftMarkerHu},
            Marker{m.anteriorMm, s, kPhantomAnteriorMarkerHu},
            Marker{m.superiorMm, s, kPhantomSuperiorMarkerHu}};
}

}  // namespace

PhantomMarkers headPhantomMarkers(const HeadPhantomOptions& o) {
    const HeadShape h = headShape(o);
    const Vec3d& a = h.semiAxesMm;
    // Left is +x, anterior is -y, superior is +z in LPS.
    return {h.centre + Vec3d{1.04 * a.x, 0, 0}, h.centre + Vec3d{0, -1.13 * a.y, -0.15 * a.z},
            h.centre + Vec3d{0, 0.1 * a.y, 1.04 * a.z}};
}

namespace {

Result<Volume> phantomSlab(const HeadPhantomOptions& o,
                           std::int64_t z0,
                           std::int64_t z1,
                           std::uint64_t maxBytes) {
    if (!(z0 >= 0 && z0 < z1 && z1 <= o.dims.z))
        return makeError(ErrorCode::InvalidArgument, "phantom slab outside the phantom");
    VolumeGeometry g;
    g.dims = o.dims;
    g.spacingMm = o.spacingMm;
    // Centre the volume on the world origin.
    g.originMm = cwiseMul(toDouble(o.dims) - Vec3d{1, 1, 1}, o.spacingMm) * -0.5;
    const Affine3 w = g.worldFromIndex();
    VolumeGeometry slab = g;
    slab.dims.z = z1 - z0;
    slab.originMm = w.apply(Vec3d{0, 0, double(z0)});
    LUCENT_ASSIGN_OR_RETURN(Volume volume,
                            Volume::createForOverwrite(slab, VoxelType::Int16, maxBytes));
    volume.info().modality = "CT";
    volume.info().sourceFormat = "phantom";
    volume.info().seriesDescription = "Lucent head phantom";

    const HeadShape h = headShape(o);
    const auto marks = markers(o);
    const double voxelMm = std::min({o.spacingMm.x, o.spacingMm.y, o.spacingMm.z});
    auto voxels = volume.voxels<std::int16_t>();
    parallelFor(z1 - z0, [&](std::int64_t kSlab) {
        const std::int64_t k = z0 + kSlab;
        for (std::int64_t j = 0; j < o.dims.y; ++j) {
            for (std::int64_t i = 0; i < o.dims.x; ++i) {
                const Vec3d p = w.apply(toDouble(Vec3i{i, j, k}));
                double v = headValue(p, h, voxelMm);
                // Markers are hard-edged cubes, so their exact value is unique in the volume.
                for (const Marker& m : marks) {
                    const Vec3d d = p - m.centreMm;
                    if (std::abs(d.x) <= m.halfSizeMm && std::abs(d.y) <= m.halfSizeMm &&
                        std::abs(d.z) <= m.halfSizeMm) {
                        v = m.value;
                    }
                }
                // Round half away from zero; values near marker values cannot arise from blends
                // because blends lie between tissue values below 1000 HU.
                voxels[static_cast<std::size_t>(volume.linearIndex(i, j, kSlab))] =
                    static_cast<std::int16_t>(std::lround(std::clamp(v, -1024.0, 3071.0)));
            }
        }
    });
    return volume;
}

}  // namespace

Result<Volume> makeHeadPhantom(const HeadPhantomOptions& o) {
    return phantomSlab(o, 0, o.dims.z, kDefaultMaxVolumeBytes);
}

Result<Volume> makeHeadPhantomSlab(const HeadPhantomOptions& o, std::int64_t z0, std::int64_t z1) {
    return phantomSlab(o, z0, z1, ~std::uint64_t(0));
}

std::optional<Vec3d> centroidOfValue(const Volume& volume, double value) {
    Vec3d sum{0, 0, 0};
    std::int64_t n = 0;
    const Vec3i d = volume.dims();
    for (std::int64_t k = 0; k < d.z; ++k) {
        for (std::int64_t j = 0; j < d.y; ++j) {
            for (std::int64_t i = 0; i < d.x; ++i) {
                if (volume.value(i, j, k) == value) {
                    sum += toDouble(Vec3i{i, j, k});
                    ++n;
                }
            }
        }
    }
    if (n == 0)
        return std::nullopt;
    return volume.worldFromIndex().apply(sum / double(n));
}

}  // namespace lucent
