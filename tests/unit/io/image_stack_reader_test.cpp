// Image-stack reader on small images the tests write themselves (libpng, libjpeg, libtiff,
// BMP by hand), so every expected value is known independently of the decoder.
#include <gtest/gtest.h>
#include <lucent/io/image_stack.h>
#include <lucent/io/open.h>
#include <png.h>
#include <support/test_support.h>
#include <tiffio.h>
#include <zlib.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <random>
#include <string>
#include <vector>
// jpeglib.h needs FILE and size_t declared first.
#include <jpeglib.h>

namespace lucent::io {
namespace {

namespace fs = std::filesystem;
using test::TempDir;

// "head" 7 ".png" -> "head7.png" (built with += : GCC 12 warns falsely on "lit" + string).
std::string numbered(const char* prefix, int k, const char* suffix) {
    std::string s = prefix;
    s += std::to_string(k);
    s += suffix;
    return s;
}

// --- writers -------------------------------------------------------------------------------

void writeBytes(const fs::path& path, const std::vector<unsigned char>& bytes) {
    std::ofstream out(path, std::ios::binary);
    out.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
}

std::vector<unsigned char> readBytes(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// colorType: PNG_COLOR_TYPE_GRAY / _GRAY_ALPHA / _RGB / _RGBA; samples in channel order,
// 16-bit samples as host values (written big-endian as PNG requires).
void writePngFile(const fs::path& path,
                  int width,
                  int height,
                  int colorType,
                  int bitDepth,
                  const std::vector<std::uint16_t>& samples) {
    FILE* f = std::fopen(path.c_str(), "wb");
    ASSERT_NE(f, nullptr);
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
    png_infop info = png_create_info_struct(png);
    png_init_io(png, f);
    png_set_IHDR(png, info, png_uint_32(width), png_uint_32(height), bitDepth, colorType,
                 PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_write_info(png, info);
    const int channels = png_get_channels(png, info);
    const int bytes = bitDepth / 8;
    std::vector<unsigned char> row(std::size_t(width * channels * bytes));
    for (int y = 0; y < height; ++y) {
        for (int s = 0; s < width * channels; ++s) {
            const std::uint16_t v = samples[std::size_t(y * width * channels + s)];
            if (bytes == 1) {
                row[std::size_t(s)] = static_cast<unsigned char>(v);
            } else {
                row[std::size_t(2 * s)] = static_cast<unsigned char>(v >> 8);
                row[std::size_t(2 * s + 1)] = static_cast<unsigned char>(v & 0xff);
            }
        }
        png_write_row(png, row.data());
    }
    png_write_end(png, nullptr);
    png_destroy_write_struct(&png, &info);
    std::fclose(f);
}

void writeGrayPng8(const fs::path& path, int width, int height, std::uint8_t base) {
    std::vector<std::uint16_t> s(std::size_t(width * height));
    for (std::size_t i = 0; i < s.size(); ++i) s[i] = std::uint16_t((base + i) & 0xff);
    writePngFile(path, width, height, PNG_COLOR_TYPE_GRAY, 8, s);
}

void writeJpegFile(const fs::path& path, int width, int height, std::uint8_t value) {
    jpeg_compress_struct cinfo;
    jpeg_error_mgr err;
    cinfo.err = jpeg_std_error(&err);
    jpeg_create_compress(&cinfo);
    unsigned char* buffer = nullptr;
    unsigned long size = 0;
    jpeg_mem_dest(&cinfo, &buffer, &size);
    cinfo.image_width = JDIMENSION(width);
    cinfo.image_height = JDIMENSION(height);
    cinfo.input_components = 1;
    cinfo.in_color_space = JCS_GRAYSCALE;
    jpeg_set_defaults(&cinfo);
    jpeg_set_quality(&cinfo, 95, TRUE);
    jpeg_start_compress(&cinfo, TRUE);
    std::vector<unsigned char> row(static_cast<std::size_t>(width));
    while (cinfo.next_scanline < cinfo.image_height) {
        for (int x = 0; x < width; ++x)
            row[std::size_t(x)] =
                std::uint8_t(value + ((x / 8 + int(cinfo.next_scanline) / 8) % 2) * 60);
        JSAMPROW r = row.data();
        jpeg_write_scanlines(&cinfo, &r, 1);
    }
    jpeg_finish_compress(&cinfo);
    writeBytes(path, std::vector<unsigned char>(buffer, buffer + size));
    jpeg_destroy_compress(&cinfo);
    std::free(buffer);
}

// 16-bit gray TIFF, stripped (rowsPerStrip) or tiled (tile > 0).
void writeTiff16(const fs::path& path,
                 int width,
                 int height,
                 const std::vector<std::uint16_t>& v,
                 int tile = 0) {
    TIFF* tif = TIFFOpen(path.c_str(), "w");
    ASSERT_NE(tif, nullptr);
    TIFFSetField(tif, TIFFTAG_IMAGEWIDTH, std::uint32_t(width));
    TIFFSetField(tif, TIFFTAG_IMAGELENGTH, std::uint32_t(height));
    TIFFSetField(tif, TIFFTAG_BITSPERSAMPLE, 16);
    TIFFSetField(tif, TIFFTAG_SAMPLESPERPIXEL, 1);
    TIFFSetField(tif, TIFFTAG_PHOTOMETRIC, PHOTOMETRIC_MINISBLACK);
    TIFFSetField(tif, TIFFTAG_PLANARCONFIG, PLANARCONFIG_CONTIG);
    TIFFSetField(tif, TIFFTAG_COMPRESSION, COMPRESSION_ADOBE_DEFLATE);
    if (tile > 0) {
        TIFFSetField(tif, TIFFTAG_TILEWIDTH, std::uint32_t(tile));
        TIFFSetField(tif, TIFFTAG_TILELENGTH, std::uint32_t(tile));
        std::vector<std::uint16_t> buf(std::size_t(tile * tile));
        for (int y0 = 0; y0 < height; y0 += tile) {
            for (int x0 = 0; x0 < width; x0 += tile) {
                std::fill(buf.begin(), buf.end(), std::uint16_t(0));
                for (int y = y0; y < std::min(height, y0 + tile); ++y) {
                    for (int x = x0; x < std::min(width, x0 + tile); ++x) {
                        buf[std::size_t((y - y0) * tile + (x - x0))] =
                            v[std::size_t(y * width + x)];
                    }
                }
                TIFFWriteTile(tif, buf.data(), std::uint32_t(x0), std::uint32_t(y0), 0, 0);
            }
        }
    } else {
        TIFFSetField(tif, TIFFTAG_ROWSPERSTRIP, 3);
        std::vector<std::uint16_t> row(static_cast<std::size_t>(width));
        for (int y = 0; y < height; ++y) {
            std::copy_n(v.begin() + y * width, width, row.begin());
            TIFFWriteScanline(tif, row.data(), std::uint32_t(y), 0);
        }
    }
    TIFFClose(tif);
}

void writeRgbTiff8(const fs::path& path,
                   int width,
                   int height,
                   const std::vector<std::uint8_t>& rgb) {
    TIFF* tif = TIFFOpen(path.c_str(), "w");
    ASSERT_NE(tif, nullptr);
    TIFFSetField(tif, TIFFTAG_IMAGEWIDTH, std::uint32_t(width));
    TIFFSetField(tif, TIFFTAG_IMAGELENGTH, std::uint32_t(height));
    TIFFSetField(tif, TIFFTAG_BITSPERSAMPLE, 8);
    TIFFSetField(tif, TIFFTAG_SAMPLESPERPIXEL, 3);
    TIFFSetField(tif, TIFFTAG_PHOTOMETRIC, PHOTOMETRIC_RGB);
    TIFFSetField(tif, TIFFTAG_PLANARCONFIG, PLANARCONFIG_CONTIG);
    TIFFSetField(tif, TIFFTAG_ROWSPERSTRIP, std::uint32_t(height));
    for (int y = 0; y < height; ++y) {
        TIFFWriteScanline(tif, const_cast<std::uint8_t*>(rgb.data()) + y * width * 3,
                          std::uint32_t(y), 0);
    }
    TIFFClose(tif);
}

void put16(std::vector<unsigned char>& b, std::size_t at, std::uint32_t v) {
    b[at] = static_cast<unsigned char>(v & 0xff);
    b[at + 1] = static_cast<unsigned char>((v >> 8) & 0xff);
}
void put32(std::vector<unsigned char>& b, std::size_t at, std::uint32_t v) {
    put16(b, at, v & 0xffff);
    put16(b, at + 2, v >> 16);
}

// A BMP written by hand from the Microsoft layout. pixels: for 8-bit one palette index per
// pixel; for 24/32-bit B,G,R(,X) per pixel; rows given top to bottom, stored bottom-up
// unless topDown (negative height).
std::vector<unsigned char> makeBmp(int width,
                                   int height,
                                   int bits,
                                   bool topDown,
                                   const std::vector<unsigned char>& pixels,
                                   const std::vector<std::array<unsigned char, 3>>& paletteRgb = {},
                                   std::uint32_t compression = 0) {
    const int bpp = bits / 8;
    const std::size_t stride = std::size_t((width * bpp + 3) / 4 * 4);
    const std::size_t paletteBytes = paletteRgb.size() * 4;
    const std::size_t offset = 14 + 40 + paletteBytes;
    std::vector<unsigned char> b(offset + stride * std::size_t(height), 0);
    b[0] = 'B';
    b[1] = 'M';
    put32(b, 2, std::uint32_t(b.size()));
    put32(b, 10, std::uint32_t(offset));
    put32(b, 14, 40);
    put32(b, 18, std::uint32_t(width));
    put32(b, 22, std::uint32_t(topDown ? -height : height));
    put16(b, 26, 1);
    put16(b, 28, std::uint32_t(bits));
    put32(b, 30, compression);
    put32(b, 46, std::uint32_t(paletteRgb.size()));
    for (std::size_t i = 0; i < paletteRgb.size(); ++i) {
        b[54 + 4 * i] = paletteRgb[i][2];
        b[54 + 4 * i + 1] = paletteRgb[i][1];
        b[54 + 4 * i + 2] = paletteRgb[i][0];
    }
    for (int y = 0; y < height; ++y) {
        const int fileRow = topDown ? y : height - 1 - y;
        std::memcpy(b.data() + offset + std::size_t(fileRow) * stride,
                    pixels.data() + std::size_t(y * width * bpp), std::size_t(width * bpp));
    }
    return b;
}

// Rec. 601 luma, computed independently in double precision.
int luma601(int r, int g, int b) {
    return int(std::lround(0.299 * r + 0.587 * g + 0.114 * b));
}

Result<SliceImage> decodeFile(const fs::path& path) {
    const auto bytes = readBytes(path);
    return decodeSliceImage({reinterpret_cast<const std::byte*>(bytes.data()), bytes.size()}, path);
}

std::uint8_t pixel8(const SliceImage& img, std::int64_t x, std::int64_t y) {
    return std::to_integer<std::uint8_t>(img.pixels[std::size_t(y * img.width + x)]);
}
std::uint16_t pixel16(const SliceImage& img, std::int64_t x, std::int64_t y) {
    std::uint16_t v;
    std::memcpy(&v, img.pixels.data() + 2 * std::size_t(y * img.width + x), 2);
    return v;
}

// --- natural order --------------------------------------------------------------------------

TEST(NaturalLess, DigitRunsCompareByValue) {
    EXPECT_TRUE(naturalLess("img9", "img10"));
    EXPECT_FALSE(naturalLess("img10", "img9"));
    EXPECT_TRUE(naturalLess("head2.png", "head10.png"));
    EXPECT_TRUE(naturalLess("head99.png", "head100.png"));
    EXPECT_TRUE(naturalLess("a2b3", "a2b10"));
    EXPECT_TRUE(naturalLess("img", "img1"));
    EXPECT_TRUE(naturalLess("abc", "abd"));
    // Longer than any integer type: compared digit by digit.
    EXPECT_TRUE(naturalLess("s99999999999999999999999", "s100000000000000000000000"));
}

TEST(NaturalLess, EqualValuesTieByLengthThenText) {
    EXPECT_TRUE(naturalLess("img1", "img01"));
    EXPECT_FALSE(naturalLess("img01", "img1"));
    EXPECT_TRUE(naturalLess("img01", "img001"));
    EXPECT_TRUE(naturalLess("x1y02", "x01y2"));  // the first differing run length decides
    EXPECT_FALSE(naturalLess("img5", "img5"));   // irreflexive
}

TEST(NaturalLess, SortsAShuffledListNumerically) {
    std::vector<std::string> expected;
    for (int i = 0; i <= 120; ++i) expected.push_back(numbered("head", i, ".png"));
    std::vector<std::string> names = expected;
    std::mt19937 rng(7);
    std::shuffle(names.begin(), names.end(), rng);
    std::sort(names.begin(), names.end(), naturalLess);
    EXPECT_EQ(names, expected);
}

// --- file listing ---------------------------------------------------------------------------

TEST(ImageStackList, DirectoryUsesMagicNumbersAndNaturalOrder) {
    TempDir dir;
    for (int i : {10, 2, 1, 0}) writeGrayPng8(dir / numbered("head", i, ".png"), 4, 3, 0);
    writeGrayPng8(dir / "head5", 4, 3, 0);  // no extension: still an image by content
    std::ofstream(dir / "README.txt") << "not an image\n";
    // A file named like an image that is not one is refused (stack_safety_test.cpp).
    auto files = listStackFiles(dir.path());
    ASSERT_TRUE(files) << files.error().describe();
    std::vector<std::string> names;
    for (const auto& f : *files) names.push_back(f.filename().string());
    EXPECT_EQ(names, (std::vector<std::string>{"head0.png", "head1.png", "head2.png", "head5",
                                               "head10.png"}));
}

TEST(ImageStackList, GlobPatternSelectsFileNames) {
    TempDir dir;
    for (const char* n :
         {"img1.png", "img2.png", "img10.png", "img3.jpg.png", "other1.png", "img4.bmp"}) {
        writeGrayPng8(dir / n, 2, 2, 0);
    }
    auto files = listStackFiles(dir / "img?.png");
    ASSERT_TRUE(files) << files.error().describe();
    ASSERT_EQ(files->size(), 2u);
    EXPECT_EQ((*files)[0].filename(), "img1.png");
    EXPECT_EQ((*files)[1].filename(), "img2.png");

    files = listStackFiles(dir / "img*.png");
    ASSERT_TRUE(files);
    std::vector<std::string> names;
    for (const auto& f : *files) names.push_back(f.filename().string());
    EXPECT_EQ(names,
              (std::vector<std::string>{"img1.png", "img2.png", "img3.jpg.png", "img10.png"}));

    auto none = listStackFiles(dir / "nothing*.png");
    ASSERT_FALSE(none);
    EXPECT_EQ(none.error().code, ErrorCode::NotFound);
    auto wildDir = listStackFiles(dir / "sub*" / "img*.png");
    ASSERT_FALSE(wildDir);
    EXPECT_EQ(wildDir.error().code, ErrorCode::InvalidArgument);

    // Through the reader and io::open, a glob is a stack of the matching files only.
    ReadOptions options;
    options.spacingMm = Vec3d{1, 1, 1};
    auto volume = open(dir / "img?.png", options);
    ASSERT_TRUE(volume) << volume.error().describe();
    EXPECT_EQ(volume->dims(), (Vec3i{2, 2, 2}));
}

TEST(ImageStackList, MagicNumbers) {
    TempDir dir;
    writeGrayPng8(dir / "a.png", 2, 2, 0);
    writeJpegFile(dir / "b.jpg", 8, 8, 10);
    writeBytes(dir / "c.bmp", makeBmp(2, 2, 24, false, std::vector<unsigned char>(12, 0)));
    writeTiff16(dir / "d.tif", 2, 2, {1, 2, 3, 4});
    writeBytes(dir / "e.txt", {'h', 'e', 'l', 'l', 'o'});
    writeBytes(dir / "f.bin", {});
    EXPECT_TRUE(isSliceImageFile(dir / "a.png"));
    EXPECT_TRUE(isSliceImageFile(dir / "b.jpg"));
    EXPECT_TRUE(isSliceImageFile(dir / "c.bmp"));
    EXPECT_TRUE(isSliceImageFile(dir / "d.tif"));
    EXPECT_FALSE(isSliceImageFile(dir / "e.txt"));
    EXPECT_FALSE(isSliceImageFile(dir / "f.bin"));
    EXPECT_FALSE(isSliceImageFile(dir.path()));
    EXPECT_FALSE(isSliceImageFile(dir / "missing.png"));
}

// --- decoders: exact values -----------------------------------------------------------------

TEST(SliceDecode, Png16BitGrayIsExact) {
    TempDir dir;
    const int w = 5, h = 3;
    std::vector<std::uint16_t> v;
    for (int i = 0; i < w * h; ++i)
        v.push_back(std::uint16_t(i * 4099 + 7));  // up to ~57k: both bytes used
    v[3] = 65535;
    writePngFile(dir / "g16.png", w, h, PNG_COLOR_TYPE_GRAY, 16, v);
    auto img = decodeFile(dir / "g16.png");
    ASSERT_TRUE(img) << img.error().describe();
    EXPECT_EQ(img->width, w);
    EXPECT_EQ(img->height, h);
    EXPECT_EQ(img->bitsPerSample, 16);
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x)
            EXPECT_EQ(pixel16(*img, x, y), v[std::size_t(y * w + x)]) << x << "," << y;
    }
}

TEST(SliceDecode, PngColourBecomesLumaAndGrayStaysExact) {
    TempDir dir;
    // RGBA: pure red, pure green, pure blue, and gray 0..255 with R=G=B.
    std::vector<std::uint16_t> rgba = {255, 0, 0,   255, 0,  255, 0,  10,
                                       0,   0, 255, 0,   17, 200, 90, 255};
    for (int g = 0; g < 256; ++g)
        rgba.insert(rgba.end(),
                    {std::uint16_t(g), std::uint16_t(g), std::uint16_t(g), std::uint16_t(255 - g)});
    const int w = 4 + 256;
    writePngFile(dir / "rgba.png", w, 1, PNG_COLOR_TYPE_RGB_ALPHA, 8, rgba);
    auto img = decodeFile(dir / "rgba.png");
    ASSERT_TRUE(img) << img.error().describe();
    EXPECT_EQ(img->bitsPerSample, 8);
    EXPECT_EQ(pixel8(*img, 0, 0), luma601(255, 0, 0));  // 76
    EXPECT_EQ(pixel8(*img, 1, 0), luma601(0, 255, 0));  // 150
    EXPECT_EQ(pixel8(*img, 2, 0), luma601(0, 0, 255));  // 29
    EXPECT_EQ(pixel8(*img, 3, 0), luma601(17, 200, 90));
    for (int g = 0; g < 256; ++g) EXPECT_EQ(pixel8(*img, 4 + g, 0), g);

    // Gray + alpha: the gray sample, whatever the alpha.
    writePngFile(dir / "ga.png", 3, 1, PNG_COLOR_TYPE_GRAY_ALPHA, 8, {0, 255, 128, 0, 255, 7});
    img = decodeFile(dir / "ga.png");
    ASSERT_TRUE(img);
    EXPECT_EQ(pixel8(*img, 0, 0), 0);
    EXPECT_EQ(pixel8(*img, 1, 0), 128);
    EXPECT_EQ(pixel8(*img, 2, 0), 255);

    // 16-bit RGB with R=G=B keeps the exact 16-bit value.
    writePngFile(dir / "rgb16.png", 2, 1, PNG_COLOR_TYPE_RGB, 16,
                 {40000, 40000, 40000, 65535, 0, 0});
    img = decodeFile(dir / "rgb16.png");
    ASSERT_TRUE(img);
    EXPECT_EQ(img->bitsPerSample, 16);
    EXPECT_EQ(pixel16(*img, 0, 0), 40000);
    EXPECT_EQ(pixel16(*img, 1, 0), luma601(65535, 0, 0));
}

TEST(SliceDecode, Tiff16BitStrippedAndTiledAreExact) {
    TempDir dir;
    const int w = 37, h = 21;  // not a multiple of the 16-pixel tiles or 3-row strips
    std::vector<std::uint16_t> v(std::size_t(w * h));
    for (int i = 0; i < w * h; ++i) v[std::size_t(i)] = std::uint16_t((i * 2654435761u) >> 16);
    writeTiff16(dir / "s.tif", w, h, v);
    writeTiff16(dir / "t.tif", w, h, v, 16);
    for (const char* name : {"s.tif", "t.tif"}) {
        auto img = decodeFile(dir / name);
        ASSERT_TRUE(img) << img.error().describe();
        EXPECT_EQ(img->width, w);
        EXPECT_EQ(img->height, h);
        EXPECT_EQ(img->bitsPerSample, 16);
        int mismatches = 0;
        for (int y = 0; y < h; ++y) {
            for (int x = 0; x < w; ++x)
                mismatches += pixel16(*img, x, y) != v[std::size_t(y * w + x)];
        }
        EXPECT_EQ(mismatches, 0) << name;
    }
}

TEST(SliceDecode, TiffRgbBecomesLuma) {
    TempDir dir;
    writeRgbTiff8(dir / "c.tif", 3, 1, {255, 0, 0, 123, 123, 123, 10, 20, 250});
    auto img = decodeFile(dir / "c.tif");
    ASSERT_TRUE(img) << img.error().describe();
    EXPECT_EQ(img->bitsPerSample, 8);
    EXPECT_EQ(pixel8(*img, 0, 0), luma601(255, 0, 0));
    EXPECT_EQ(pixel8(*img, 1, 0), 123);
    EXPECT_EQ(pixel8(*img, 2, 0), luma601(10, 20, 250));
}

TEST(SliceDecode, Bmp24BitBottomUpAnd32BitTopDown) {
    // 3x2 so each 24-bit row (9 bytes) needs 3 padding bytes.
    const std::vector<unsigned char> bgr = {0, 0, 255, 0,   255, 0,  255, 0, 0,  // red, green, blue
                                            7, 7, 7,   200, 100, 50, 0,   0, 0};
    const auto bmp24 = makeBmp(3, 2, 24, false, bgr);
    auto img = decodeSliceImage(std::as_bytes(std::span(bmp24)), "a.bmp");
    ASSERT_TRUE(img) << img.error().describe();
    EXPECT_EQ(img->width, 3);
    EXPECT_EQ(img->height, 2);
    EXPECT_EQ(pixel8(*img, 0, 0), luma601(255, 0, 0));
    EXPECT_EQ(pixel8(*img, 1, 0), luma601(0, 255, 0));
    EXPECT_EQ(pixel8(*img, 2, 0), luma601(0, 0, 255));
    EXPECT_EQ(pixel8(*img, 0, 1), 7);
    EXPECT_EQ(pixel8(*img, 1, 1), luma601(50, 100, 200));
    EXPECT_EQ(pixel8(*img, 2, 1), 0);

    const std::vector<unsigned char> bgrx = {9, 9, 9, 0, 255, 255, 255, 0, 1, 2, 3, 0, 4, 4, 4, 99};
    const auto bytes = makeBmp(2, 2, 32, true, bgrx);
    img = decodeSliceImage(std::as_bytes(std::span(bytes)), "b.bmp");
    ASSERT_TRUE(img) << img.error().describe();
    EXPECT_EQ(pixel8(*img, 0, 0), 9);
    EXPECT_EQ(pixel8(*img, 1, 0), 255);
    EXPECT_EQ(pixel8(*img, 0, 1), luma601(3, 2, 1));
    EXPECT_EQ(pixel8(*img, 1, 1), 4);
}

TEST(SliceDecode, Bmp8BitPaletteGivesPaletteLuminance) {
    std::vector<std::array<unsigned char, 3>> palette(256);
    for (int i = 0; i < 256; ++i) {
        const auto g = static_cast<unsigned char>(255 - i);  // an inverted gray ramp
        palette[std::size_t(i)] = {g, g, g};
    }
    palette[5] = {255, 0, 0};
    // 5x1: a row of 5 bytes padded to 8.
    const auto bytes = makeBmp(5, 2, 8, false, {0, 1, 5, 254, 255, 10, 20, 30, 40, 50}, palette);
    auto img = decodeSliceImage(std::as_bytes(std::span(bytes)), "p.bmp");
    ASSERT_TRUE(img) << img.error().describe();
    EXPECT_EQ(pixel8(*img, 0, 0), 255);
    EXPECT_EQ(pixel8(*img, 1, 0), 254);
    EXPECT_EQ(pixel8(*img, 2, 0), luma601(255, 0, 0));
    EXPECT_EQ(pixel8(*img, 3, 0), 1);
    EXPECT_EQ(pixel8(*img, 4, 0), 0);
    EXPECT_EQ(pixel8(*img, 0, 1), 245);
    EXPECT_EQ(pixel8(*img, 4, 1), 205);
}

TEST(SliceDecode, UnsupportedAndOversizedBmp) {
    auto rle =
        makeBmp(2, 2, 8, false, std::vector<unsigned char>(4, 0), {{1, 2, 3}}, /*BI_RLE8*/ 1);
    auto r = decodeSliceImage(std::as_bytes(std::span(rle)), "rle.bmp");
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().code, ErrorCode::Unsupported);
    auto b16 = makeBmp(2, 2, 16, false, std::vector<unsigned char>(8, 0));
    r = decodeSliceImage(std::as_bytes(std::span(b16)), "16.bmp");
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().code, ErrorCode::Unsupported);

