#include "measurements.h"

#include <lucent/io/file_util.h>

#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <span>

namespace lucent::viewer {

const char* toString(MeasureTool tool) {
    switch (tool) {
        case MeasureTool::Ruler:
            return "ruler";
        case MeasureTool::Angle:
            return "angle";
        case MeasureTool::Rectangle:
            return "rectangle";
        case MeasureTool::Ellipse:
            return "ellipse";
        default:
            return "crosshair";
    }
}

std::optional<mpr::Orientation> viewOrientation(const std::string& view) {
    if (view == "axial")
        return mpr::Orientation::Axial;
    if (view == "coronal")
        return mpr::Orientation::Coronal;
    if (view == "sagittal")
        return mpr::Orientation::Sagittal;
    return std::nullopt;
}

const char* viewName(mpr::Orientation orientation) {
    switch (orientation) {
        case mpr::Orientation::Axial:
            return "axial";
        case mpr::Orientation::Coronal:
            return "coronal";
        default:
            return "sagittal";
    }
}

double rulerLengthMm(const scene::Measurement& m) {
    return m.pointsMm.size() < 2 ? 0 : length(m.pointsMm[1] - m.pointsMm[0]);
}

double angleDeg(const scene::Measurement& m) {
    if (m.pointsMm.size() < 3)
        return 0;
    const Vec3d a = m.pointsMm[0] - m.pointsMm[1], b = m.pointsMm[2] - m.pointsMm[1];
    const double la = length(a), lb = length(b);
    if (!(la > 0 && lb > 0))
        return 0;
    const double c = std::clamp(dot(a, b) / (la * lb), -1.0, 1.0);
    return std::acos(c) * 180 / std::numbers::pi;
}

namespace {

// The ROI's frame: the view's plane through the first corner, and its [u0,u1] x [v0,v1] box.
struct RoiFrame {
    mpr::Plane plane;
    double u0 = 0, u1 = 0, v0 = 0, v1 = 0;
};

std::optional<RoiFrame> roiFrame(const scene::Measurement& m) {
    const auto orientation = viewOrientation(m.view);
    if (!orientation || m.pointsMm.size() != 2 || (m.kind != "rectangle" && m.kind != "ellipse"))
        return std::nullopt;
    RoiFrame f;
    f.plane = mpr::Plane::standard(*orientation, m.pointsMm[0]);
    const double ua = dot(m.pointsMm[0], f.plane.u), ub = dot(m.pointsMm[1], f.plane.u);
    const double va = dot(m.pointsMm[0], f.plane.v), vb = dot(m.pointsMm[1], f.plane.v);
    f.u0 = std::min(ua, ub);
    f.u1 = std::max(ua, ub);
    f.v0 = std::min(va, vb);
    f.v1 = std::max(va, vb);
    return f;
}

bool insideUv(bool rectangle, const RoiFrame& f, double u, double v) {
    if (rectangle)
        return u >= f.u0 && u <= f.u1 && v >= f.v0 && v <= f.v1;
    const double au = (f.u1 - f.u0) / 2, av = (f.v1 - f.v0) / 2;
    if (!(au > 0 && av > 0))
        return false;
    const double x = (u - (f.u0 + f.u1) / 2) / au, y = (v - (f.v0 + f.v1) / 2) / av;
    return x * x + y * y <= 1;
}

bool inside(const scene::Measurement& m, const RoiFrame& f, const Vec3d& p) {
    return insideUv(m.kind == "rectangle", f, dot(p, f.plane.u), dot(p, f.plane.v));
}

}  // namespace

double roiAreaMm2(const scene::Measurement& m) {
    const auto f = roiFrame(m);
    if (!f)
        return 0;
    const double area = (f->u1 - f->u0) * (f->v1 - f->v0);
    return m.kind == "ellipse" ? area * std::numbers::pi / 4 : area;
}

bool roiContains(const scene::Measurement& m, const Vec3d& pointMm) {
    const auto f = roiFrame(m);
    return f && inside(m, *f, pointMm);
}

Result<RoiStats> roiStats(const Volume& volume, const scene::Measurement& m) {
    const auto f = roiFrame(m);
    if (!f)
        return makeError(ErrorCode::InvalidArgument, "not a rectangle or ellipse ROI");
    const auto orientation = *viewOrientation(m.view);
    const int axis = mpr::volumeAxisFor(orientation, volume.geometry());
    const Affine3 indexFromWorld = volume.indexFromWorld();
    const Affine3 worldFromIndex = volume.worldFromIndex();
    const auto& d = volume.dims();
    const auto layer = std::llround(indexFromWorld.apply(m.pointsMm[0])[axis]);
    if (layer < 0 || layer >= d[axis])
        return makeError(ErrorCode::InvalidArgument, "the ROI's slice is outside the volume");
    // The ROI's box in index space (its four corners on the plane), clamped to the volume.
    const double n = dot(m.pointsMm[0], f->plane.normal);
    Vec3d lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
    for (const double u : {f->u0, f->u1}) {
        for (const double v : {f->v0, f->v1}) {
            const Vec3d p =
                indexFromWorld.apply(f->plane.u * u + f->plane.v * v + f->plane.normal * n);
            for (int a = 0; a < 3; ++a) {
                lo[a] = std::min(lo[a], p[a]);
                hi[a] = std::max(hi[a], p[a]);
            }
        }
    }
    std::int64_t begin[3], end[3];
    for (int a = 0; a < 3; ++a) {
        if (a == axis) {
            begin[a] = layer;
            end[a] = layer + 1;
            continue;
        }
        begin[a] = std::clamp<std::int64_t>(std::int64_t(std::floor(lo[a])), 0, d[a]);
        end[a] = std::clamp<std::int64_t>(std::int64_t(std::ceil(hi[a])) + 1, 0, d[a]);
    }
    RoiStats s;
    s.areaMm2 = roiAreaMm2(m);
    s.min = std::numeric_limits<double>::infinity();
    s.max = -s.min;
    double mean = 0, m2 = 0;  // Welford: stable for HU values around +1000
    // Along i the plane coordinates change by a constant step: no matrix per voxel.
    const bool rectangle = m.kind == "rectangle";
    const Vec3d origin = worldFromIndex.apply({0, 0, 0});
    const Vec3d stepI = worldFromIndex.apply({1, 0, 0}) - origin;
    const double du = dot(stepI, f->plane.u), dv = dot(stepI, f->plane.v);
    for (std::int64_t k = begin[2]; k < end[2]; ++k) {
        for (std::int64_t j = begin[1]; j < end[1]; ++j) {
            const Vec3d rowStart = worldFromIndex.apply({double(begin[0]), double(j), double(k)});
            const double u0 = dot(rowStart, f->plane.u), v0 = dot(rowStart, f->plane.v);
            for (std::int64_t i = begin[0]; i < end[0]; ++i) {
                const double steps = double(i - begin[0]);
                if (!insideUv(rectangle, *f, u0 + steps * du, v0 + steps * dv))
                    continue;
                const double x = volume.value(i, j, k);
                ++s.voxels;
                const double delta = x - mean;
                mean += delta / double(s.voxels);
                m2 += delta * (x - mean);
                s.min = std::min(s.min, x);
                s.max = std::max(s.max, x);
            }
        }
    }
    if (s.voxels == 0)
        return makeError(ErrorCode::InvalidArgument, "the ROI holds no voxel centre");
    s.mean = mean;
    s.stdDev = std::sqrt(m2 / double(s.voxels));
    return s;
}

MeasuredItem measure(const Volume& volume, scene::Measurement m) {
    MeasuredItem item{std::move(m), std::nullopt, {}};
    if (item.measurement.kind == "rectangle" || item.measurement.kind == "ellipse") {
        if (auto s = roiStats(volume, item.measurement))
            item.stats = *s;
        else
            item.error = s.error().message;
    }
    return item;
}

namespace {
std::string format(const char* fmt, double v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, fmt, v);
    return buf;
}
}  // namespace

