// NIfTI reader tests. Synthetic files are built byte by byte here from the offsets in the
// public nifti1.h / nifti2.h (independently of src/io), so a wrong offset in the reader fails.
#include <gtest/gtest.h>
#include <lucent/io/file_util.h>
#include <lucent/io/nifti.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "support/test_support.h"

namespace lucent::io {
namespace {

namespace fs = std::filesystem;

// A hand-made NIfTI file (version 1 or 2, either byte order).
class NiftiBuilder {
public:
    NiftiBuilder(int version, bool bigEndian) : version_(version), big_(bigEndian) {
        const std::size_t headerSize = version == 1 ? 348 : 540;
        bytes_.assign(headerSize + 4, 0);
        put<std::int32_t>(0, static_cast<std::int32_t>(headerSize));
        if (version == 1) {
            std::memcpy(bytes_.data() + 344, "n+1", 4);
        } else {
            std::memcpy(bytes_.data() + 4, "n+2\0\r\n\032\n", 8);
        }
        voxOffset(static_cast<double>(headerSize + 4));
        pixdim({1, 1, 1, 1, 0, 0, 0, 0});
    }

    template <class T>
    void put(std::size_t off, T v) {
        unsigned char raw[sizeof(T)];
        std::memcpy(raw, &v, sizeof(T));
        const bool hostLittle = std::endian::native == std::endian::little;
        if (big_ == hostLittle)
            std::reverse(raw, raw + sizeof(T));
        std::memcpy(bytes_.data() + off, raw, sizeof(T));
    }
    void putFloat(std::size_t off, double v) {
        if (version_ == 1) {
            put<float>(off, static_cast<float>(v));
        } else {
            put<double>(off, v);
        }
    }
    std::size_t floatSize() const { return version_ == 1 ? 4 : 8; }

