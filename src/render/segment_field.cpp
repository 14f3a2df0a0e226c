// The segment layer's smooth field: the shown labels' indicator on the sub-grid around them,
// blurred by a separable Gaussian (zero outside the map), a brick maximum grid for skipping,
// and the ray queries the caster makes (first entry, exit, normal, nearest label).
#include "render/segment_field.h"

#include <lucent/core/parallel.h>
#include <lucent/transfer/appearance.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace lucent::render {

namespace {

constexpr float kLevel = 0.5f;
constexpr int kBisections = 12;

Result<void> bad(const std::string& message) {
    return makeError(ErrorCode::InvalidArgument, message);
}

// One separable pass of the blur along `axis` (0, 1, 2), zero beyond the ends. Each line is
// independent, so any thread count gives the same field.
void blurAxis(std::vector<float>& data,
              const Vec3i& n,
              int axis,
              const std::vector<float>& kernel,
              int threads) {
    const int radius = int(kernel.size() / 2);
    const std::int64_t len = n[axis];
    const std::int64_t stride = axis == 0 ? 1 : axis == 1 ? n.x : n.x * n.y;
    const int a1 = axis == 0 ? 1 : 0, a2 = axis == 2 ? 1 : 2;
    const std::int64_t lines = n[a1] * n[a2];
    parallelFor(
        lines,
        [&](std::int64_t line) {
            const std::int64_t u = line % n[a1], v = line / n[a1];
            Vec3i start{0, 0, 0};
            start[a1] = u;
            start[a2] = v;
            const std::int64_t base = start.x + n.x * (start.y + n.y * start.z);
            std::vector<float> in(static_cast<std::size_t>(len));
            for (std::int64_t i = 0; i < len; ++i)
                in[std::size_t(i)] = data[std::size_t(base + i * stride)];
            for (std::int64_t i = 0; i < len; ++i) {
                float sum = 0;
                const std::int64_t lo = std::max<std::int64_t>(0, i - radius),
                                   hi = std::min<std::int64_t>(len - 1, i + radius);
                for (std::int64_t j = lo; j <= hi; ++j)
                    sum += kernel[std::size_t(j - i + radius)] * in[std::size_t(j)];
                data[std::size_t(base + i * stride)] = sum;
            }
        },
        threads);
}

}  // namespace

Result<void> validateSegmentLayer(const SegmentLayer& layer) {
    if (!layer.labels)
        return bad("the segment layer has no label volume");
    if (!(layer.anatomyOpacity >= 0 && layer.anatomyOpacity <= 1))
        return bad("anatomy opacity must be 0..1");
    if (!(layer.smoothingVoxels >= 0.25 && layer.smoothingVoxels <= 4))
        return bad("segment smoothing must be 0.25..4 voxels");
    for (const auto& s : layer.shown) {
        if (s.label < 1 || s.label > 65535)
            return bad("segment label " + std::to_string(s.label) + " is not 1..65535");
        if (!(s.opacity >= 0 && s.opacity <= 1))
            return bad("segment " + std::to_string(s.label) + ": opacity must be 0..1");
        for (double c : s.rgb) {
            if (!(c >= 0 && c <= 1))
                return bad("segment " + std::to_string(s.label) + ": colour must be 0..1");
        }
    }
    return {};
}

SegmentField::Key SegmentField::keyOf(const SegmentLayer& layer) {
    Key key;
    key.labels = layer.labels.get();
    for (const auto& s : layer.shown) {
        if (s.opacity > 0)
            key.shown.push_back(s.label);
    }
    std::sort(key.shown.begin(), key.shown.end());
    key.shown.erase(std::unique(key.shown.begin(), key.shown.end()), key.shown.end());
    key.smoothingVoxels = layer.smoothingVoxels;
    return key;
}

bool SegmentField::builtFor(const SegmentLayer& layer) const {
    return key_ == keyOf(layer);
}

