#include <lucent/mpr/plane.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <limits>

namespace lucent::mpr {

namespace {

// The anatomical axis (0 = x, 1 = y, 2 = z) a standard view is stacked along.
int anatomicalAxis(Orientation orientation) {
    switch (orientation) {
        case Orientation::Axial:
            return 2;
        case Orientation::Coronal:
            return 1;
        case Orientation::Sagittal:
            return 0;
        case Orientation::Oblique:
            break;
    }
    return 2;
}

bool finite(const Vec3d& p) {
    return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
}

// The world corners of the voxel box (index -0.5 .. n-0.5); corner c has bit 0 = i, 1 = j, 2 = k.
std::array<Vec3d, 8> voxelBoxCorners(const VolumeGeometry& geometry) {
    const Affine3 worldFromIndex = geometry.worldFromIndex();
    std::array<Vec3d, 8> corners;
    for (int c = 0; c < 8; ++c) {
        const Vec3d pIndex{(c & 1) ? double(geometry.dims.x) - 0.5 : -0.5,
                           (c & 2) ? double(geometry.dims.y) - 0.5 : -0.5,
                           (c & 4) ? double(geometry.dims.z) - 0.5 : -0.5};
        corners[std::size_t(c)] = worldFromIndex.apply(pIndex);
    }
    return corners;
}

Vec3d centreIndex(const VolumeGeometry& geometry) {
    return {0.5 * double(geometry.dims.x - 1), 0.5 * double(geometry.dims.y - 1),
            0.5 * double(geometry.dims.z - 1)};
}

Result<void> requireStandard(Orientation orientation) {
    if (orientation == Orientation::Oblique) {
        return makeError(
            ErrorCode::InvalidArgument,
            "an oblique plane needs a normal and a point, not an index, position or fraction");
    }
    return {};
}

}  // namespace

const char* toString(Orientation orientation) {
    switch (orientation) {
        case Orientation::Axial:
            return "axial";
        case Orientation::Coronal:
            return "coronal";
        case Orientation::Sagittal:
            return "sagittal";
        case Orientation::Oblique:
            return "oblique";
    }
    return "oblique";
}

std::optional<Orientation> orientationFromString(std::string_view name) {
    if (name == "axial")
        return Orientation::Axial;
    if (name == "coronal")
        return Orientation::Coronal;
    if (name == "sagittal")
        return Orientation::Sagittal;
    if (name == "oblique")
        return Orientation::Oblique;
    return std::nullopt;
}

Plane Plane::standard(Orientation orientation, const Vec3d& pointMm) {
    Plane p;
    p.originMm = pointMm;
    switch (orientation) {
        case Orientation::Coronal:
            p.u = {1, 0, 0};
            p.v = {0, 0, -1};
            break;
        case Orientation::Sagittal:
            p.u = {0, 1, 0};
            p.v = {0, 0, -1};
            break;
        case Orientation::Axial:
        case Orientation::Oblique:
            p.u = {1, 0, 0};
            p.v = {0, 1, 0};
            break;
    }
    p.normal = cross(p.u, p.v);
    return p;
}

Result<Plane> Plane::oblique(const Vec3d& normal, const Vec3d& pointMm) {
    if (!finite(normal) || !finite(pointMm)) {
        return makeError(ErrorCode::InvalidArgument,
                         "the plane's normal and point must be finite numbers");
    }
    const double len = length(normal);
    if (!(len > 1e-9)) {
        return makeError(ErrorCode::InvalidArgument,
                         "the plane's normal is degenerate (zero length)");
    }
    Vec3d n = normal / len;
    // The closest standard view: the dominant component of the normal.
    Orientation closest = Orientation::Axial;
    if (std::abs(n.x) > std::abs(n.y) && std::abs(n.x) > std::abs(n.z)) {
        closest = Orientation::Sagittal;
    } else if (std::abs(n.y) > std::abs(n.z)) {
        closest = Orientation::Coronal;
    }
    const Plane reference = standard(closest, pointMm);
    if (dot(n, reference.normal) < 0)
        n = -n;
    Plane p;
    p.originMm = pointMm;
    p.normal = n;
    p.u = normalize(reference.u - n * dot(reference.u, n));
    p.v = cross(n, p.u);
    return p;
}

int volumeAxisFor(Orientation orientation, const VolumeGeometry& geometry) {
    const int a = anatomicalAxis(orientation);
    int best = 0;
    double bestAbs = -1;
    for (int c = 0; c < 3; ++c) {
        const double w = std::abs(geometry.direction.m[std::size_t(a)][std::size_t(c)]);
        if (w > bestAbs) {
            bestAbs = w;
            best = c;
        }
    }
    return best;
}

Result<Plane> planeAtIndex(Orientation orientation, const VolumeGeometry& geometry, double index) {
    LUCENT_TRY(requireStandard(orientation));
    const int axis = volumeAxisFor(orientation, geometry);
    const double n = double(geometry.dims[axis]);
    if (!std::isfinite(index) || index < 0 || index > n - 1) {
        char msg[160];
        std::snprintf(msg, sizeof msg,
                      "%s index %g is out of range: the volume has %lld slices along %c (0..%lld)",
                      toString(orientation), index, (long long)n, "ijk"[axis], (long long)n - 1);
        return makeError(ErrorCode::InvalidArgument, msg);
    }
    Vec3d pIndex = centreIndex(geometry);
    pIndex[axis] = index;
    return Plane::standard(orientation, geometry.worldFromIndex().apply(pIndex));
}

Result<Plane> planeAtPosition(Orientation orientation,
                              const VolumeGeometry& geometry,
                              double positionMm) {
    LUCENT_TRY(requireStandard(orientation));
    const int a = anatomicalAxis(orientation);
    Vec3d axisDir{0, 0, 0};
    axisDir[a] = 1;
    const Interval span = volumeSpanAlong(geometry, Vec3d{0, 0, 0}, axisDir);
    if (!std::isfinite(positionMm) || positionMm < span.lower || positionMm > span.upper) {
        char msg[200];
        std::snprintf(msg, sizeof msg,
                      "%s position %g mm misses the volume, which spans %c = %.2f .. %.2f mm",
                      toString(orientation), positionMm, "xyz"[a], span.lower, span.upper);
        return makeError(ErrorCode::InvalidArgument, msg);
    }
    Vec3d point = geometry.worldFromIndex().apply(centreIndex(geometry));
    point[a] = positionMm;
    return Plane::standard(orientation, point);
}

Result<Plane> planeAtFraction(Orientation orientation,
                              const VolumeGeometry& geometry,
                              double fraction) {
    LUCENT_TRY(requireStandard(orientation));
    if (!std::isfinite(fraction) || fraction < 0 || fraction > 1) {
        char msg[120];
        std::snprintf(msg, sizeof msg, "fraction %g is out of range 0..1", fraction);
        return makeError(ErrorCode::InvalidArgument, msg);
    }
    const int axis = volumeAxisFor(orientation, geometry);
    return planeAtIndex(orientation, geometry, fraction * double(geometry.dims[axis] - 1));
}

std::optional<PlaneExtent> planeExtent(const Plane& plane, const VolumeGeometry& geometry) {
    const std::array<Vec3d, 8> corners = voxelBoxCorners(geometry);
    std::array<double, 8> d{};
    for (std::size_t c = 0; c < 8; ++c) d[c] = plane.distanceMm(corners[c]);
    const double eps = 1e-9 * (1 + length(corners[7] - corners[0]));
    PlaneExtent e{std::numeric_limits<double>::max(), std::numeric_limits<double>::lowest(),
                  std::numeric_limits<double>::max(), std::numeric_limits<double>::lowest()};
    bool any = false;
    auto add = [&](const Vec3d& p) {
        const Vec3d rel = p - plane.originMm;
        const double pu = dot(rel, plane.u), pv = dot(rel, plane.v);
        e.uMin = std::min(e.uMin, pu);
        e.uMax = std::max(e.uMax, pu);
        e.vMin = std::min(e.vMin, pv);
        e.vMax = std::max(e.vMax, pv);
        any = true;
    };
    for (std::size_t c = 0; c < 8; ++c) {
        if (std::abs(d[c]) <= eps)
            add(corners[c]);
    }
    // Edges join corners that differ in one index bit.
    for (std::size_t a = 0; a < 8; ++a) {
        for (std::size_t bit = 1; bit < 8; bit <<= 1) {
            const std::size_t b = a | bit;
            if (b == a)
                continue;
            if ((d[a] < -eps && d[b] > eps) || (d[a] > eps && d[b] < -eps)) {
                const double t = d[a] / (d[a] - d[b]);
                add(corners[a] + (corners[b] - corners[a]) * t);
            }
        }
    }
    if (!any)
        return std::nullopt;
    return e;
}

Interval volumeSpanAlong(const VolumeGeometry& geometry, const Vec3d& pointMm, const Vec3d& dir) {
    Interval s{std::numeric_limits<double>::max(), std::numeric_limits<double>::lowest()};
    for (const Vec3d& c : voxelBoxCorners(geometry)) {
        const double t = dot(c - pointMm, dir);
        s.lower = std::min(s.lower, t);
        s.upper = std::max(s.upper, t);
    }
    return s;
}

char patientLetter(const Vec3d& dir) {
    const double ax = std::abs(dir.x), ay = std::abs(dir.y), az = std::abs(dir.z);
    if (ax >= ay && ax >= az)
        return dir.x >= 0 ? 'L' : 'R';
    if (ay >= az)
        return dir.y >= 0 ? 'P' : 'A';
    return dir.z >= 0 ? 'S' : 'I';
}

}  // namespace lucent::mpr