    NiftiBuilder& dims(std::vector<std::int64_t> d) {
        for (std::size_t i = 0; i < 8; ++i) {
            const std::int64_t v = i < d.size() ? d[i] : 1;
            if (version_ == 1) {
                put<std::int16_t>(40 + 2 * i, static_cast<std::int16_t>(v));
            } else {
                put<std::int64_t>(16 + 8 * i, v);
            }
        }
        return *this;
    }
    NiftiBuilder& datatype(std::int16_t code, std::int16_t bitpix) {
        put<std::int16_t>(version_ == 1 ? 70 : 12, code);
        put<std::int16_t>(version_ == 1 ? 72 : 14, bitpix);
        return *this;
    }
    NiftiBuilder& pixdim(std::vector<double> p) {
        for (std::size_t i = 0; i < 8; ++i)
            putFloat((version_ == 1 ? 76 : 104) + floatSize() * i, p[i]);
        return *this;
    }
    NiftiBuilder& voxOffset(double off) {
        if (version_ == 1) {
            put<float>(108, static_cast<float>(off));
        } else {
            put<std::int64_t>(168, static_cast<std::int64_t>(off));
        }
        return *this;
    }
    NiftiBuilder& scaling(double slope, double inter) {
        putFloat(version_ == 1 ? 112 : 176, slope);
        putFloat((version_ == 1 ? 112 : 176) + floatSize(), inter);
        return *this;
    }
    NiftiBuilder& qform(int code, double b, double c, double d, double x, double y, double z) {
        if (version_ == 1) {
            put<std::int16_t>(252, static_cast<std::int16_t>(code));
        } else {
            put<std::int32_t>(344, code);
        }
        const double q[6] = {b, c, d, x, y, z};
        for (int i = 0; i < 6; ++i) putFloat((version_ == 1 ? 256 : 352) + floatSize() * i, q[i]);
        return *this;
    }
    NiftiBuilder& sform(int code, const std::array<std::array<double, 4>, 3>& rows) {
        if (version_ == 1) {
            put<std::int16_t>(254, static_cast<std::int16_t>(code));
        } else {
            put<std::int32_t>(348, code);
        }
        for (int r = 0; r < 3; ++r) {
            for (int c = 0; c < 4; ++c)
                putFloat((version_ == 1 ? 280 : 400) + floatSize() * (r * 4 + c), rows[r][c]);
        }
        return *this;
    }
    template <class T>
    NiftiBuilder& data(const std::vector<T>& values) {
        for (T v : values) {
            const std::size_t off = bytes_.size();
            bytes_.resize(off + sizeof(T));
            put<T>(off, v);
        }
        return *this;
    }
    std::vector<std::byte> bytes() const {
        std::vector<std::byte> out(bytes_.size());
        std::memcpy(out.data(), bytes_.data(), bytes_.size());
        return out;
    }
    fs::path write(const fs::path& path) const {
        std::ofstream out(path, std::ios::binary);
        out.write(reinterpret_cast<const char*>(bytes_.data()),
                  static_cast<std::streamsize>(bytes_.size()));
        return path;
    }
    std::vector<unsigned char>& raw() { return bytes_; }

private:
    int version_;
    bool big_;
    std::vector<unsigned char> bytes_;
};

using Rows = std::array<std::array<double, 4>, 3>;
constexpr Rows kIdentityRows{{{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}}};

// 3x2x2 int16 volume with raw values 0..11.
NiftiBuilder smallInt16(int version, bool big) {
    NiftiBuilder b(version, big);
    b.dims({3, 3, 2, 2}).datatype(4, 16).sform(1, kIdentityRows);
    std::vector<std::int16_t> v(12);
    for (int i = 0; i < 12; ++i) v[i] = static_cast<std::int16_t>(i * 100 - 300);
    b.data(v);
    return b;
}

Result<Volume> readBytes(const NiftiBuilder& b, const ReadOptions& options = {}) {
    const auto bytes = b.bytes();
    return readNiftiBytes(bytes, options, "synthetic.nii");
}

void expectNear(const Vec3d& a, const Vec3d& b, double tol) {
    EXPECT_NEAR(a.x, b.x, tol);
    EXPECT_NEAR(a.y, b.y, tol);
    EXPECT_NEAR(a.z, b.z, tol);
}

TEST(NiftiReader, LittleAndBigEndianGiveTheSameVolume) {
    for (int version : {1, 2}) {
        for (bool big : {false, true}) {
            SCOPED_TRACE("version " + std::to_string(version) + (big ? " big" : " little"));
            auto r = readBytes(smallInt16(version, big));
            ASSERT_TRUE(r) << r.error().describe();
            EXPECT_EQ(r->dims(), Vec3i(3, 2, 2));
            EXPECT_EQ(r->type(), VoxelType::Int16);
            EXPECT_EQ(r->value(0, 0, 0), -300);
            EXPECT_EQ(r->value(1, 0, 0), -200);
            EXPECT_EQ(r->value(0, 1, 0), 0);
            EXPECT_EQ(r->value(2, 1, 1), 800);
            EXPECT_EQ(r->info().sourceFormat, "nifti");
            EXPECT_EQ(r->info().modality, "");
        }
    }
}

TEST(NiftiReader, SlopeAndInterceptGiveHounsfieldUnits) {
    // CT stored as raw int16 with HU = raw * 2 - 1024.
    NiftiBuilder b(1, false);
    b.dims({3, 3, 2, 1})
        .datatype(4, 16)
        .scaling(2, -1024)
        .data(std::vector<std::int16_t>{0, 1, 512, 1000, -5, 2000});
    auto r = readBytes(b);
    ASSERT_TRUE(r) << r.error().describe();
    EXPECT_EQ(r->type(), VoxelType::Int16);
    EXPECT_EQ(r->value(0, 0, 0), -1024);
    EXPECT_EQ(r->value(1, 0, 0), -1022);
    EXPECT_EQ(r->value(2, 0, 0), 0);
    EXPECT_EQ(r->value(0, 1, 0), 976);
    EXPECT_EQ(r->value(1, 1, 0), -1034);
    EXPECT_EQ(r->value(2, 1, 0), 2976);
}

TEST(NiftiReader, ScalingChoosesTheStorageType) {
    struct Case {
        const char* what;
        double slope, inter;
        VoxelType expected;
        double expectedFirst;
    };
    // uint8 raw values 0 and 200.
    const Case cases[] = {
        {"slope 0 means no scaling", 0, 7, VoxelType::UInt8, 0},
        {"identity", 1, 0, VoxelType::UInt8, 0},
        {"integer shift below 0 needs int16", 1, -1024, VoxelType::Int16, -1024},
        {"fractional slope needs float", 0.5, 0.25, VoxelType::Float32, 0.25},
        {"large integers fit uint16", 300, 0, VoxelType::UInt16, 0},
        {"too large for 16 bits", 1000, 0, VoxelType::Float32, 0},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.what);
        NiftiBuilder b(1, false);
        b.dims({3, 2, 1, 1})
            .datatype(2, 8)
            .scaling(c.slope, c.inter)
            .data(std::vector<std::uint8_t>{0, 200});
        auto r = readBytes(b);
        ASSERT_TRUE(r) << r.error().describe();
        EXPECT_EQ(r->type(), c.expected);
        EXPECT_DOUBLE_EQ(r->value(0, 0, 0), c.expectedFirst);
        const double s = c.slope == 0 ? 1 : c.slope;
        const double i = c.slope == 0 ? 0 : c.inter;
        EXPECT_DOUBLE_EQ(r->value(1, 0, 0), 200 * s + i);
    }
}

TEST(NiftiReader, ConvertsEveryIntegerAndFloatDatatype) {
    {
        NiftiBuilder b(1, true);
        b.dims({3, 3, 1, 1}).datatype(256, 8).data(std::vector<std::int8_t>{-128, 0, 127});
        auto r = readBytes(b);
        ASSERT_TRUE(r) << r.error().describe();
        EXPECT_EQ(r->type(), VoxelType::Int16);
        EXPECT_EQ(r->value(0, 0, 0), -128);
        EXPECT_EQ(r->value(2, 0, 0), 127);
    }
    {
        NiftiBuilder b(1, true);
        b.dims({3, 3, 1, 1}).datatype(512, 16).data(std::vector<std::uint16_t>{0, 40000, 65535});
        auto r = readBytes(b);
        ASSERT_TRUE(r) << r.error().describe();
        EXPECT_EQ(r->type(), VoxelType::UInt16);
        EXPECT_EQ(r->value(1, 0, 0), 40000);
        EXPECT_EQ(r->value(2, 0, 0), 65535);
    }
    {
        NiftiBuilder b(1, false);
        b.dims({3, 3, 1, 1}).datatype(8, 32).data(std::vector<std::int32_t>{-1000, 5, 32767});
        auto r = readBytes(b);
        ASSERT_TRUE(r) << r.error().describe();
        EXPECT_EQ(r->type(), VoxelType::Int16);
        EXPECT_EQ(r->value(0, 0, 0), -1000);
    }
    {
        NiftiBuilder b(1, true);
        b.dims({3, 3, 1, 1}).datatype(8, 32).data(std::vector<std::int32_t>{-1000, 5, 100000});
        auto r = readBytes(b);
        ASSERT_TRUE(r) << r.error().describe();
        EXPECT_EQ(r->type(), VoxelType::Float32);
        EXPECT_EQ(r->value(2, 0, 0), 100000);
    }
    {
        NiftiBuilder b(1, true);
        b.dims({3, 3, 1, 1}).datatype(768, 32).data(std::vector<std::uint32_t>{0, 7, 60000});
        auto r = readBytes(b);
        ASSERT_TRUE(r) << r.error().describe();
        EXPECT_EQ(r->type(), VoxelType::UInt16);
        EXPECT_EQ(r->value(2, 0, 0), 60000);
    }
    {
        NiftiBuilder b(2, true);
        b.dims({3, 3, 1, 1}).datatype(16, 32).data(std::vector<float>{-1.5f, 0.25f, 3e5f});
        auto r = readBytes(b);
        ASSERT_TRUE(r) << r.error().describe();
        EXPECT_EQ(r->type(), VoxelType::Float32);
        EXPECT_EQ(r->value(0, 0, 0), -1.5);
        EXPECT_EQ(r->value(1, 0, 0), 0.25);
        EXPECT_EQ(r->value(2, 0, 0), 3e5);
    }
    {
        NiftiBuilder b(1, false);
        b.dims({3, 3, 1, 1}).datatype(64, 64).data(std::vector<double>{-2, 0, 1000});
        auto r = readBytes(b);
        ASSERT_TRUE(r) << r.error().describe();
        EXPECT_EQ(r->type(), VoxelType::Int16);
        EXPECT_EQ(r->value(0, 0, 0), -2);
    }
    {
        NiftiBuilder b(1, false);
        b.dims({3, 3, 1, 1}).datatype(64, 64).data(std::vector<double>{-2.5, 0, 1000});
        auto r = readBytes(b);
        ASSERT_TRUE(r) << r.error().describe();
        EXPECT_EQ(r->type(), VoxelType::Float32);
        EXPECT_EQ(r->value(0, 0, 0), -2.5);
    }
}

TEST(NiftiReader, RejectsComplexAndRgbAsUnsupported) {
    for (const std::int16_t code :
         {std::int16_t(32), std::int16_t(1792), std::int16_t(128), std::int16_t(2304)}) {
        NiftiBuilder b(1, false);
        b.dims({3, 1, 1, 1}).datatype(code, 64).data(std::vector<double>{0});
        auto r = readBytes(b);
        ASSERT_FALSE(r);
        EXPECT_EQ(r.error().code, ErrorCode::Unsupported) << code;
    }
}

TEST(NiftiReader, SformWinsOverQform) {
    NiftiBuilder b(1, false);
    // sform: i -> 2 mm along +R... i.e. RAS x, j -> 3 mm along y, k -> 4 mm along z, with shear.
    const Rows sform{{{2, 0, 0, -10.5}, {0, 3, 1, 20.25}, {0, 0, 4, 30}}};
    b.dims({3, 2, 2, 2}).datatype(2, 8).pixdim({1, 9, 9, 9, 0, 0, 0, 0});
    b.qform(1, 0, 0, 0, 100, 100, 100).sform(2, sform).data(std::vector<std::uint8_t>(8, 1));
    auto r = readBytes(b);
    ASSERT_TRUE(r) << r.error().describe();
    // LPS = RAS with x and y negated.
    expectNear(r->originMm(), {10.5, -20.25, 30}, 1e-9);
    expectNear(r->spacingMm(), {2, 3, std::sqrt(17.0)}, 1e-9);
    expectNear(r->direction().col(0), {-1, 0, 0}, 1e-12);
    expectNear(r->direction().col(1), {0, -1, 0}, 1e-12);
    expectNear(r->direction().col(2), {0, -1 / std::sqrt(17.0), 4 / std::sqrt(17.0)}, 1e-7);
}

TEST(NiftiReader, QformUsedWhenSformCodeIsZero) {
    // 90 degrees about z: a = cos 45, d = sin 45; qfac -1 flips k. pixdim 2,3,4.
    NiftiBuilder b(1, true);
    const double s = std::sqrt(0.5);
    b.dims({3, 2, 2, 2}).datatype(2, 8).pixdim({-1, 2, 3, 4, 0, 0, 0, 0});
    b.qform(1, 0, 0, s, 10, 20, 30).sform(0, Rows{{{5, 0, 0, 1}, {0, 5, 0, 1}, {0, 0, 5, 1}}});
    b.data(std::vector<std::uint8_t>(8, 1));
    auto r = readBytes(b);
    ASSERT_TRUE(r) << r.error().describe();
    // RAS: i -> +y, j -> -x, k -> -z. LPS: i -> -y, j -> +x, k -> -z.
    expectNear(r->spacingMm(), {2, 3, 4}, 1e-6);
    expectNear(r->direction().col(0), {0, -1, 0}, 1e-6);
    expectNear(r->direction().col(1), {1, 0, 0}, 1e-6);
    expectNear(r->direction().col(2), {0, 0, -1}, 1e-6);
    expectNear(r->originMm(), {-10, -20, 30}, 1e-6);
    EXPECT_EQ(r->geometry().orientationCode(), "ALI");
}

TEST(NiftiReader, NoTransformCodesUsePixdimOnly) {
    NiftiBuilder b(1, false);
    b.dims({3, 2, 2, 2})
        .datatype(2, 8)
        .pixdim({0, 1.5, 2, 2.5, 0, 0, 0, 0})
        .data(std::vector<std::uint8_t>(8, 0));
    auto r = readBytes(b);
    ASSERT_TRUE(r) << r.error().describe();
    expectNear(r->spacingMm(), {1.5, 2, 2.5}, 1e-7);
    expectNear(r->originMm(), {0, 0, 0}, 0);
    EXPECT_EQ(r->geometry().orientationCode(), "RAS");
}

TEST(NiftiReader, FourDimensionalReadsTheFirstVolumeAndWarns) {
    NiftiBuilder b(1, false);
    b.dims({4, 2, 2, 1, 3}).datatype(2, 8).sform(1, kIdentityRows);
    b.data(std::vector<std::uint8_t>{1, 2, 3, 4, 11, 12, 13, 14, 21, 22, 23, 24});
    std::vector<std::string> warnings;
    ReadOptions options;
    options.warn = [&](const std::string& w) { warnings.push_back(w); };
    auto r = readBytes(b, options);
    ASSERT_TRUE(r) << r.error().describe();
    EXPECT_EQ(r->dims(), Vec3i(2, 2, 1));
    EXPECT_EQ(r->value(0, 0, 0), 1);
    EXPECT_EQ(r->value(1, 1, 0), 4);
    ASSERT_EQ(warnings.size(), 1u);
    EXPECT_NE(warnings[0].find("3 volumes"), std::string::npos) << warnings[0];
}

TEST(NiftiReader, Nifti2KeepsDoublePrecisionGeometry) {
    for (bool big : {false, true}) {
        NiftiBuilder b(2, big);
        const Rows sform{{{-0.9, 0, 0, 83.123456789012},
                          {0, 0.9, 0, -118.987654321098},
                          {0, 0, 1.25, -77.5000000001}}};
        b.dims({3, 2, 2, 2}).datatype(4, 16).sform(4, sform).data(std::vector<std::int16_t>(8, -7));
        auto r = readBytes(b);
        ASSERT_TRUE(r) << r.error().describe();
        expectNear(r->originMm(), {-83.123456789012, 118.987654321098, -77.5000000001}, 1e-12);
        expectNear(r->spacingMm(), {0.9, 0.9, 1.25}, 1e-12);
        EXPECT_EQ(r->geometry().orientationCode(), "LAS");
        EXPECT_EQ(r->value(1, 1, 1), -7);
    }
}

TEST(NiftiReader, GzipIsDetectedByContentNotExtension) {
    test::TempDir dir;
    const auto plain = smallInt16(1, true).bytes();
    const auto packed = deflate(plain, CompressFormat::Gzip);
    const fs::path path = dir / "compressed_but_named.nii";
    std::ofstream(path, std::ios::binary)
        .write(reinterpret_cast<const char*>(packed.data()),
               static_cast<std::streamsize>(packed.size()));
    auto r = readNifti(path);
    ASSERT_TRUE(r) << r.error().describe();
    EXPECT_EQ(r->value(2, 1, 1), 800);
    auto m = readNiftiBytes(packed, {}, "mem.nii.gz");
    ASSERT_TRUE(m) << m.error().describe();
    EXPECT_EQ(m->value(2, 1, 1), 800);
}

TEST(NiftiReader, CutOrCorruptGzipIsRefused) {
    // Incompressible voxel data, so a cut stream really lacks voxels.
    NiftiBuilder b(1, false);
    std::vector<std::uint8_t> noise(4096);
    std::uint32_t x = 12345;
    for (auto& v : noise) {
        x = x * 1664525u + 1013904223u;
        v = static_cast<std::uint8_t>(x >> 24);
    }
    b.dims({3, 16, 16, 16}).datatype(2, 8).data(noise);
    auto packed = deflate(b.bytes(), CompressFormat::Gzip);
    auto whole = readNiftiBytes(packed, {}, "whole.nii.gz");
    ASSERT_TRUE(whole) << whole.error().describe();
    EXPECT_EQ(whole->value(15, 15, 15), noise.back());

    std::vector<std::byte> cut(packed.begin(),
                               packed.begin() + static_cast<std::ptrdiff_t>(packed.size() / 2));
    auto r = readNiftiBytes(cut, {}, "cut.nii.gz");
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().code, ErrorCode::Truncated);