Result<std::shared_ptr<const SegmentField>> SegmentField::build(const SegmentLayer& layer,
                                                                int threads) {
    LUCENT_TRY(validateSegmentLayer(layer));
    auto field = std::make_shared<SegmentField>();
    field->key_ = keyOf(layer);
    field->keep_ = layer.labels;
    const Volume& labels = *layer.labels;
    const Vec3i d = labels.dims();
    std::vector<std::uint8_t> shown(65536, 0);
    for (int l : field->key_.shown) shown[std::size_t(l)] = 1;

    // The bounds of the shown labels' voxels, then a margin the blur needs to fall below 0.5.
    Vec3i lo{d.x, d.y, d.z}, hi{-1, -1, -1};
    // The shown label of voxel n, 0 for background and hidden labels.
    const auto shownAt = [&shown](auto voxels, std::int64_t n) -> std::uint16_t {
        const double v = double(voxels[std::size_t(n)]);
        if (!(v >= 1 && v <= 65535))
            return 0;
        const auto l = static_cast<std::uint16_t>(v);
        return shown[l] ? l : 0;
    };
    visitVoxels(labels, [&](auto voxels) {
        for (std::int64_t k = 0, n = 0; k < d.z; ++k)
            for (std::int64_t j = 0; j < d.y; ++j)
                for (std::int64_t i = 0; i < d.x; ++i, ++n) {
                    if (!shownAt(voxels, n))
                        continue;
                    lo = {std::min(lo.x, i), std::min(lo.y, j), std::min(lo.z, k)};
                    hi = {std::max(hi.x, i), std::max(hi.y, j), std::max(hi.z, k)};
                }
    });
    const Vec3d sp = labels.spacingMm();
    field->spacingMm_ = sp;
    field->stepMm_ = 0.5 * std::min({sp.x, sp.y, sp.z});
    if (hi.x < 0)
        return std::shared_ptr<const SegmentField>(field);  // nothing shown: empty
    const int radius = int(std::ceil(3 * layer.smoothingVoxels));
    const int margin = radius + 2;
    for (int a = 0; a < 3; ++a) {
        lo[a] = std::max<std::int64_t>(0, lo[a] - margin);
        hi[a] = std::min<std::int64_t>(d[a] - 1, hi[a] + margin);
    }
    const Vec3i n{hi.x - lo.x + 1, hi.y - lo.y + 1, hi.z - lo.z + 1};
    field->dims_ = n;
    const std::size_t count = std::size_t(n.x * n.y * n.z);
    field->data_.assign(count, 0.0f);
    field->label_.assign(count, 0);
    visitVoxels(labels, [&](auto voxels) {
        for (std::int64_t k = 0; k < n.z; ++k)
            for (std::int64_t j = 0; j < n.y; ++j)
                for (std::int64_t i = 0; i < n.x; ++i) {
                    const std::uint16_t l =
                        shownAt(voxels, labels.linearIndex(i + lo.x, j + lo.y, k + lo.z));
                    const std::size_t o = std::size_t(i + n.x * (j + n.y * k));
                    field->label_[o] = l;
                    field->data_[o] = l ? 1.0f : 0.0f;
                }
    });
    std::vector<float> kernel(std::size_t(2 * radius + 1));
    float sum = 0;
    for (int i = -radius; i <= radius; ++i) {
        const double x = double(i) / layer.smoothingVoxels;
        kernel[std::size_t(i + radius)] = float(std::exp(-0.5 * x * x));
        sum += kernel[std::size_t(i + radius)];
    }
    for (auto& w : kernel) w /= sum;
    for (int axis = 0; axis < 3; ++axis) blurAxis(field->data_, n, axis, kernel, threads);

    // Brick maxima over the voxels a trilinear sample inside the brick reads (one past its end).
    field->bricks_ = {(n.x + kBrick - 1) / kBrick, (n.y + kBrick - 1) / kBrick,
                      (n.z + kBrick - 1) / kBrick};
    const Vec3i nb = field->bricks_;
    field->brickMax_.assign(std::size_t(nb.x * nb.y * nb.z), 0.0f);
    parallelFor(
        nb.z,
        [&](std::int64_t bz) {
            for (std::int64_t by = 0; by < nb.y; ++by)
                for (std::int64_t bx = 0; bx < nb.x; ++bx) {
                    float m = 0;
                    for (std::int64_t k = bz * kBrick; k <= std::min(n.z - 1, (bz + 1) * kBrick);
                         ++k)
                        for (std::int64_t j = by * kBrick;
                             j <= std::min(n.y - 1, (by + 1) * kBrick); ++j)
                            for (std::int64_t i = bx * kBrick;
                                 i <= std::min(n.x - 1, (bx + 1) * kBrick); ++i)
                                m = std::max(m, field->data_[std::size_t(i + n.x * (j + n.y * k))]);
                    field->brickMax_[std::size_t(bx + nb.x * (by + nb.y * bz))] = m;
                }
        },
        threads);

    // Sub-grid index q = label-map index - lo.
    Affine3 qFromWorld = labels.indexFromWorld();
    qFromWorld.translation -= toDouble(lo);
    field->qFromWorld_ = qFromWorld;
    field->gradientWorldFromQ_ = labels.worldFromIndex().linear.inverse().transposed();
    return std::shared_ptr<const SegmentField>(field);
}

