// Image stacks and DICOM series that used to give silently wrong volumes: a broken slice file
// dropped (spacing compressed), a multi-page TIFF read as one slice, a stray DICOM file taking
// over an image folder, a DICOM slice without PixelData, a shear the resampling cannot hold.
// Every case now refuses or warns naming the file. Fixtures are written here.
#include <gtest/gtest.h>
#include <lucent/io/dicom.h>
#include <lucent/io/image_stack.h>
#include <lucent/io/open.h>
#include <lucent/io/png_writer.h>
#include <tiffio.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "support/dicom_slice_bytes.h"
#include "support/test_support.h"

namespace lucent::io {
namespace {

namespace fs = std::filesystem;
using test::TempDir;

void writeGrayPng(const fs::path& path, std::uint8_t value, int side = 4) {
    std::vector<std::uint8_t> pixels(std::size_t(side * side), value);
    ASSERT_TRUE(writePng(path, side, side, 1, pixels));
}

// A TIFF of `pages` 8-bit 4x4 pages, page p filled with 10 * (p + 1).
void writeMultiPageTiff(const fs::path& path, int pages) {
    TIFF* tif = TIFFOpen(path.c_str(), "w");
    ASSERT_NE(tif, nullptr);
    for (int p = 0; p < pages; ++p) {
        TIFFSetField(tif, TIFFTAG_IMAGEWIDTH, 4u);
        TIFFSetField(tif, TIFFTAG_IMAGELENGTH, 4u);
        TIFFSetField(tif, TIFFTAG_BITSPERSAMPLE, 8);
        TIFFSetField(tif, TIFFTAG_SAMPLESPERPIXEL, 1);
        TIFFSetField(tif, TIFFTAG_PHOTOMETRIC, PHOTOMETRIC_MINISBLACK);
        TIFFSetField(tif, TIFFTAG_PLANARCONFIG, PLANARCONFIG_CONTIG);
        TIFFSetField(tif, TIFFTAG_ROWSPERSTRIP, 4u);
        TIFFSetField(tif, TIFFTAG_SUBFILETYPE, FILETYPE_PAGE);
        TIFFSetField(tif, TIFFTAG_PAGENUMBER, p, pages);
        std::vector<unsigned char> row(4, static_cast<unsigned char>(10 * (p + 1)));
        for (std::uint32_t y = 0; y < 4; ++y) TIFFWriteScanline(tif, row.data(), y, 0);
        TIFFWriteDirectory(tif);
    }
    TIFFClose(tif);
}

struct Warnings {
    std::vector<std::string> lines;
    ReadOptions options() {
        ReadOptions o;
        o.spacingMm = Vec3d{1, 1, 1};
        o.warn = [this](const std::string& w) { lines.push_back(w); };
        return o;
    }
    bool any(const std::string& a, const std::string& b = "") const {
        for (const auto& w : lines) {
            if (w.find(a) != std::string::npos && w.find(b) != std::string::npos)
                return true;
        }
        return false;
    }
};

// --- a broken file among the slices --------------------------------------------------------

TEST(StackSafety, ZeroByteJpegInTheMiddleIsRefusedNamingIt) {
    TempDir dir;
    writeGrayPng(dir / "s0.png", 10);
    std::ofstream(dir / "s1.jpg").flush();  // zero bytes
    writeGrayPng(dir / "s2.png", 30);
    for (auto result : {readImageStack(dir.path()), open(dir.path())}) {
        ASSERT_FALSE(result);
        EXPECT_EQ(result.error().code, ErrorCode::InvalidFormat);
        EXPECT_EQ(result.error().path, dir / "s1.jpg");
        EXPECT_NE(result.error().message.find("empty file"), std::string::npos)
            << result.error().message;
    }
}

TEST(StackSafety, UndecodableJpegIsRefusedNamingIt) {
    TempDir dir;
    writeGrayPng(dir / "s0.png", 10);
    std::ofstream(dir / "s1.jpg") << "this is not a JPEG at all";
    writeGrayPng(dir / "s2.png", 30);
    auto result = readImageStack(dir.path());
    ASSERT_FALSE(result);
    EXPECT_EQ(result.error().path, dir / "s1.jpg");

    // JPEG magic, then garbage: the decoder fails and names the file.
    std::ofstream(dir / "s1.jpg", std::ios::binary) << std::string("\xFF\xD8\xFF\xE0garbage", 11);
    result = readImageStack(dir.path());
    ASSERT_FALSE(result);
    EXPECT_EQ(result.error().path, dir / "s1.jpg");
}

TEST(StackSafety, ZeroByteImagesOnlyFolderSaysWhatIsWrong) {
    TempDir dir;
    std::ofstream(dir / "a.jpg").flush();
    std::ofstream(dir / "b.jpg").flush();
    auto result = open(dir.path());
    ASSERT_FALSE(result);
    EXPECT_NE(result.error().message.find("empty file"), std::string::npos)
        << result.error().describe();
}

// --- multi-page TIFF -----------------------------------------------------------------------

TEST(StackSafety, SingleMultiPageTiffReadsEveryPageAsASlice) {
    TempDir dir;
    writeMultiPageTiff(dir / "stack.tif", 3);
    Warnings w;
    auto volume = open(dir / "stack.tif", w.options());
    ASSERT_TRUE(volume) << volume.error().describe();
    ASSERT_EQ(volume->dims(), (Vec3i{4, 4, 3}));
    for (int k = 0; k < 3; ++k) EXPECT_EQ(volume->value(2, 1, k), 10.0 * (k + 1)) << k;

    ReadOptions flipped = w.options();
    flipped.flipSlices = true;
    auto reversed = open(dir / "stack.tif", flipped);
    ASSERT_TRUE(reversed) << reversed.error().describe();
    for (int k = 0; k < 3; ++k) EXPECT_EQ(reversed->value(2, 1, k), 10.0 * (3 - k)) << k;
}

TEST(StackSafety, MultiPageTiffAmongSingleImagesIsRefusedNamingIt) {
    TempDir dir;
    writeGrayPng(dir / "s0.png", 10);
    writeMultiPageTiff(dir / "s1.tif", 2);
    writeGrayPng(dir / "s2.png", 30);
    auto result = readImageStack(dir.path());
    ASSERT_FALSE(result);
    EXPECT_EQ(result.error().path, dir / "s1.tif");
    EXPECT_NE(result.error().message.find("multi-page"), std::string::npos)
        << result.error().message;

    TempDir first;  // the multi-page file sorts first
    writeMultiPageTiff(first / "a.tif", 2);
    writeGrayPng(first / "b.png", 30);
    result = readImageStack(first.path());
    ASSERT_FALSE(result);
    EXPECT_EQ(result.error().path, first / "a.tif");
}

// --- DICOM and images in one folder --------------------------------------------------------

test::DicomSliceSpec sliceAt(int k) {
    test::DicomSliceSpec s;
    s.position = {0, 0, double(k)};
    s.instance = k + 1;
    s.stored.assign(16, std::uint16_t(100 * (k + 1)));
    return s;
}

TEST(StackSafety, StrayDicomInAnImageFolderIsIgnoredWithAWarning) {
    TempDir dir;
    for (int k = 0; k < 3; ++k)
        writeGrayPng(dir / ("s" + std::to_string(k) + ".png"), std::uint8_t(10 * (k + 1)));
    test::writeDicomSlice(dir / "stray.dcm", sliceAt(0));
    Warnings w;
    auto volume = open(dir.path(), w.options());
    ASSERT_TRUE(volume) << volume.error().describe();
    EXPECT_EQ(volume->info().sourceFormat, "image-stack");
    EXPECT_EQ(volume->dims().z, 3);
    EXPECT_TRUE(w.any("ignoring the DICOM files", "stray.dcm"));
}

TEST(StackSafety, StrayImageInADicomFolderIsIgnoredWithAWarning) {
    TempDir dir;
    for (int k = 0; k < 3; ++k)
        test::writeDicomSlice(dir / ("s" + std::to_string(k) + ".dcm"), sliceAt(k));
    writeGrayPng(dir / "preview.png", 10);
    Warnings w;
    auto volume = open(dir.path(), w.options());
    ASSERT_TRUE(volume) << volume.error().describe();
    EXPECT_EQ(volume->info().sourceFormat, "dicom");
    EXPECT_EQ(volume->dims().z, 3);
    EXPECT_TRUE(w.any("ignoring the images", "preview.png"));
}

TEST(StackSafety, AsManyDicomFilesAsImagesIsRefused) {
    TempDir dir;
    writeGrayPng(dir / "s0.png", 10);
    test::writeDicomSlice(dir / "s1.dcm", sliceAt(0));
    auto result = open(dir.path());
    ASSERT_FALSE(result);
    EXPECT_EQ(result.error().code, ErrorCode::InvalidFormat);
    EXPECT_NE(result.error().message.find("1 DICOM file(s) and 1 slice image(s)"),
              std::string::npos)
        << result.error().message;
}

// --- DICOM series ----------------------------------------------------------------------------

TEST(StackSafety, DicomSliceWithoutPixelDataIsNamedInAWarning) {
    TempDir dir;
    for (int k = 0; k < 4; ++k) {
        test::DicomSliceSpec s = sliceAt(k);
        s.pixelData = k != 2;
        test::writeDicomSlice(dir / ("s" + std::to_string(k) + ".dcm"), s);
    }
    Warnings w;
    auto volume = readDicom(dir.path(), w.options());
    ASSERT_TRUE(volume) << volume.error().describe();
    EXPECT_TRUE(w.any("without PixelData", "s2.dcm")) << (w.lines.empty() ? "" : w.lines.front());
}

// Slices 1 mm apart along the normal and shifted along the column direction by tan(deg) mm
// per slice, on a 16x16 grid of 1 mm pixels.
void writeShearedSeries(const fs::path& dir, double deg, int slices) {
    for (int k = 0; k < slices; ++k) {
        test::DicomSliceSpec s;
        s.rows = s.columns = 16;
        s.position = {0, k * std::tan(deg * M_PI / 180), double(k)};
        s.instance = k + 1;
        s.stored.assign(256, 100);
        s.stored[8 * 16 + 8] = 2000;
        test::writeDicomSlice(dir / ("s" + std::to_string(k) + ".dcm"), s);
    }
}

TEST(StackSafety, ShearBeyondTheLimitIsRefused) {
    TempDir dir;
    writeShearedSeries(dir.path(), 84, 4);
    auto result = readDicom(dir.path());
    ASSERT_FALSE(result);
    EXPECT_EQ(result.error().code, ErrorCode::Unsupported);
    EXPECT_NE(result.error().message.find("sheared by 84.0 deg"), std::string::npos)
        << result.error().message;
}

TEST(StackSafety, GantryTiltWithinTheLimitIsResampledWithAWarning) {
    TempDir dir;
    writeShearedSeries(dir.path(), 18, 4);
    Warnings w;
    auto volume = readDicom(dir.path(), w.options());
    ASSERT_TRUE(volume) << volume.error().describe();
    EXPECT_TRUE(w.any("gantry tilt 18.0 deg"));
    EXPECT_GT(volume->range().max, 1000);  // the marker survives the resampling
}

}  // namespace
}  // namespace lucent::io