    std::vector<std::byte> corrupt = packed;
    for (std::size_t i = 20; i < 60; ++i) corrupt[i] = std::byte{0xff};
    auto c = readNiftiBytes(corrupt, {}, "corrupt.nii.gz");
    ASSERT_FALSE(c);
    EXPECT_TRUE(c.error().code == ErrorCode::InvalidFormat ||
                c.error().code == ErrorCode::Truncated)
        << c.error().describe();
}

TEST(NiftiReader, ReadsHdrImgPairs) {
    test::TempDir dir;
    NiftiBuilder b(1, false);
    std::memcpy(b.raw().data() + 344, "ni1", 4);
    b.dims({3, 2, 1, 1}).datatype(4, 16).voxOffset(0);
    b.write(dir / "pair.hdr");
    NiftiBuilder data(1, false);
    data.raw().clear();
    data.data(std::vector<std::int16_t>{-5, 1234});
    data.write(dir / "pair.img");
    auto r = readNifti(dir / "pair.hdr");
    ASSERT_TRUE(r) << r.error().describe();
    EXPECT_EQ(r->value(0, 0, 0), -5);
    EXPECT_EQ(r->value(1, 0, 0), 1234);
    fs::remove(dir / "pair.img");
    auto missing = readNifti(dir / "pair.hdr");
    ASSERT_FALSE(missing);
    EXPECT_EQ(missing.error().code, ErrorCode::NotFound);
}