    // A header claiming 60000 x 60000 pixels is refused before any allocation.
    auto huge = makeBmp(1, 1, 24, false, {0, 0, 0});
    put32(huge, 18, 60000);
    put32(huge, 22, 60000);
    r = decodeSliceImage(std::as_bytes(std::span(huge)), "huge.bmp", 64ull << 20);
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().code, ErrorCode::TooLarge);
    EXPECT_EQ(r.error().path, "huge.bmp");
}

TEST(SliceDecode, OversizedPngHeaderIsRefused) {
    TempDir dir;
    writeGrayPng8(dir / "small.png", 2, 2, 0);
    auto bytes = readBytes(dir / "small.png");
    // IHDR width/height at bytes 16..23 (big-endian); the CRC then mismatches, so also fix it.
    for (int i : {16, 20}) {
        bytes[std::size_t(i)] = 0x00;
        bytes[std::size_t(i + 1)] = 0x00;
        bytes[std::size_t(i + 2)] = 0xC0;
        bytes[std::size_t(i + 3)] = 0x00;
    }
    const std::uint32_t crc = std::uint32_t(crc32(0, bytes.data() + 12, 17));
    for (int b = 0; b < 4; ++b)
        bytes[std::size_t(29 + b)] = static_cast<unsigned char>(crc >> (24 - 8 * b));
    auto r = decodeSliceImage(std::as_bytes(std::span(bytes)), "big.png", 64ull << 20);
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().code, ErrorCode::TooLarge) << r.error().describe();
}

