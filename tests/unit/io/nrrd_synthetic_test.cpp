// NRRD reader on tiny files written by the tests: type spellings, conversions, spaces,
// component axes, skips, detached LIST/pattern files, and one test per malformation.
#include <gtest/gtest.h>
#include <lucent/io/nrrd.h>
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

template <class T>
std::string rawOf(const std::vector<T>& values, bool bigEndian = false) {
    std::string s(values.size() * sizeof(T), '\0');
    std::memcpy(s.data(), values.data(), s.size());
    if (bigEndian) {
        for (std::size_t i = 0; i < s.size(); i += sizeof(T))
            std::reverse(s.begin() + i, s.begin() + i + sizeof(T));
    }
    return s;
}

std::string gzipOf(const std::string& data) {
    z_stream zs{};
    deflateInit2(&zs, 6, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY);
    std::string out(deflateBound(&zs, data.size()) + 64, '\0');
    zs.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(data.data()));
    zs.avail_in = static_cast<uInt>(data.size());
    zs.next_out = reinterpret_cast<Bytef*>(out.data());
    zs.avail_out = static_cast<uInt>(out.size());
    deflate(&zs, Z_FINISH);
    out.resize(zs.total_out);
    deflateEnd(&zs);
    return out;
}

void writeText(const fs::path& p, const std::string& s) {
    std::ofstream(p, std::ios::binary).write(s.data(), static_cast<std::streamsize>(s.size()));
}

Result<Volume> readText(const std::string& file,
                        const fs::path& path = "mem.nrrd",
                        const io::ReadOptions& options = {}) {
    return io::readNrrdBytes(bytesOf(file), options, path);
}

std::string header2x2x2(const std::string& type, const std::string& extra = "") {
    return "NRRD0004\ntype: " + type +
           "\ndimension: 3\nsizes: 2 2 2\nendian: little\nencoding: raw\n" + extra + "\n";
}

TEST(NrrdSynthetic, LooksLikeNrrd) {
    EXPECT_TRUE(io::looksLikeNrrd(bytesOf("NRRD0004\n")));
    EXPECT_FALSE(io::looksLikeNrrd(bytesOf("NRRX0004\n")));
    EXPECT_FALSE(io::looksLikeNrrd(bytesOf("NRR")));
}

TEST(NrrdSynthetic, TypeSpellings) {
    struct Case {
        const char* spelling;
        std::size_t size;
        VoxelType expected;
    };
    const Case cases[] = {
        {"uchar", 1, VoxelType::UInt8},
        {"unsigned char", 1, VoxelType::UInt8},
        {"uint8", 1, VoxelType::UInt8},
        {"uint8_t", 1, VoxelType::UInt8},
        {"signed char", 1, VoxelType::Int16},
        {"int8", 1, VoxelType::Int16},
        {"short", 2, VoxelType::Int16},
        {"short int", 2, VoxelType::Int16},
        {"int16", 2, VoxelType::Int16},
        {"int16_t", 2, VoxelType::Int16},
        {"signed short int", 2, VoxelType::Int16},
        {"ushort", 2, VoxelType::UInt16},
        {"unsigned short", 2, VoxelType::UInt16},
        {"uint16", 2, VoxelType::UInt16},
        {"int", 4, VoxelType::Int16},
        {"int32", 4, VoxelType::Int16},
        {"uint", 4, VoxelType::Int16},
        {"unsigned int", 4, VoxelType::Int16},
        {"long long", 8, VoxelType::Int16},
        {"uint64", 8, VoxelType::Int16},
        {"float", 4, VoxelType::Float32},
        {"double", 8, VoxelType::Float32},
    };
    for (const Case& c : cases) {
        // All-zero samples: every integer type fits int16 (or its own native type).
        const std::string data(8 * c.size, '\0');
        auto v = readText(header2x2x2(c.spelling) + data);
        ASSERT_TRUE(v) << c.spelling << ": " << v.error().describe();
        EXPECT_EQ(v->type(), c.expected) << c.spelling;
    }
}

