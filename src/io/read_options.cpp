// ReadOptions <-> the string map scene files record ("input": {"options": {...}}); only the
// scene file reader and writer (src/scene/scene_file.cpp) use it.
#include <lucent/io/read_options.h>

#include <charconv>
#include <cmath>
#include <string>

namespace lucent::io {

namespace {

// The shortest text that reads back as v ("0.7", not "0.69999999999999996"): a recorded
// spacing looks as it was typed.
std::string number(double v) {
    char buf[64];
    const auto r = std::to_chars(buf, buf + sizeof buf, v);
    return std::string(buf, r.ptr);
}

// "a,b,c" -> three finite numbers.
std::optional<Vec3d> triple(const std::string& text) {
    Vec3d v;
    const char* p = text.c_str();
    const char* end = p + text.size();
    for (int c = 0; c < 3; ++c) {
        if (c > 0) {
            if (p == end || *p != ',')
                return std::nullopt;
            ++p;
        }
        double x = 0;
        const auto r = std::from_chars(p, end, x);
        if (r.ec != std::errc() || !std::isfinite(x))
            return std::nullopt;
        v[c] = x;
        p = r.ptr;
    }
    if (p != end)
        return std::nullopt;
    return v;
}

}  // namespace

std::map<std::string, std::string> readOptionsToMap(const ReadOptions& o) {
    std::map<std::string, std::string> m;
    if (o.seriesUid)
        m["series"] = *o.seriesUid;
    if (o.singleFile)
        m["singleFile"] = "true";
    if (o.spacingMm)
        m["spacing"] =
            number(o.spacingMm->x) + "," + number(o.spacingMm->y) + "," + number(o.spacingMm->z);
    if (o.stackOrientation != "LPS")
        m["stackOrientation"] = o.stackOrientation;
    if (o.flipSlices)
        m["flipSlices"] = "true";
    if (o.rawDims) {
        m["rawDims"] = std::to_string(o.rawDims->x) + "," + std::to_string(o.rawDims->y) + "," +
                       std::to_string(o.rawDims->z);
    }
    if (o.rawType)
        m["rawType"] = toString(*o.rawType);
    if (o.rawEndian == Endian::Big)
        m["endian"] = "big";
    if (o.rawHeaderBytes)
        m["rawHeaderBytes"] = std::to_string(o.rawHeaderBytes);
    return m;
}

Result<void> applyReadOptionsMap(const std::map<std::string, std::string>& m, ReadOptions& o) {
    const auto bad = [](const std::string& key, const std::string& value, const char* expected) {
        return makeError(ErrorCode::InvalidArgument,
                         "reader option \"" + key + "\" is '" + value + "', expected " + expected);
    };
    for (const auto& [key, value] : m) {
        if (key == "series") {
            o.seriesUid = value;
        } else if (key == "singleFile" || key == "flipSlices") {
            if (value != "true" && value != "false")
                return bad(key, value, "true or false");
            (key == "singleFile" ? o.singleFile : o.flipSlices) = value == "true";
        } else if (key == "spacing") {
            const auto s = triple(value);
            if (!s || !(s->x > 0 && s->y > 0 && s->z > 0))
                return bad(key, value, "three positive numbers x,y,z");
            o.spacingMm = *s;
        } else if (key == "stackOrientation") {
            o.stackOrientation = value;  // the image-stack reader validates the letters
        } else if (key == "rawDims") {
            const auto d = triple(value);
            if (!d || d->x < 1 || d->y < 1 || d->z < 1 || d->x != std::floor(d->x) ||
                d->y != std::floor(d->y) || d->z != std::floor(d->z)) {
                return bad(key, value, "three positive integers x,y,z");
            }
            o.rawDims = Vec3i{std::int64_t(d->x), std::int64_t(d->y), std::int64_t(d->z)};
        } else if (key == "rawType") {
            o.rawType = voxelTypeFromString(value);
            if (!o.rawType)
                return bad(key, value, "uint8, int16, uint16 or float32");
        } else if (key == "endian") {
            if (value != "little" && value != "big")
                return bad(key, value, "little or big");
            o.rawEndian = value == "big" ? Endian::Big : Endian::Little;
        } else if (key == "rawHeaderBytes") {
            std::uint64_t n = 0;
            const auto r = std::from_chars(value.data(), value.data() + value.size(), n);
            if (r.ec != std::errc() || r.ptr != value.data() + value.size())
                return bad(key, value, "a byte count");
            o.rawHeaderBytes = n;
        }
    }
    return {};
}

}  // namespace lucent::io
