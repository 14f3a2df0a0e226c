#include <lucent/segment/label_map.h>
#include <lucent/segment/slicer_segmentation.h>

#include <algorithm>
#include <cctype>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

namespace lucent::segment {

namespace {

// The header ends at the first empty line; Slicer's headers are a few kB.
constexpr std::size_t kMaxHeaderBytes = 1 << 20;

struct SegmentFields {
    std::string name;
    std::string color;
    std::string labelValue;
    std::string layer;
};

Error badField(const std::filesystem::path& path,
               const std::string& field,
               const std::string& why) {
    return makeError(ErrorCode::InvalidFormat, field + ": " + why, path);
}

// "Segment12_Name" -> (12, "Name"); false for other keys.
bool splitSegmentKey(const std::string& key, int& index, std::string& field) {
    if (key.rfind("Segment", 0) != 0)
        return false;
    std::size_t at = 7;
    std::size_t digits = 0;
    while (at + digits < key.size() && std::isdigit(static_cast<unsigned char>(key[at + digits])))
        ++digits;
    if (digits == 0 || digits > 5 || at + digits >= key.size() || key[at + digits] != '_')
        return false;
    index = std::stoi(key.substr(at, digits));
    field = key.substr(at + digits + 1);
    return true;
}

// The header: the text before the first empty line, read in at most kMaxHeaderBytes.
Result<std::string> readHeader(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in)
        return makeError(ErrorCode::NotFound, "cannot open the segmentation", path);
    std::string bytes(kMaxHeaderBytes, '\0');
    in.read(bytes.data(), std::streamsize(bytes.size()));
    bytes.resize(std::size_t(in.gcount()));
    for (const char* end : {"\n\n", "\r\n\r\n"}) {
        const auto at = bytes.find(end);
        if (at != std::string::npos)
            return bytes.substr(0, at);
    }
    // A detached header (.nhdr-style) may end without an empty line.
    if (bytes.size() < kMaxHeaderBytes)
        return bytes;
    return badField(path, "header", "no end of the header in its first 1 MiB");
}

Result<std::map<int, SegmentFields>> readFields(const std::filesystem::path& path, int& dimension) {
    LUCENT_ASSIGN_OR_RETURN(const std::string header, readHeader(path));
    std::map<int, SegmentFields> segments;
    std::istringstream lines(header);
    std::string line;
    while (std::getline(lines, line)) {
        if (!line.empty() && line.back() == '\r')
            line.pop_back();
        if (line.rfind("dimension:", 0) == 0)
            dimension = std::atoi(line.c_str() + 10);
        const auto sep = line.find(":=");
        if (sep == std::string::npos)
            continue;
        int index = 0;
        std::string field;
        if (!splitSegmentKey(line.substr(0, sep), index, field))
            continue;
        const std::string value = line.substr(sep + 2);
        SegmentFields& s = segments[index];
        if (field == "Name")
            s.name = value;
        if (field == "Color")
            s.color = value;
        if (field == "LabelValue")
            s.labelValue = value;
        if (field == "Layer")
            s.layer = value;
    }
    return segments;
}

Result<SegmentStyle> styleOf(const SegmentFields& f, int index, const std::filesystem::path& path) {
    const std::string key = "Segment" + std::to_string(index) + "_";
    SegmentStyle style;
    style.name = f.name.empty() ? "Segment " + std::to_string(index + 1) : f.name;
    if (!f.color.empty()) {
        std::istringstream rgb(f.color);
        float c[3] = {-1, -1, -1};
        rgb >> c[0] >> c[1] >> c[2];
        for (const float v : c) {
            if (!(v >= 0 && v <= 1))
                return badField(path, key + "Color", "expected \"r g b\" in 0..1");
        }
        style.color = {c[0], c[1], c[2]};
    }
    return style;
}

}  // namespace

bool isSlicerSegmentation(const std::filesystem::path& path) {
    std::string name = path.filename().string();
    std::transform(name.begin(), name.end(), name.begin(),
                   [](unsigned char c) { return char(std::tolower(c)); });
    return name.size() > 9 && name.ends_with(".seg.nrrd");
}

Result<ColorTable> readSlicerSegmentTable(const std::filesystem::path& path) {
    int dimension = 3;
    LUCENT_ASSIGN_OR_RETURN(const auto segments, readFields(path, dimension));
    if (dimension == 4) {
        return makeError(ErrorCode::Unsupported,
                         "segments on several layers (overlapping segments) are not supported yet; "
                         "in Slicer, export the segmentation as a labelmap",
                         path);
    }
    ColorTable table;
    for (const auto& [index, fields] : segments) {
        if (!fields.layer.empty() && fields.layer != "0") {
            return makeError(ErrorCode::Unsupported,
                             "Segment" + std::to_string(index) +
                                 "_Layer is not 0: several layers are not supported yet",
                             path);
        }
        // Slicer writes LabelValue; files before it numbered the segments 1, 2, ... in order.
        int label = index + 1;
        if (!fields.labelValue.empty()) {
            char* end = nullptr;
            const long value = std::strtol(fields.labelValue.c_str(), &end, 10);
            if (*end != '\0' || value < 1 || value > kMaxLabel) {
                return badField(path, "Segment" + std::to_string(index) + "_LabelValue",
                                "expected a label 1 to 65535");
            }
            label = static_cast<int>(value);
        }
        LUCENT_ASSIGN_OR_RETURN(SegmentStyle style, styleOf(fields, index, path));
        table.set(label, std::move(style));
    }
    return table;
}

}  // namespace lucent::segment
