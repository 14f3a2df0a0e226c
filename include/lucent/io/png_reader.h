// 8-bit PNG input (any colour type, expanded to RGBA8), for golden-image tests and tools.
#pragma once

#include <lucent/core/result.h>

#include <cstdint>
#include <filesystem>
#include <vector>

namespace lucent::io {

struct RgbaImage {
    int width = 0;
    int height = 0;
    std::vector<std::uint8_t> rgba;  // rows top to bottom
};

// Reads a PNG; 16-bit channels are reduced to 8 bits, palettes and grey expanded, alpha
// added (opaque) when absent. Errors: NotFound, InvalidFormat (not a PNG or corrupt).
Result<RgbaImage> readPng(const std::filesystem::path& path);

}  // namespace lucent::io
