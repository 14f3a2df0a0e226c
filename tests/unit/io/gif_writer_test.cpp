// The animated GIF writer, decoded by giflib's reader: frame count and size, the loop and
// delay extensions, and colours within the palette reduction's tolerance (giflib's median cut
// keeps 5 bits per channel, so a colour comes back within 8 levels).
#include <gif_lib.h>
#include <gtest/gtest.h>
#include <lucent/io/gif_writer.h>

#include <array>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <vector>

#include "support/test_support.h"

namespace lucent::io {
namespace {

constexpr int kW = 24, kH = 16;

using Rgba = std::array<std::uint8_t, 4>;

std::vector<std::uint8_t> frameOf(Rgba (*colourAt)(int x, int y)) {
    std::vector<std::uint8_t> rgba;
    for (int y = 0; y < kH; ++y) {
        for (int x = 0; x < kW; ++x) {
            const Rgba c = colourAt(x, y);
            rgba.insert(rgba.end(), c.begin(), c.end());
        }
    }
    return rgba;
}

Rgba red(int, int) {
    return {255, 0, 0, 255};
}
Rgba halfGreen(int x, int) {
    return x < kW / 2 ? Rgba{0, 0, 0, 255} : Rgba{0, 200, 0, 255};
}
// Sixteen grey columns, and a transparent bottom row (flattened over black).
Rgba greys(int x, int y) {
    const auto v = std::uint8_t((x % 16) * 17);
    return y == kH - 1 ? Rgba{250, 250, 250, 0} : Rgba{v, v, v, 255};
}

// The decoded colour of pixel (x, y) of frame i.
std::array<int, 3> decoded(const GifFileType* gif, int i, int x, int y) {
    const SavedImage& image = gif->SavedImages[i];
    const ColorMapObject* map =
        image.ImageDesc.ColorMap ? image.ImageDesc.ColorMap : gif->SColorMap;
    const GifColorType c = map->Colors[image.RasterBits[y * image.ImageDesc.Width + x]];
    return {c.Red, c.Green, c.Blue};
}

void expectNear(const std::array<int, 3>& got, int r, int g, int b, const char* what) {
    EXPECT_NEAR(got[0], r, 8) << what;
    EXPECT_NEAR(got[1], g, 8) << what;
    EXPECT_NEAR(got[2], b, 8) << what;
}

TEST(GifWriter, FramesLoopDelayAndColoursSurviveARoundTrip) {
    test::TempDir dir;
    const auto path = dir / "turntable.gif";
    GifAnimation gif(kW, kH, 10);
    ASSERT_TRUE(gif.addFrame(frameOf(red)));
    ASSERT_TRUE(gif.addFrame(frameOf(halfGreen)));
    ASSERT_TRUE(gif.addFrame(frameOf(greys)));
    ASSERT_TRUE(gif.write(path));

    int error = 0;
    GifFileType* in = DGifOpenFileName(path.c_str(), &error);
    ASSERT_NE(in, nullptr) << GifErrorString(error);
    ASSERT_EQ(DGifSlurp(in), GIF_OK) << GifErrorString(in->Error);
    EXPECT_EQ(in->SWidth, kW);
    EXPECT_EQ(in->SHeight, kH);
    ASSERT_EQ(in->ImageCount, 3);
    for (int i = 0; i < 3; ++i) {
        GraphicsControlBlock gcb;
        ASSERT_EQ(DGifSavedExtensionToGCB(in, i, &gcb), GIF_OK) << "frame " << i;
        EXPECT_EQ(gcb.DelayTime, 10) << "frame " << i;
        EXPECT_EQ(in->SavedImages[i].ImageDesc.Width, kW);
        EXPECT_EQ(in->SavedImages[i].ImageDesc.Height, kH);
    }
    // Loop forever: the NETSCAPE2.0 application block, then the count 0.
    bool loops = false;
    const SavedImage& first = in->SavedImages[0];
    for (int k = 0; k + 1 < first.ExtensionBlockCount; ++k) {
        const ExtensionBlock& e = first.ExtensionBlocks[k];
        const ExtensionBlock& next = first.ExtensionBlocks[k + 1];
        if (e.Function == APPLICATION_EXT_FUNC_CODE && e.ByteCount == 11 &&
            std::memcmp(e.Bytes, "NETSCAPE2.0", 11) == 0 && next.ByteCount == 3) {
            loops = next.Bytes[0] == 1 && next.Bytes[1] == 0 && next.Bytes[2] == 0;
        }
    }
    EXPECT_TRUE(loops);

    expectNear(decoded(in, 0, 3, 4), 255, 0, 0, "red frame");
    expectNear(decoded(in, 1, 2, 9), 0, 0, 0, "left half of the second frame");
    expectNear(decoded(in, 1, 20, 9), 0, 200, 0, "right half of the second frame");
    for (int x = 0; x < 16; ++x)
        expectNear(decoded(in, 2, x, 3), x * 17, x * 17, x * 17, "grey column");
    expectNear(decoded(in, 2, 5, kH - 1), 0, 0, 0, "transparent row over black");
    DGifCloseFile(in, &error);
}

TEST(GifWriter, RefusesBadFramesAndWritesNothingWithoutFrames) {
    test::TempDir dir;
    GifAnimation gif(kW, kH, 10);
    EXPECT_FALSE(gif.addFrame(std::vector<std::uint8_t>(kW * kH * 3)));  // RGB, not RGBA
    const auto path = dir / "empty.gif";
    const auto written = gif.write(path);
    ASSERT_FALSE(written);
    EXPECT_NE(written.error().message.find("frame"), std::string::npos) << written.error().message;
    EXPECT_FALSE(std::filesystem::exists(path));
}

TEST(GifWriter, AnUnwritablePathIsAnErrorNamingIt) {
    test::TempDir dir;
    GifAnimation gif(kW, kH, 10);
    ASSERT_TRUE(gif.addFrame(frameOf(red)));
    const auto path = dir / "no-such-folder" / "a.gif";
    const auto written = gif.write(path);
    ASSERT_FALSE(written);
    EXPECT_NE(written.error().describe().find("a.gif"), std::string::npos)
        << written.error().describe();
}

}  // namespace
}  // namespace lucent::io