// --- the stack reader -----------------------------------------------------------------------

TEST(ImageStack, Png16BitSlicesInNaturalOrder) {
    TempDir dir;
    const int w = 4, h = 3;
    for (int k : {0, 1, 2, 10, 11}) {
        std::vector<std::uint16_t> v(std::size_t(w * h));
        for (int i = 0; i < w * h; ++i) v[std::size_t(i)] = std::uint16_t(1000 * k + i);
        writePngFile(dir / numbered("s", k, ".png"), w, h, PNG_COLOR_TYPE_GRAY, 16, v);
    }
    ReadOptions options;
    options.spacingMm = Vec3d{0.5, 0.6, 2.0};
    std::vector<double> progress;
    options.progress = [&](double f) {
        progress.push_back(f);
        return true;
    };
    auto volume = readImageStack(dir.path(), options);
    ASSERT_TRUE(volume) << volume.error().describe();
    EXPECT_EQ(volume->dims(), (Vec3i{4, 3, 5}));
    EXPECT_EQ(volume->type(), VoxelType::UInt16);
    EXPECT_EQ(volume->spacingMm(), (Vec3d{0.5, 0.6, 2.0}));
    EXPECT_EQ(volume->originMm(), (Vec3d{0, 0, 0}));
    EXPECT_EQ(volume->direction(), Mat3::identity());
    EXPECT_EQ(volume->geometry().orientationCode(), "LPS");
    EXPECT_EQ(volume->info().sourceFormat, "image-stack");
    EXPECT_EQ(volume->info().modality, "");
    const int expectedK[] = {0, 1, 2, 10, 11};
    for (int k = 0; k < 5; ++k) {
        EXPECT_EQ(volume->value(0, 0, k), 1000 * expectedK[k]);
        EXPECT_EQ(volume->value(3, 2, k), 1000 * expectedK[k] + 11);
        EXPECT_EQ(volume->value(1, 2, k), 1000 * expectedK[k] + 9);
    }
    ASSERT_EQ(progress.size(), 5u);  // once per slice, increasing, ending at 1
    EXPECT_TRUE(std::is_sorted(progress.begin(), progress.end()));
    EXPECT_DOUBLE_EQ(progress.back(), 1.0);

    // Returning false from progress cancels the read.
    ReadOptions cancelling = options;
    cancelling.progress = [](double) { return false; };
    auto cancelled = readImageStack(dir.path(), cancelling);
    ASSERT_FALSE(cancelled);
    EXPECT_EQ(cancelled.error().code, ErrorCode::Cancelled);
    EXPECT_NE(cancelled.error().message.find("cancelled"), std::string::npos);

    options.flipSlices = true;
    auto flipped = readImageStack(dir.path(), options);
    ASSERT_TRUE(flipped);
    for (int k = 0; k < 5; ++k) EXPECT_EQ(flipped->value(2, 1, k), volume->value(2, 1, 4 - k));
}

