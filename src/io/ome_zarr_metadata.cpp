#include "ome_zarr_metadata.h"

#include <lucent/io/ome_zarr.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "header_tokens.h"
#include "reader_limits.h"

namespace lucent::io::ome {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

Error bad(const std::string& message, const fs::path& path) {
    return makeError(ErrorCode::InvalidFormat, message, path);
}

// NGFF's units of length (UDUNITS-2 names) in millimetres.
std::optional<double> mmPerUnit(const std::string& unit) {
    static const std::pair<const char*, double> kUnits[] = {
        {"angstrom", 1e-7},    {"attometer", 1e-15},  {"centimeter", 10},
        {"decimeter", 100},    {"exameter", 1e21},    {"femtometer", 1e-12},
        {"foot", 304.8},       {"gigameter", 1e12},   {"hectometer", 1e5},
        {"inch", 25.4},        {"kilometer", 1e6},    {"megameter", 1e9},
        {"meter", 1e3},        {"micrometer", 1e-3},  {"mile", 1609344},
        {"millimeter", 1},     {"nanometer", 1e-6},   {"parsec", 3.0856775814913673e19},
        {"petameter", 1e18},   {"picometer", 1e-9},   {"terameter", 1e15},
        {"yard", 914.4},       {"yoctometer", 1e-21}, {"yottameter", 1e27},
        {"zeptometer", 1e-18}, {"zettameter", 1e24},
    };
    for (const auto& [name, mm] : kUnits) {
        if (unit == name)
            return mm;
    }
    return std::nullopt;
}

Result<std::vector<double>> numbers(const json& v, const std::string& what, const fs::path& path) {
    if (!v.is_array())
        return bad(what + " is not a list of numbers", path);
    std::vector<double> out;
    for (const json& x : v) {
        if (!x.is_number() || !std::isfinite(x.get<double>()))
            return bad(what + " holds " + x.dump() + ", not a finite number", path);
        out.push_back(x.get<double>());
    }
    return out;
}

// Composes a coordinateTransformations list onto `t` (applied after it).
Result<void> applyTransforms(const json& list,
                             const std::string& where,
                             Transform& t,
                             const fs::path& path) {
    if (!list.is_array())
        return bad(where + " \"coordinateTransformations\" is not a list", path);
    for (const json& item : list) {
        if (!item.is_object() || !item.contains("type") || !item["type"].is_string())
            return bad(where + " has a coordinate transformation without a \"type\"", path);
        const std::string type = item["type"].get<std::string>();
        if (type == "identity")
            continue;
        if (type != "scale" && type != "translation") {
            return makeError(ErrorCode::Unsupported,
                             where + " coordinate transformation \"" + type +
                                 "\" is not supported (only scale and translation)",
                             path);
        }
        if (!item.contains(type)) {
            return makeError(
                ErrorCode::Unsupported,
                where + " " + type + " without inline values (a \"path\") is not supported", path);
        }
        LUCENT_ASSIGN_OR_RETURN(auto v, numbers(item[type], where + " " + type, path));
        if (t.scale.empty()) {
            t.scale.assign(v.size(), 1.0);
            t.translation.assign(v.size(), 0.0);
        }
        if (v.size() != t.scale.size())
            return bad(where + " " + type + " has " + std::to_string(v.size()) +
                           " values; the other transformations have " +
                           std::to_string(t.scale.size()),
                       path);
        for (std::size_t i = 0; i < v.size(); ++i) {
            if (type == "scale") {
                t.scale[i] *= v[i];
                t.translation[i] *= v[i];
            } else {
                t.translation[i] += v[i];
            }
        }
    }
    return {};
}

Result<std::vector<Axis>> parseAxes(const json& ms, const fs::path& path) {
    std::vector<Axis> axes;
    const auto it = ms.find("axes");
    if (it == ms.end())
        return axes;
    if (!it->is_array() || it->size() > zarr::kMaxDims)
        return bad("multiscales \"axes\" is not a list of at most 8 axes", path);
    for (const json& a : *it) {
        Axis axis;
        if (a.is_string()) {  // NGFF 0.3: names only
            axis.name = a.get<std::string>();
        } else if (a.is_object() && a.contains("name") && a["name"].is_string()) {
            axis.name = a["name"].get<std::string>();
            if (a.contains("type") && a["type"].is_string())
                axis.type = a["type"].get<std::string>();
            if (a.contains("unit")) {
                if (!a["unit"].is_string())
                    return bad("axis \"" + axis.name + "\" has a \"unit\" that is not a string",
                               path);
                const std::string unit = a["unit"].get<std::string>();
                if (axis.type == "space" || axis.type.empty()) {
                    const auto mm = mmPerUnit(unit);
                    if (!mm && (axis.name == "x" || axis.name == "y" || axis.name == "z" ||
                                axis.type == "space")) {
                        return bad("axis \"" + axis.name + "\" has unit \"" + unit +
                                       "\", not a length NGFF names (micrometer, millimeter, ...)",
                                   path);
                    }
                    if (mm)
                        axis.mmPerUnit = *mm;
                }
            }
        } else {
            return bad("multiscales \"axes\" holds " + a.dump() + ", not an axis", path);
        }
        if (axis.type.empty()) {
            axis.type = (axis.name == "x" || axis.name == "y" || axis.name == "z") ? "space"
                        : axis.name == "t"                                         ? "time"
                        : axis.name == "c"                                         ? "channel"
                                                                                   : "";
        }
        axes.push_back(axis);
    }
    return axes;
}

// A level's folder inside the group: relative, no "..", no empty or hidden parts.
Result<std::string> datasetPath(const json& v, const fs::path& path) {
    if (!v.is_string() || v.get<std::string>().empty())
        return bad("a multiscales dataset has no \"path\"", path);
    const std::string s = v.get<std::string>();
    const bool badChar = s.find_first_of("\\:") != std::string::npos || s.front() == '/';
    bool badPart = false;
    std::size_t start = 0;
    while (start <= s.size()) {
        const std::size_t end = std::min(s.find('/', start), s.size());
        const std::string part = s.substr(start, end - start);
        if (part.empty() || part == "." || part == "..")
            badPart = true;
        start = end + 1;
    }
    if (badChar || badPart || s.size() > 255)
        return bad("dataset path \"" + s + "\" is not a folder inside the group", path);
    return s;
}

}  // namespace

