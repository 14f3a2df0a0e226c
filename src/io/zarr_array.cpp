#include "zarr_array.h"

#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <nlohmann/json.hpp>

namespace lucent::io::zarr {

namespace fs = std::filesystem;
using detail::ElementType;
using nlohmann::json;

const char* toString(Codec codec) {
    switch (codec) {
        case Codec::None:
            return "none";
        case Codec::Zlib:
            return "zlib";
        case Codec::Gzip:
            return "gzip";
        case Codec::Zstd:
            return "zstd";
        case Codec::Blosc:
            return "blosc";
    }
    return "unknown";
}

std::uint64_t ArrayMeta::chunkElements() const {
    std::uint64_t n = 1;
    for (std::int64_t c : chunks) n *= static_cast<std::uint64_t>(c);
    return n;
}

std::uint64_t ArrayMeta::chunkBytes() const {
    return chunkElements() * detail::elementSize(type);
}

namespace {

Error bad(const std::string& message, const fs::path& path) {
    return makeError(ErrorCode::InvalidFormat, message, path);
}

Result<std::vector<std::int64_t>> readExtents(const json& doc,
                                              const char* key,
                                              std::int64_t max,
                                              const fs::path& path) {
    const auto it = doc.find(key);
    if (it == doc.end() || !it->is_array())
        return bad(std::string("\"") + key + "\" is missing or not a list", path);
    if (it->empty() || it->size() > kMaxDims) {
        return bad(std::string("\"") + key + "\" has " + std::to_string(it->size()) +
                       " dimensions (expected 1 to " + std::to_string(kMaxDims) + ")",
                   path);
    }
    std::vector<std::int64_t> out;
    for (const json& v : *it) {
        if (!v.is_number_integer() || v.get<std::int64_t>() < 1 || v.get<std::int64_t>() > max) {
            return bad(std::string("\"") + key + "\" holds " + v.dump() +
                           ", not an extent from 1 to " + std::to_string(max),
                       path);
        }
        out.push_back(v.get<std::int64_t>());
    }
    return out;
}

Result<void> readDtype(const json& doc, ArrayMeta& meta, const fs::path& path) {
    const auto it = doc.find("dtype");
    if (it == doc.end() || !it->is_string())
        return bad("\"dtype\" is missing or not a string (structured dtypes are not supported)",
                   path);
    const std::string s = it->get<std::string>();
    struct Known {
        const char* code;
        ElementType type;
    };
    static constexpr Known kKnown[] = {
        {"u1", ElementType::UInt8},   {"i1", ElementType::Int8},   {"u2", ElementType::UInt16},
        {"i2", ElementType::Int16},   {"u4", ElementType::UInt32}, {"i4", ElementType::Int32},
        {"u8", ElementType::UInt64},  {"i8", ElementType::Int64},  {"f4", ElementType::Float32},
        {"f8", ElementType::Float64},
    };
    if (s.size() == 3 && (s[0] == '<' || s[0] == '>' || s[0] == '|')) {
        for (const Known& k : kKnown) {
            if (s.compare(1, 2, k.code) != 0)
                continue;
            if (s[0] == '|' && detail::elementSize(k.type) != 1)
                return bad("dtype \"" + s + "\" has no byte order ('<' or '>')", path);
            meta.type = k.type;
            meta.bigEndian = s[0] == '>';
            return {};
        }
    }
    return makeError(
        ErrorCode::Unsupported,
        "dtype \"" + s +
            "\" is not supported (Lucent reads u1, i1, u2, i2, u4, i4, u8, i8, f4, f8)",
        path);
}

Result<void> readCompressor(const json& doc, ArrayMeta& meta, const fs::path& path) {
    const auto it = doc.find("compressor");
    if (it == doc.end() || it->is_null()) {
        meta.codec = Codec::None;
        return {};
    }
    if (!it->is_object() || !it->contains("id") || !(*it)["id"].is_string())
        return bad("\"compressor\" is not null or an object with an \"id\"", path);
    const std::string id = (*it)["id"].get<std::string>();
    if (id == "zlib") {
        meta.codec = Codec::Zlib;
    } else if (id == "gzip") {
        meta.codec = Codec::Gzip;
    } else if (id == "zstd") {
        meta.codec = Codec::Zstd;
    } else if (id == "blosc") {
        meta.codec = Codec::Blosc;
    } else {
        return makeError(ErrorCode::Unsupported,
                         "compressor \"" + id +
                             "\" is not supported (Lucent reads blosc, zstd, zlib, gzip or none)",
                         path);
    }
    return {};
}

Result<double> readFill(const json& doc, const fs::path& path) {
    const auto it = doc.find("fill_value");
    if (it == doc.end() || it->is_null())
        return 0.0;
    if (it->is_number())
        return it->get<double>();
    if (it->is_string()) {
        const std::string s = it->get<std::string>();
        if (s == "NaN")
            return std::numeric_limits<double>::quiet_NaN();
        if (s == "Infinity")
            return std::numeric_limits<double>::infinity();
        if (s == "-Infinity")
            return -std::numeric_limits<double>::infinity();
    }
    return bad("\"fill_value\" " + it->dump() + " is not a number", path);
}

}  // namespace

Result<ArrayMeta> parseArrayMeta(std::string_view text, const fs::path& path) {
    const json doc = json::parse(text.begin(), text.end(), nullptr, /*allow_exceptions=*/false);
    if (doc.is_discarded() || !doc.is_object())
        return bad("is not a JSON object (a zarr v2 .zarray)", path);
    const auto format = doc.find("zarr_format");
    if (format == doc.end() || !format->is_number_integer() || format->get<std::int64_t>() != 2)
        return makeError(ErrorCode::Unsupported, "\"zarr_format\" is not 2", path);
    ArrayMeta meta;
    // Extents up to 2^40 per axis pass here; the reader's memory limit bounds their product.
    LUCENT_ASSIGN_OR_RETURN(meta.shape, readExtents(doc, "shape", std::int64_t(1) << 40, path));
    LUCENT_ASSIGN_OR_RETURN(meta.chunks, readExtents(doc, "chunks", std::int64_t(1) << 30, path));
    if (meta.chunks.size() != meta.shape.size()) {
        return bad("\"chunks\" has " + std::to_string(meta.chunks.size()) +
                       " dimensions but \"shape\" has " + std::to_string(meta.shape.size()),
                   path);
    }
    LUCENT_TRY(readDtype(doc, meta, path));
    std::uint64_t bytes = detail::elementSize(meta.type);
    for (std::int64_t c : meta.chunks) {
        if (bytes > kMaxChunkBytes / static_cast<std::uint64_t>(c)) {
            return makeError(ErrorCode::TooLarge,
                             "chunks of " + json(meta.chunks).dump() +
                                 " are larger than 1 GiB each; rechunk the array",
                             path);
        }
        bytes *= static_cast<std::uint64_t>(c);
    }
    const auto order = doc.find("order");
    if (order != doc.end() && !(order->is_string() && order->get<std::string>() == "C"))
        return makeError(ErrorCode::Unsupported,
                         "\"order\" " + order->dump() + " is not supported (only \"C\")", path);
    const auto filters = doc.find("filters");
    if (filters != doc.end() && !filters->is_null() && !(filters->is_array() && filters->empty()))
        return makeError(ErrorCode::Unsupported, "zarr \"filters\" are not supported", path);
    LUCENT_TRY(readCompressor(doc, meta, path));
    LUCENT_ASSIGN_OR_RETURN(meta.fill, readFill(doc, path));
    const auto sep = doc.find("dimension_separator");
    if (sep != doc.end()) {
        if (!sep->is_string() || (sep->get<std::string>() != "." && sep->get<std::string>() != "/"))
            return bad("\"dimension_separator\" " + sep->dump() + " is not \".\" or \"/\"", path);
        meta.separator = sep->get<std::string>()[0];
    }
    return meta;
}

std::string dtypeString(ElementType type, bool bigEndian) {
    const char* code = "u1";
    switch (type) {
        case ElementType::UInt8:
            code = "u1";
            break;
        case ElementType::Int8:
            code = "i1";
            break;
        case ElementType::UInt16:
            code = "u2";
            break;
        case ElementType::Int16:
            code = "i2";
            break;
        case ElementType::UInt32:
            code = "u4";
            break;
        case ElementType::Int32:
            code = "i4";
            break;
        case ElementType::UInt64:
            code = "u8";
            break;
        case ElementType::Int64:
            code = "i8";
            break;
        case ElementType::Float32:
            code = "f4";
            break;
        case ElementType::Float64:
            code = "f8";
            break;
    }
    const char order = detail::elementSize(type) == 1 ? '|' : (bigEndian ? '>' : '<');
    return std::string(1, order) + code;
}

std::string arrayMetaToJson(const ArrayMeta& meta) {
    json doc;
    doc["zarr_format"] = 2;
    doc["shape"] = meta.shape;
    doc["chunks"] = meta.chunks;
    doc["dtype"] = dtypeString(meta.type, meta.bigEndian);
    doc["order"] = "C";
    doc["filters"] = nullptr;
    doc["fill_value"] = meta.fill;
    doc["dimension_separator"] = std::string(1, meta.separator);
    switch (meta.codec) {
        case Codec::None:
            doc["compressor"] = nullptr;
            break;
        case Codec::Zlib:
            doc["compressor"] = {{"id", "zlib"}, {"level", 6}};
            break;
        case Codec::Gzip:
            doc["compressor"] = {{"id", "gzip"}, {"level", 6}};
            break;
        case Codec::Zstd:
            doc["compressor"] = {{"id", "zstd"}, {"level", 3}};
            break;
        case Codec::Blosc:
            doc["compressor"] = {{"id", "blosc"},
                                 {"cname", "zstd"},
                                 {"clevel", 5},
                                 {"shuffle", 1},
                                 {"blocksize", 0}};
            break;
    }
    return doc.dump(4) + "\n";
}

void fillWithFillValue(const ArrayMeta& meta, std::span<std::byte> out) {
    const std::size_t size = detail::elementSize(meta.type);
    std::array<std::byte, 8> one{};
    const double v = meta.fill;
    auto put = [&]<class T>(T) {
        T t{};
        if constexpr (std::is_floating_point_v<T>) {
            t = static_cast<T>(v);
        } else if (std::isfinite(v)) {
            t = static_cast<T>(std::clamp(v, double(std::numeric_limits<T>::lowest()),
                                          double(std::numeric_limits<T>::max())));
        }
        std::memcpy(one.data(), &t, sizeof(T));
    };
    switch (meta.type) {
        case ElementType::UInt8:
            put(std::uint8_t{});
            break;
        case ElementType::Int8:
            put(std::int8_t{});
            break;
        case ElementType::UInt16:
            put(std::uint16_t{});
            break;
        case ElementType::Int16:
            put(std::int16_t{});
            break;
        case ElementType::UInt32:
            put(std::uint32_t{});
            break;
        case ElementType::Int32:
            put(std::int32_t{});
            break;
        case ElementType::UInt64:
            put(std::uint64_t{});
            break;
        case ElementType::Int64:
            put(std::int64_t{});
            break;
        case ElementType::Float32:
            put(float{});
            break;
        case ElementType::Float64:
            put(double{});
            break;
    }
    if (meta.bigEndian != (std::endian::native == std::endian::big))
        std::reverse(one.begin(), one.begin() + static_cast<std::ptrdiff_t>(size));
    for (std::size_t i = 0; i + size <= out.size(); i += size)
        std::memcpy(out.data() + i, one.data(), size);
}

std::string chunkKey(std::span<const std::int64_t> index, char separator) {
    std::string key;
    for (std::size_t i = 0; i < index.size(); ++i) {
        if (i)
            key += separator;
        key += std::to_string(index[i]);
    }
    return key;
}

}  // namespace lucent::io::zarr