float SegmentField::valueAt(const Vec3d& q) const {
    double c[3];
    std::int64_t i0[3];
    double f[3];
    for (int a = 0; a < 3; ++a) {
        c[a] = std::clamp(q[a], 0.0, double(dims_[a] - 1));
        i0[a] = std::min<std::int64_t>(std::int64_t(c[a]), std::max<std::int64_t>(0, dims_[a] - 2));
        f[a] = c[a] - double(i0[a]);
    }
    const std::int64_t sx = dims_.x > 1 ? 1 : 0, sy = dims_.y > 1 ? dims_.x : 0,
                       sz = dims_.z > 1 ? dims_.x * dims_.y : 0;
    const float* p = data_.data() + (i0[0] + dims_.x * (i0[1] + dims_.y * i0[2]));
    auto lerp = [](double a, double b, double t) { return a + (b - a) * t; };
    const double x00 = lerp(p[0], p[sx], f[0]), x10 = lerp(p[sy], p[sy + sx], f[0]),
                 x01 = lerp(p[sz], p[sz + sx], f[0]), x11 = lerp(p[sz + sy], p[sz + sy + sx], f[0]);
    return float(lerp(lerp(x00, x10, f[1]), lerp(x01, x11, f[1]), f[2]));
}

Vec3d SegmentField::normalAt(const Vec3d& q, const Vec3d& dirWorld) const {
    // Central differences half a voxel either side: the field is smooth at that scale.
    Vec3d g;
    for (int a = 0; a < 3; ++a) {
        Vec3d e{0, 0, 0};
        e[a] = 1.0;
        g[a] = double(valueAt(q + e)) - double(valueAt(q - e));
    }
    const Vec3d gw = gradientWorldFromQ_ * g;
    // The field rises inwards; deep inside (a cut by a clip plane) face the viewer.
    return length(gw) > 1e-9 ? normalize(-gw) : -dirWorld;
}

int SegmentField::labelNear(const Vec3d& q) const {
    // The nearest shown voxel (in mm) within two voxels: the surface lies up to about a voxel
    // outside the label's voxel centres, where the nearest voxel is background.
    int best = 0;
    double bestD = std::numeric_limits<double>::infinity();
    const std::int64_t ci = std::llround(q.x), cj = std::llround(q.y), ck = std::llround(q.z);
    for (int r = 0; r <= 2 && best == 0; ++r) {
        for (std::int64_t k = ck - r; k <= ck + r; ++k)
            for (std::int64_t j = cj - r; j <= cj + r; ++j)
                for (std::int64_t i = ci - r; i <= ci + r; ++i) {
                    if (i < 0 || j < 0 || k < 0 || i >= dims_.x || j >= dims_.y || k >= dims_.z)
                        continue;
                    const std::uint16_t l = label_[std::size_t(i + dims_.x * (j + dims_.y * k))];
                    if (!l)
                        continue;
                    const Vec3d dv =
                        cwiseMul(Vec3d{double(i), double(j), double(k)} - q, spacingMm_);
                    const double dd = dot(dv, dv);
                    if (dd < bestD) {
                        bestD = dd;
                        best = l;
                    }
                }
    }
    return best ? best : (key_.shown.empty() ? 0 : key_.shown.front());
}

std::int64_t SegmentField::brickOf(const Vec3d& q) const {
    std::int64_t b[3];
    for (int a = 0; a < 3; ++a) {
        const double c = std::clamp(q[a], 0.0, double(dims_[a] - 1));
        b[a] = std::min<std::int64_t>(std::int64_t(c) / kBrick, bricks_[a] - 1);
    }
    return b[0] + bricks_.x * (b[1] + bricks_.y * b[2]);
}

double SegmentField::brickExit(const Vec3d& o,
                               const Vec3d& d,
                               std::int64_t brick,
                               double tMax) const {
    const std::int64_t b[3] = {brick % bricks_.x, (brick / bricks_.x) % bricks_.y,
                               brick / (bricks_.x * bricks_.y)};
    double t = tMax;
    for (int a = 0; a < 3; ++a) {
        if (d[a] > 0 && b[a] < bricks_[a] - 1)
            t = std::min(t, (double((b[a] + 1) * kBrick) - o[a]) / d[a]);
        else if (d[a] < 0 && b[a] > 0)
            t = std::min(t, (double(b[a] * kBrick) - o[a]) / d[a]);
    }
    return t;
}

bool SegmentField::clipToBox(const Vec3d& o, const Vec3d& d, double& t0, double& t1) const {
    for (int a = 0; a < 3; ++a) {
        const double lower = -0.5, upper = double(dims_[a]) - 0.5;
        if (std::abs(d[a]) < 1e-12) {
            if (o[a] < lower || o[a] > upper)
                return false;
            continue;
        }
        double ta = (lower - o[a]) / d[a], tb = (upper - o[a]) / d[a];
        if (ta > tb)
            std::swap(ta, tb);
        t0 = std::max(t0, ta);
        t1 = std::min(t1, tb);
    }
    return t1 > t0;
}