TEST(ImageStack, SameBytesOnAnyThreadCount) {
    TempDir dir;
    for (int k = 0; k < 12; ++k)
        writeGrayPng8(dir / numbered("z", k, ".png"), 7, 5, std::uint8_t(k * 13));
    ReadOptions options;
    options.spacingMm = Vec3d{1, 1, 1};
    options.threads = 1;
    auto serial = readImageStack(dir.path(), options);
    options.threads = 4;
    auto parallel = readImageStack(dir.path(), options);
    ASSERT_TRUE(serial && parallel);
    EXPECT_TRUE(std::equal(serial->bytes().begin(), serial->bytes().end(),
                           parallel->bytes().begin(), parallel->bytes().end()));
}

TEST(ImageStack, MismatchedSliceSizeNamesTheFileAndBothSizes) {
    TempDir dir;
    writeGrayPng8(dir / "a1.png", 8, 6, 0);
    writeGrayPng8(dir / "a2.png", 8, 6, 0);
    writeGrayPng8(dir / "a3.png", 8, 5, 0);  // the first offender
    writeGrayPng8(dir / "a10.png", 9, 6, 0);
    ReadOptions options;
    options.spacingMm = Vec3d{1, 1, 1};
    auto r = readImageStack(dir.path(), options);
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().code, ErrorCode::InvalidFormat);
    EXPECT_EQ(r.error().path.filename(), "a3.png");
    EXPECT_NE(r.error().message.find("8x5"), std::string::npos) << r.error().message;
    EXPECT_NE(r.error().message.find("8x6"), std::string::npos) << r.error().message;
    EXPECT_NE(r.error().message.find("a1.png"), std::string::npos) << r.error().message;
}

