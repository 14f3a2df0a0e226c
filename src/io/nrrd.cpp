// NRRD reader (attached .nrrd and detached .nhdr), after the Teem NRRD format definition
// (teem.sourceforge.net/nrrd/format.html): "NRRD000X" magic, "field: value" lines, a blank
// line before attached data, raw or gzip encoding, world geometry from space directions and
// space origin (converted to LPS), detached data as one file, a LIST or a %d pattern.
#include <lucent/io/file_util.h>
#include <lucent/io/inflate.h>
#include <lucent/io/nrrd.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "data_files.h"
#include "header_geometry.h"
#include "header_layout.h"
#include "header_tokens.h"
#include "samples.h"

namespace lucent::io {

namespace fs = std::filesystem;
using namespace detail;

bool looksLikeNrrd(std::span<const std::byte> head) {
    constexpr std::string_view kMagic = "NRRD000";
    return head.size() >= kMagic.size() &&
           std::memcmp(head.data(), kMagic.data(), kMagic.size()) == 0;
}

namespace {

struct NrrdHeader {
    std::map<std::string, std::string> fields;  // field name (lower case) -> value
    std::vector<std::string> listedFiles;       // the lines after "data file: LIST"
    std::optional<std::size_t> dataOffset;      // attached data start (after the blank line)
    std::string modality;                       // "modality:=CT" key/value pair, if any
};

Error bad(const fs::path& path, const std::string& message) {
    return makeError(ErrorCode::InvalidFormat, message, path);
}

// The header lines up to the first blank line (attached data follows) or the end.
Result<NrrdHeader> parseHeader(std::span<const std::byte> data, const fs::path& path) {
    const std::string_view text(reinterpret_cast<const char*>(data.data()), data.size());
    if (!looksLikeNrrd(data) || text.size() < 8 || text[7] < '1' || text[7] > '9') {
        return bad(path,
                   "not a NRRD file (expected the magic NRRD0001 .. NRRD0005 on the first line)");
    }
    NrrdHeader header;
    std::size_t pos = text.find('\n');
    if (pos == std::string_view::npos)
        return bad(path, "NRRD header ends after the magic line");
    ++pos;
    bool inList = false;
    int lineNumber = 1;
    while (pos < text.size()) {
        std::size_t end = text.find('\n', pos);
        const std::size_t next = end == std::string_view::npos ? text.size() : end + 1;
        if (end == std::string_view::npos)
            end = text.size();
        std::string_view line = text.substr(pos, end - pos);
        if (!line.empty() && line.back() == '\r')
            line.remove_suffix(1);
        pos = next;
        ++lineNumber;
        if (trim(line).empty()) {
            if (end < text.size())
                header.dataOffset = pos;
            break;
        }
        if (inList) {
            header.listedFiles.emplace_back(trim(line));
            continue;
        }
        if (line.front() == '#')
            continue;
        const std::size_t colon = line.find(':');
        if (colon != std::string_view::npos && colon + 1 < line.size() && line[colon + 1] == '=') {
            // "key:=value" pair: free-form metadata, not geometry; Lucent writes "modality".
            if (trim(line.substr(0, colon)) == "modality")
                header.modality = trim(line.substr(colon + 2));
            continue;
        }
        if (colon == std::string_view::npos ||
            (colon + 1 < line.size() && line[colon + 1] != ' ')) {
            return bad(path, "header line " + std::to_string(lineNumber) + " " + showValue(line) +
                                 " is not \"field: value\"");
        }
        std::string name = toLower(trim(line.substr(0, colon)));
        if (name == "datafile")
            name = "data file";
        if (name == "centerings")
            name = "centers";
        const std::string_view value = trim(line.substr(colon + 1));
        if (!header.fields.emplace(name, std::string(value)).second) {
            return bad(path, "field \"" + name + "\" appears twice");
        }
        if (name == "data file") {
            const auto words = splitWords(value);
            inList = !words.empty() && words[0] == "LIST";
        }
    }
    return header;
}

Result<ElementType> parseType(std::string_view spelling, const fs::path& path) {
    struct Spelling {
        const char* names;
        ElementType type;
    };
    // Every spelling the format definition allows, separated by '|'.
    static const Spelling kTypes[] = {
        {"signed char|int8|int8_t", ElementType::Int8},
        {"uchar|unsigned char|uint8|uint8_t", ElementType::UInt8},
        {"short|short int|signed short|signed short int|int16|int16_t", ElementType::Int16},
        {"ushort|unsigned short|unsigned short int|uint16|uint16_t", ElementType::UInt16},
        {"int|signed int|int32|int32_t", ElementType::Int32},
        {"uint|unsigned int|uint32|uint32_t", ElementType::UInt32},
        {"longlong|long long|long long int|signed long long|signed long long int|int64|int64_t",
         ElementType::Int64},
        {"ulonglong|unsigned long long|unsigned long long int|uint64|uint64_t",
         ElementType::UInt64},
        {"float", ElementType::Float32},
        {"double", ElementType::Float64},
    };
    // Collapse runs of spaces ("unsigned  char").
    std::string normal;
    for (std::string_view w : splitWords(spelling)) {
        if (!normal.empty())
            normal += ' ';
        normal.append(w);
    }
    normal = toLower(normal);
    for (const auto& t : kTypes) {
        std::string_view names = t.names;
        while (!names.empty()) {
            const std::size_t bar = names.find('|');
            if (names.substr(0, bar) == normal)
                return t.type;
            names = bar == std::string_view::npos ? std::string_view() : names.substr(bar + 1);
        }
    }
    if (normal == "block")
        return makeError(ErrorCode::Unsupported, "NRRD type \"block\" is not supported", path);
    return bad(path, "unknown NRRD type " + showValue(spelling));
}

// "(x,y,z)" vectors or "none", one per axis.
struct AxisVector {
    bool none = true;
    Vec3d v;
};

Result<std::vector<AxisVector>> parseVectors(std::string_view text,
                                             const fs::path& path,
                                             const char* field) {
    std::vector<AxisVector> out;
    std::size_t i = 0;
    while (true) {
        while (i < text.size() && (text[i] == ' ' || text[i] == '\t')) ++i;
        if (i >= text.size())
            break;
        if (text.substr(i, 4) == "none") {
            out.push_back({});
            i += 4;
            continue;
        }
        if (text[i] != '(')
            return bad(path,
                       std::string(field) + ": expected \"(x,y,z)\" or none in " + showValue(text));
        const std::size_t close = text.find(')', i);
        if (close == std::string_view::npos)
            return bad(path, std::string(field) + ": missing ')' in " + showValue(text));
        std::string_view inner = text.substr(i + 1, close - i - 1);
        std::vector<double> values;
        while (true) {
            const std::size_t comma = inner.find(',');
            auto v = parseDouble(inner.substr(0, comma));
            if (!v)
                return bad(path, std::string(field) + ": " +
                                     showValue(text.substr(i, close - i + 1)) + " is not a vector");
            values.push_back(*v);
            if (comma == std::string_view::npos)
                break;
            inner.remove_prefix(comma + 1);
        }
        if (values.size() != 3) {
            return makeError(ErrorCode::Unsupported,
                             std::string(field) + " vectors have " + std::to_string(values.size()) +
                                 " components; only 3D spaces are supported",
                             path);
        }
        out.push_back({false, {values[0], values[1], values[2]}});
        i = close + 1;
    }
    return out;
}

// The matrix taking vectors of the header's space to LPS.
Result<Vec3d> spaceToLps(const NrrdHeader& header, VolumeInfo& info, const fs::path& path) {
    auto it = header.fields.find("space");
    if (it == header.fields.end()) {
        auto dim = header.fields.find("space dimension");
        if (dim != header.fields.end() && parseInt(dim->second) != std::optional<std::int64_t>(3)) {
            return makeError(ErrorCode::Unsupported,
                             "space dimension " + showValue(dim->second) + " (only 3 is supported)",
                             path);
        }
        return Vec3d{1, 1, 1};
    }
    const std::string space = toLower(it->second);
    if (space == "left-posterior-superior" || space == "lps")
        return Vec3d{1, 1, 1};
    if (space == "right-anterior-superior" || space == "ras")
        return Vec3d{-1, -1, 1};
    if (space == "left-anterior-superior" || space == "las")
        return Vec3d{1, -1, 1};
    if (space == "scanner-xyz" || space == "3d-right-handed" || space == "3d-left-handed") {
        info.notes.push_back("NRRD space \"" + it->second + "\" taken as LPS");
        return Vec3d{1, 1, 1};
    }
    if (space.find("time") != std::string::npos) {
        return makeError(ErrorCode::Unsupported,
                         "NRRD space " + showValue(it->second) + " (space-time) is not supported",
                         path);
    }
    return bad(path, "unknown NRRD space " + showValue(it->second));
}

bool isComponentKind(std::string_view kind) {
    const std::string k = toLower(kind);
    return !(k == "domain" || k == "space" || k == "time" || k == "???" || k == "none");
}

struct Layout {
    VolumeGeometry geometry;
    ElementType type = ElementType::UInt8;
    std::size_t components = 1;
    bool bigEndian = false;
    bool gzip = false;
    std::int64_t lineSkip = 0;
    std::int64_t byteSkip = 0;
};

const std::string* field(const NrrdHeader& header, const char* name) {
    auto it = header.fields.find(name);
    return it == header.fields.end() ? nullptr : &it->second;
}

// The four fields every NRRD header must have.
Result<void> requireFields(const NrrdHeader& header, const fs::path& path) {
    for (const char* name : {"type", "dimension", "sizes", "encoding"}) {
        if (!field(header, name))
            return bad(path, std::string("NRRD header has no \"") + name + "\" field");
    }
    return {};
}

// dimension and sizes.
Result<std::vector<std::int64_t>> parseSizes(const NrrdHeader& header, const fs::path& path) {
    const std::string& dimText = *field(header, "dimension");
    const auto dimension = parseInt(dimText);
    if (!dimension || *dimension < 1 || *dimension > 16)
        return bad(path, "dimension " + showValue(dimText) + ", expected 1..16");
    return parseAxisSizes(*field(header, "sizes"), static_cast<std::size_t>(*dimension),
                          /*exact=*/true, "sizes", path);
}

// encoding, endian (needed for multi-byte types), line skip and byte skip.
Result<void> parseEncoding(const NrrdHeader& header, Layout& layout, const fs::path& path) {
    const std::string& encodingText = *field(header, "encoding");
    const std::string encoding = toLower(encodingText);
    if (encoding == "gzip" || encoding == "gz") {
        layout.gzip = true;
    } else if (encoding == "bzip2" || encoding == "bz2" || encoding == "txt" ||
               encoding == "text" || encoding == "ascii" || encoding == "hex" ||
               encoding == "zrl") {
        return makeError(
            ErrorCode::Unsupported,
            "NRRD encoding " + showValue(encodingText) + " is not supported (only raw and gzip)",
            path);
    } else if (encoding != "raw") {
        return bad(path, "unknown NRRD encoding " + showValue(encodingText));
    }
    if (elementSize(layout.type) > 1) {
        const std::string* endian = field(header, "endian");
        if (!endian)
            return bad(path, "NRRD header has no \"endian\" field (needed for multi-byte types)");
        const std::string e = toLower(*endian);
        if (e != "little" && e != "big")
            return bad(path, "endian " + showValue(*endian) + ", expected little or big");
        layout.bigEndian = e == "big";
    }
    if (const std::string* s = field(header, "line skip")) {
        auto v = parseInt(*s);
        if (!v || *v < 0)
            return bad(path, "line skip " + showValue(*s) + ", expected a count >= 0");
        layout.lineSkip = *v;
    }
    if (const std::string* s = field(header, "byte skip")) {
        auto v = parseInt(*s);
        if (!v || *v < -1)
            return bad(path, "byte skip " + showValue(*s) + ", expected -1 or a count >= 0");
        if (*v == -1 && layout.gzip)
            return bad(path, "byte skip -1 is only allowed with raw encoding");
        layout.byteSkip = *v;
    }
    return {};
}

// Per-axis geometry fields and what each axis is: space directions (else spacings), and kinds
// saying which axes hold components rather than space.
struct AxisRoles {
    bool haveDirections = false;
    std::vector<AxisVector> directions;
    std::vector<double> spacings;
    std::vector<std::size_t> spaceAxes;  // the volume's i, j (, k) axes among the NRRD axes
    std::size_t components = 1;          // samples per voxel on a leading component axis
    // A trailing "list" axis of a 3-axis image: a stack of 2D images (a PLUS/IGSIO tracked
    // ultrasound sequence's frames), read as the slice axis at unit spacing.
    bool listAxisAsSlices = false;
};

Result<AxisRoles> parseAxisRoles(const NrrdHeader& header,
                                 const std::vector<std::int64_t>& sizes,
                                 const fs::path& path) {
    const std::size_t n = sizes.size();
    AxisRoles roles;
    roles.directions.resize(n);
    const std::string* dirText = field(header, "space directions");
    roles.haveDirections = dirText != nullptr;
    if (dirText) {
        LUCENT_ASSIGN_OR_RETURN(auto parsed, parseVectors(*dirText, path, "space directions"));
        if (parsed.size() != n) {
            return bad(path, "space directions has " + std::to_string(parsed.size()) +
                                 " entries, expected " + std::to_string(n));
        }
        roles.directions = std::move(parsed);
    }
    roles.spacings.assign(n, 1.0);
    if (const std::string* s = field(header, "spacings"); s && !dirText) {
        auto parsed = parseDoubles(*s);
        if (!parsed || parsed->size() != n) {
            return bad(
                path, "spacings " + showValue(*s) + ", expected " + std::to_string(n) + " numbers");
        }
        roles.spacings = std::move(parsed).value();
    }
    std::vector<std::string> kinds;
    if (const std::string* s = field(header, "kinds")) {
        for (auto w : splitWords(*s)) kinds.emplace_back(w);
        if (kinds.size() != n) {
            // Multi-word kinds do not exist; a count mismatch is a broken header.
            return bad(path,
                       "kinds " + showValue(*s) + ", expected " + std::to_string(n) + " entries");
        }
    }
    std::vector<bool> spatial(n, true);
    for (std::size_t a = 0; a < n; ++a) {
        if (dirText)
            spatial[a] = !roles.directions[a].none;
        if (!kinds.empty() && isComponentKind(kinds[a]))
            spatial[a] = false;
    }
    if (n == 3 && !kinds.empty() && toLower(kinds[2]) == "list" && sizes[0] > 1) {
        spatial[2] = true;
        roles.listAxisAsSlices = true;
    }
    // Without kinds or directions, the leading axis of a 4D image is a component axis when it
    // has size 1 or no spacing ("nan").
    if (n == 4 && !dirText && kinds.empty() && (sizes[0] == 1 || std::isnan(roles.spacings[0])))
        spatial[0] = false;

    for (std::size_t a = 0; a < n; ++a) {
        if (spatial[a]) {
            roles.spaceAxes.push_back(a);
        } else if (a == 0) {
            roles.components = static_cast<std::size_t>(sizes[0]);
        } else if (sizes[a] != 1) {
            return makeError(ErrorCode::Unsupported,
                             "non-spatial axis " + std::to_string(a) + " of size " +
                                 std::to_string(sizes[a]) +
                                 " (only a leading component axis is supported)",
                             path);
        }
    }
    dropTrailingUnitAxes(roles.spaceAxes, sizes);
    if (roles.spaceAxes.size() > 3) {
        return makeError(ErrorCode::Unsupported,
                         std::to_string(roles.spaceAxes.size()) + "D NRRD image (sizes " +
                             *field(header, "sizes") + "); only 3D volumes are supported",
                         path);
    }
    if (roles.spaceAxes.size() < 2)
        return makeError(ErrorCode::Unsupported, "NRRD image with fewer than 2 spatial axes", path);
    return roles;
}

// Dimensions, spacing, direction and origin in LPS (`flip` takes the header's space to LPS).
Result<void> parseGeometry(const NrrdHeader& header,
                           const std::vector<std::int64_t>& sizes,
                           const AxisRoles& roles,
                           const Vec3d& flip,
                           VolumeGeometry& g,
                           const fs::path& path) {
    Vec3d axes[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    for (std::size_t s = 0; s < roles.spaceAxes.size(); ++s) {
        const std::size_t a = roles.spaceAxes[s];
        g.dims[static_cast<int>(s)] = sizes[a];
        if (roles.listAxisAsSlices && a == 2 &&
            (!roles.haveDirections || roles.directions[a].none)) {
            axes[s] = normalize(cross(axes[0], axes[1]));
        } else if (roles.haveDirections) {
            axes[s] = cwiseMul(roles.directions[a].v, flip);
        } else {
            const double sp = roles.spacings[a];
            if (!std::isfinite(sp) || sp == 0) {
                return bad(path, "spacing " + formatDouble(sp) + " of axis " + std::to_string(a) +
                                     " must be finite and non-zero");
            }
            // A negative spacing means the axis runs the other way (format definition).
            Vec3d unit{0, 0, 0};
            unit[static_cast<int>(s)] = 1;
            axes[s] = unit * sp;
        }
    }
    for (std::size_t s = roles.spaceAxes.size(); s < 3; ++s) {
        g.dims[static_cast<int>(s)] = 1;
        if (roles.haveDirections && s == 2)
            axes[2] = normalize(cross(axes[0], axes[1]));
    }
    LUCENT_TRY(geometryFromAxes(axes, g, path));

    if (const std::string* s = field(header, "space origin")) {
        LUCENT_ASSIGN_OR_RETURN(const auto parsed, parseVectors(*s, path, "space origin"));
        if (parsed.size() != 1 || parsed[0].none)
            return bad(path, "space origin " + showValue(*s) + ", expected (x,y,z)");
        g.originMm = cwiseMul(parsed[0].v, flip);
        for (int c = 0; c < 3; ++c) {
            if (!std::isfinite(g.originMm[c]))
                return bad(path, "space origin " + showValue(*s) + " is not finite");
        }
    }
    return {};
}

Result<Layout> parseLayout(const NrrdHeader& header, VolumeInfo& info, const fs::path& path) {
    LUCENT_TRY(requireFields(header, path));
    Layout layout;
    LUCENT_ASSIGN_OR_RETURN(layout.type, parseType(*field(header, "type"), path));
    LUCENT_ASSIGN_OR_RETURN(const auto sizes, parseSizes(header, path));
    LUCENT_TRY(parseEncoding(header, layout, path));
    LUCENT_ASSIGN_OR_RETURN(const Vec3d flip, spaceToLps(header, info, path));
    LUCENT_ASSIGN_OR_RETURN(const AxisRoles roles, parseAxisRoles(header, sizes, path));
    layout.components = roles.components;
    if (layout.components > 1) {
        info.notes.push_back("NRRD axis 0 holds " + std::to_string(layout.components) +
                             " components per voxel; the first is used");
    }
    if (roles.listAxisAsSlices)
        info.notes.push_back(
            "NRRD axis 2 (kind list) is read as the slice axis at unit spacing: "
            "a stack of 2D images, such as a tracked ultrasound sequence");
    LUCENT_TRY(parseGeometry(header, sizes, roles, flip, layout.geometry, path));
    return layout;
}

// Skips `lines` newline-terminated lines.
Result<std::span<const std::byte>> skipLines(std::span<const std::byte> data,
                                             std::int64_t lines,
                                             const fs::path& file) {
    std::size_t pos = 0;
    for (std::int64_t l = 0; l < lines; ++l) {
        const void* nl =
            pos < data.size() ? std::memchr(data.data() + pos, '\n', data.size() - pos) : nullptr;
        if (!nl)
            return makeError(ErrorCode::Truncated,
                             "ends before the " + std::to_string(lines) + " lines to skip", file);
        pos = static_cast<std::size_t>(static_cast<const std::byte*>(nl) - data.data()) + 1;
    }
    return data.subspan(pos);
}

// Decodes one data stream (a file's content, or the attached data) into out.
Result<void> readStream(std::span<const std::byte> content,
                        const Layout& layout,
                        std::span<std::byte> out,
                        std::uint64_t maxBytes,
                        const fs::path& file,
                        VolumeInfo& info) {
    LUCENT_ASSIGN_OR_RETURN(const auto afterLines, skipLines(content, layout.lineSkip, file));
    if (!layout.gzip) {
        LUCENT_ASSIGN_OR_RETURN(const auto slice,
                                dataSlice(afterLines, layout.byteSkip, out.size(), file));
        copyBytes(out, slice.first(out.size()));
        if (layout.byteSkip >= 0 &&
            afterLines.size() - static_cast<std::size_t>(layout.byteSkip) > out.size() + 1) {
            info.notes.push_back(file.filename().string() +
                                 ": data continues past the samples (ignored)");
        }
        return {};
    }
    // gzip: byte skip counts decompressed bytes.
    bool trailing = false;
    if (layout.byteSkip == 0) {
        LUCENT_ASSIGN_OR_RETURN(trailing, inflateInto(afterLines, out, file));
    } else {
        const auto skip = static_cast<std::uint64_t>(layout.byteSkip);
        if (skip > maxBytes || out.size() > maxBytes - skip) {
            return makeError(ErrorCode::TooLarge,
                             "byte skip " + std::to_string(skip) + " exceeds the memory limit",
                             file);
        }
        std::vector<std::byte> all(static_cast<std::size_t>(skip) + out.size());
        LUCENT_ASSIGN_OR_RETURN(trailing, inflateInto(afterLines, all, file));
        std::memcpy(out.data(), all.data() + skip, out.size());
    }
    if (trailing)
        info.notes.push_back(file.filename().string() +
                             ": compressed data continues past the samples (ignored)");
    return {};
}

// The detached files "data file" names: one file, "LIST [subdim]" (the lines after it) or
// "<format> <min> <max> <step> [<subdim>]". Empty without the field (attached data).
Result<std::vector<std::string>> parseDataFiles(const NrrdHeader& header,
                                                const Vec3i& dims,
                                                const fs::path& path) {
    const std::string* dataFile = field(header, "data file");
    if (!dataFile) {
        if (!header.dataOffset) {
            return bad(path,
                       "NRRD header has no \"data file\" field and no data after a blank line");
        }
        return std::vector<std::string>();
    }
    const auto words = splitWords(*dataFile);
    const std::size_t maxFiles = maxDataFiles(dims);
    std::vector<std::string> names;
    std::optional<std::int64_t> subdim;
    if (!words.empty() && words[0] == "LIST") {
        if (words.size() > 2)
            return bad(path, "data file " + showValue(*dataFile) + ", expected LIST [subdim]");
        if (words.size() == 2)
            subdim = parseInt(words[1]);
        names = header.listedFiles;
        if (names.empty())
            return bad(path, "data file LIST names no files");
        if (names.size() > maxFiles)
            return bad(path, "data file LIST names too many files");
    } else if (words.size() >= 4 && words.size() <= 5 &&
               words[0].find('%') != std::string_view::npos) {
        const auto first = parseInt(words[1]);
        const auto last = parseInt(words[2]);
        const auto step = parseInt(words[3]);
        if (!first || !last || !step) {
            return bad(path, "data file " + showValue(*dataFile) +
                                 ", expected \"<format> <min> <max> <step> [<subdim>]\"");
        }
        if (words.size() == 5)
            subdim = parseInt(words[4]);
        LUCENT_ASSIGN_OR_RETURN(names,
                                expandFilePattern(words[0], *first, *last, *step, maxFiles, path));
    } else {
        names.push_back(*dataFile);
    }
    if (subdim && (*subdim < 1 || *subdim > 16))
        return bad(path, "data file subdim must be 1..16");
    return names;
}

Result<Volume> readImpl(std::span<const std::byte> data,
                        const ReadOptions& options,
                        const fs::path& path,
                        bool confineDataFiles) {
    LUCENT_ASSIGN_OR_RETURN(const NrrdHeader header, parseHeader(data, path));
    VolumeInfo info;
    info.sourceFormat = "nrrd";
    info.modality = header.modality;
    LUCENT_ASSIGN_OR_RETURN(const Layout layout, parseLayout(header, info, path));
    const DataFileRules rules{path.parent_path(), confineDataFiles, path,
                              options.allowExternalData};
    LUCENT_ASSIGN_OR_RETURN(const auto names, parseDataFiles(header, layout.geometry.dims, path));
    const bool attached = names.empty();

    // Refuse sizes, missing files and data too short to hold the samples before allocating.
    LUCENT_ASSIGN_OR_RETURN(
        const std::uint64_t needed,
        sampleBytes(layout.geometry.dims, layout.components, layout.type, options.maxBytes, path));
    DataFileSizes sizes;
    if (attached) {
        sizes.total = data.size() - *header.dataOffset;
    } else {
        LUCENT_ASSIGN_OR_RETURN(sizes, measureDataFiles(names, rules));
    }
    LUCENT_TRY(checkAvailable(needed, sizes.total, layout.gzip, path));
    auto fill = [&](std::span<std::byte> out) -> Result<void> {
        if (attached) {
            return readStream(data.subspan(*header.dataOffset), layout, out, options.maxBytes, path,
                              info);
        }
        return readDataFilesInto(names, rules, options.maxBytes, out,
                                 [&](std::span<const std::byte> content, std::span<std::byte> part,
                                     const fs::path& file) {
                                     return readStream(content, layout, part, options.maxBytes,
                                                       file, info);
                                 });
    };
    // Held meanwhile: the attached data (the whole file), or the largest detached file.
    LUCENT_ASSIGN_OR_RETURN(
        auto volume,
        buildVolume(layout.geometry, layout.type, layout.components, layout.bigEndian,
                    options.maxBytes, attached ? data.size() : sizes.largest, path, fill));
    for (auto& note : volume.info().notes) info.notes.push_back(note);
    volume.info() = std::move(info);
    return volume;
}

}  // namespace

Result<Volume> readNrrdBytes(std::span<const std::byte> data,
                             const ReadOptions& options,
                             const fs::path& path,
                             bool confineDataFiles) {
    return readImpl(data, options, path, confineDataFiles);
}

Result<Volume> readNrrdBytes(std::span<const std::byte> data,
                             const ReadOptions& options,
                             const fs::path& path) {
    return readImpl(data, options, path, false);
}

Result<Volume> readNrrd(const fs::path& path, const ReadOptions& options) {
    // The file holds the header plus (for .nrrd) the data: allow header room beyond maxBytes.
    // Mapped, so the samples are copied once, from the page cache into the volume.
    LUCENT_ASSIGN_OR_RETURN(const auto data, FileBytes::open(path, options.maxBytes + (1u << 20)));
    return readImpl(data.bytes(), options, path, false);
}

}  // namespace lucent::io