TEST(NiftiReader, TruncatedDataIsTruncated) {
    test::TempDir dir;
    auto b = smallInt16(1, false);
    b.raw().resize(b.raw().size() - 3);
    auto r = readNifti(b.write(dir / "short.nii"));
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().code, ErrorCode::Truncated);
    EXPECT_NE(r.error().describe().find("short.nii"), std::string::npos);
    // Cut inside the header.
    auto h = smallInt16(2, false);
    h.raw().resize(300);
    auto rh = readBytes(h);
    ASSERT_FALSE(rh);
    EXPECT_EQ(rh.error().code, ErrorCode::Truncated);
}

TEST(NiftiReader, DimZeroOutOfRangeIsInvalidFormat) {
    test::TempDir dir;
    auto b = smallInt16(1, false);
    b.put<std::int16_t>(40, 9);
    auto r = readNifti(b.write(dir / "ct.nii"));
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().code, ErrorCode::InvalidFormat);
    const std::string line = r.error().describe();
    EXPECT_NE(line.find("ct.nii: dim[0]=9, expected 1..7"), std::string::npos) << line;
}

TEST(NiftiReader, RejectsNonPositiveDims) {
    auto b = smallInt16(1, false);
    b.put<std::int16_t>(44, 0);  // dim[2]
    auto r = readBytes(b);
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().code, ErrorCode::InvalidFormat);
    b.put<std::int16_t>(44, -2);
    auto n = readBytes(b);
    ASSERT_FALSE(n);
    EXPECT_EQ(n.error().code, ErrorCode::InvalidFormat);
}

