#include <lucent/core/text_file.h>
#include <lucent/segment/color_table.h>
#include <lucent/segment/label_map.h>

#include <array>
#include <cctype>
#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>

namespace lucent::segment {

namespace {

using nlohmann::json;

Error badTable(const std::filesystem::path& source, const std::string& message) {
    return makeError(ErrorCode::InvalidFormat, "colour table: " + message, source);
}

bool inUnitRange(double v) {
    return std::isfinite(v) && v >= 0 && v <= 1;
}

Result<int> labelFromKey(const std::string& key, const std::filesystem::path& source) {
    std::size_t used = 0;
    long value = -1;
    try {
        value = std::stol(key, &used);
    } catch (const std::exception&) {
        used = 0;
    }
    if (used != key.size() || value < 1 || value > kMaxLabel) {
        return badTable(source,
                        "key \"" + key + "\" is not a label 1 to " + std::to_string(kMaxLabel));
    }
    return static_cast<int>(value);
}

Result<SegmentStyle> lucentEntry(int label,
                                 const json& entry,
                                 const std::filesystem::path& source) {
    const std::string where = "label " + std::to_string(label) + ": ";
    if (!entry.is_object())
        return badTable(source, where + "expected an object");
    SegmentStyle style = defaultStyle(label);
    if (entry.contains("name")) {
        if (!entry["name"].is_string())
            return badTable(source, where + "\"name\" is not text");
        style.name = entry["name"].get<std::string>();
    }
    if (entry.contains("color")) {
        const json& c = entry["color"];
        if (!c.is_array() || c.size() != 3) {
            return badTable(source, where + "\"color\" must be [r, g, b] in 0..1");
        }
        for (int i = 0; i < 3; ++i) {
            if (!c[i].is_number() || !inUnitRange(c[i].get<double>())) {
                return badTable(source, where + "\"color\" must be [r, g, b] in 0..1");
            }
            style.color[i] = c[i].get<float>();
        }
    }
    if (entry.contains("opacity")) {
        const json& a = entry["opacity"];
        if (!a.is_number() || !inUnitRange(a.get<double>())) {
            return badTable(source, where + "\"opacity\" must be in 0..1");
        }
        style.opacity = a.get<float>();
    }
    if (entry.contains("visible")) {
        if (!entry["visible"].is_boolean())
            return badTable(source, where + "\"visible\" is not true/false");
        style.visible = entry["visible"].get<bool>();
    }
    return style;
}

Result<ColorTable> parseLucentJson(const json& root, const std::filesystem::path& source) {
    ColorTable table;
    for (const auto& [key, entry] : root.items()) {
        LUCENT_ASSIGN_OR_RETURN(const int label, labelFromKey(key, source));
        LUCENT_ASSIGN_OR_RETURN(auto style, lucentEntry(label, entry, source));
        table.set(label, std::move(style));
    }
    return table;
}

// niivue's label map JSON (colortables.ts, makeLabelLut): R, G, B (0-255), optional A and I.
Result<ColorTable> parseNiivueJson(const json& root, const std::filesystem::path& source) {
    const json& r = root["R"];
    const json* g = root.contains("G") ? &root["G"] : nullptr;
    const json* b = root.contains("B") ? &root["B"] : nullptr;
    if (!r.is_array() || !g || !b || !g->is_array() || !b->is_array() || g->size() != r.size() ||
        b->size() != r.size()) {
        return badTable(source, "\"R\", \"G\" and \"B\" must be arrays of the same length");
    }
    const std::size_t n = r.size();
    auto optionalArray = [&](const char* key) -> const json* {
        return root.contains(key) && root[key].is_array() && root[key].size() == n ? &root[key]
                                                                                   : nullptr;
    };
    const json* alpha = optionalArray("A");
    const json* values = optionalArray("I");
    const json* names = optionalArray("labels");
    if ((root.contains("I") && !values) || (root.contains("A") && !alpha)) {
        return badTable(source, "\"I\" and \"A\" must have as many entries as \"R\"");
    }
    ColorTable table;
    for (std::size_t k = 0; k < n; ++k) {
        const json& label = values ? (*values)[k] : json(k);
        if (!label.is_number_integer() || label.get<long>() < 0 || label.get<long>() > kMaxLabel) {
            return badTable(source, "entry " + std::to_string(k) + " is not a label 0 to 65535");
        }
        if (label.get<int>() == 0)
            continue;  // background ("Air" in niivue's tables)
        SegmentStyle style = defaultStyle(label.get<int>());
        const json* channels[] = {&r[k], &(*g)[k], &(*b)[k]};
        for (int c = 0; c < 3; ++c) {
            if (!channels[c]->is_number() || channels[c]->get<double>() < 0 ||
                channels[c]->get<double>() > 255) {
                return badTable(source, "entry " + std::to_string(k) + ": colours are 0 to 255");
            }
            style.color[c] = channels[c]->get<float>() / 255.0f;
        }
        if (alpha) {
            if (!(*alpha)[k].is_number())
                return badTable(source, "\"A\" holds a non-number");
            style.opacity = std::clamp((*alpha)[k].get<float>() / 255.0f, 0.0f, 1.0f);
        }
        if (names && (*names)[k].is_string())
            style.name = (*names)[k].get<std::string>();
        table.set(label.get<int>(), std::move(style));
    }
    return table;
}

// ITK-SNAP: `IDX R G B A VIS MSH "LABEL"` per line, '#' comments; A in 0..1, RGB 0..255.
Result<ColorTable> parseItkSnap(std::string_view text, const std::filesystem::path& source) {
    ColorTable table;
    std::istringstream lines{std::string(text)};
    std::string line;
    int lineNumber = 0;
    while (std::getline(lines, line)) {
        ++lineNumber;
        const auto first = line.find_first_not_of(" \t\r");
        if (first == std::string::npos || line[first] == '#')
            continue;
        std::istringstream fields(line);
        long label = -1;
        double rgb[3] = {-1, -1, -1};
        double alpha = -1;
        int visible = -1, mesh = -1;
        fields >> label >> rgb[0] >> rgb[1] >> rgb[2] >> alpha >> visible >> mesh;
        const auto open = line.find('"');
        const auto close = open == std::string::npos ? open : line.find('"', open + 1);
        const bool valid = !fields.fail() && label >= 0 && label <= kMaxLabel &&
                           inUnitRange(rgb[0] / 255) && inUnitRange(rgb[1] / 255) &&
                           inUnitRange(rgb[2] / 255) && inUnitRange(alpha) &&
                           close != std::string::npos;
        if (!valid) {
            return badTable(source, "line " + std::to_string(lineNumber) +
                                        " is not `IDX R G B A VIS MSH \"LABEL\"` (ITK-SNAP)");
        }
        if (label == 0)
            continue;
        SegmentStyle style;
        style.name = line.substr(open + 1, close - open - 1);
        style.color = {float(rgb[0] / 255), float(rgb[1] / 255), float(rgb[2] / 255)};
        style.opacity = static_cast<float>(alpha);
        style.visible = visible != 0;
        table.set(static_cast<int>(label), std::move(style));
    }
    if (table.empty())
        return badTable(source, "no labels found (expected JSON or ITK-SNAP text)");
    return table;
}

}  // namespace

SegmentStyle defaultStyle(int label) {
    // Twelve hues far apart in hue and lightness, so neighbouring labels stay distinguishable.
    static constexpr std::array<std::array<float, 3>, 12> kPalette = {{
        {0.90f, 0.30f, 0.24f},
        {0.20f, 0.60f, 0.86f},
        {0.95f, 0.77f, 0.06f},
        {0.18f, 0.80f, 0.44f},
        {0.61f, 0.35f, 0.71f},
        {0.90f, 0.49f, 0.13f},
        {0.10f, 0.74f, 0.74f},
        {0.91f, 0.45f, 0.70f},
        {0.55f, 0.76f, 0.29f},
        {0.40f, 0.40f, 0.95f},
        {0.75f, 0.56f, 0.40f},
        {0.85f, 0.85f, 0.85f},
    }};
    const auto& c = kPalette[static_cast<std::size_t>(std::max(label - 1, 0)) % kPalette.size()];
    SegmentStyle style;
    style.name = "Segment " + std::to_string(label);
    style.color = {c[0], c[1], c[2]};
    return style;
}

SegmentStyle ColorTable::styleOf(int label) const {
    const auto it = entries_.find(label);
    return it == entries_.end() ? defaultStyle(label) : it->second;
}

void ColorTable::override(const ColorTable& other) {
    for (const auto& [label, style] : other.entries_) entries_[label] = style;
}

namespace {

// "liver" for liver.nii.gz, liver.seg.nrrd or liver.mha: the file name up to its first dot
// (a name that starts with a dot keeps it).
std::string fileStem(const std::filesystem::path& path) {
    const std::string name = path.filename().string();
    const std::size_t dot = name.find('.', 1);
    return dot == std::string::npos ? name : name.substr(0, dot);
}

}  // namespace

void nameAfterFile(ColorTable& table,
                   const std::vector<int>& present,
                   const std::filesystem::path& labelMap,
                   int paletteOffset) {
    const std::string stem = fileStem(labelMap);
    for (const int label : present) {
        if (table.contains(label))
            continue;
        SegmentStyle style = defaultStyle(label + paletteOffset);
        style.name = present.size() == 1 ? stem : stem + " " + std::to_string(label);
        table.set(label, std::move(style));
    }
}

std::vector<int> ColorTable::labels() const {
    std::vector<int> labels;
    for (const auto& [label, style] : entries_) labels.push_back(label);
    return labels;
}

Result<ColorTable> parseColorTable(std::string_view text, const std::filesystem::path& source) {
    const auto first = text.find_first_not_of(" \t\r\n");
    if (first == std::string_view::npos || text[first] != '{')
        return parseItkSnap(text, source);
    LUCENT_TRY(checkJsonText(text, source));
    const json root = json::parse(text);
    if (!root.is_object())
        return badTable(source, "expected a JSON object");
    if (root.contains("R"))
        return parseNiivueJson(root, source);
    return parseLucentJson(root, source);
}

Result<ColorTable> readColorTable(const std::filesystem::path& path) {
    LUCENT_ASSIGN_OR_RETURN(const std::string text, readTextFile(path, "colour table"));
    return parseColorTable(text, path);
}

}  // namespace lucent::segment