TEST(ImageStack, MismatchedBitDepthIsAnError) {
    TempDir dir;
    writeGrayPng8(dir / "b1.png", 4, 4, 0);
    writePngFile(dir / "b2.png", 4, 4, PNG_COLOR_TYPE_GRAY, 16,
                 std::vector<std::uint16_t>(16, 300));
    auto r = readImageStack(dir.path(), {});
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().path.filename(), "b2.png");
    EXPECT_NE(r.error().message.find("16-bit"), std::string::npos) << r.error().message;
}

TEST(ImageStack, TruncatedPngOrJpegNamesTheFile) {
    TempDir dir;
    for (int k = 1; k <= 3; ++k)
        writeGrayPng8(dir / numbered("p", k, ".png"), 64, 64, std::uint8_t(k));
    auto bytes = readBytes(dir / "p2.png");
    bytes.resize(bytes.size() / 2);
    writeBytes(dir / "p2.png", bytes);
    ReadOptions options;
    options.spacingMm = Vec3d{1, 1, 1};
    auto r = readImageStack(dir.path(), options);
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().path.filename(), "p2.png");
    EXPECT_TRUE(r.error().code == ErrorCode::Truncated ||
                r.error().code == ErrorCode::InvalidFormat)
        << r.error().describe();
    EXPECT_NE(r.error().describe().find("p2.png"), std::string::npos);

    TempDir jdir;
    for (int k = 1; k <= 3; ++k) writeJpegFile(jdir / numbered("j", k, ".jpg"), 64, 48, 40);
    bytes = readBytes(jdir / "j3.jpg");
    bytes.resize(bytes.size() * 2 / 3);
    writeBytes(jdir / "j3.jpg", bytes);
    r = readImageStack(jdir.path(), options);
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().path.filename(), "j3.jpg");
    EXPECT_EQ(r.error().code, ErrorCode::Truncated) << r.error().describe();

    // A file with an image magic number but garbage after it.
    writeBytes(jdir / "j2.jpg", {0xFF, 0xD8, 0xFF, 0x00, 0x13, 0x37});
    r = readImageStack(jdir.path(), options);
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().path.filename(), "j2.jpg");
}

