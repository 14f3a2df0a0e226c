// Raw reader: dims/type/byte order/header/spacing from the options.
#include <gtest/gtest.h>
#include <lucent/io/raw.h>

#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "support/test_support.h"

namespace lucent::io {
namespace {

namespace fs = std::filesystem;

fs::path writeBytes(const fs::path& path, const std::vector<unsigned char>& bytes) {
    std::ofstream(path, std::ios::binary)
        .write(reinterpret_cast<const char*>(bytes.data()),
               static_cast<std::streamsize>(bytes.size()));
    return path;
}

ReadOptions rawOptions(Vec3i dims, VoxelType type, Endian endian) {
    ReadOptions o;
    o.rawDims = dims;
    o.rawType = type;
    o.rawEndian = endian;
    o.spacingMm = Vec3d{1, 1, 1};
    return o;
}

TEST(RawReader, HeadsqQuarterSliceIsLittleEndianInt16) {
    LUCENT_REQUIRE_DATA(path, "headsq_vtk/quarter.1");
    ReadOptions o = rawOptions({64, 64, 1}, VoxelType::Int16, Endian::Little);
    o.spacingMm = Vec3d{3.2, 3.2, 1.5};
    auto r = readRaw(path, o);
    ASSERT_TRUE(r) << r.error().describe();
    EXPECT_EQ(r->dims(), Vec3i(64, 64, 1));
    EXPECT_EQ(r->spacingMm(), Vec3d(3.2, 3.2, 1.5));
    EXPECT_EQ(r->info().sourceFormat, "raw");
    // SOURCES.md: the whole volume lies in 0 .. 3926.
    const auto range = r->range();
    EXPECT_GE(range.min, 0);
    EXPECT_LE(range.max, 3926);
    EXPECT_GT(range.max, 0);
    EXPECT_EQ(r->originMm(), Vec3d(0, 0, 0));
    EXPECT_EQ(r->direction(), Mat3::identity());
}

TEST(RawReader, CtHeadIsBigEndian) {
    LUCENT_REQUIRE_DATA(path, "cthead_stanford_raw/CThead.1");
    auto big = readRaw(path, rawOptions({256, 256, 1}, VoxelType::Int16, Endian::Big));
    ASSERT_TRUE(big) << big.error().describe();
    // SOURCES.md: 0 .. 3272 read big-endian; noise (-32768 .. 32524) read little-endian.
    EXPECT_GE(big->range().min, 0);
    EXPECT_LE(big->range().max, 3272);
    auto little = readRaw(path, rawOptions({256, 256, 1}, VoxelType::Int16, Endian::Little));
    ASSERT_TRUE(little) << little.error().describe();
    EXPECT_TRUE(little->range().min < 0 || little->range().max > 3272);
}

TEST(RawReader, HeaderBytesByteOrderAndTypes) {
    test::TempDir dir;
    // 4 junk header bytes, then 2x1x1 uint16 big-endian 0x0102, 0xfffe.
    const auto path = writeBytes(dir / "v.raw", {9, 9, 9, 9, 0x01, 0x02, 0xff, 0xfe});
    ReadOptions o = rawOptions({2, 1, 1}, VoxelType::UInt16, Endian::Big);
    o.rawHeaderBytes = 4;
    auto r = readRaw(path, o);
    ASSERT_TRUE(r) << r.error().describe();
    EXPECT_EQ(r->value(0, 0, 0), 0x0102);
    EXPECT_EQ(r->value(1, 0, 0), 0xfffe);
    o.rawEndian = Endian::Little;
    auto l = readRaw(path, o);
    ASSERT_TRUE(l);
    EXPECT_EQ(l->value(0, 0, 0), 0x0201);

    float f = -2.5f;
    std::vector<unsigned char> fb(4);
    std::memcpy(fb.data(), &f, 4);
    if (std::endian::native == std::endian::big)
        std::reverse(fb.begin(), fb.end());
    auto fr = readRaw(writeBytes(dir / "f.raw", fb),
                      rawOptions({1, 1, 1}, VoxelType::Float32, Endian::Little));
    ASSERT_TRUE(fr) << fr.error().describe();
    EXPECT_EQ(fr->value(0, 0, 0), -2.5);
}

TEST(RawReader, ShortFileIsTruncatedWithBothSizes) {
    test::TempDir dir;
    const auto path = writeBytes(dir / "short.raw", std::vector<unsigned char>(100, 1));
    auto r = readRaw(path, rawOptions({10, 10, 1}, VoxelType::Int16, Endian::Little));
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().code, ErrorCode::Truncated);
    const std::string msg = r.error().describe();
    EXPECT_NE(msg.find("100"), std::string::npos) << msg;
    EXPECT_NE(msg.find("200"), std::string::npos) << msg;
    EXPECT_NE(msg.find("short.raw"), std::string::npos) << msg;
}

TEST(RawReader, LongerFileAndMissingSpacingWarn) {
    test::TempDir dir;
    const auto path = writeBytes(dir / "long.raw", std::vector<unsigned char>(10, 3));
    ReadOptions o = rawOptions({2, 2, 2}, VoxelType::UInt8, Endian::Little);
    o.spacingMm.reset();
    std::vector<std::string> warnings;
    o.warn = [&](const std::string& w) { warnings.push_back(w); };
    auto r = readRaw(path, o);
    ASSERT_TRUE(r) << r.error().describe();
    EXPECT_EQ(r->spacingMm(), Vec3d(1, 1, 1));
    ASSERT_EQ(warnings.size(), 2u);
    EXPECT_NE(warnings[0].find("spacing"), std::string::npos);
    EXPECT_NE(warnings[1].find("2 more"), std::string::npos) << warnings[1];
}

TEST(RawReader, BadOptionsAreRefused) {
    test::TempDir dir;
    const auto path = writeBytes(dir / "x.raw", std::vector<unsigned char>(8, 0));
    ReadOptions none;
    auto a = readRaw(path, none);
    ASSERT_FALSE(a);
    EXPECT_EQ(a.error().code, ErrorCode::InvalidArgument);
    auto zero = readRaw(path, rawOptions({0, 2, 2}, VoxelType::UInt8, Endian::Little));
    ASSERT_FALSE(zero);
    EXPECT_EQ(zero.error().code, ErrorCode::InvalidFormat);
    ReadOptions huge = rawOptions({1 << 20, 1 << 20, 1 << 20}, VoxelType::Float32, Endian::Little);
    auto big = readRaw(path, huge);
    ASSERT_FALSE(big);
    EXPECT_EQ(big.error().code, ErrorCode::TooLarge);
    auto missing =
        readRaw(dir / "nope.raw", rawOptions({2, 2, 2}, VoxelType::UInt8, Endian::Little));
    ASSERT_FALSE(missing);
    EXPECT_EQ(missing.error().code, ErrorCode::NotFound);
}

}  // namespace
}  // namespace lucent::io
