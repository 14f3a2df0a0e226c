#include <lucent/core/text_file.h>
#include <lucent/ultrasound/plus_config.h>

#include <cmath>
#include <pugixml.hpp>
#include <sstream>

namespace lucent::ultrasound {

namespace fs = std::filesystem;

namespace {

class AttributeReader {
public:
    AttributeReader(const pugi::xml_node& node, const fs::path& path) : node_(node), path_(path) {}

    bool has(const char* name) const { return !node_.attribute(name).empty(); }
    std::string text(const char* name) const { return node_.attribute(name).as_string(); }

    // Exactly n finite numbers.
    Result<std::vector<double>> numbers(const char* name, std::size_t n) const {
        std::istringstream in(text(name));
        std::vector<double> v;
        for (double x; in >> x;) v.push_back(x);
        if (!in.eof() || v.size() != n ||
            std::any_of(v.begin(), v.end(), [](double x) { return !std::isfinite(x); }))
            return bad(name, "needs " + std::to_string(n) + " numbers");
        return v;
    }
    Result<double> number(const char* name) const {
        LUCENT_ASSIGN_OR_RETURN(std::vector<double> v, numbers(name, 1));
        return v[0];
    }
    Result<int> integer(const char* name, int lo, int hi) const {
        LUCENT_ASSIGN_OR_RETURN(double v, number(name));
        if (v != std::floor(v) || v < lo || v > hi)
            return bad(name, "must be a whole number from " + std::to_string(lo) + " to " +
                                 std::to_string(hi));
        return int(v);
    }
    Result<bool> onOff(const char* name) const {
        const std::string v = text(name);
        if (v == "ON" || v == "TRUE" || v == "true")
            return true;
        if (v == "OFF" || v == "FALSE" || v == "false")
            return false;
        return bad(name, "must be ON or OFF");
    }
    Error bad(const char* name, const std::string& problem) const {
        return makeError(
            ErrorCode::InvalidFormat,
            std::string(node_.name()) + " " + name + "=\"" + text(name) + "\" " + problem, path_);
    }

private:
    pugi::xml_node node_;
    fs::path path_;
};

Result<FrameTransform> readTransform(const pugi::xml_node& node, const fs::path& path) {
    const AttributeReader a(node, path);
    FrameTransform t{a.text("From"), a.text("To"), {}};
    if (t.from.empty() || t.to.empty())
        return a.bad("From", "and To must name two coordinate frames");
    LUCENT_ASSIGN_OR_RETURN(std::vector<double> m, a.numbers("Matrix", 16));
    if (std::abs(m[12]) > 1e-9 || std::abs(m[13]) > 1e-9 || std::abs(m[14]) > 1e-9 ||
        std::abs(m[15] - 1) > 1e-9)
        return a.bad("Matrix", "is not affine (its last row must be 0 0 0 1)");
    for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) t.matrix.linear.m[r][c] = m[std::size_t(4 * r + c)];
    }
    t.matrix.translation = {m[3], m[7], m[11]};
    return t;
}

Result<HoleFillingElement> readHoleFillingElement(const pugi::xml_node& node,
                                                  const fs::path& path) {
    const AttributeReader a(node, path);
    HoleFillingElement e;
    const std::string type = a.text("Type");
    using Type = HoleFillingElement::Type;
    if (type == "STICK") {
        e.type = Type::Stick;
        if (a.has("StickLengthLimit")) {
            LUCENT_ASSIGN_OR_RETURN(e.stickLengthLimit, a.integer("StickLengthLimit", 1, 64));
        }
        if (a.has("NumberOfSticksToUse")) {
            LUCENT_ASSIGN_OR_RETURN(e.numberOfSticksToUse, a.integer("NumberOfSticksToUse", 1, 13));
        }
        return e;
    }
    if (type == "NEAREST_NEIGHBOR") {
        e.type = Type::NearestNeighbor;
    } else if (type == "GAUSSIAN") {
        e.type = Type::Gaussian;
    } else if (type == "GAUSSIAN_ACCUMULATION") {
        e.type = Type::GaussianAccumulation;
    } else if (type == "DISTANCE_WEIGHT_INVERSE") {
        e.type = Type::DistanceWeightInverse;
    } else {
        return a.bad("Type",
                     "is not STICK, NEAREST_NEIGHBOR, GAUSSIAN, GAUSSIAN_ACCUMULATION or "
                     "DISTANCE_WEIGHT_INVERSE");
    }
    if (a.has("Size")) {
        LUCENT_ASSIGN_OR_RETURN(e.size, a.integer("Size", 3, 15));
    }
    if (a.has("Stdev")) {
        LUCENT_ASSIGN_OR_RETURN(e.stdevVoxels, a.number("Stdev"));
    }
    if (a.has("MinimumKnownVoxelsRatio")) {
        LUCENT_ASSIGN_OR_RETURN(e.minimumKnownVoxelsRatio, a.number("MinimumKnownVoxelsRatio"));
    }
    return e;
}