Result<Multiscale> parseMultiscales(std::string_view text, const fs::path& path) {
    const json doc = json::parse(text.begin(), text.end(), nullptr, /*allow_exceptions=*/false);
    if (doc.is_discarded() || !doc.is_object())
        return bad("is not a JSON object (an OME-Zarr .zattrs)", path);
    const auto list = doc.find("multiscales");
    if (list == doc.end() || !list->is_array() || list->empty() || !(*list)[0].is_object())
        return bad("has no \"multiscales\" image (not an OME-NGFF image group)", path);
    const json& ms = (*list)[0];
    Multiscale out;
    if (ms.contains("version") && ms["version"].is_string())
        out.version = ms["version"].get<std::string>();
    LUCENT_ASSIGN_OR_RETURN(out.axes, parseAxes(ms, path));
    const auto datasets = ms.find("datasets");
    if (datasets == ms.end() || !datasets->is_array() || datasets->empty())
        return bad("multiscales has no \"datasets\"", path);
    if (datasets->size() > 64)
        return bad("multiscales has more than 64 datasets", path);
    Transform common;
    if (ms.contains("coordinateTransformations"))
        LUCENT_TRY(applyTransforms(ms["coordinateTransformations"], "multiscales", common, path));
    for (const json& d : *datasets) {
        if (!d.is_object())
            return bad("a multiscales dataset is not an object", path);
        Dataset ds;
        LUCENT_ASSIGN_OR_RETURN(ds.path,
                                datasetPath(d.contains("path") ? d["path"] : json(), path));
        if (d.contains("coordinateTransformations")) {
            LUCENT_TRY(applyTransforms(d["coordinateTransformations"],
                                       "dataset \"" + ds.path + "\"", ds.transform, path));
        }
        if (!common.scale.empty()) {
            json wrapped = json::array();
            wrapped.push_back({{"type", "scale"}, {"scale", common.scale}});
            wrapped.push_back({{"type", "translation"}, {"translation", common.translation}});
            LUCENT_TRY(applyTransforms(wrapped, "multiscales", ds.transform, path));
        }
        out.datasets.push_back(std::move(ds));
    }
    // Lucent's own attribute: the LPS directions of the x, y and z axes.
    const auto lucent = doc.find("lucent");
    if (lucent != doc.end() && lucent->is_object() && lucent->contains("direction")) {
        const json& dir = (*lucent)["direction"];
        if (!dir.is_array() || dir.size() != 3)
            return bad("\"lucent\" \"direction\" is not three axis directions", path);
        Mat3 m;
        for (int c = 0; c < 3; ++c) {
            LUCENT_ASSIGN_OR_RETURN(auto col, numbers(dir[std::size_t(c)], "direction", path));
            if (col.size() != 3)
                return bad("\"lucent\" \"direction\" has an axis without three numbers", path);
            m.setCol(c, {col[0], col[1], col[2]});
        }
        out.direction = m;
    }
    return out;
}