TEST(NiftiReader, RejectsNegativeOrZeroPixdimInTheUsedTransform) {
    for (double bad : {-1.0, 0.0, std::nan("")}) {
        NiftiBuilder b(1, false);
        b.dims({3, 2, 1, 1})
            .datatype(2, 8)
            .pixdim({1, 1, bad, 1, 0, 0, 0, 0})
            .qform(1, 0, 0, 0, 0, 0, 0);
        b.data(std::vector<std::uint8_t>{1, 2});
        auto r = readBytes(b);
        ASSERT_FALSE(r) << bad;
        EXPECT_EQ(r.error().code, ErrorCode::InvalidFormat);
        EXPECT_NE(r.error().message.find("pixdim[2]"), std::string::npos) << r.error().message;
        // With a valid sform the pixdim is not used.
        b.sform(1, kIdentityRows);
        EXPECT_TRUE(readBytes(b)) << bad;
    }
}

TEST(NiftiReader, RejectsNanInSform) {
    NiftiBuilder b(1, false);
    b.dims({3, 2, 1, 1})
        .datatype(2, 8)
        .sform(1, Rows{{{1, 0, 0, 0}, {0, std::nan(""), 0, 0}, {0, 0, 1, 0}}});
    b.data(std::vector<std::uint8_t>{1, 2});
    auto r = readBytes(b);
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().code, ErrorCode::InvalidFormat);
    // A singular sform (zero column) is refused too.
    b.sform(1, Rows{{{1, 0, 0, 0}, {0, 0, 0, 0}, {0, 0, 1, 0}}});
    auto z = readBytes(b);
    ASSERT_FALSE(z);
    EXPECT_EQ(z.error().code, ErrorCode::InvalidFormat);
}

