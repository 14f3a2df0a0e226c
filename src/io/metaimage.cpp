// MetaImage reader (.mha with LOCAL data, .mhd with detached data), after the ITK MetaIO
// documentation: "Key = Value" lines ending with ElementDataFile, which is LOCAL (data follows),
// a file name, "LIST [ND]" (one file per following line) or "pattern min max step [ND]".
// TransformMatrix is the ITK direction matrix written column by column: its first NDims
// numbers are the world direction of the i axis (itk::MetaImageIO reads element
// [ii * NDims + jj] as component jj of axis ii). MetaImage space is LPS (ITK convention).
#include <lucent/io/file_util.h>
#include <lucent/io/inflate.h>
#include <lucent/io/metaimage.h>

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
#include "reader_limits.h"
#include "samples.h"

namespace lucent::io {

namespace fs = std::filesystem;
using namespace detail;

namespace {

// Keys that may start a MetaImage header (used for format detection).
constexpr std::string_view kLeadingKeys[] = {
    "ObjectType",
    "ObjectSubType",
    "NDims",
    "DimSize",
    "Comment",
    "Name",
    "ID",
    "ParentID",
    "ElementType",
    "ElementSpacing",
    "ElementSize",
    "BinaryData",
    "BinaryDataByteOrderMSB",
    "ElementByteOrderMSB",
    "CompressedData",
    "TransformMatrix",
    "Offset",
    "Position",
    "Origin",
    "CenterOfRotation",
    "AnatomicalOrientation",
    "HeaderSize",
    "Modality",
    "ElementDataFile",
};

struct MetaHeader {
    std::map<std::string, std::string> keys;  // key (lower case) -> value, each key once
    std::string dataFile;                     // ElementDataFile value
    std::vector<std::string> listedFiles;     // the lines after "ElementDataFile = LIST"
    std::size_t dataOffset = 0;               // LOCAL data start
};

Error bad(const fs::path& path, const std::string& message) {
    return makeError(ErrorCode::InvalidFormat, message, path);
}

Result<MetaHeader> parseHeader(std::span<const std::byte> data, const fs::path& path) {
    const std::string_view text(reinterpret_cast<const char*>(data.data()), data.size());
    MetaHeader header;
    std::size_t pos = 0;
    int lineNumber = 0;
    bool haveDataFile = false;
    while (pos < text.size()) {
        std::size_t end = text.find('\n', pos);
        const std::size_t next = end == std::string_view::npos ? text.size() : end + 1;
        if (end == std::string_view::npos)
            end = text.size();
        std::string_view line = trim(text.substr(pos, end - pos));
        pos = next;
        ++lineNumber;
        if (haveDataFile) {
            // Only reached for LIST: the remaining lines are file names.
            if (!line.empty())
                header.listedFiles.emplace_back(line);
            continue;
        }
        if (line.empty())
            continue;
        const std::size_t eq = line.find('=');
        if (eq == std::string_view::npos) {
            return bad(path, "header line " + std::to_string(lineNumber) + " " + showValue(line) +
                                 " is not \"Key = Value\" (ElementDataFile missing?)");
        }
        const std::string key = toLower(trim(line.substr(0, eq)));
        const std::string_view value = trim(line.substr(eq + 1));
        if (key.empty())
            return bad(path, "header line " + std::to_string(lineNumber) + " has no key");
        if (key == "elementdatafile") {
            header.dataFile = std::string(value);
            header.dataOffset = pos;
            haveDataFile = true;
            const auto words = splitWords(value);
            if (words.empty() || !equalsIgnoreCase(words[0], "LIST"))
                break;
            continue;
        }
        // A repeated key is ambiguous (MetaIO keeps the last, other readers the first).
        if (auto [it, inserted] = header.keys.emplace(key, std::string(value)); !inserted) {
            return bad(path, "header line " + std::to_string(lineNumber) + " repeats the key " +
                                 std::string(trim(line.substr(0, eq))));
        }
    }
    if (!haveDataFile)
        return bad(path, "MetaImage header has no ElementDataFile line");
    return header;
}

const std::string* key(const MetaHeader& header, const char* lowerName) {
    auto it = header.keys.find(lowerName);
    return it == header.keys.end() ? nullptr : &it->second;
}

Result<bool> parseBool(const std::string& value, const char* name, const fs::path& path) {
    if (equalsIgnoreCase(value, "true") || value == "1")
        return true;
    if (equalsIgnoreCase(value, "false") || value == "0")
        return false;
    return bad(path, std::string(name) + " = " + showValue(value) + ", expected True or False");
}

Result<ElementType> parseElementType(const std::string& value, const fs::path& path) {
    struct Name {
        const char* name;
        ElementType type;
    };
    // MetaIO's MET_ValueTypeSize: MET_LONG and MET_ULONG are 4 bytes.
    static const Name kNames[] = {
        {"MET_CHAR", ElementType::Int8},       {"MET_UCHAR", ElementType::UInt8},
        {"MET_SHORT", ElementType::Int16},     {"MET_USHORT", ElementType::UInt16},
        {"MET_INT", ElementType::Int32},       {"MET_UINT", ElementType::UInt32},
        {"MET_LONG", ElementType::Int32},      {"MET_ULONG", ElementType::UInt32},
        {"MET_LONG_LONG", ElementType::Int64}, {"MET_ULONG_LONG", ElementType::UInt64},
        {"MET_FLOAT", ElementType::Float32},   {"MET_DOUBLE", ElementType::Float64},
    };
    for (const auto& n : kNames) {
        if (equalsIgnoreCase(value, n.name))
            return n.type;
    }
    if (value.find("_ARRAY") != std::string::npos || equalsIgnoreCase(value, "MET_STRING") ||
        equalsIgnoreCase(value, "MET_ASCII_CHAR")) {
        return makeError(ErrorCode::Unsupported,
                         "ElementType " + showValue(value) + " is not supported", path);
    }
    return bad(path, "unknown ElementType " + showValue(value));
}

// NDims numbers from a key (first of the alternative spellings present).
Result<std::optional<std::vector<double>>> numbers(const MetaHeader& header,
                                                   std::initializer_list<const char*> names,
                                                   std::size_t count,
                                                   const fs::path& path) {
    for (const char* name : names) {
        const std::string* v = key(header, name);
        if (!v)
            continue;
        auto parsed = parseDoubles(*v);
        if (!parsed || parsed->size() < count) {
            return bad(path, std::string(name) + " = " + showValue(*v) + ", expected " +
                                 std::to_string(count) + " numbers");
        }
        parsed->resize(count);
        return std::optional<std::vector<double>>(std::move(parsed).value());
    }
    return std::optional<std::vector<double>>();
}

struct Layout {
    VolumeGeometry geometry;
    ElementType type = ElementType::UInt8;
    bool bigEndian = false;
    bool compressed = false;
    std::optional<std::int64_t> compressedSize;
    std::int64_t headerSize = 0;
};

// NDims and DimSize: the sizes of all NDims axes, and how many of them the volume has.
struct Axes {
    std::size_t n = 0;
    std::vector<std::int64_t> sizes;
    std::size_t spatial = 0;
};

Result<Axes> parseAxes(const MetaHeader& header, const fs::path& path) {
    const std::string* ndimsText = key(header, "ndims");
    if (!ndimsText)
        return bad(path, "MetaImage header has no NDims");
    // A volume reader takes 2D and 3D images, and images with more axes when those past the
    // third have size 1 (a single time point, as ITK writes them); 16 axes at most, which
    // bounds the NDims x NDims TransformMatrix.
    constexpr std::int64_t kMaxNDims = 16;
    const auto ndims = parseInt(*ndimsText);
    if (!ndims || *ndims < 1) {
        return bad(path, "NDims = " + showValue(*ndimsText) +
                             ", expected a number of axes (2 or 3 for a volume)");
    }
    if (*ndims == 1 || *ndims > kMaxNDims) {
        return makeError(
            ErrorCode::Unsupported,
            "NDims = " + std::to_string(*ndims) + ": only 2D and 3D images are read (up to " +
                std::to_string(kMaxNDims) + " axes when those past the third have size 1)",
            path);
    }
    Axes axes;
    axes.n = static_cast<std::size_t>(*ndims);
    const std::string* dimText = key(header, "dimsize");
    if (!dimText)
        return bad(path, "MetaImage header has no DimSize");
    LUCENT_ASSIGN_OR_RETURN(axes.sizes,
                            parseAxisSizes(*dimText, axes.n, /*exact=*/false, "DimSize =", path));
    std::vector<std::size_t> spatial(axes.n);
    for (std::size_t a = 0; a < axes.n; ++a) spatial[a] = a;
    dropTrailingUnitAxes(spatial, axes.sizes);
    if (spatial.size() > 3) {
        return makeError(ErrorCode::Unsupported,
                         "NDims = " + std::to_string(axes.n) + " with DimSize " +
                             showValue(*dimText) +
                             ": only 2D and 3D images are read (the axes past the third must "
                             "have size 1)",
                         path);
    }
    axes.spatial = spatial.size();
    return axes;
}

// ElementType, channels, BinaryData, byte order, compression and HeaderSize.
Result<void> parseSampleFormat(const MetaHeader& header, Layout& layout, const fs::path& path) {
    const std::string* typeText = key(header, "elementtype");
    if (!typeText)
        return bad(path, "MetaImage header has no ElementType");
    LUCENT_ASSIGN_OR_RETURN(layout.type, parseElementType(*typeText, path));
    if (const std::string* v = key(header, "elementnumberofchannels")) {
        const auto channels = parseInt(*v);
        if (!channels || *channels < 1)
            return bad(path, "ElementNumberOfChannels = " + showValue(*v));
        if (*channels > 1) {
            return makeError(
                ErrorCode::Unsupported,
                "ElementNumberOfChannels = " + *v + " (only single-channel images are supported)",
                path);
        }
    }
    if (const std::string* v = key(header, "binarydata")) {
        LUCENT_ASSIGN_OR_RETURN(const bool binary, parseBool(*v, "BinaryData", path));
        if (!binary)
            return makeError(ErrorCode::Unsupported,
                             "BinaryData = False (ASCII voxel data) is not supported", path);
    }
    // ElementByteOrderMSB wins over its older synonym BinaryDataByteOrderMSB.
    for (const char* name : {"binarydatabyteordermsb", "elementbyteordermsb"}) {
        if (const std::string* v = key(header, name)) {
            LUCENT_ASSIGN_OR_RETURN(
                layout.bigEndian,
                parseBool(*v, name[0] == 'b' ? "BinaryDataByteOrderMSB" : "ElementByteOrderMSB",
                          path));
        }
    }
    if (const std::string* v = key(header, "compresseddata")) {
        LUCENT_ASSIGN_OR_RETURN(layout.compressed, parseBool(*v, "CompressedData", path));
    }
    if (const std::string* v = key(header, "compresseddatasize"); v && layout.compressed) {
        const auto size = parseInt(*v);
        if (!size || *size < 0)
            return bad(path, "CompressedDataSize = " + showValue(*v));
        layout.compressedSize = *size;
    }
    if (const std::string* v = key(header, "headersize")) {
        const auto size = parseInt(*v);
        if (!size || *size < -1)
            return bad(path, "HeaderSize = " + showValue(*v) + ", expected -1 or a count >= 0");
        layout.headerSize = *size;
    }
    return {};
}

// ElementSpacing, Offset and TransformMatrix (each under any of its MetaIO spellings).
Result<void> parseGeometry(const MetaHeader& header,
                           const Axes& axes,
                           VolumeGeometry& g,
                           const fs::path& path) {
    const std::size_t n = axes.n, spatial = axes.spatial;
    for (std::size_t a = 0; a < 3; ++a)
        g.dims[static_cast<int>(a)] = a < spatial ? axes.sizes[a] : 1;
    LUCENT_ASSIGN_OR_RETURN(const auto spacing,
                            numbers(header, {"elementspacing", "elementsize"}, n, path));
    Vec3d spacingMm{1, 1, 1};
    if (spacing) {
        for (std::size_t a = 0; a < spatial; ++a) {
            const double s = (*spacing)[a];
            LUCENT_TRY(
                limits::checkSpacing(s, "ElementSpacing of axis " + std::to_string(a), path));
            spacingMm[static_cast<int>(a)] = s;
        }
    }
    LUCENT_ASSIGN_OR_RETURN(const auto origin,
                            numbers(header, {"offset", "position", "origin"}, n, path));
    if (origin) {
        for (std::size_t a = 0; a < spatial; ++a) {
            const double o = (*origin)[a];
            LUCENT_TRY(limits::checkPosition(o, "Offset of axis " + std::to_string(a), path));
            g.originMm[static_cast<int>(a)] = o;
        }
    }
    // NDims x NDims numbers; the spatial block is the leading one.
    LUCENT_ASSIGN_OR_RETURN(
        const auto matrix,
        numbers(header, {"transformmatrix", "rotation", "orientation"}, n * n, path));
    Vec3d directions[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    if (matrix) {
        for (std::size_t a = 0; a < spatial; ++a) {
            Vec3d axis{0, 0, 0};
            for (std::size_t c = 0; c < spatial; ++c)
                axis[static_cast<int>(c)] = (*matrix)[a * n + c];
            directions[a] = axis;
        }
        if (spatial == 2)
            directions[2] = normalize(cross(directions[0], directions[1]));
    }
    for (int a = 0; a < 3; ++a) directions[a] = normalize(directions[a]) * spacingMm[a];
    return geometryFromAxes(directions, g, path);
}

// Modality and AnatomicalOrientation, for the volume's description only.
void parseDescription(const MetaHeader& header, VolumeInfo& info) {
    if (const std::string* v = key(header, "modality")) {
        static const std::pair<const char*, const char*> kModalities[] = {
            {"MET_MOD_CT", "CT"}, {"MET_MOD_MR", "MR"}, {"MET_MOD_US", "US"}, {"MET_MOD_NM", "NM"}};
        for (const auto& [name, code] : kModalities) {
            if (equalsIgnoreCase(*v, name))
                info.modality = code;
        }
    }
    if (const std::string* v = key(header, "anatomicalorientation");
        v && !v->empty() && *v != "???") {
        info.notes.push_back("AnatomicalOrientation " + *v +
                             " (informational; geometry from TransformMatrix)");
    }
}

Result<Layout> parseLayout(const MetaHeader& header, VolumeInfo& info, const fs::path& path) {
    if (const std::string* v = key(header, "objecttype"); v && !equalsIgnoreCase(*v, "Image")) {
        return makeError(ErrorCode::Unsupported,
                         "ObjectType " + showValue(*v) + " (only Image is supported)", path);
    }
    LUCENT_ASSIGN_OR_RETURN(const Axes axes, parseAxes(header, path));
    Layout layout;
    LUCENT_TRY(parseSampleFormat(header, layout, path));
    LUCENT_TRY(parseGeometry(header, axes, layout.geometry, path));
    parseDescription(header, info);
    return layout;
}

// Decodes one data stream (the LOCAL data or one file's content) into out.
Result<void> readStream(std::span<const std::byte> content,
                        const Layout& layout,
                        bool local,
                        std::span<std::byte> out,
                        const fs::path& file,
                        VolumeInfo& info) {
    if (!layout.compressed) {
        // HeaderSize skips a foreign header in detached files; -1: the data are the last bytes.
        const std::int64_t skip = local ? (layout.headerSize == -1 ? -1 : 0) : layout.headerSize;
        LUCENT_ASSIGN_OR_RETURN(const auto slice, dataSlice(content, skip, out.size(), file));
        copyBytes(out, slice.first(out.size()));
        return {};
    }
    if (!local && layout.headerSize > 0) {
        LUCENT_TRY(dataSlice(content, layout.headerSize, 0, file));
        content = content.subspan(static_cast<std::size_t>(layout.headerSize));
    } else if (layout.headerSize == -1) {
        return makeError(ErrorCode::Unsupported, "HeaderSize = -1 with CompressedData = True",
                         file);
    }
    if (layout.compressedSize) {
        const auto size = static_cast<std::uint64_t>(*layout.compressedSize);
        if (size > content.size()) {
            return makeError(ErrorCode::Truncated,
                             "holds " + std::to_string(content.size()) +
                                 " compressed bytes, CompressedDataSize says " +
                                 std::to_string(size),
                             file);
        }
        content = content.first(static_cast<std::size_t>(size));
    }
    LUCENT_ASSIGN_OR_RETURN(const bool trailing, inflateInto(content, out, file));
    if (trailing)
        info.notes.push_back(file.filename().string() +
                             ": compressed data continues past the samples (ignored)");
    return {};
}

// Where ElementDataFile puts the samples: LOCAL (after the header), one file, "LIST [ND]"
// (the lines after it) or "pattern min max step [ND]".
struct DataFiles {
    bool local = false;
    std::vector<std::string> names;
    std::optional<std::int64_t> sliceDims;  // "LIST 2D": each file holds a 2D slice
};

Result<std::int64_t> parseSliceDims(std::string_view w,
                                    const MetaHeader& header,
                                    const fs::path& path) {
    if (w.size() >= 2 && (w.back() == 'D' || w.back() == 'd'))
        w.remove_suffix(1);
    const auto dims = parseInt(w);
    if (!dims || *dims < 1 || *dims > 3)
        return bad(path,
                   "ElementDataFile = " + showValue(header.dataFile) + ": bad slice dimension");
    return *dims;
}

Result<DataFiles> parseDataFiles(const MetaHeader& header,
                                 const Vec3i& dims,
                                 const fs::path& path) {
    const auto words = splitWords(header.dataFile);
    DataFiles files;
    if (words.empty())
        return bad(path, "ElementDataFile is empty");
    if (words.size() == 1 && equalsIgnoreCase(words[0], "LOCAL")) {
        files.local = true;
        return files;
    }
    const std::size_t maxFiles = maxDataFiles(dims);
    if (equalsIgnoreCase(words[0], "LIST")) {
        if (words.size() > 2)
            return bad(path,
                       "ElementDataFile = " + showValue(header.dataFile) + ", expected LIST [ND]");
        if (words.size() == 2) {
            LUCENT_ASSIGN_OR_RETURN(files.sliceDims, parseSliceDims(words[1], header, path));
        }
        files.names = header.listedFiles;
        if (files.names.empty())
            return bad(path, "ElementDataFile = LIST names no files");
        if (files.names.size() > maxFiles)
            return bad(path, "ElementDataFile = LIST names too many files");
    } else if ((words.size() == 4 || words.size() == 5) &&
               words[0].find('%') != std::string_view::npos && parseInt(words[1]) &&
               parseInt(words[2]) && parseInt(words[3])) {
        if (words.size() == 5) {
            LUCENT_ASSIGN_OR_RETURN(files.sliceDims, parseSliceDims(words[4], header, path));
        }
        LUCENT_ASSIGN_OR_RETURN(
            files.names, expandFilePattern(words[0], *parseInt(words[1]), *parseInt(words[2]),
                                           *parseInt(words[3]), maxFiles, path));
    } else {
        files.names.push_back(header.dataFile);
    }
    return files;
}

// "LIST 2D" and the like: the files' slices must add up to the image.
Result<void> checkSliceFiles(const DataFiles& files,
                             const Layout& layout,
                             std::uint64_t needed,
                             const fs::path& path) {
    if (!files.sliceDims || files.local)
        return {};
    const auto& d = layout.geometry.dims;
    std::uint64_t slice = elementSize(layout.type);
    for (std::int64_t a = 0; a < *files.sliceDims; ++a)
        slice *= static_cast<std::uint64_t>(d[static_cast<int>(a)]);
    if (slice * files.names.size() != needed) {
        return bad(path, std::to_string(files.names.size()) + " files of " +
                             std::to_string(*files.sliceDims) + "D slices do not match DimSize");
    }
    return {};
}

Result<Volume> readImpl(std::span<const std::byte> data,
                        const ReadOptions& options,
                        const fs::path& path,
                        bool confineDataFiles) {
    LUCENT_ASSIGN_OR_RETURN(const MetaHeader header, parseHeader(data, path));
    VolumeInfo info;
    info.sourceFormat = "metaimage";
    LUCENT_ASSIGN_OR_RETURN(const Layout layout, parseLayout(header, info, path));
    const DataFileRules rules{path.parent_path(), confineDataFiles, path,
                              options.allowExternalData};
    LUCENT_ASSIGN_OR_RETURN(const DataFiles files,
                            parseDataFiles(header, layout.geometry.dims, path));

    // Refuse sizes, missing files and data too short to hold the samples before allocating.
    LUCENT_ASSIGN_OR_RETURN(
        const std::uint64_t needed,
        sampleBytes(layout.geometry.dims, 1, layout.type, options.maxBytes, path));
    LUCENT_TRY(checkSliceFiles(files, layout, needed, path));
    DataFileSizes sizes;
    if (files.local) {
        sizes.total = data.size() - header.dataOffset;
    } else {
        LUCENT_ASSIGN_OR_RETURN(sizes, measureDataFiles(files.names, rules));
    }
    LUCENT_TRY(checkAvailable(needed, sizes.total, layout.compressed, path));

    auto fill = [&](std::span<std::byte> out) -> Result<void> {
        if (files.local)
            return readStream(data.subspan(header.dataOffset), layout, true, out, path, info);
        Layout perFile = layout;
        if (files.names.size() > 1)
            perFile.compressedSize.reset();  // sizes one stream only
        return readDataFilesInto(files.names, rules, options.maxBytes + (1u << 20), out,
                                 [&](std::span<const std::byte> content, std::span<std::byte> part,
                                     const fs::path& file) {
                                     return readStream(content, perFile, false, part, file, info);
                                 });
    };
    // Held meanwhile: the LOCAL data (the whole file), or the largest detached file.
    LUCENT_ASSIGN_OR_RETURN(
        auto volume,
        buildVolume(layout.geometry, layout.type, 1, layout.bigEndian, options.maxBytes,
                    files.local ? data.size() : sizes.largest, path, fill));
    for (auto& note : volume.info().notes) info.notes.push_back(note);
    volume.info() = std::move(info);
    return volume;
}

}  // namespace

bool looksLikeMetaImage(std::span<const std::byte> head) {
    std::string_view text(reinterpret_cast<const char*>(head.data()), head.size());
    std::size_t pos = 0;
    while (pos < text.size()) {
        std::size_t end = text.find('\n', pos);
        if (end == std::string_view::npos)
            end = text.size();
        const std::string_view line = trim(text.substr(pos, end - pos));
        pos = end + 1;
        if (line.empty())
            continue;
        const std::size_t eq = line.find('=');
        if (eq == std::string_view::npos)
            return false;
        const std::string_view k = trim(line.substr(0, eq));
        return std::any_of(std::begin(kLeadingKeys), std::end(kLeadingKeys),
                           [&](std::string_view known) { return equalsIgnoreCase(k, known); });
    }
    return false;
}

Result<Volume> readMetaImageBytes(std::span<const std::byte> data,
                                  const ReadOptions& options,
                                  const fs::path& path,
                                  bool confineDataFiles) {
    return readImpl(data, options, path, confineDataFiles);
}

Result<Volume> readMetaImageBytes(std::span<const std::byte> data,
                                  const ReadOptions& options,
                                  const fs::path& path) {
    return readImpl(data, options, path, false);
}

Result<Volume> readMetaImage(const fs::path& path, const ReadOptions& options) {
    // Mapped, so the samples are copied once, from the page cache into the volume.
    LUCENT_ASSIGN_OR_RETURN(const auto data, FileBytes::open(path, options.maxBytes + (1u << 20)));
    return readImpl(data.bytes(), options, path, false);
}

}  // namespace lucent::io
