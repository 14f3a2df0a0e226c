// DICOM MONOCHROME1 (PS3.3 C.7.6.3.1.2, C.11.1): the modality rescale gives the physical values
// from the stored values unchanged; "minimum is white" is a display instruction, carried as
// VolumeInfo::displayInverted. The oracles are computed here from the stored values.
#include <gtest/gtest.h>
#include <lucent/io/dicom.h>
#include <lucent/io/open.h>

#include <cstring>
#include <fstream>
#include <iterator>

#include "support/dicom_slice_bytes.h"
#include "support/test_support.h"

namespace lucent::io {
namespace {

namespace fs = std::filesystem;

constexpr int kSide = 4;
constexpr int kSlices = 3;

// Stored value of voxel (i, j, k): a ramp, with the 12-bit maximum at (1,1,1) and 0 at (2,2,0).
std::uint16_t storedAt(int i, int j, int k) {
    if (i == 1 && j == 1 && k == 1)
        return 4095;
    if (i == 2 && j == 2 && k == 0)
        return 0;
    return std::uint16_t(500 + i + 4 * j + 16 * k);
}

// A MONOCHROME1 (or other photometric) series, slope 2, intercept -1024, 1 mm apart along z.
void writeSeries(const fs::path& dir,
                 const std::string& photometricOfSlice1 = "MONOCHROME1",
                 const std::string& photometric = "MONOCHROME1") {
    for (int k = 0; k < kSlices; ++k) {
        test::DicomSliceSpec s;
        s.rows = s.columns = kSide;
        s.photometric = k == 1 ? photometricOfSlice1 : photometric;
        s.slope = 2;
        s.intercept = -1024;
        s.position = {0, 0, double(k)};
        s.instance = k + 1;
        for (int j = 0; j < kSide; ++j)
            for (int i = 0; i < kSide; ++i) s.stored.push_back(storedAt(i, j, k));
        test::writeDicomSlice(dir / ("slice" + std::to_string(k) + ".dcm"), s);
    }
}

TEST(Monochrome1, ValuesAreTheRescaleOfTheStoredValues) {
    test::TempDir tmp;
    writeSeries(tmp.path());
    auto volume = readDicom(tmp.path());
    ASSERT_TRUE(volume) << volume.error().describe();
    ASSERT_EQ(volume->dims(), (Vec3i{kSide, kSide, kSlices}));
    for (int k = 0; k < kSlices; ++k)
        for (int j = 0; j < kSide; ++j)
            for (int i = 0; i < kSide; ++i)
                ASSERT_EQ(volume->value(i, j, k), 2.0 * storedAt(i, j, k) - 1024)
                    << i << "," << j << "," << k;
    EXPECT_EQ(volume->value(1, 1, 1), 7166);  // the marker keeps its value: 2 * 4095 - 1024
    EXPECT_EQ(volume->value(2, 2, 0), -1024);
    EXPECT_TRUE(volume->info().displayInverted);
    EXPECT_EQ(volume->info().photometric, "MONOCHROME1");
}

TEST(Monochrome1, SameValuesAsMonochrome2OnlyTheDisplayFlagDiffers) {
    test::TempDir one, two;
    writeSeries(one.path());
    writeSeries(two.path(), "MONOCHROME2", "MONOCHROME2");
    auto a = readDicom(one.path());
    auto b = readDicom(two.path());
    ASSERT_TRUE(a && b);
    ASSERT_EQ(a->bytes().size(), b->bytes().size());
    EXPECT_EQ(std::memcmp(a->bytes().data(), b->bytes().data(), a->bytes().size()), 0);
    EXPECT_FALSE(b->info().displayInverted);
    EXPECT_EQ(b->info().photometric, "MONOCHROME2");
}

TEST(Monochrome1, SingleFileKeepsValuesAndFlag) {
    test::TempDir tmp;
    writeSeries(tmp.path());
    io::ReadOptions onlyThisFile;  // not the series it belongs to
    onlyThisFile.singleFile = true;
    auto volume = open(tmp / "slice1.dcm", onlyThisFile);
    ASSERT_TRUE(volume) << volume.error().describe();
    EXPECT_EQ(volume->value(1, 1, 0), 7166);
    EXPECT_TRUE(volume->info().displayInverted);
}

TEST(Monochrome1, MixedWithMonochrome2InOneSeriesIsRefusedNamingTheFiles) {
    test::TempDir tmp;
    writeSeries(tmp.path(), "MONOCHROME2");
    auto volume = readDicom(tmp.path());
    ASSERT_FALSE(volume);
    EXPECT_EQ(volume.error().code, ErrorCode::Unsupported);
    EXPECT_NE(volume.error().message.find("MONOCHROME1 and MONOCHROME2"), std::string::npos)
        << volume.error().message;
    EXPECT_NE(volume.error().message.find("slice1.dcm"), std::string::npos)
        << volume.error().message;
}

// The shared CR images (pydicom's dicomdirtests) are MONOCHROME1, 16x16, 12 of 16 bits,
// RescaleSlope 0.684, RescaleIntercept 200, PixelData the last element of the file.
TEST(Monochrome1, SharedCrImagesReadAsTheStandardSays) {
    LUCENT_REQUIRE_DATA(dir, "dicom_robustness/pydicom_test_files/dicomdirtests/77654033");
    for (const char* name : {"CR1/6154", "CR2/6247", "CR3/6278"}) {
        const fs::path file = dir / name;
        std::ifstream in(file, std::ios::binary);
        const std::string bytes((std::istreambuf_iterator<char>(in)),
                                std::istreambuf_iterator<char>());
        ASSERT_NE(bytes.find("MONOCHROME1"), std::string::npos) << name;
        ASSERT_NE(bytes.find(std::string("DS\x06\x00"
                                         "0.684",
                                         9)),
                  std::string::npos)
            << name;
        ASSERT_NE(bytes.find(std::string("DS\x04\x00"
                                         "200 ",
                                         8)),
                  std::string::npos)
            << name;
        constexpr std::size_t kPixels = 16 * 16;
        ASSERT_EQ(bytes.compare(bytes.size() - 2 * kPixels - 12, 8,
                                std::string("\xe0\x7f\x10\x00OW\0\0", 8)),
                  0)
            << name;
        auto volume = readDicom(file);
        ASSERT_TRUE(volume) << volume.error().describe();
        ASSERT_EQ(volume->dims(), (Vec3i{16, 16, 1}));
        EXPECT_TRUE(volume->info().displayInverted) << name;
        const char* pixels = bytes.data() + bytes.size() - 2 * kPixels;
        for (std::size_t p = 0; p < kPixels; ++p) {
            const unsigned stored = (unsigned(std::uint8_t(pixels[2 * p])) |
                                     unsigned(std::uint8_t(pixels[2 * p + 1])) << 8) &
                                    0x0fffu;
            const double expected = float(stored * 0.684 + 200);
            ASSERT_NEAR(volume->value(std::int64_t(p % 16), std::int64_t(p / 16), 0), expected,
                        1e-3)
                << name << " pixel " << p;
        }
    }
}

}  // namespace
}  // namespace lucent::io