Result<void> readFan(const AttributeReader& a, ReconstructionSettings& s) {
    const char* angles = a.has("FanAnglesDeg") ? "FanAnglesDeg" : "FanAngles";
    if (!a.has(angles))
        return {};
    LUCENT_ASSIGN_OR_RETURN(std::vector<double> deg, a.numbers(angles, 2));
    FanMask fan;
    fan.anglesDeg = {deg[0], deg[1]};
    const char* origin = a.has("FanOriginPixel") ? "FanOriginPixel" : "FanOrigin";
    if (a.has(origin)) {
        LUCENT_ASSIGN_OR_RETURN(std::vector<double> o, a.numbers(origin, 2));
        fan.originPixel = {o[0], o[1]};
    }
    if (a.has("FanRadiusStartPixel")) {
        LUCENT_ASSIGN_OR_RETURN(fan.radiusStartPixel, a.number("FanRadiusStartPixel"));
    }
    if (a.has("FanRadiusStopPixel")) {
        LUCENT_ASSIGN_OR_RETURN(fan.radiusStopPixel, a.number("FanRadiusStopPixel"));
    }
    s.fan = fan;
    return {};
}

Result<void> readGrid(const AttributeReader& a, ReconstructionSettings& s) {
    if (a.has("OutputSpacing")) {
        LUCENT_ASSIGN_OR_RETURN(std::vector<double> v, a.numbers("OutputSpacing", 3));
        s.spacingMm = {v[0], v[1], v[2]};
    }
    if (a.has("OutputOrigin")) {
        LUCENT_ASSIGN_OR_RETURN(std::vector<double> v, a.numbers("OutputOrigin", 3));
        s.originMm = Vec3d{v[0], v[1], v[2]};
    }
    if (a.has("OutputExtent")) {
        LUCENT_ASSIGN_OR_RETURN(std::vector<double> e, a.numbers("OutputExtent", 6));
        Vec3i dims;
        for (int i = 0; i < 3; ++i) {
            const double n = e[std::size_t(2 * i + 1)] - e[std::size_t(2 * i)] + 1;
            if (n < 1 || n > 1e6 || e[std::size_t(2 * i)] != std::floor(e[std::size_t(2 * i)]))
                return a.bad("OutputExtent", "must be whole numbers lo hi for each axis, lo <= hi");
            dims[i] = std::int64_t(n);
        }
        s.dims = dims;
        // A non-zero lower extent moves the first voxel away from the origin.
        Vec3d origin = s.originMm.value_or(Vec3d{0, 0, 0});
        for (int i = 0; i < 3; ++i) origin[i] += e[std::size_t(2 * i)] * s.spacingMm[i];
        s.originMm = origin;
    }
    if (a.has("ClipRectangleOrigin") || a.has("ClipRectangleSize")) {
        LUCENT_ASSIGN_OR_RETURN(std::vector<double> o, a.numbers("ClipRectangleOrigin", 2));
        LUCENT_ASSIGN_OR_RETURN(std::vector<double> z, a.numbers("ClipRectangleSize", 2));
        s.clip = ClipRectangle{int(o[0]), int(o[1]), int(z[0]), int(z[1])};
    }
    return {};
}

