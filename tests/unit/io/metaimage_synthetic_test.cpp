// MetaImage reader on tiny files written by the tests: the TransformMatrix convention, byte
// order, compression, HeaderSize, detached files, modality, and one test per malformation.
#include <gtest/gtest.h>
#include <lucent/io/metaimage.h>
#include <lucent/io/open.h>
#include <support/test_support.h>
#include <zlib.h>

#include <cstdint>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

namespace lucent {
namespace {

namespace fs = std::filesystem;

std::vector<std::byte> bytesOf(const std::string& s) {
    std::vector<std::byte> out(s.size());
    std::memcpy(out.data(), s.data(), s.size());
    return out;
}

std::string zlibOf(const std::string& data) {
    uLongf size = compressBound(static_cast<uLong>(data.size()));
    std::string out(size, '\0');
    compress(reinterpret_cast<Bytef*>(out.data()), &size,
             reinterpret_cast<const Bytef*>(data.data()), static_cast<uLong>(data.size()));
    out.resize(size);
    return out;
}

void writeText(const fs::path& p, const std::string& s) {
    std::ofstream(p, std::ios::binary).write(s.data(), static_cast<std::streamsize>(s.size()));
}

Result<Volume> readText(const std::string& file,
                        const fs::path& path = "mem.mha",
                        const io::ReadOptions& options = {}) {
    return io::readMetaImageBytes(bytesOf(file), options, path);
}

std::string header(const std::string& type,
                   const std::string& extra = "",
                   const std::string& dims = "2 2 2") {
    return "ObjectType = Image\nNDims = 3\nDimSize = " + dims + "\nElementType = " + type + "\n" +
           extra + "ElementDataFile = LOCAL\n";
}

TEST(MetaImageSynthetic, LooksLikeMetaImage) {
    EXPECT_TRUE(io::looksLikeMetaImage(bytesOf("ObjectType = Image\nNDims = 3\n")));
    EXPECT_TRUE(io::looksLikeMetaImage(bytesOf("\n  NDims=3\n")));
    EXPECT_TRUE(io::looksLikeMetaImage(bytesOf("DimSize =  147 106  104\n")));
    EXPECT_FALSE(io::looksLikeMetaImage(bytesOf("NRRD0004\n")));
    EXPECT_FALSE(io::looksLikeMetaImage(bytesOf("Colour = red\n")));
    EXPECT_FALSE(io::looksLikeMetaImage(bytesOf("")));
}

TEST(MetaImageSynthetic, TransformMatrixRowsAreAxisDirections) {
    // itk::MetaImageIO reads TransformMatrix[ii * 3 + jj] as component jj of axis ii: the first
    // three numbers are the world direction of the i axis.
    auto v = readText(header("MET_UCHAR",
                             "TransformMatrix = 0 1 0 -1 0 0 0 0 1\nElementSpacing = 2 3 4\n"
                             "Offset = 1 2 3\n") +
                      std::string(8, '\0'));
    ASSERT_TRUE(v) << v.error().describe();
    const Vec3d origin{1, 2, 3};
    const Vec3d iStep = v->worldFromIndex().apply({1, 0, 0}) - origin;
    const Vec3d jStep = v->worldFromIndex().apply({0, 1, 0}) - origin;
    const Vec3d kStep = v->worldFromIndex().apply({0, 0, 1}) - origin;
    EXPECT_NEAR(iStep.x, 0, 1e-12);
    EXPECT_NEAR(iStep.y, 2, 1e-12);
    EXPECT_NEAR(jStep.x, -3, 1e-12);
    EXPECT_NEAR(jStep.y, 0, 1e-12);
    EXPECT_NEAR(kStep.z, 4, 1e-12);
    EXPECT_EQ(v->originMm(), origin);
}

TEST(MetaImageSynthetic, OddWhitespaceUnknownKeysAndModality) {
    auto v = readText(
        "ObjectType = Image\nNDims = 3\nDimSize =  2   2\t 2   \nElementType=MET_UCHAR\n"
        "Seq_Frame0000_ImageStatus = OK\nUltrasoundImageOrientation = MFA\nModality = MET_MOD_US\n"
        "ElementDataFile = LOCAL\n" +
        std::string(8, '\4'));
    ASSERT_TRUE(v) << v.error().describe();
    EXPECT_EQ(v->dims(), (Vec3i{2, 2, 2}));
    EXPECT_EQ(v->info().modality, "US");
    EXPECT_EQ(v->value(1, 1, 1), 4);
}

TEST(MetaImageSynthetic, TypesAndByteOrder) {
    std::string be;
    for (const int value : {1, -2, 300, 4, 5, 6, 7, -32768}) {
        const auto s = static_cast<std::int16_t>(value);
        be += static_cast<char>((static_cast<std::uint16_t>(s) >> 8) & 0xff);
        be += static_cast<char>(static_cast<std::uint16_t>(s) & 0xff);
    }
    auto v = readText(header("MET_SHORT", "ElementByteOrderMSB = True\n") + be);
    ASSERT_TRUE(v) << v.error().describe();
    EXPECT_EQ(v->type(), VoxelType::Int16);
    EXPECT_EQ(v->value(1, 0, 0), -2);
    EXPECT_EQ(v->value(0, 1, 0), 300);
    EXPECT_EQ(v->value(1, 1, 1), -32768);

    std::vector<double> d = {0.5, 1, 2, 3, 4, 5, 6, -7.25};
    std::string raw(sizeof(double) * d.size(), '\0');
    std::memcpy(raw.data(), d.data(), raw.size());
    auto dv = readText(header("MET_DOUBLE") + raw);
    ASSERT_TRUE(dv) << dv.error().describe();
    EXPECT_EQ(dv->type(), VoxelType::Float32);
    EXPECT_EQ(dv->value(1, 1, 1), -7.25);

    std::vector<std::int32_t> i = {0, 1, 2, 3, 4, 5, 6, 65535};
    std::string iraw(sizeof(std::int32_t) * i.size(), '\0');
    std::memcpy(iraw.data(), i.data(), iraw.size());
    auto iv = readText(header("MET_INT") + iraw);
    ASSERT_TRUE(iv) << iv.error().describe();
    EXPECT_EQ(iv->type(), VoxelType::UInt16);
    EXPECT_EQ(iv->value(1, 1, 1), 65535);

    auto cv = readText(header("MET_CHAR") + std::string(7, '\0') + "\xff");
    ASSERT_TRUE(cv);
    EXPECT_EQ(cv->type(), VoxelType::Int16);
    EXPECT_EQ(cv->value(1, 1, 1), -1);
}

TEST(MetaImageSynthetic, CompressedLocalIgnoresExtraOutput) {
    const std::string payload = std::string("\1\2\3\4\5\6\7\10") + std::string(1000, '\11');
    const std::string z = zlibOf(payload);
    auto v = readText(header("MET_UCHAR", "CompressedData = True\nCompressedDataSize = " +
                                              std::to_string(z.size()) + "\n") +
                      z);
    ASSERT_TRUE(v) << v.error().describe();
    EXPECT_EQ(v->value(0, 0, 0), 1);
    EXPECT_EQ(v->value(1, 1, 1), 8);
}

TEST(MetaImageSynthetic, DetachedHeaderSizeAndPattern) {
    test::TempDir dir;
    writeText(dir / "d.bin", "HEADERJUNK" + std::string(8, '\5'));
    writeText(dir / "a.mhd",
              "NDims = 3\nDimSize = 2 2 2\nElementType = MET_UCHAR\nHeaderSize = 10\n"
              "ElementDataFile = d.bin\n");
    auto skip = io::open(dir / "a.mhd");
    ASSERT_TRUE(skip) << skip.error().describe();
    EXPECT_EQ(skip->value(0, 0, 0), 5);

    writeText(dir / "b.mhd",
              "NDims = 3\nDimSize = 2 2 2\nElementType = MET_UCHAR\nHeaderSize = -1\n"
              "ElementDataFile = d.bin\n");
    auto last = io::readMetaImage(dir / "b.mhd");
    ASSERT_TRUE(last) << last.error().describe();
    EXPECT_EQ(last->value(1, 1, 1), 5);

    writeText(dir / "img_01.raw", std::string(4, '\1'));
    writeText(dir / "img_02.raw", std::string(4, '\2'));
    writeText(dir / "c.mhd",
              "NDims = 3\nDimSize = 2 2 2\nElementType = MET_UCHAR\n"
              "ElementDataFile = img_%02d.raw 1 2 1 2D\n");
    auto pattern = io::readMetaImage(dir / "c.mhd");
    ASSERT_TRUE(pattern) << pattern.error().describe();
    EXPECT_EQ(pattern->value(0, 0, 0), 1);
    EXPECT_EQ(pattern->value(0, 0, 1), 2);
}

// --- malformed input

void expectError(const Result<Volume>& r, ErrorCode code, const std::string& needle) {
    ASSERT_FALSE(r) << "expected " << toString(code);
    EXPECT_EQ(r.error().code, code) << r.error().describe();
    EXPECT_NE(r.error().describe().find(needle), std::string::npos) << r.error().describe();
    EXPECT_EQ(r.error().describe().find('\n'), std::string::npos) << "one line";
}

TEST(MetaImageMalformed, TruncatedData) {
    expectError(readText(header("MET_USHORT") + std::string(15, '\0')), ErrorCode::Truncated,
                "mem.mha");
    std::string z = zlibOf(std::string(8, '\1'));
    expectError(
        readText(header("MET_UCHAR", "CompressedData = True\n") + z.substr(0, z.size() / 2)),
        ErrorCode::Truncated, "mem.mha");
    expectError(
        readText(header("MET_UCHAR", "CompressedData = True\nCompressedDataSize = 500\n") + z),
        ErrorCode::Truncated, "CompressedDataSize");
}

TEST(MetaImageMalformed, MissingKeys) {
    expectError(readText("NDims = 3\nElementType = MET_UCHAR\nElementDataFile = LOCAL\n" +
                         std::string(8, '\0')),
                ErrorCode::InvalidFormat, "DimSize");
    expectError(
        readText("NDims = 3\nDimSize = 2 2 2\nElementDataFile = LOCAL\n" + std::string(8, '\0')),
        ErrorCode::InvalidFormat, "ElementType");
    expectError(readText("NDims = 3\nDimSize = 2 2 2\nElementType = MET_UCHAR\n"),
                ErrorCode::InvalidFormat, "ElementDataFile");
}

TEST(MetaImageMalformed, BadDimsAndSpacing) {
    expectError(readText(header("MET_UCHAR", "", "0 5 5")), ErrorCode::InvalidFormat, "positive");
    expectError(readText(header("MET_UCHAR", "", "2 2")), ErrorCode::InvalidFormat, "DimSize");
    for (const char* spacing : {"1 nan 1", "1 0 1", "1 -1 1", "1 inf 1"}) {
        expectError(
            readText(header("MET_UCHAR", std::string("ElementSpacing = ") + spacing + "\n") +
                     std::string(8, '\0')),
            ErrorCode::InvalidFormat, "ElementSpacing");
    }
    expectError(readText(header("MET_UCHAR", "TransformMatrix = 1 0 0 1 0 0 0 0 1\n") +
                         std::string(8, '\0')),
                ErrorCode::InvalidFormat, "parallel");
}

TEST(MetaImageMalformed, HugeDimSizeRefusedBeforeAllocating) {
    expectError(readText(header("MET_FLOAT", "", "100000 100000 100000")), ErrorCode::TooLarge,
                "memory limit");
    // A small header whose compressed data would expand far beyond the limit.
    io::ReadOptions small;
    small.maxBytes = 1 << 20;
    expectError(readText(header("MET_UCHAR", "CompressedData = True\n", "1024 1024 2") +
                             zlibOf(std::string(1, 'x')),
                         "mem.mha", small),
                ErrorCode::TooLarge, "mem.mha");
}

TEST(MetaImageMalformed, UnsupportedFeatures) {
    expectError(
        readText(header("MET_UCHAR", "ElementNumberOfChannels = 3\n") + std::string(24, '\0')),
        ErrorCode::Unsupported, "ElementNumberOfChannels");
    expectError(readText(header("MET_UCHAR_ARRAY") + std::string(8, '\0')), ErrorCode::Unsupported,
                "ElementType");
    expectError(readText(header("MET_UCHAR", "BinaryData = False\n")), ErrorCode::Unsupported,
                "ASCII");
    expectError(readText("ObjectType = Transform\nNDims = 3\nElementDataFile = LOCAL\n"),
                ErrorCode::Unsupported, "ObjectType");
    expectError(readText(header("MET_BOGUS")), ErrorCode::InvalidFormat, "MET_BOGUS");
}

TEST(MetaImageMalformed, DetachedFilesMissingNamed) {
    test::TempDir dir;
    writeText(dir / "x.mhd",
              "NDims = 3\nDimSize = 2 2 2\nElementType = MET_UCHAR\nElementDataFile = gone.raw\n");
    expectError(io::readMetaImage(dir / "x.mhd"), ErrorCode::NotFound, "gone.raw");
    writeText(dir / "s1", std::string(4, '\0'));
    writeText(dir / "y.mhd",
              "NDims = 3\nDimSize = 2 2 2\nElementType = MET_UCHAR\nElementDataFile = LIST 2D\n"
              "s1\ns2\n");
    expectError(io::readMetaImage(dir / "y.mhd"), ErrorCode::NotFound, "s2");
    writeText(dir / "z.mhd",
              "NDims = 3\nDimSize = 2 2 2\nElementType = MET_UCHAR\nElementDataFile = LIST 2D\n"
              "s1\n");
    expectError(io::readMetaImage(dir / "z.mhd"), ErrorCode::InvalidFormat, "DimSize");
}

TEST(MetaImageMalformed, ConfinedReaderRefusesEscapes) {
    test::TempDir dir;
    for (const char* name : {"../x.raw", "/etc/passwd", "a/b.raw"}) {
        const std::string text =
            std::string("NDims = 3\nDimSize = 2 2 2\nElementType = MET_UCHAR\nElementDataFile = ") +
            name + "\n";
        auto r = io::readMetaImageBytes(bytesOf(text), {}, dir / "fuzz.mhd", true);
        ASSERT_FALSE(r) << name;
        EXPECT_EQ(r.error().code, ErrorCode::InvalidArgument) << r.error().describe();
    }
}

}  // namespace
}  // namespace lucent
