// Animated GIF output (turntables): frames added one at a time, each reduced to its own palette
// of at most 256 colours (giflib's median cut), looping forever, written atomically at the end.
#pragma once

#include <lucent/core/result.h>

#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>

namespace lucent::io {

class GifAnimation {
public:
    // delayCentiseconds: how long each frame shows (GIF counts in hundredths of a second).
    GifAnimation(int width, int height, int delayCentiseconds);
    ~GifAnimation();
    GifAnimation(const GifAnimation&) = delete;
    GifAnimation& operator=(const GifAnimation&) = delete;

    // rgba: width * height * 4 bytes, rows top to bottom, straight alpha. GIF has no partial
    // transparency, so colours are flattened over black.
    Result<void> addFrame(std::span<const std::uint8_t> rgba);

    // Ends the animation and writes it to path (temporary file, then rename).
    Result<void> write(const std::filesystem::path& path);

private:
    struct Encoder;
    std::unique_ptr<Encoder> encoder_;
    int width_, height_, delay_;
    int frames_ = 0;
};

}  // namespace lucent::io