SegmentHit SegmentField::hitAt(const Vec3d& o, const Vec3d& d, const Ray& ray, double t) const {
    const Vec3d q = o + d * t;
    return {t, normalAt(q, ray.direction), labelNear(q)};
}

std::optional<SegmentHit> SegmentField::nextHit(const Ray& ray,
                                                double tFrom,
                                                double tTo,
                                                double offset) const {
    if (empty())
        return std::nullopt;
    const Vec3d o = qFromWorld_.apply(ray.origin), d = qFromWorld_.applyToVector(ray.direction);
    double t0 = tFrom, t1 = tTo;
    if (!clipToBox(o, d, t0, t1))
        return std::nullopt;
    if (valueAt(o + d * t0) >= kLevel)
        return hitAt(o, d, ray, t0);  // the ray starts inside (a cut): the cut is the surface
    const double h = stepMm_;
    auto tAt = [&](std::int64_t i) { return t0 + (double(i) + offset) * h; };
    double tOut = t0;  // the last position known to be outside
    for (std::int64_t i = 0;;) {
        const double t = tAt(i);
        if (!(t < t1))
            break;
        const Vec3d q = o + d * t;
        const std::int64_t b = brickOf(q);
        if (brickMax_[std::size_t(b)] < kLevel) {
            // Empty-space skipping: no sample in this brick reaches the level.
            const double tExit = brickExit(o, d, b, t1);
            const auto next = static_cast<std::int64_t>(std::ceil((tExit - t0) / h - offset));
            i = std::max(i + 1, next);
            tOut = tAt(i - 1);
            continue;
        }
        if (valueAt(q) >= kLevel) {
            double a = tOut, c = t;  // f(a) < level <= f(c)
            for (int n = 0; n < kBisections; ++n) {
                const double m = 0.5 * (a + c);
                (valueAt(o + d * m) >= kLevel ? c : a) = m;
            }
            return hitAt(o, d, ray, 0.5 * (a + c));
        }
        tOut = t;
        ++i;
    }
    return std::nullopt;
}

double SegmentField::exitAfter(const Ray& ray, double tIn, double tTo) const {
    const Vec3d o = qFromWorld_.apply(ray.origin), d = qFromWorld_.applyToVector(ray.direction);
    double t0 = tIn, t1 = tTo;
    if (!clipToBox(o, d, t0, t1))
        return tTo;
    for (double t = tIn + stepMm_; t < t1; t += stepMm_) {
        if (valueAt(o + d * t) < kLevel)
            return t;
    }
    return tTo;
}

SegmentFrame SegmentFrame::make(const SegmentLayer& layer, const SegmentField& field) {
    SegmentFrame frame;
    frame.field = &field;
    for (const auto& s : layer.shown) {
        if (!(s.opacity > 0))
            continue;
        frame.looks.push_back({s.label,
                               {transfer::srgbToLinear(s.rgb[0]), transfer::srgbToLinear(s.rgb[1]),
                                transfer::srgbToLinear(s.rgb[2])},
                               s.opacity});
    }
    // Sorted, and for a label listed twice the first entry wins.
    std::stable_sort(frame.looks.begin(), frame.looks.end(),
                     [](const Look& a, const Look& b) { return a.label < b.label; });
    frame.looks.erase(std::unique(frame.looks.begin(), frame.looks.end(),
                                  [](const Look& a, const Look& b) { return a.label == b.label; }),
                      frame.looks.end());
    frame.anatomyOpacity = layer.anatomyOpacity;
    frame.ambient = layer.ambient;
    frame.diffuse = layer.diffuse;
    frame.specular = layer.specular;
    frame.specularPower = layer.specularPower;
    return frame;
}

std::array<double, 4> SegmentFrame::shade(const SegmentHit& hit, const Vec3d& dirWorld) const {
    const auto it = std::lower_bound(looks.begin(), looks.end(), hit.label,
                                     [](const Look& l, int label) { return l.label < label; });
    const Look look = it != looks.end() && it->label == hit.label ? *it : Look{};
    // Headlight: the light comes from the eye, so N.L = N.H; two-sided.
    const double ndl = std::abs(dot(hit.normal, dirWorld));
    const double spec = specular * std::pow(ndl, specularPower);
    const double a = look.opacity;
    std::array<double, 4> out{};
    for (int c = 0; c < 3; ++c)
        out[std::size_t(c)] = a * ((ambient + diffuse * ndl) * look.linear[std::size_t(c)] + spec);
    out[3] = a;
    return out;
}

}  // namespace lucent::render
