// Private to lucent_io: the per-format slice decoders behind decodeSliceImage and
// readImageStack. Each decoder reads the header, asks `destination` where to put the gray
// pixels (so the stack reader can decode straight into the volume and refuse mismatched
// slices before decoding), then fills that span.
#pragma once

#include <lucent/core/result.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <span>

namespace lucent::io::detail {

struct SliceHeader {
    std::int64_t width = 0;
    std::int64_t height = 0;
    int bitsPerSample = 8;  // of the gray output: 8 or 16
    int pages = 1;          // images in the file (a multi-page TIFF holds several)

    std::uint64_t outputBytes() const {
        return std::uint64_t(width) * std::uint64_t(height) * (bitsPerSample == 16 ? 2u : 1u);
    }
};

// Returns a span of exactly header.outputBytes() bytes, or an error that aborts decoding.
using SliceDestination = std::function<Result<std::span<std::byte>>(const SliceHeader&)>;

enum class SliceFormat { Unknown, Png, Jpeg, Bmp, Tiff };
SliceFormat sliceFormatOf(std::span<const std::byte> head);
const char* toString(SliceFormat format);

// maxBytes bounds every buffer a decoder allocates for the image (output or intermediate).
using Name = std::filesystem::path;
Result<SliceHeader> decodePng(std::span<const std::byte> data,
                              const Name& name,
                              std::uint64_t maxBytes,
                              const SliceDestination& destination);
Result<SliceHeader> decodeJpeg(std::span<const std::byte> data,
                               const Name& name,
                               std::uint64_t maxBytes,
                               const SliceDestination& destination);
Result<SliceHeader> decodeBmp(std::span<const std::byte> data,
                              const Name& name,
                              std::uint64_t maxBytes,
                              const SliceDestination& destination);
Result<SliceHeader> decodeTiff(std::span<const std::byte> data,
                               const Name& name,
                               std::uint64_t maxBytes,
                               const SliceDestination& destination);

// Page `page` (0-based) of a multi-page TIFF; decodeTiff reads page 0.
Result<SliceHeader> decodeTiffPage(std::span<const std::byte> data,
                                   const Name& name,
                                   std::uint64_t maxBytes,
                                   int page,
                                   const SliceDestination& destination);

// Dispatches on the magic number.
Result<SliceHeader> decodeSlice(std::span<const std::byte> data,
                                const Name& name,
                                std::uint64_t maxBytes,
                                const SliceDestination& destination);

// Refuses width x height x channels x bytesPerSample above maxBytes (or overflowing).
Result<void> checkImageSize(std::int64_t width,
                            std::int64_t height,
                            int channels,
                            int bytesPerSample,
                            std::uint64_t maxBytes,
                            const Name& name,
                            const char* format);

// Rec. 601 luma, Y = 0.299 R + 0.587 G + 0.114 B, rounded; the weights sum to 1000 so
// R = G = B gives back exactly that value.
inline std::uint32_t lumaRec601(std::uint32_t r, std::uint32_t g, std::uint32_t b) {
    return (299u * r + 587u * g + 114u * b + 500u) / 1000u;
}

}  // namespace lucent::io::detail