TEST(NrrdSynthetic, WideIntegersChooseExactStorage) {
    auto small =
        readText(header2x2x2("int32") + rawOf<std::int32_t>({-5, 0, 1, 2, 3, 4, 5, 32767}));
    ASSERT_TRUE(small) << small.error().describe();
    EXPECT_EQ(small->type(), VoxelType::Int16);
    EXPECT_EQ(small->value(0, 0, 0), -5);
    EXPECT_EQ(small->value(1, 1, 1), 32767);

    auto unsigned16 =
        readText(header2x2x2("uint32") + rawOf<std::uint32_t>({0, 1, 2, 3, 4, 5, 6, 65535}));
    ASSERT_TRUE(unsigned16);
    EXPECT_EQ(unsigned16->type(), VoxelType::UInt16);
    EXPECT_EQ(unsigned16->value(1, 1, 1), 65535);

    auto wide =
        readText(header2x2x2("int32") + rawOf<std::int32_t>({-100000, 0, 1, 2, 3, 4, 5, 100000}));
    ASSERT_TRUE(wide);
    EXPECT_EQ(wide->type(), VoxelType::Float32);
    EXPECT_EQ(wide->value(0, 0, 0), -100000);
    EXPECT_EQ(wide->value(1, 1, 1), 100000);

    auto dbl = readText(header2x2x2("double") + rawOf<double>({0.25, -1.5, 2, 3, 4, 5, 6, 1e300}));
    ASSERT_TRUE(dbl);
    EXPECT_EQ(dbl->type(), VoxelType::Float32);
    EXPECT_EQ(dbl->value(0, 0, 0), 0.25);
    EXPECT_EQ(dbl->value(1, 0, 0), -1.5);
    EXPECT_TRUE(std::isinf(dbl->value(1, 1, 1)));  // beyond float range: infinite, not undefined
}

TEST(NrrdSynthetic, BigEndianAndSignedChar) {
    auto be = readText(
        "NRRD0004\ntype: short\ndimension: 3\nsizes: 2 2 2\nendian: big\nencoding: raw\n\n" +
        rawOf<std::int16_t>({1, -2, 300, 4, 5, 6, 7, -32768}, true));
    ASSERT_TRUE(be) << be.error().describe();
    EXPECT_EQ(be->value(0, 0, 0), 1);
    EXPECT_EQ(be->value(1, 0, 0), -2);
    EXPECT_EQ(be->value(0, 1, 0), 300);
    EXPECT_EQ(be->value(1, 1, 1), -32768);

    auto sc = readText(header2x2x2("int8") + rawOf<std::int8_t>({-128, 127, 0, 1, 2, 3, 4, -1}));
    ASSERT_TRUE(sc);
    EXPECT_EQ(sc->type(), VoxelType::Int16);
    EXPECT_EQ(sc->value(0, 0, 0), -128);
    EXPECT_EQ(sc->value(1, 1, 1), -1);
}

TEST(NrrdSynthetic, RasSpaceConvertedToLps) {
    auto v = readText(header2x2x2("uint8",
                                  "space: right-anterior-superior\n"
                                  "space directions: (2,0,0) (0,3,0) (0,0,4)\n"
                                  "space origin: (10,20,30)\n") +
                      std::string(8, '\1'));
    ASSERT_TRUE(v) << v.error().describe();
    EXPECT_EQ(v->spacingMm(), (Vec3d{2, 3, 4}));
    EXPECT_EQ(v->originMm(), (Vec3d{-10, -20, 30}));
    EXPECT_EQ(v->direction().col(0), (Vec3d{-1, 0, 0}));
    EXPECT_EQ(v->direction().col(1), (Vec3d{0, -1, 0}));
    EXPECT_EQ(v->direction().col(2), (Vec3d{0, 0, 1}));
    EXPECT_EQ(v->geometry().orientationCode(), "RAS");
}

TEST(NrrdSynthetic, SpacingsWithoutSpaceAndNegativeSpacing) {
    auto v = readText(header2x2x2("uint8", "spacings: 0.5 0.75 -2\n") + std::string(8, '\0'));
    ASSERT_TRUE(v) << v.error().describe();
    EXPECT_EQ(v->spacingMm(), (Vec3d{0.5, 0.75, 2}));
    // A negative spacing means the axis runs the other way (format definition).
    EXPECT_EQ(v->direction().col(2), (Vec3d{0, 0, -1}));
}

TEST(NrrdSynthetic, LeadingVectorAxisKeepsFirstComponent) {
    std::vector<std::uint8_t> samples;
    for (int voxel = 0; voxel < 8; ++voxel) {
        for (int c = 0; c < 3; ++c) samples.push_back(static_cast<std::uint8_t>(voxel * 10 + c));
    }
    auto v = readText(
        "NRRD0005\ntype: uchar\ndimension: 4\nsizes: 3 2 2 2\nkinds: vector domain domain domain\n"
        "space: LPS\nspace directions: none (1,0,0) (0,1,0) (0,0,1)\nencoding: raw\n\n" +
        rawOf(samples));
    ASSERT_TRUE(v) << v.error().describe();
    EXPECT_EQ(v->dims(), (Vec3i{2, 2, 2}));
    for (int voxel = 0; voxel < 8; ++voxel) {
        EXPECT_EQ(v->value(voxel % 2, (voxel / 2) % 2, voxel / 4), voxel * 10);
    }

    auto single =
        readText("NRRD0004\ntype: uchar\ndimension: 4\nsizes: 1 2 2 2\nencoding: raw\n\n" +
                 std::string(8, '\7'));
    ASSERT_TRUE(single) << single.error().describe();
    EXPECT_EQ(single->dims(), (Vec3i{2, 2, 2}));

    auto timeSeries =
        readText("NRRD0004\ntype: uchar\ndimension: 4\nsizes: 2 2 2 3\nencoding: raw\n\n" +
                 std::string(24, '\7'));
    ASSERT_FALSE(timeSeries);
    EXPECT_EQ(timeSeries.error().code, ErrorCode::Unsupported);
}

