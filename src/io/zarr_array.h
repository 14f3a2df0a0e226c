// Private to the OME-Zarr reader and writer: zarr v2 array metadata (.zarray), the chunk codecs
// (none, zlib, gzip, zstd, blosc) and chunk keys. Every size in a .zarray is checked here
// before anything is allocated from it.
#pragma once

#include <lucent/core/result.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "samples.h"

namespace lucent::io::zarr {

enum class Codec { None, Zlib, Gzip, Zstd, Blosc };
const char* toString(Codec codec);

// One uncompressed chunk at most this large (zarr's own default chunks are a few MiB).
inline constexpr std::uint64_t kMaxChunkBytes = 1ull << 30;
// Dimensions of an array (t, c, z, y, x at most in NGFF; a little slack for other zarr files).
inline constexpr std::size_t kMaxDims = 8;

struct ArrayMeta {
    std::vector<std::int64_t> shape;   // slowest axis first (C order)
    std::vector<std::int64_t> chunks;  // same length as shape
    detail::ElementType type = detail::ElementType::UInt8;
    bool bigEndian = false;
    Codec codec = Codec::None;
    char separator = '.';
    double fill = 0;  // fill_value (null reads as 0)

    std::uint64_t chunkElements() const;
    std::uint64_t chunkBytes() const;
};

// Parses and checks a .zarray document (zarr_format 2, order "C", no filters, a supported
// dtype and compressor, sizes in range). `path` names the file in messages.
Result<ArrayMeta> parseArrayMeta(std::string_view json, const std::filesystem::path& path);

// A .zarray document for `meta` (blosc: zstd level 5 with byte shuffle).
std::string arrayMetaToJson(const ArrayMeta& meta);

// The dtype string, e.g. "<i2".
std::string dtypeString(detail::ElementType type, bool bigEndian);

// Decodes one stored chunk into `out`, which must be exactly the chunk's size; a stored chunk
// that decodes to another size is refused (a truncated chunk, or one of another dtype).
Result<void> decodeChunk(Codec codec,
                         std::span<const std::byte> stored,
                         std::span<std::byte> out,
                         const std::filesystem::path& path);

// Encodes one chunk (typeSize: bytes per element, for blosc's shuffle). Deterministic.
Result<std::vector<std::byte>> encodeChunk(Codec codec,
                                           std::span<const std::byte> raw,
                                           std::size_t typeSize);

// Fills `out` with the array's fill value in its dtype and byte order.
void fillWithFillValue(const ArrayMeta& meta, std::span<std::byte> out);

// The chunk's key relative to the array folder: "0.3.1" or "0/3/1".
std::string chunkKey(std::span<const std::int64_t> index, char separator);

}  // namespace lucent::io::zarr