std::string valueText(const MeasuredItem& item) {
    const auto& m = item.measurement;
    if (m.kind == "ruler")
        return format("%.2f mm", rulerLengthMm(m));
    if (m.kind == "angle")
        return format("%.1f\u00b0", angleDeg(m));
    if (!item.stats)
        return item.error;
    const RoiStats& s = *item.stats;
    return format("mean %.4g", s.mean) + format("  sd %.4g", s.stdDev) +
           format("  min %.4g", s.min) + format("  max %.4g", s.max) +
           format("  area %.1f mm\u00b2", s.areaMm2);
}

std::string measurementsCsv(const std::vector<MeasuredItem>& items) {
    std::string csv =
        "index,kind,view,length_mm,angle_deg,mean,std,min,max,area_mm2,voxels,points_mm\n";
    int index = 0;
    for (const MeasuredItem& item : items) {
        const auto& m = item.measurement;
        csv += std::to_string(++index);
        csv += ',';
        csv += m.kind;
        csv += ',';
        csv += m.view;
        csv += ',';
        csv += m.kind == "ruler" ? format("%.6g", rulerLengthMm(m)) : "";
        csv += ",";
        csv += m.kind == "angle" ? format("%.6g", angleDeg(m)) : "";
        if (item.stats) {
            const RoiStats& s = *item.stats;
            for (const double v : {s.mean, s.stdDev, s.min, s.max, s.areaMm2})
                csv += format(",%.8g", v);
            csv += ',';
            csv += std::to_string(s.voxels);
        } else {
            csv += ",,,,,,";
        }
        // The points as "x y z; x y z" in one quoted field (LPS mm).
        csv += ",\"";
        for (std::size_t i = 0; i < m.pointsMm.size(); ++i) {
            const Vec3d& p = m.pointsMm[i];
            if (i > 0)
                csv += "; ";
            csv += format("%.6g", p.x);
            csv += format(" %.6g", p.y);
            csv += format(" %.6g", p.z);
        }
        csv += "\"\n";
    }
    return csv;
}