TEST(ImageStack, NoSpacingWarnsAndAssumesOneMillimetre) {
    TempDir dir;
    writeGrayPng8(dir / "a.png", 3, 3, 0);
    std::vector<std::string> warnings;
    ReadOptions options;
    options.warn = [&](const std::string& w) { warnings.push_back(w); };
    auto v = readImageStack(dir.path(), options);
    ASSERT_TRUE(v) << v.error().describe();
    EXPECT_EQ(v->spacingMm(), (Vec3d{1, 1, 1}));
    ASSERT_EQ(warnings.size(), 1u);
    EXPECT_NE(warnings[0].find("no spacing given; assuming 1,1,1 mm (use --spacing X,Y,Z)"),
              std::string::npos)
        << warnings[0];
    EXPECT_EQ(warnings[0].rfind(dir.path().string(), 0), 0u) << "the warning names the input";

    warnings.clear();
    options.spacingMm = Vec3d{2, 2, 3};
    v = readImageStack(dir.path(), options);
    ASSERT_TRUE(v);
    EXPECT_TRUE(warnings.empty());

    options.spacingMm = Vec3d{2, 0, 3};
    auto bad = readImageStack(dir.path(), options);
    ASSERT_FALSE(bad);
    EXPECT_EQ(bad.error().code, ErrorCode::InvalidArgument);
}

