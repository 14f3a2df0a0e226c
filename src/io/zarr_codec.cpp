// The chunk codecs of zarr v2 arrays: libblosc, libzstd and zlib, each bounded by the chunk's
// known size so that a hostile chunk cannot make it write or allocate more.
#include <blosc.h>
#include <lucent/io/file_util.h>
#include <lucent/io/inflate.h>
#include <zstd.h>
#include <zstd_errors.h>

#include <cstring>

#include "zarr_array.h"

namespace lucent::io::zarr {

namespace fs = std::filesystem;

namespace {

std::string sizes(std::uint64_t got, std::uint64_t expected) {
    return std::to_string(got) + " bytes, expected " + std::to_string(expected) +
           " (the chunk shape times the dtype's size)";
}

Result<void> decodeBlosc(std::span<const std::byte> stored,
                         std::span<std::byte> out,
                         const fs::path& path) {
    if (stored.size() < BLOSC_MIN_HEADER_LENGTH)
        return makeError(ErrorCode::Truncated, "blosc chunk is cut short (no header)", path);
    std::size_t nbytes = 0, cbytes = 0, blocksize = 0;
    blosc_cbuffer_sizes(stored.data(), &nbytes, &cbytes, &blocksize);
    if (cbytes > stored.size()) {
        return makeError(ErrorCode::Truncated,
                         "blosc chunk is cut short: " + std::to_string(stored.size()) +
                             " bytes stored, its header says " + std::to_string(cbytes),
                         path);
    }
    if (nbytes != out.size())
        return makeError(ErrorCode::InvalidFormat, "blosc chunk holds " + sizes(nbytes, out.size()),
                         path);
    if (blosc_cbuffer_validate(stored.data(), stored.size(), &nbytes) < 0 || nbytes != out.size())
        return makeError(ErrorCode::InvalidFormat, "blosc chunk header is corrupt", path);
    const int got = blosc_decompress_ctx(stored.data(), out.data(), out.size(), 1);
    if (got < 0 || static_cast<std::size_t>(got) != out.size())
        return makeError(ErrorCode::InvalidFormat, "blosc chunk is corrupt", path);
    return {};
}

Result<void> decodeZstd(std::span<const std::byte> stored,
                        std::span<std::byte> out,
                        const fs::path& path) {
    const unsigned long long content = ZSTD_getFrameContentSize(stored.data(), stored.size());
    if (content == ZSTD_CONTENTSIZE_ERROR)
        return makeError(ErrorCode::InvalidFormat, "zstd chunk is corrupt (no frame header)", path);
    if (content != ZSTD_CONTENTSIZE_UNKNOWN && content != out.size())
        return makeError(ErrorCode::InvalidFormat, "zstd chunk holds " + sizes(content, out.size()),
                         path);
    const std::size_t got = ZSTD_decompress(out.data(), out.size(), stored.data(), stored.size());
    if (ZSTD_isError(got)) {
        const bool cut = ZSTD_getErrorCode(got) == ZSTD_error_srcSize_wrong;
        return makeError(cut ? ErrorCode::Truncated : ErrorCode::InvalidFormat,
                         std::string("zstd chunk: ") + ZSTD_getErrorName(got), path);
    }
    if (got != out.size())
        return makeError(ErrorCode::Truncated, "zstd chunk holds " + sizes(got, out.size()), path);
    return {};
}

}  // namespace

Result<void> decodeChunk(Codec codec,
                         std::span<const std::byte> stored,
                         std::span<std::byte> out,
                         const fs::path& path) {
    switch (codec) {
        case Codec::None:
            if (stored.size() != out.size()) {
                return makeError(
                    stored.size() < out.size() ? ErrorCode::Truncated : ErrorCode::InvalidFormat,
                    "uncompressed chunk holds " + sizes(stored.size(), out.size()), path);
            }
            std::memcpy(out.data(), stored.data(), out.size());
            return {};
        case Codec::Zlib:
        case Codec::Gzip: {
            LUCENT_ASSIGN_OR_RETURN(const bool more, inflateInto(stored, out, path));
            if (more) {
                return makeError(ErrorCode::InvalidFormat,
                                 std::string(toString(codec)) +
                                     " chunk decompresses to more than " +
                                     std::to_string(out.size()) +
                                     " bytes (the chunk shape times the dtype's size)",
                                 path);
            }
            return {};
        }
        case Codec::Zstd:
            return decodeZstd(stored, out, path);
        case Codec::Blosc:
            return decodeBlosc(stored, out, path);
    }
    return makeError(ErrorCode::Internal, "unknown codec", path);
}

Result<std::vector<std::byte>> encodeChunk(Codec codec,
                                           std::span<const std::byte> raw,
                                           std::size_t typeSize) {
    switch (codec) {
        case Codec::None:
            return std::vector<std::byte>(raw.begin(), raw.end());
        case Codec::Zlib:
            return deflate(raw, CompressFormat::Zlib);
        case Codec::Gzip:
            return deflate(raw, CompressFormat::Gzip);
        case Codec::Zstd: {
            std::vector<std::byte> out(ZSTD_compressBound(raw.size()));
            const std::size_t n = ZSTD_compress(out.data(), out.size(), raw.data(), raw.size(), 3);
            if (ZSTD_isError(n))
                return makeError(ErrorCode::Internal,
                                 std::string("zstd compression failed: ") + ZSTD_getErrorName(n));
            out.resize(n);
            return out;
        }
        case Codec::Blosc: {
            std::vector<std::byte> out(raw.size() + BLOSC_MAX_OVERHEAD);
            // One thread inside blosc: the writer compresses chunks in parallel instead.
            const int n = blosc_compress_ctx(5, BLOSC_SHUFFLE, typeSize, raw.size(), raw.data(),
                                             out.data(), out.size(), "zstd", 0, 1);
            if (n <= 0)
                return makeError(ErrorCode::Internal, "blosc compression failed");
            out.resize(static_cast<std::size_t>(n));
            return out;
        }
    }
    return makeError(ErrorCode::Internal, "unknown codec");
}

}  // namespace lucent::io::zarr