TEST(NrrdSynthetic, GzipWithByteSkipAndLineSkip) {
    const std::string payload = "junk" + std::string("\1\2\3\4\5\6\7\10");
    // With gzip, byte skip counts decompressed bytes.
    auto gz = readText(
        "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 2 2 2\nencoding: gzip\nbyte skip: 4\n\n" +
        gzipOf(payload));
    ASSERT_TRUE(gz) << gz.error().describe();
    EXPECT_EQ(gz->value(0, 0, 0), 1);
    EXPECT_EQ(gz->value(1, 1, 1), 8);

    auto endRaw =
        readText(header2x2x2("uint8", "byte skip: -1\n") + "0123456789" + std::string(8, '\5'));
    ASSERT_TRUE(endRaw) << endRaw.error().describe();
    EXPECT_EQ(endRaw->value(0, 0, 0), 5);

    auto lines =
        readText(header2x2x2("uint8", "line skip: 2\n") + "first\nsecond\n" + std::string(8, '\6'));
    ASSERT_TRUE(lines) << lines.error().describe();
    EXPECT_EQ(lines->value(1, 1, 1), 6);
}

TEST(NrrdSynthetic, DetachedSingleListAndPattern) {
    test::TempDir dir;
    writeText(dir / "all.raw", std::string(8, '\3'));
    writeText(dir / "one.nhdr", header2x2x2("uint8", "data file: all.raw\n"));
    auto single = io::readNrrd(dir / "one.nhdr");
    ASSERT_TRUE(single) << single.error().describe();
    EXPECT_EQ(single->value(1, 1, 1), 3);

    // Slices in reverse order through a negative step, gzip-compressed per file.
    writeText(dir / "s001.gz", gzipOf(std::string(4, '\1')));
    writeText(dir / "s002.gz", gzipOf(std::string(4, '\2')));
    writeText(dir / "pattern.nhdr",
              "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 2 2 2\nencoding: gzip\ndata file: "
              "s%03d.gz 2 1 -1 2\n");
    auto pattern = io::readNrrd(dir / "pattern.nhdr");
    ASSERT_TRUE(pattern) << pattern.error().describe();
    EXPECT_EQ(pattern->value(0, 0, 0), 2);
    EXPECT_EQ(pattern->value(0, 0, 1), 1);

    writeText(dir / "a", std::string(4, '\7'));
    writeText(dir / "b", std::string(4, '\10'));
    // The names after "data file: LIST" run to the end of the header.
    writeText(dir / "list.nhdr",
              "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 2 2 2\nencoding: raw\n"
              "data file: LIST\na\nb\n");
    auto list = io::readNrrd(dir / "list.nhdr");
    ASSERT_TRUE(list) << list.error().describe();
    EXPECT_EQ(list->value(0, 0, 0), 7);
    EXPECT_EQ(list->value(1, 1, 1), 8);
}

// --- malformed input: one test each, asserting the exact code and that the file is named.

void expectError(const Result<Volume>& r, ErrorCode code, const std::string& needle) {
    ASSERT_FALSE(r) << "expected " << toString(code);
    EXPECT_EQ(r.error().code, code) << r.error().describe();
    EXPECT_NE(r.error().describe().find(needle), std::string::npos) << r.error().describe();
    EXPECT_EQ(r.error().describe().find('\n'), std::string::npos) << "one line";
}

TEST(NrrdMalformed, TruncatedRawData) {
    expectError(readText(header2x2x2("uint16") + std::string(15, '\0')), ErrorCode::Truncated,
                "mem.nrrd");
}

TEST(NrrdMalformed, TruncatedGzipData) {
    std::string gz = gzipOf(std::string(8, '\1'));
    gz.resize(gz.size() / 2);
    expectError(
        readText("NRRD0004\ntype: uint8\ndimension: 3\nsizes: 2 2 2\nencoding: gzip\n\n" + gz),
        ErrorCode::Truncated, "mem.nrrd");
    // A stream that is complete but holds fewer bytes than promised.
    expectError(readText("NRRD0004\ntype: uint8\ndimension: 3\nsizes: 2 2 2\nencoding: gzip\n\n" +
                         gzipOf(std::string(7, '\1'))),
                ErrorCode::Truncated, "expected 8");
}

