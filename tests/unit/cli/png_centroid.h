// Where a kind of pixel is in a PNG a test read back: its centroid in pixels.
#pragma once

#include <lucent/io/png_reader.h>

#include <cstdint>

namespace lucent::cli_test {

struct PixelStats {
    double x = 0, y = 0;
    int count = 0;
};

template <class Select>
PixelStats centroid(const io::RgbaImage& image, Select select) {
    PixelStats s;
    for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < image.width; ++x) {
            const std::uint8_t* p = &image.rgba[4 * (std::size_t(y) * image.width + x)];
            if (!select(p))
                continue;
            s.x += x;
            s.y += y;
            ++s.count;
        }
    if (s.count) {
        s.x /= s.count;
        s.y /= s.count;
    }
    return s;
}

}  // namespace lucent::cli_test
