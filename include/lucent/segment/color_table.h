// Names, colours and opacities of labels. Read from a Lucent JSON table
// ({"7": {"name": "tumour", "color": [1, 0, 0], "opacity": 1.0}, ...}), niivue's label map
// JSON (arrays "R", "G", "B" of 0-255 and "labels"; entry k is label k unless "I" lists the
// labels; optional "A"), or an ITK-SNAP label description file. Labels without an entry get a
// fixed, distinguishable default colour.
#pragma once

#include <lucent/core/math.h>
#include <lucent/core/result.h>

#include <filesystem>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace lucent::segment {

struct SegmentStyle {
    std::string name;
    Vec3f color{1, 1, 1};  // linear RGB in [0, 1]
    float opacity = 1;     // [0, 1]
    bool visible = true;
};

// The default look of a label: "Segment N" in the N-th colour of a fixed palette.
SegmentStyle defaultStyle(int label);

class ColorTable {
public:
    void set(int label, SegmentStyle style) { entries_[label] = std::move(style); }
    // The table's entry, or defaultStyle(label).
    SegmentStyle styleOf(int label) const;
    bool contains(int label) const { return entries_.count(label) > 0; }
    // Labels with an entry, ascending.
    std::vector<int> labels() const;
    bool empty() const { return entries_.empty(); }
    // Takes every entry of `other`, replacing entries for the same labels.
    void override(const ColorTable& other);

private:
    std::map<int, SegmentStyle> entries_;
};

// Several label maps drawn together: the labels of `present` without an entry in `table` get
// an entry named after the label map's file ("liver" for the only label of liver.nii.gz,
// "atlas 3" for label 3 of atlas.seg.nrrd) in the default colour of label + paletteOffset, so
// that the layers' unnamed labels differ (offset: the highest label of the earlier layers).
void nameAfterFile(ColorTable& table,
                   const std::vector<int>& present,
                   const std::filesystem::path& labelMap,
                   int paletteOffset);

// Parses any of the three formats (JSON object with "R"/"G"/"B" arrays: niivue; other JSON
// object: Lucent; otherwise ITK-SNAP text). Errors are InvalidFormat naming `source`.
Result<ColorTable> parseColorTable(std::string_view text, const std::filesystem::path& source);
Result<ColorTable> readColorTable(const std::filesystem::path& path);

}  // namespace lucent::segment
