// 8-bit PNG output (gray, gray+alpha, RGB or RGBA), written atomically.
#pragma once

#include <lucent/core/result.h>

#include <cstdint>
#include <filesystem>
#include <span>

namespace lucent::io {

// pixels: rows top to bottom, `channels` bytes per pixel (1, 2, 3 or 4).
Result<void> writePng(const std::filesystem::path& path,
                      int width,
                      int height,
                      int channels,
                      std::span<const std::uint8_t> pixels);

}  // namespace lucent::io
