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

Result<Layout> parseLayout(const NrrdHeader& header, VolumeInfo& info, const fs::path& path) {
    Layout layout;
    const std::string* typeText = field(header, "type");
    const std::string* dimText = field(header, "dimension");
    const std::string* sizesText = field(header, "sizes");
    const std::string* encodingText = field(header, "encoding");
    if (!typeText)
        return bad(path, "NRRD header has no \"type\" field");
    if (!dimText)
        return bad(path, "NRRD header has no \"dimension\" field");
    if (!sizesText)
        return bad(path, "NRRD header has no \"sizes\" field");
    if (!encodingText)
        return bad(path, "NRRD header has no \"encoding\" field");

    auto type = parseType(*typeText, path);
    if (!type)
        return std::move(type).error();
    layout.type = *type;

    const auto dimension = parseInt(*dimText);
    if (!dimension || *dimension < 1 || *dimension > 16) {
        return bad(path, "dimension " + showValue(*dimText) + ", expected 1..16");
    }
    const auto n = static_cast<std::size_t>(*dimension);
    const auto sizes = parseInts(*sizesText);
    if (!sizes || sizes->size() != n) {
        return bad(path, "sizes " + showValue(*sizesText) + ", expected " + std::to_string(n) +
                             " integers");
    }
    for (std::int64_t s : *sizes) {
        if (s <= 0)
            return bad(path, "sizes " + showValue(*sizesText) + " must all be positive");
    }

    const std::string encoding = toLower(*encodingText);
    if (encoding == "gzip" || encoding == "gz") {
        layout.gzip = true;
    } else if (encoding == "bzip2" || encoding == "bz2" || encoding == "txt" ||
               encoding == "text" || encoding == "ascii" || encoding == "hex" ||
               encoding == "zrl") {
        return makeError(
            ErrorCode::Unsupported,
            "NRRD encoding " + showValue(*encodingText) + " is not supported (only raw and gzip)",
            path);
    } else if (encoding != "raw") {
        return bad(path, "unknown NRRD encoding " + showValue(*encodingText));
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

    // Per-axis geometry: space directions, else spacings; kinds say which axes are components.
    auto flip = spaceToLps(header, info, path);
    if (!flip)
        return std::move(flip).error();
    std::vector<AxisVector> directions(n);
    const std::string* dirText = field(header, "space directions");
    if (dirText) {
        auto parsed = parseVectors(*dirText, path, "space directions");
        if (!parsed)
            return std::move(parsed).error();
        if (parsed->size() != n) {
            return bad(path, "space directions has " + std::to_string(parsed->size()) +
                                 " entries, expected " + std::to_string(n));
        }
        directions = std::move(parsed).value();
    }
    std::vector<double> spacings(n, 1.0);
    if (const std::string* s = field(header, "spacings"); s && !dirText) {
        auto parsed = parseDoubles(*s);
        if (!parsed || parsed->size() != n) {
            return bad(
                path, "spacings " + showValue(*s) + ", expected " + std::to_string(n) + " numbers");
        }
        spacings = std::move(parsed).value();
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
            spatial[a] = !directions[a].none;
        if (!kinds.empty() && isComponentKind(kinds[a]))
            spatial[a] = false;
    }
    // Without kinds or directions, the leading axis of a 4D image is a component axis when it
    // has size 1 or no spacing ("nan").
    if (n == 4 && !dirText && kinds.empty() && ((*sizes)[0] == 1 || std::isnan(spacings[0]))) {
        spatial[0] = false;
    }

    std::vector<std::size_t> spaceAxes;
    for (std::size_t a = 0; a < n; ++a) {
        if (spatial[a]) {
            spaceAxes.push_back(a);
        } else if (a == 0) {
            layout.components = static_cast<std::size_t>((*sizes)[0]);
        } else if ((*sizes)[a] != 1) {
            return makeError(ErrorCode::Unsupported,
                             "non-spatial axis " + std::to_string(a) + " of size " +
                                 std::to_string((*sizes)[a]) +
                                 " (only a leading component axis is supported)",
                             path);
        }
    }
    // Trailing size-1 axes (a single time point) carry no data.
    while (spaceAxes.size() > 3 && (*sizes)[spaceAxes.back()] == 1) spaceAxes.pop_back();
    if (spaceAxes.size() > 3) {
        return makeError(ErrorCode::Unsupported,
                         std::to_string(spaceAxes.size()) + "D NRRD image (sizes " + *sizesText +
                             "); only 3D volumes are supported",
                         path);
    }
    if (spaceAxes.size() < 2) {
        return makeError(ErrorCode::Unsupported, "NRRD image with fewer than 2 spatial axes", path);
    }
    if (layout.components > 1) {
        info.notes.push_back("NRRD axis 0 holds " + std::to_string(layout.components) +
                             " components per voxel; the first is used");
    }

    VolumeGeometry& g = layout.geometry;
    Vec3d axes[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    for (std::size_t s = 0; s < spaceAxes.size(); ++s) {
        const std::size_t a = spaceAxes[s];
        g.dims[static_cast<int>(s)] = (*sizes)[a];
        if (dirText) {
            axes[s] = cwiseMul(directions[a].v, *flip);
        } else {
            const double sp = spacings[a];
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
    for (std::size_t s = spaceAxes.size(); s < 3; ++s) {
        g.dims[static_cast<int>(s)] = 1;
        if (dirText && s == 2)
            axes[2] = normalize(cross(axes[0], axes[1]));
    }
    LUCENT_TRY(geometryFromAxes(axes, g, path));

    if (const std::string* s = field(header, "space origin")) {
        auto parsed = parseVectors(*s, path, "space origin");
        if (!parsed)
            return std::move(parsed).error();
        if (parsed->size() != 1 || (*parsed)[0].none)
            return bad(path, "space origin " + showValue(*s) + ", expected (x,y,z)");
        g.originMm = cwiseMul((*parsed)[0].v, *flip);
        for (int c = 0; c < 3; ++c) {
            if (!std::isfinite(g.originMm[c]))
                return bad(path, "space origin " + showValue(*s) + " is not finite");
        }
    }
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
    auto afterLines = skipLines(content, layout.lineSkip, file);
    if (!afterLines)
        return std::move(afterLines).error();
    if (!layout.gzip) {
        auto slice = dataSlice(*afterLines, layout.byteSkip, out.size(), file);
        if (!slice)
            return std::move(slice).error();
        std::memcpy(out.data(), slice->data(), out.size());
        if (layout.byteSkip >= 0 &&
            afterLines->size() - static_cast<std::size_t>(layout.byteSkip) > out.size() + 1) {
            info.notes.push_back(file.filename().string() +
                                 ": data continues past the samples (ignored)");
        }
        return {};
    }
    // gzip: byte skip counts decompressed bytes.
    bool trailing = false;
    if (layout.byteSkip == 0) {
        auto r = inflateInto(*afterLines, out, file);
        if (!r)
            return std::move(r).error();
        trailing = *r;
    } else {
        const auto skip = static_cast<std::uint64_t>(layout.byteSkip);
        if (skip > maxBytes || out.size() > maxBytes - skip) {
            return makeError(ErrorCode::TooLarge,
                             "byte skip " + std::to_string(skip) + " exceeds the memory limit",
                             file);
        }
        std::vector<std::byte> all(static_cast<std::size_t>(skip) + out.size());
        auto r = inflateInto(*afterLines, all, file);
        if (!r)
            return std::move(r).error();
        trailing = *r;
        std::memcpy(out.data(), all.data() + skip, out.size());
    }
    if (trailing)
        info.notes.push_back(file.filename().string() +
                             ": compressed data continues past the samples (ignored)");
    return {};
}

Result<Volume> readImpl(std::span<const std::byte> data,
                        const ReadOptions& options,
                        const fs::path& path,
                        bool confineDataFiles) {
    auto header = parseHeader(data, path);
    if (!header)
        return std::move(header).error();
    VolumeInfo info;
    info.sourceFormat = "nrrd";
    info.modality = header->modality;
    auto layout = parseLayout(*header, info, path);
    if (!layout)
        return std::move(layout).error();

    const DataFileRules rules{path.parent_path(), confineDataFiles, path,
                              options.allowExternalData};
    const std::string* dataFile = field(*header, "data file");
    std::vector<std::string> names;
    std::optional<std::int64_t> subdim;
    if (dataFile) {
        const auto words = splitWords(*dataFile);
        const std::size_t maxFiles = maxDataFiles(layout->geometry.dims);
        if (!words.empty() && words[0] == "LIST") {
            if (words.size() > 2)
                return bad(path, "data file " + showValue(*dataFile) + ", expected LIST [subdim]");
            if (words.size() == 2)
                subdim = parseInt(words[1]);
            names = header->listedFiles;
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
            auto expanded = expandFilePattern(words[0], *first, *last, *step, maxFiles, path);
            if (!expanded)
                return std::move(expanded).error();
            names = std::move(expanded).value();
        } else {
            names.push_back(*dataFile);
        }
        if (subdim && (*subdim < 1 || *subdim > 16))
            return bad(path, "data file subdim must be 1..16");
    } else if (!header->dataOffset) {
        return bad(path, "NRRD header has no \"data file\" field and no data after a blank line");
    }

    const ElementType type = layout->type;
    const std::size_t components = layout->components;

    // Refuse sizes, missing files and data too short to hold the samples before allocating.
    auto needed = sampleBytes(layout->geometry.dims, components, type, options.maxBytes, path);
    if (!needed)
        return std::move(needed).error();
    std::uint64_t available = 0;
    std::uint64_t largestFile = 0;
    if (!dataFile) {
        available = data.size() - *header->dataOffset;
    } else {
        for (const std::string& name : names) {
            auto file = resolveDataFile(name, rules);
            if (!file)
                return std::move(file).error();
            auto size = dataFileSize(*file, rules);
            if (!size)
                return std::move(size).error();
            available += *size;
            largestFile = std::max(largestFile, *size);
        }
    }
    LUCENT_TRY(checkAvailable(*needed, available, layout->gzip, path));
    auto fill = [&](std::span<std::byte> out) -> Result<void> {
        if (!dataFile) {
            return readStream(data.subspan(*header->dataOffset), *layout, out, options.maxBytes,
                              path, info);
        }
        if (out.size() % names.size() != 0) {
            return bad(path, std::to_string(names.size()) + " data files cannot hold " +
                                 std::to_string(out.size()) + " bytes evenly");
        }
        const std::size_t perFile = out.size() / names.size();
        for (std::size_t f = 0; f < names.size(); ++f) {
            auto file = resolveDataFile(names[f], rules);
            if (!file)
                return std::move(file).error();
            auto content = readDataFile(*file, options.maxBytes, rules);
            if (!content)
                return std::move(content).error();
            LUCENT_TRY(readStream(*content, *layout, out.subspan(f * perFile, perFile),
                                  options.maxBytes, *file, info));
        }
        return {};
    };
    // Held meanwhile: the attached data (the whole file), or the largest detached file.
    auto volume = buildVolume(layout->geometry, type, components, layout->bigEndian,
                              options.maxBytes, dataFile ? largestFile : data.size(), path, fill);
    if (!volume)
        return std::move(volume).error();
    for (auto& note : volume->info().notes) info.notes.push_back(note);
    volume->info() = std::move(info);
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
    auto data = readFile(path, options.maxBytes + (1u << 20));
    if (!data)
        return std::move(data).error();
    return readImpl(*data, options, path, false);
}

}  // namespace lucent::io
