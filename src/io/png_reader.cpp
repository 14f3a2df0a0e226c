#include <lucent/io/png_reader.h>
#include <png.h>

#include <cstdio>
#include <memory>

namespace lucent::io {

Result<RgbaImage> readPng(const std::filesystem::path& path) {
    std::unique_ptr<FILE, int (*)(FILE*)> file(std::fopen(path.c_str(), "rb"), &std::fclose);
    if (!file)
        return makeError(ErrorCode::NotFound, "cannot open the PNG file", path);
    png_image image{};
    image.version = PNG_IMAGE_VERSION;
    if (!png_image_begin_read_from_stdio(&image, file.get())) {
        return makeError(ErrorCode::InvalidFormat,
                         std::string("not a readable PNG: ") + image.message, path);
    }
    if (image.width == 0 || image.height == 0 || image.width > 65536 || image.height > 65536) {
        png_image_free(&image);
        return makeError(ErrorCode::InvalidFormat, "PNG size out of range", path);
    }
    image.format = PNG_FORMAT_RGBA;
    RgbaImage out;
    out.width = static_cast<int>(image.width);
    out.height = static_cast<int>(image.height);
    out.rgba.resize(PNG_IMAGE_SIZE(image));
    if (!png_image_finish_read(&image, nullptr, out.rgba.data(), 0, nullptr)) {
        png_image_free(&image);
        return makeError(ErrorCode::InvalidFormat, std::string("corrupt PNG: ") + image.message,
                         path);
    }
    return out;
}

}  // namespace lucent::io
