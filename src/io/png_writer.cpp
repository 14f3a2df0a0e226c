#include <lucent/io/file_util.h>
#include <lucent/io/png_writer.h>
#include <png.h>

#include <cstdio>
#include <vector>

namespace lucent::io {

namespace {
void appendToVector(png_structp png, png_bytep data, png_size_t length) {
    auto* out = static_cast<std::vector<std::byte>*>(png_get_io_ptr(png));
    const auto* bytes = reinterpret_cast<const std::byte*>(data);
    out->insert(out->end(), bytes, bytes + length);
}
void flushNothing(png_structp) {}
}  // namespace

Result<void> writePng(const std::filesystem::path& path,
                      int width,
                      int height,
                      int channels,
                      std::span<const std::uint8_t> pixels) {
    if (width <= 0 || height <= 0 || channels < 1 || channels > 4 ||
        pixels.size() != std::size_t(width) * std::size_t(height) * std::size_t(channels)) {
        return makeError(ErrorCode::InvalidArgument,
                         "PNG image size does not match its pixel buffer", path);
    }
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
    png_infop info = png ? png_create_info_struct(png) : nullptr;
    if (!png || !info) {
        png_destroy_write_struct(&png, &info);
        return makeError(ErrorCode::Internal, "libpng could not be initialised", path);
    }
    std::vector<std::byte> encoded;
    // libpng reports errors by longjmp; nothing below owns resources that need unwinding.
    if (setjmp(png_jmpbuf(png))) {
        png_destroy_write_struct(&png, &info);
        return makeError(ErrorCode::Internal, "libpng failed to encode the image", path);
    }
    static constexpr int kColorTypes[5] = {0, PNG_COLOR_TYPE_GRAY, PNG_COLOR_TYPE_GRAY_ALPHA,
                                           PNG_COLOR_TYPE_RGB, PNG_COLOR_TYPE_RGB_ALPHA};
    png_set_write_fn(png, &encoded, appendToVector, flushNothing);
    png_set_IHDR(png, info, static_cast<png_uint_32>(width), static_cast<png_uint_32>(height), 8,
                 kColorTypes[channels], PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
                 PNG_FILTER_TYPE_DEFAULT);
    png_set_sRGB(png, info, PNG_sRGB_INTENT_PERCEPTUAL);
    png_write_info(png, info);
    const std::size_t stride = std::size_t(width) * std::size_t(channels);
    for (int y = 0; y < height; ++y) {
        png_write_row(png, const_cast<png_bytep>(pixels.data() + stride * std::size_t(y)));
    }
    png_write_end(png, info);
    png_destroy_write_struct(&png, &info);
    return writeFileAtomically(path, encoded);
}

}  // namespace lucent::io