TEST(ImageStack, Orientation) {
    TempDir dir;
    writeGrayPng8(dir / "a.png", 3, 2, 0);
    writeGrayPng8(dir / "b.png", 3, 2, 0);
    ReadOptions options;
    options.spacingMm = Vec3d{1, 1, 1};
    for (const char* bad : {"LPX", "LLS", "LRS", "PA", "LPSI", ""}) {
        if (std::string(bad).empty())
            continue;  // empty means the default
        options.stackOrientation = bad;
        auto r = readImageStack(dir.path(), options);
        ASSERT_FALSE(r) << bad;
        EXPECT_EQ(r.error().code, ErrorCode::InvalidArgument) << bad;
    }
    // "PIL": columns run to posterior (+y), rows to inferior (-z), files to the left (+x).
    options.stackOrientation = "PIL";
    auto v = readImageStack(dir.path(), options);
    ASSERT_TRUE(v) << v.error().describe();
    EXPECT_EQ(v->direction(), Mat3::fromColumns({0, 1, 0}, {0, 0, -1}, {1, 0, 0}));
    EXPECT_EQ(v->geometry().orientationCode(), "PIL");
    options.stackOrientation = "ras";
    v = readImageStack(dir.path(), options);
    ASSERT_TRUE(v);
    EXPECT_EQ(v->direction(), Mat3::fromColumns({-1, 0, 0}, {0, -1, 0}, {0, 0, 1}));
}

