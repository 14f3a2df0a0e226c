// PNG slices through libpng. libpng reports errors by longjmp, so the two functions that call
// setjmp (readHeader, readRows) hold only trivially destructible locals; every C++ object
// (buffers, Results) lives in decodePng, which never has a jump target of its own.
#include <png.h>

#include <bit>
#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <vector>

#include "io/image_decode.h"

namespace lucent::io::detail {

namespace {

struct PngSource {
    const unsigned char* data = nullptr;
    std::size_t size = 0;
    std::size_t pos = 0;
    bool truncated = false;
    char message[200] = {};
};

void onPngError(png_structp png, png_const_charp text) {
    auto* src = static_cast<PngSource*>(png_get_error_ptr(png));
    std::snprintf(src->message, sizeof src->message, "%s", text ? text : "libpng error");
    png_longjmp(png, 1);
}

void onPngWarning(png_structp, png_const_charp) {}  // library code never prints

void readFromMemory(png_structp png, png_bytep out, png_size_t n) {
    auto* src = static_cast<PngSource*>(png_get_io_ptr(png));
    if (n > src->size - src->pos) {
        src->truncated = true;
        png_error(png, "file ends early");
    }
    std::memcpy(out, src->data + src->pos, n);
    src->pos += n;
}

struct PngLayout {
    png_uint_32 width = 0;
    png_uint_32 height = 0;
    int bitDepth = 0;  // after the transforms: 8 or 16
    int channels = 0;  // after the transforms: 1..4
    std::size_t rowBytes = 0;
};

// Reads the header and sets the transforms: palette -> RGB, gray 1/2/4 bit -> 8 bit,
// 16-bit samples in host byte order, interlacing handled by libpng. tRNS is ignored.
bool readHeader(png_structp png, png_infop info, PngLayout* layout) {
    if (setjmp(png_jmpbuf(png)))
        return false;
    png_read_info(png, info);
    const int colorType = png_get_color_type(png, info);
    const int bitDepth = png_get_bit_depth(png, info);
    if (colorType == PNG_COLOR_TYPE_PALETTE)
        png_set_palette_to_rgb(png);
    if (colorType == PNG_COLOR_TYPE_GRAY && bitDepth < 8)
        png_set_expand_gray_1_2_4_to_8(png);
    if (bitDepth == 16 && std::endian::native == std::endian::little)
        png_set_swap(png);
    png_set_interlace_handling(png);
    png_read_update_info(png, info);
    layout->width = png_get_image_width(png, info);
    layout->height = png_get_image_height(png, info);
    layout->bitDepth = png_get_bit_depth(png, info);
    layout->channels = png_get_channels(png, info);
    layout->rowBytes = png_get_rowbytes(png, info);
    return true;
}

bool readRows(png_structp png, png_bytepp rows) {
    if (setjmp(png_jmpbuf(png)))
        return false;
    png_read_image(png, rows);
    return true;
}

// Gray (+alpha) keeps the gray sample; RGB(A) becomes Rec. 601 luma.
template <class T>
void rowToGray(const unsigned char* src, T* dst, std::int64_t width, int channels) {
    for (std::int64_t x = 0; x < width; ++x) {
        T s[4] = {};
        std::memcpy(s, src + x * channels * std::int64_t(sizeof(T)),
                    sizeof(T) * std::size_t(channels));
        dst[x] = channels <= 2 ? s[0] : static_cast<T>(lumaRec601(s[0], s[1], s[2]));
    }
}

struct PngHandles {
    png_structp png = nullptr;
    png_infop info = nullptr;
    ~PngHandles() { png_destroy_read_struct(&png, info ? &info : nullptr, nullptr); }
};

}  // namespace

Result<SliceHeader> decodePng(std::span<const std::byte> data,
                              const Name& name,
                              std::uint64_t maxBytes,
                              const SliceDestination& destination) {
    PngSource src;
    src.data = reinterpret_cast<const unsigned char*>(data.data());
    src.size = data.size();
    PngHandles h;
    h.png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &src, onPngError, onPngWarning);
    if (!h.png)
        return makeError(ErrorCode::Internal, "libpng could not start", name);
    h.info = png_create_info_struct(h.png);
    if (!h.info)
        return makeError(ErrorCode::Internal, "libpng could not start", name);
    png_set_read_fn(h.png, &src, readFromMemory);

    auto fail = [&](const char* stage) {
        return makeError(src.truncated ? ErrorCode::Truncated : ErrorCode::InvalidFormat,
                         std::string("corrupt PNG ") + stage + ": " + src.message, name);
    };
    PngLayout layout;
    if (!readHeader(h.png, h.info, &layout))
        return fail("header");
    if ((layout.bitDepth != 8 && layout.bitDepth != 16) || layout.channels < 1 ||
        layout.channels > 4) {
        return makeError(ErrorCode::Unsupported,
                         "PNG with " + std::to_string(layout.channels) + " channels of " +
                             std::to_string(layout.bitDepth) + " bits is not supported",
                         name);
    }
    const int sampleBytes = layout.bitDepth / 8;
    LUCENT_TRY(checkImageSize(layout.width, layout.height, layout.channels, sampleBytes, maxBytes,
                              name, "PNG"));
    if (layout.rowBytes != std::size_t(layout.width) * std::size_t(layout.channels * sampleBytes)) {
        return makeError(ErrorCode::Internal, "unexpected PNG row size", name);
    }

    const SliceHeader header{layout.width, layout.height, layout.bitDepth};
    LUCENT_ASSIGN_OR_RETURN(std::span<std::byte> dst, destination(header));

    // Gray reads straight into the destination; other layouts go through a native buffer.
    std::vector<unsigned char> native;
    unsigned char* base = reinterpret_cast<unsigned char*>(dst.data());
    if (layout.channels != 1) {
        native.resize(layout.rowBytes * layout.height);
        base = native.data();
    }
    std::vector<png_bytep> rows(layout.height);
    for (png_uint_32 y = 0; y < layout.height; ++y)
        rows[y] = base + std::size_t(y) * layout.rowBytes;
    if (!readRows(h.png, rows.data()))
        return fail("image data");

    if (layout.channels != 1) {
        for (png_uint_32 y = 0; y < layout.height; ++y) {
            if (sampleBytes == 1) {
                rowToGray(
                    rows[y],
                    reinterpret_cast<std::uint8_t*>(dst.data()) + std::size_t(y) * layout.width,
                    layout.width, layout.channels);
            } else {
                auto* row =
                    reinterpret_cast<std::uint16_t*>(dst.data()) + std::size_t(y) * layout.width;
                rowToGray(rows[y], row, layout.width, layout.channels);
            }
        }
    }
    return header;
}

}  // namespace lucent::io::detail