std::string measurementsJson(const std::vector<MeasuredItem>& items) {
    QJsonArray all;
    for (const MeasuredItem& item : items) {
        const auto& m = item.measurement;
        QJsonObject o;
        o["kind"] = QString::fromStdString(m.kind);
        o["view"] = QString::fromStdString(m.view);
        QJsonArray points;
        for (const Vec3d& p : m.pointsMm) points.append(QJsonArray{p.x, p.y, p.z});
        o["pointsMm"] = points;
        if (m.kind == "ruler")
            o["lengthMm"] = rulerLengthMm(m);
        if (m.kind == "angle")
            o["angleDeg"] = angleDeg(m);
        if (item.stats) {
            const RoiStats& s = *item.stats;
            o["stats"] =
                QJsonObject{{"mean", s.mean}, {"std", s.stdDev},      {"min", s.min},
                            {"max", s.max},   {"areaMm2", s.areaMm2}, {"voxels", qint64(s.voxels)}};
        } else if (!item.error.empty()) {
            o["error"] = QString::fromStdString(item.error);
        }
        all.append(o);
    }
    return QJsonDocument(QJsonObject{{"measurements", all}}).toJson().toStdString();
}

Result<void> exportMeasurements(const std::filesystem::path& path,
                                const std::vector<MeasuredItem>& items) {
    std::string ext = path.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return char(std::tolower(c)); });
    std::string text;
    if (ext == ".csv")
        text = measurementsCsv(items);
    else if (ext == ".json")
        text = measurementsJson(items);
    else
        return makeError(ErrorCode::InvalidArgument,
                         "unknown measurements format (use .csv or .json)", path);
    return io::writeFileAtomically(path, std::as_bytes(std::span(text.data(), text.size())));
}

}  // namespace lucent::viewer