TEST(NiftiReader, AbsurdDimsAreTooLargeBeforeAllocating) {
    NiftiBuilder b1(1, false);
    b1.dims({3, 32767, 32767, 32767}).datatype(16, 32);
    auto r1 = readBytes(b1);
    ASSERT_FALSE(r1);
    EXPECT_EQ(r1.error().code, ErrorCode::TooLarge);

    NiftiBuilder b2(2, true);
    b2.dims({3, 4'000'000'000, 4'000'000'000, 4'000'000'000}).datatype(2, 8);
    auto r2 = readBytes(b2);
    ASSERT_FALSE(r2);
    EXPECT_EQ(r2.error().code, ErrorCode::TooLarge);

    // Under a small limit, a modest file is refused as well.
    NiftiBuilder b3(1, false);
    b3.dims({3, 256, 256, 256}).datatype(4, 16);
    ReadOptions small;
    small.maxBytes = 1 << 20;
    auto r3 = readBytes(b3, small);
    ASSERT_FALSE(r3);
    EXPECT_EQ(r3.error().code, ErrorCode::TooLarge);
}

TEST(NiftiReader, MemoryLimitCountsTheStorageType) {
    // 500 uint8 voxels fit a 1000-byte limit; scaled to float32 (2000 bytes) they do not.
    NiftiBuilder b(1, false);
    b.dims({3, 10, 10, 5}).datatype(2, 8).data(std::vector<std::uint8_t>(500, 3));
    ReadOptions limit;
    limit.maxBytes = 1000;
    auto plain = readBytes(b, limit);
    ASSERT_TRUE(plain) << plain.error().describe();
    EXPECT_EQ(plain->type(), VoxelType::UInt8);
    b.scaling(0.5, 0);
    auto scaled = readBytes(b, limit);
    ASSERT_FALSE(scaled);
    EXPECT_EQ(scaled.error().code, ErrorCode::TooLarge);
}

TEST(NiftiReader, VoxOffsetBeyondTheFileIsRefused) {
    auto b = smallInt16(1, false);
    b.voxOffset(1e6);
    auto r = readBytes(b);
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().code, ErrorCode::InvalidFormat);
    b.voxOffset(100);  // inside the header
    auto inside = readBytes(b);
    ASSERT_FALSE(inside);
    EXPECT_EQ(inside.error().code, ErrorCode::InvalidFormat);
}

TEST(NiftiReader, LooksLikeNifti) {
    for (int version : {1, 2}) {
        for (bool big : {false, true})
            EXPECT_TRUE(looksLikeNifti(smallInt16(version, big).bytes()));
    }
    auto analyze = smallInt16(1, false);
    std::memset(analyze.raw().data() + 344, 0, 4);
    EXPECT_FALSE(looksLikeNifti(analyze.bytes()));
    auto r = readBytes(analyze);
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().code, ErrorCode::Unsupported);
    std::vector<std::byte> junk(400, std::byte{0x5a});
    EXPECT_FALSE(looksLikeNifti(junk));
    EXPECT_FALSE(looksLikeNifti({}));
}