TEST(ImageStack, SingleImageFileIsAOneSliceStack) {
    TempDir dir;
    writeTiff16(dir / "one.tif", 3, 2, {1, 2, 3, 4, 5, 60000});
    ReadOptions options;
    options.spacingMm = Vec3d{1, 1, 1};
    auto v = open(dir / "one.tif", options);
    ASSERT_TRUE(v) << v.error().describe();
    EXPECT_EQ(v->dims(), (Vec3i{3, 2, 1}));
    EXPECT_EQ(v->type(), VoxelType::UInt16);
    EXPECT_EQ(v->value(2, 1, 0), 60000);
    EXPECT_EQ(v->info().sourceFormat, "image-stack");
}

TEST(ImageStack, RefusesVolumesAboveMaxBytesBeforeReading) {
    TempDir dir;
    for (int k = 0; k < 4; ++k) writeGrayPng8(dir / numbered("m", k, ".png"), 32, 32, 0);
    ReadOptions options;
    options.spacingMm = Vec3d{1, 1, 1};
    options.maxBytes = 32 * 32 * 3;  // three slices fit, four do not
    auto r = readImageStack(dir.path(), options);
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().code, ErrorCode::TooLarge);
}

TEST(ImageStack, MissingInput) {
    TempDir dir;
    auto r = readImageStack(dir / "nope", {});
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().code, ErrorCode::NotFound);
    r = readImageStack(dir.path(), {});  // empty folder
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().code, ErrorCode::NotFound);
}

}  // namespace
}  // namespace lucent::io
