// Orientation labels (A/P, L/R, S/I) drawn into an 8-bit gray image with a tiny built-in 5x7
// bitmap font. The letter at each edge names the patient direction the image points to there:
// left edge -u, right edge +u, top -v, bottom +v (the dominant axis of that direction).
#pragma once

#include <lucent/core/math.h>

#include <cstdint>
#include <span>

namespace lucent::mpr {

struct EdgeLabels {
    char left = '?', right = '?', top = '?', bottom = '?';
};

EdgeLabels edgeLabels(const Vec3d& u, const Vec3d& v);

// The 5x7 glyph of one of A, P, L, R, S, I: 7 rows, bit 4 = leftmost column; nullptr for any
// other character.
const std::uint8_t* glyph5x7(char letter);

// Draws one letter with its top-left corner at (x, y), white (255) with a black 1-pixel
// outline, each font pixel `scale` x `scale` image pixels; clipped to the image.
void drawLetter(
    std::span<std::uint8_t> gray, int width, int height, int x, int y, char letter, int scale);

// Draws the four labels at the middle of each edge, with a margin; the scale grows with the
// image (1 below 128 pixels, then 2, 3 from 512).
void drawEdgeLabels(std::span<std::uint8_t> gray, int width, int height, const EdgeLabels& labels);

}  // namespace lucent::mpr