Result<void> readMethod(const AttributeReader& a, ReconstructionSettings& s) {
    if (a.has("Interpolation")) {
        const std::string v = a.text("Interpolation");
        if (v == "LINEAR") {
            s.interpolation = Interpolation::Linear;
        } else if (v == "NEAREST_NEIGHBOR") {
            s.interpolation = Interpolation::NearestNeighbor;
        } else {
            return a.bad("Interpolation", "is not LINEAR or NEAREST_NEIGHBOR");
        }
    }
    if (a.has("CompoundingMode")) {
        const std::string v = a.text("CompoundingMode");
        if (v == "MEAN") {
            s.compounding = Compounding::Mean;
        } else if (v == "MAXIMUM") {
            s.compounding = Compounding::Maximum;
        } else if (v == "LATEST") {
            s.compounding = Compounding::Latest;
        } else if (v == "IMPORTANCE_MASK") {
            return makeError(ErrorCode::Unsupported,
                             "CompoundingMode IMPORTANCE_MASK is not supported (it needs an "
                             "importance mask image); use MEAN, MAXIMUM or LATEST");
        } else {
            return a.bad("CompoundingMode", "is not MEAN, MAXIMUM or LATEST");
        }
    } else if (a.has("Compounding")) {  // older configs: ON = MEAN, OFF = LATEST
        LUCENT_ASSIGN_OR_RETURN(bool on, a.onOff("Compounding"));
        s.compounding = on ? Compounding::Mean : Compounding::Latest;
    }
    if (a.has("FillHoles")) {
        LUCENT_ASSIGN_OR_RETURN(s.fillHoles, a.onOff("FillHoles"));
    }
    if (a.has("PixelRejectionThreshold")) {
        LUCENT_ASSIGN_OR_RETURN(s.pixelRejectionThreshold, a.number("PixelRejectionThreshold"));
    }
    if (a.has("ImageCoordinateFrame"))
        s.imageFrame = a.text("ImageCoordinateFrame");
    if (a.has("ReferenceCoordinateFrame"))
        s.referenceFrame = a.text("ReferenceCoordinateFrame");
    return {};
}

}  // namespace

Result<PlusConfig> readPlusConfig(const fs::path& path) {
    // Through readTextFile: a regular file of at most 16 MiB (no FIFO, device or folder).
    LUCENT_ASSIGN_OR_RETURN(const std::string text, readTextFile(path, "PLUS config"));
    pugi::xml_document doc;
    const pugi::xml_parse_result parsed = doc.load_buffer(text.data(), text.size());
    if (!parsed)
        return makeError(ErrorCode::InvalidFormat,
                         std::string("is not valid XML: ") + parsed.description() + " at byte " +
                             std::to_string(parsed.offset),
                         path);
    PlusConfig config;
    for (const pugi::xpath_node& t : doc.select_nodes("//CoordinateDefinitions/Transform")) {
        LUCENT_ASSIGN_OR_RETURN(FrameTransform transform, readTransform(t.node(), path));
        config.coordinateDefinitions.push_back(transform);
    }
    const pugi::xml_node rec = doc.select_node("//VolumeReconstruction").node();
    if (!rec)
        return config;
    config.hasVolumeReconstruction = true;
    const AttributeReader a(rec, path);
    ReconstructionSettings& s = config.reconstruction;
    LUCENT_TRY(readGrid(a, s));
    LUCENT_TRY(readFan(a, s));
    LUCENT_TRY(readMethod(a, s));
    for (const pugi::xml_node& e : rec.child("HoleFilling").children("HoleFillingElement")) {
        LUCENT_ASSIGN_OR_RETURN(HoleFillingElement element, readHoleFillingElement(e, path));
        s.holeFilling.push_back(element);
    }
    if (s.fillHoles && s.holeFilling.empty())
        config.notes.push_back(
            "FillHoles is ON but no HoleFillingElement is given: no holes filled");
    return config;
}

}  // namespace lucent::ultrasound