TEST(NrrdMalformed, MissingSizes) {
    expectError(
        readText("NRRD0004\ntype: uint8\ndimension: 3\nencoding: raw\n\n" + std::string(8, '\0')),
        ErrorCode::InvalidFormat, "sizes");
}

TEST(NrrdMalformed, ZeroSize) {
    expectError(readText("NRRD0004\ntype: uint8\ndimension: 3\nsizes: 0 5 5\nencoding: raw\n\n"),
                ErrorCode::InvalidFormat, "positive");
}

TEST(NrrdMalformed, NanSpacing) {
    expectError(readText(header2x2x2("uint8", "spacings: 1 nan 1\n") + std::string(8, '\0')),
                ErrorCode::InvalidFormat, "spacing");
    expectError(
        readText(header2x2x2("uint8", "space: LPS\nspace directions: (1,0,0) (0,nan,0) (0,0,1)\n") +
                 std::string(8, '\0')),
        ErrorCode::InvalidFormat, "finite");
    expectError(readText(header2x2x2("uint8", "spacings: 1 0 1\n") + std::string(8, '\0')),
                ErrorCode::InvalidFormat, "spacing");
}

TEST(NrrdMalformed, HugeSizesRefusedBeforeAllocating) {
    expectError(
        readText(
            "NRRD0004\ntype: float\ndimension: 3\nsizes: 100000 100000 100000\nendian: little\n"
            "encoding: raw\n\n"),
        ErrorCode::TooLarge, "memory limit");
    io::ReadOptions small;
    small.maxBytes = 1000;
    expectError(readText("NRRD0004\ntype: uint8\ndimension: 3\nsizes: 10 10 11\nencoding: gzip\n\n",
                         "mem.nrrd", small),
                ErrorCode::TooLarge, "mem.nrrd");
}

TEST(NrrdMalformed, UnsupportedEncodingAndType) {
    expectError(readText("NRRD0004\ntype: uint8\ndimension: 3\nsizes: 2 2 2\nencoding: bzip2\n\n"),
                ErrorCode::Unsupported, "bzip2");
    expectError(readText("NRRD0004\ntype: block\ndimension: 3\nsizes: 2 2 2\nencoding: raw\n\n"),
                ErrorCode::Unsupported, "block");
    expectError(readText("NRRD0004\ntype: complex\ndimension: 3\nsizes: 2 2 2\nencoding: raw\n\n"),
                ErrorCode::InvalidFormat, "complex");
}

TEST(NrrdMalformed, MissingEndianAndBadMagic) {
    expectError(readText("NRRD0004\ntype: short\ndimension: 3\nsizes: 2 2 2\nencoding: raw\n\n" +
                         std::string(16, '\0')),
                ErrorCode::InvalidFormat, "endian");
    expectError(readText("NRRD000\n"), ErrorCode::InvalidFormat, "magic");
    expectError(readText("NRRD0004\ntype uint8\n\n"), ErrorCode::InvalidFormat, "field: value");
}

TEST(NrrdMalformed, DetachedFileMissingNamesIt) {
    test::TempDir dir;
    writeText(dir / "x.nhdr", header2x2x2("uint8", "data file: nowhere.raw\n"));
    expectError(io::readNrrd(dir / "x.nhdr"), ErrorCode::NotFound, "nowhere.raw");
    writeText(dir / "p.nhdr", header2x2x2("uint8", "data file: part%d.raw 1 2 1\n"));
    writeText(dir / "part1.raw", std::string(4, '\0'));
    expectError(io::readNrrd(dir / "p.nhdr"), ErrorCode::NotFound, "part2.raw");
}

TEST(NrrdMalformed, ConfinedReaderRefusesEscapes) {
    test::TempDir dir;
    for (const char* name : {"../etc/passwd", "/etc/passwd", "sub/file.raw", ".."}) {
        const std::string text = header2x2x2("uint8", std::string("data file: ") + name + "\n");
        auto r = io::readNrrdBytes(bytesOf(text), {}, dir / "fuzz.nhdr", true);
        ASSERT_FALSE(r) << name;
        EXPECT_EQ(r.error().code, ErrorCode::InvalidArgument) << r.error().describe();
    }
}

TEST(NrrdMalformed, BadPatterns) {
    for (const char* spec :
         {"f%d%d 1 2 1", "f%s 1 2 1", "f%d 1 5 0", "f%d 5 1 1", "f%d 1 99999999 1"}) {
        auto r = readText(header2x2x2("uint8", std::string("data file: ") + spec + "\n"),
                          "/nonexistent/x.nhdr");
        ASSERT_FALSE(r) << spec;
        EXPECT_EQ(r.error().code, ErrorCode::InvalidFormat) << spec << ": " << r.error().describe();
    }
}

}  // namespace
}  // namespace lucent