// ---- Real files (figures from /work/shared/data/SOURCES.md; affine entries read from the
// headers with python3's struct module, independently of this reader).

TEST(NiftiRealData, ChrisT1) {
    LUCENT_REQUIRE_DATA(path, "mri_t1_head_chris_nifti/chris_t1.nii.gz");
    auto r = readNifti(path);
    ASSERT_TRUE(r) << r.error().describe();
    EXPECT_EQ(r->dims(), Vec3i(188, 256, 190));
    expectNear(r->spacingMm(), {0.88, 0.88, 0.88}, 1e-4);
    EXPECT_EQ(r->type(), VoxelType::UInt8);
    const auto range = r->range();
    EXPECT_EQ(range.min, 0);
    EXPECT_EQ(range.max, 255);
    // RAS file axes: i points to patient Right, j Anterior, k Superior.
    EXPECT_EQ(r->geometry().orientationCode(), "RAS");
    // srow offsets (-83.12, -118.12, -77.12) RAS -> LPS.
    expectNear(r->originMm(), {83.12, 118.12, -77.12}, 1e-4);
}

TEST(NiftiRealData, Mni152Template) {
    LUCENT_REQUIRE_DATA(path, "mri_mni152_2009_template_nifti/MNI152_2009_template.nii.gz");
    auto r = readNifti(path);
    ASSERT_TRUE(r) << r.error().describe();
    EXPECT_EQ(r->dims(), Vec3i(193, 229, 193));
    expectNear(r->spacingMm(), {1, 1, 1}, 1e-6);
    EXPECT_EQ(r->type(), VoxelType::Int16);
    EXPECT_EQ(r->range().min, 0);
    EXPECT_EQ(r->range().max, 1570);
    EXPECT_EQ(r->geometry().orientationCode(), "RAS");
    expectNear(r->originMm(), {96, 132, -78}, 1e-6);
}

