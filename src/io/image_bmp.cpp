// BMP slices: a small own decoder for uncompressed (BI_RGB) 8-bit palette, 24-bit and 32-bit
// images, bottom-up (positive height) or top-down (negative height). Layout after the
// Microsoft BITMAPFILEHEADER / BITMAPINFOHEADER documentation: rows padded to 4 bytes,
// pixels stored B,G,R(,X); palette entries B,G,R,0. Everything else is Unsupported.
#include <cstring>
#include <limits>

#include "io/image_decode.h"

namespace lucent::io::detail {

namespace {

constexpr std::size_t kFileHeaderBytes = 14;

std::uint32_t u16At(const unsigned char* p) {
    return std::uint32_t(p[0]) | std::uint32_t(p[1]) << 8;
}
std::uint32_t u32At(const unsigned char* p) {
    return u16At(p) | u16At(p + 2) << 16;
}

}  // namespace

Result<SliceHeader> decodeBmp(std::span<const std::byte> data,
                              const Name& name,
                              std::uint64_t maxBytes,
                              const SliceDestination& destination) {
    const auto* p = reinterpret_cast<const unsigned char*>(data.data());
    const std::uint64_t size = data.size();
    if (size < kFileHeaderBytes + 4 || p[0] != 'B' || p[1] != 'M') {
        return makeError(
            size < kFileHeaderBytes + 4 ? ErrorCode::Truncated : ErrorCode::InvalidFormat,
            "not a BMP file (header too short or no \"BM\")", name);
    }
    const std::uint64_t pixelOffset = u32At(p + 10);
    const std::uint32_t infoBytes = u32At(p + 14);
    if (infoBytes < 40) {
        return makeError(ErrorCode::Unsupported,
                         "BMP info header of " + std::to_string(infoBytes) +
                             " bytes (OS/2 bitmap); expected 40 or more",
                         name);
    }
    if (size < kFileHeaderBytes + 40)
        return makeError(ErrorCode::Truncated, "BMP header ends early", name);
    if (pixelOffset < kFileHeaderBytes + 40) {
        return makeError(
            ErrorCode::InvalidFormat,
            "BMP pixel data offset " + std::to_string(pixelOffset) + " points into the header",
            name);
    }
    const auto width = static_cast<std::int32_t>(u32At(p + 18));
    const auto rawHeight = static_cast<std::int32_t>(u32At(p + 22));
    const std::uint32_t bitCount = u16At(p + 28);
    const std::uint32_t compression = u32At(p + 30);
    const std::uint32_t colorsUsed = u32At(p + 46);
    if (width <= 0 || rawHeight == 0 || rawHeight == std::numeric_limits<std::int32_t>::min()) {
        return makeError(
            ErrorCode::InvalidFormat,
            "BMP size " + std::to_string(width) + "x" + std::to_string(rawHeight) + " is invalid",
            name);
    }
    const bool topDown = rawHeight < 0;
    const std::int64_t height = topDown ? -std::int64_t(rawHeight) : rawHeight;
    if (compression != 0) {
        return makeError(ErrorCode::Unsupported,
                         "compressed BMP (compression " + std::to_string(compression) +
                             ") is not supported; expected uncompressed BI_RGB",
                         name);
    }
    if (bitCount != 8 && bitCount != 24 && bitCount != 32) {
        return makeError(
            ErrorCode::Unsupported,
            std::to_string(bitCount) + "-bit BMP is not supported; expected 8, 24 or 32 bits",
            name);
    }
    LUCENT_TRY(checkImageSize(width, height, 1, 1, maxBytes, name, "BMP"));

    // 8-bit: the luma of each palette entry. Indices past the palette read as black.
    std::uint8_t paletteLuma[256] = {};
    if (bitCount == 8) {
        const std::uint64_t paletteStart = kFileHeaderBytes + infoBytes;
        const std::uint64_t declared = colorsUsed == 0 || colorsUsed > 256 ? 256 : colorsUsed;
        const std::uint64_t end = std::min(pixelOffset, size);
        const std::uint64_t available = end > paletteStart ? (end - paletteStart) / 4 : 0;
        const std::uint64_t entries = std::min(declared, available);
        if (entries == 0)
            return makeError(ErrorCode::InvalidFormat, "8-bit BMP without a palette", name);
        for (std::uint64_t i = 0; i < entries; ++i) {
            const unsigned char* e = p + paletteStart + 4 * i;
            paletteLuma[i] = static_cast<std::uint8_t>(lumaRec601(e[2], e[1], e[0]));
        }
    }

    const std::uint64_t bytesPerPixel = bitCount / 8;
    const std::uint64_t stride = (std::uint64_t(width) * bytesPerPixel + 3) / 4 * 4;
    if (pixelOffset > size || stride * std::uint64_t(height) > size - pixelOffset) {
        return makeError(ErrorCode::Truncated,
                         "BMP pixel data ends early: " + std::to_string(width) + "x" +
                             std::to_string(height) + " pixels need " +
                             std::to_string(stride * std::uint64_t(height)) +
                             " bytes from offset " + std::to_string(pixelOffset) +
                             ", the file has " + std::to_string(size) + " bytes",
                         name);
    }

    const SliceHeader header{width, height, 8};
    LUCENT_ASSIGN_OR_RETURN(const std::span<std::byte> out, destination(header));
    auto* dst = reinterpret_cast<std::uint8_t*>(out.data());
    for (std::int64_t y = 0; y < height; ++y) {
        // Row 0 of the output is the top of the picture; bottom-up files store it last.
        const std::int64_t fileRow = topDown ? y : height - 1 - y;
        const unsigned char* src = p + pixelOffset + std::uint64_t(fileRow) * stride;
        std::uint8_t* row = dst + y * width;
        if (bitCount == 8) {
            for (std::int64_t x = 0; x < width; ++x) row[x] = paletteLuma[src[x]];
        } else {
            for (std::int64_t x = 0; x < width; ++x) {
                const unsigned char* px = src + std::uint64_t(x) * bytesPerPixel;
                row[x] = static_cast<std::uint8_t>(lumaRec601(px[2], px[1], px[0]));
            }
        }
    }
    return header;
}

}  // namespace lucent::io::detail