Result<VolumeGeometry> levelGeometry(const Multiscale& ms,
                                     int level,
                                     const zarr::ArrayMeta& array,
                                     const fs::path& path) {
    const std::size_t n = array.shape.size();
    std::vector<Axis> axes = ms.axes;
    if (axes.empty()) {  // NGFF 0.1/0.2 have no axes: t c z y x, trailing as many as needed
        static const char* kNames[] = {"t", "c", "z", "y", "x"};
        if (n < 3 || n > 5)
            return bad("has " + std::to_string(n) + " dimensions and no \"axes\"", path);
        for (std::size_t i = 5 - n; i < 5; ++i)
            axes.push_back({kNames[i], i < 2 ? (i == 0 ? "time" : "channel") : "space", 1});
    }
    if (axes.size() != n) {
        return bad("multiscales names " + std::to_string(axes.size()) + " axes but the array has " +
                       std::to_string(n) + " dimensions",
                   path);
    }
    std::vector<std::size_t> space;
    for (std::size_t i = 0; i < n; ++i) {
        if (axes[i].type == "space") {
            space.push_back(i);
        } else if (array.shape[i] != 1) {
            return makeError(ErrorCode::Unsupported,
                             "axis \"" + axes[i].name + "\" has " + std::to_string(array.shape[i]) +
                                 " entries; Lucent reads one 3D volume (a " + axes[i].type +
                                 " axis of size 1 only)",
                             path);
        }
    }
    if (space.size() != 3 || space[0] != n - 3) {
        return makeError(ErrorCode::Unsupported,
                         "has " + std::to_string(space.size()) +
                             " space axes; Lucent reads 3D volumes (z, y, x last)",
                         path);
    }
    const Dataset& ds = ms.datasets[static_cast<std::size_t>(level)];
    Transform t = ds.transform;
    if (t.scale.empty()) {
        t.scale.assign(n, 1.0);
        t.translation.assign(n, 0.0);
    }
    if (t.scale.size() != n) {
        return bad("dataset \"" + ds.path + "\" transformations have " +
                       std::to_string(t.scale.size()) + " values for " + std::to_string(n) +
                       " dimensions",
                   path);
    }
    VolumeGeometry g;
    double dims[3], spacing[3], origin[3];
    for (int a = 0; a < 3; ++a) {  // a: 0 = x, 1 = y, 2 = z
        const std::size_t d = n - 1 - static_cast<std::size_t>(a);
        dims[a] = double(array.shape[d]);
        spacing[a] = t.scale[d] * axes[d].mmPerUnit;
        origin[a] = t.translation[d] * axes[d].mmPerUnit;
        const std::string name = "axis \"" + axes[d].name + "\" of dataset \"" + ds.path + "\"";
        LUCENT_TRY(limits::checkSpacing(spacing[a], name + " scale (mm)", path));
        LUCENT_TRY(limits::checkPosition(origin[a], name + " translation (mm)", path));
        if (array.shape[d] > std::numeric_limits<std::int32_t>::max())
            return makeError(ErrorCode::TooLarge, name + " is too long", path);
    }
    g.dims = {std::int64_t(dims[0]), std::int64_t(dims[1]), std::int64_t(dims[2])};
    g.spacingMm = {spacing[0], spacing[1], spacing[2]};
    g.originMm = {origin[0], origin[1], origin[2]};
    if (ms.direction)
        g.direction = *ms.direction;
    // validate()'s errors carry no path: this file's is added.
    LUCENT_TRY(detail::withPath(g.validate(), path));
    return g;
}

std::optional<ValueRange> recordedValueRange(std::string_view zattrs) {
    const json doc = json::parse(zattrs.begin(), zattrs.end(), nullptr, /*allow_exceptions=*/false);
    if (doc.is_discarded() || !doc.is_object())
        return std::nullopt;
    const auto lucent = doc.find("lucent");
    if (lucent == doc.end() || !lucent->is_object())
        return std::nullopt;
    const auto range = lucent->find("valueRange");
    if (range == lucent->end() || !range->is_array() || range->size() != 2 ||
        !(*range)[0].is_number() || !(*range)[1].is_number())
        return std::nullopt;
    const double lo = (*range)[0].get<double>(), hi = (*range)[1].get<double>();
    if (!std::isfinite(lo) || !std::isfinite(hi) || lo > hi)
        return std::nullopt;
    return ValueRange{lo, hi};
}

}  // namespace lucent::io::ome

namespace lucent::io {

namespace fs = std::filesystem;

Result<VolumeGeometry> omeZarrGeometryFromJson(std::string_view zattrs,
                                               std::string_view zarray,
                                               int level,
                                               const fs::path& path) {
    LUCENT_ASSIGN_OR_RETURN(auto ms, ome::parseMultiscales(zattrs, path / ".zattrs"));
    if (level < 0 || static_cast<std::size_t>(level) >= ms.datasets.size()) {
        return makeError(ErrorCode::InvalidArgument,
                         "level " + std::to_string(level) + " does not exist (the image has " +
                             std::to_string(ms.datasets.size()) + " levels, 0 to " +
                             std::to_string(ms.datasets.size() - 1) + ")",
                         path);
    }
    const fs::path arrayPath = path / ms.datasets[std::size_t(level)].path / ".zarray";
    LUCENT_ASSIGN_OR_RETURN(auto array, zarr::parseArrayMeta(zarray, arrayPath));
    return ome::levelGeometry(ms, level, array, arrayPath);
}

}  // namespace lucent::io