TEST(NiftiRealData, Avg152UsesSformWhenQformIsZero) {
    LUCENT_REQUIRE_DATA(path, "mri_avg152t1_nifti/avg152T1_RL_nifti.nii.gz");
    auto r = readNifti(path);
    ASSERT_TRUE(r) << r.error().describe();
    EXPECT_EQ(r->dims(), Vec3i(91, 109, 91));
    expectNear(r->spacingMm(), {2, 2, 2}, 1e-6);
    EXPECT_EQ(r->type(), VoxelType::UInt8);
    EXPECT_EQ(r->range().min, 0);
    EXPECT_EQ(r->range().max, 255);
    // Big-endian header; sform_code 4, rows (2,0,0,-90) (0,2,0,-126) (0,0,2,-72).
    expectNear(r->originMm(), {90, 126, -72}, 1e-6);
    expectNear(r->direction().col(0), {-1, 0, 0}, 1e-12);
    expectNear(r->direction().col(1), {0, -1, 0}, 1e-12);
    expectNear(r->direction().col(2), {0, 0, 1}, 1e-12);
}

TEST(NiftiRealData, ClassicCarp) {
    LUCENT_REQUIRE_DATA(path, "classic_carp_ct_nifti/carp.nii.gz");
    auto r = readNifti(path);
    ASSERT_TRUE(r) << r.error().describe();
    EXPECT_EQ(r->dims(), Vec3i(256, 512, 256));
    expectNear(r->spacingMm(), {1, 1, 1}, 1e-6);
    EXPECT_EQ(r->type(), VoxelType::UInt8);
    EXPECT_EQ(r->range().min, 0);
    EXPECT_EQ(r->range().max, 254);
    // sform_code 1, rows (1,0,0,-127.5) (0,1,0,-255.5) (0,0,1,-127.5).
    expectNear(r->originMm(), {127.5, 255.5, -127.5}, 1e-6);
}

}  // namespace
}  // namespace lucent::io
