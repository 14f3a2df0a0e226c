#include <lucent/mpr/labels.h>
#include <lucent/mpr/plane.h>

namespace lucent::mpr {

namespace {

constexpr int kGlyphW = 5;
constexpr int kGlyphH = 7;

// Rows top to bottom, bit 4 = leftmost column.
constexpr std::uint8_t kA[kGlyphH] = {0b01110, 0b10001, 0b10001, 0b11111,
                                      0b10001, 0b10001, 0b10001};
constexpr std::uint8_t kP[kGlyphH] = {0b11110, 0b10001, 0b10001, 0b11110,
                                      0b10000, 0b10000, 0b10000};
constexpr std::uint8_t kL[kGlyphH] = {0b10000, 0b10000, 0b10000, 0b10000,
                                      0b10000, 0b10000, 0b11111};
constexpr std::uint8_t kR[kGlyphH] = {0b11110, 0b10001, 0b10001, 0b11110,
                                      0b10100, 0b10010, 0b10001};
constexpr std::uint8_t kS[kGlyphH] = {0b01111, 0b10000, 0b10000, 0b01110,
                                      0b00001, 0b00001, 0b11110};
constexpr std::uint8_t kI[kGlyphH] = {0b01110, 0b00100, 0b00100, 0b00100,
                                      0b00100, 0b00100, 0b01110};

bool fontPixel(const std::uint8_t* g, int col, int row) {
    if (col < 0 || row < 0 || col >= kGlyphW || row >= kGlyphH)
        return false;
    return (g[row] >> (kGlyphW - 1 - col)) & 1;
}

}  // namespace

EdgeLabels edgeLabels(const Vec3d& u, const Vec3d& v) {
    return {patientLetter(-u), patientLetter(u), patientLetter(-v), patientLetter(v)};
}

const std::uint8_t* glyph5x7(char letter) {
    switch (letter) {
        case 'A':
            return kA;
        case 'P':
            return kP;
        case 'L':
            return kL;
        case 'R':
            return kR;
        case 'S':
            return kS;
        case 'I':
            return kI;
        default:
            return nullptr;
    }
}

void drawLetter(
    std::span<std::uint8_t> gray, int width, int height, int x, int y, char letter, int scale) {
    const std::uint8_t* g = glyph5x7(letter);
    if (!g || scale < 1)
        return;
    auto put = [&](int px, int py, std::uint8_t value) {
        if (px < 0 || py < 0 || px >= width || py >= height)
            return;
        gray[std::size_t(py) * std::size_t(width) + std::size_t(px)] = value;
    };
    // Pass 0: the black outline (every image pixel within one pixel of a font pixel);
    // pass 1: the white letter.
    for (int pass = 0; pass < 2; ++pass) {
        for (int py = -1; py < kGlyphH * scale + 1; ++py) {
            for (int px = -1; px < kGlyphW * scale + 1; ++px) {
                bool on = false;
                if (pass == 1) {
                    on = px >= 0 && py >= 0 && fontPixel(g, px / scale, py / scale);
                } else {
                    for (int dy = -1; dy <= 1 && !on; ++dy) {
                        for (int dx = -1; dx <= 1 && !on; ++dx) {
                            const int qx = px + dx, qy = py + dy;
                            on = qx >= 0 && qy >= 0 && fontPixel(g, qx / scale, qy / scale);
                        }
                    }
                }
                if (on)
                    put(x + px, y + py, pass == 1 ? 255 : 0);
            }
        }
    }
}

void drawEdgeLabels(std::span<std::uint8_t> gray, int width, int height, const EdgeLabels& labels) {
    const int side = width < height ? width : height;
    const int scale = side < 128 ? 1 : (side < 512 ? 2 : 3);
    const int gw = kGlyphW * scale, gh = kGlyphH * scale;
    const int margin = 2 * scale;
    drawLetter(gray, width, height, margin, (height - gh) / 2, labels.left, scale);
    drawLetter(gray, width, height, width - margin - gw, (height - gh) / 2, labels.right, scale);
    drawLetter(gray, width, height, (width - gw) / 2, margin, labels.top, scale);
    drawLetter(gray, width, height, (width - gw) / 2, height - margin - gh, labels.bottom, scale);
}

}  // namespace lucent::mpr
