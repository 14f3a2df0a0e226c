// Every NIfTI datatype the reader converts, in both byte orders and both header versions,
// with and without scl_slope/scl_inter. The file bytes are spelled out here (shifts of the
// two's-complement or IEEE bit patterns, offsets from nifti1.h / nifti2.h), and the expected
// physical values and storage types are worked out by hand, not by src/io.
#include <gtest/gtest.h>
#include <lucent/io/nifti.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "support/test_support.h"

namespace lucent::io {
namespace {

// Appends the low `bytes` bytes of `bits`, most significant first when `big`.
void appendBits(std::vector<std::byte>& out, std::uint64_t bits, int bytes, bool big) {
    for (int i = 0; i < bytes; ++i) {
        const int shift = 8 * (big ? bytes - 1 - i : i);
        out.push_back(static_cast<std::byte>((bits >> shift) & 0xff));
    }
}

void putBits(
    std::vector<std::byte>& out, std::size_t offset, std::uint64_t bits, int bytes, bool big) {
    std::vector<std::byte> field;
    appendBits(field, bits, bytes, big);
    std::memcpy(out.data() + offset, field.data(), field.size());
}

void putReal(std::vector<std::byte>& out, std::size_t offset, double v, int version, bool big) {
    if (version == 1) {
        putBits(out, offset, std::bit_cast<std::uint32_t>(static_cast<float>(v)), 4, big);
    } else {
        putBits(out, offset, std::bit_cast<std::uint64_t>(v), 8, big);
    }
}

struct Datatype {
    const char* name;
    int code;
    int bytes;
    bool isFloat;
    std::vector<double> raw;  // exactly representable in the type
};

// 3x2x1 voxels of each type, spanning its range.
const std::vector<Datatype>& datatypes() {
    static const std::vector<Datatype> types = {
        {"int8", 256, 1, false, {-128, -1, 0, 1, 100, 127}},
        {"uint8", 2, 1, false, {0, 1, 7, 128, 200, 255}},
        {"int16", 4, 2, false, {-32768, -1, 0, 1, 1234, 32767}},
        {"uint16", 512, 2, false, {0, 1, 1234, 32768, 40000, 65535}},
        {"int32", 8, 4, false, {-2147483648.0, -70000, -1, 0, 1, 2147483647.0}},
        {"uint32", 768, 4, false, {0, 1, 70000, 3000000000.0, 4294967295.0, 5}},
        {"float32", 16, 4, true, {-1.5, 0, 3.25, 1e30, -0.125, 7}},
        {"float64", 64, 8, true, {-1.5, 0.1, 1e300, 12345.678, -0.0, 7}},
    };
    return types;
}

// The sample's bit pattern in the file.
std::uint64_t sampleBits(const Datatype& t, double v) {
    if (t.isFloat) {
        return t.bytes == 4 ? std::bit_cast<std::uint32_t>(static_cast<float>(v))
                            : std::bit_cast<std::uint64_t>(v);
    }
    // Two's complement of the integer in t.bytes bytes (appendBits keeps the low bytes).
    return v < 0 ? static_cast<std::uint64_t>(static_cast<std::int64_t>(v))
                 : static_cast<std::uint64_t>(v);
}

std::vector<std::byte> niftiFile(
    const Datatype& t, int version, bool big, double slope, double inter) {
    const std::size_t header = version == 1 ? 348 : 540;
    std::vector<std::byte> out(header + 4, std::byte{0});
    putBits(out, 0, header, 4, big);
    const std::int64_t dim[8] = {3, 3, 2, 1, 1, 1, 1, 1};
    for (int i = 0; i < 8; ++i) {
        if (version == 1) {
            putBits(out, 40 + 2 * i, static_cast<std::uint64_t>(dim[i]), 2, big);
            putReal(out, 76 + 4 * i, 1.0, 1, big);
        } else {
            putBits(out, 16 + 8 * i, static_cast<std::uint64_t>(dim[i]), 8, big);
            putReal(out, 104 + 8 * i, 1.0, 2, big);
        }
    }
    putBits(out, version == 1 ? 70 : 12, static_cast<std::uint64_t>(t.code), 2, big);
    putBits(out, version == 1 ? 72 : 14, static_cast<std::uint64_t>(t.bytes * 8), 2, big);
    if (version == 1) {
        putReal(out, 108, static_cast<double>(header + 4), 1, big);
        putReal(out, 112, slope, 1, big);
        putReal(out, 116, inter, 1, big);
        std::memcpy(out.data() + 344, "n+1", 4);
    } else {
        putBits(out, 168, header + 4, 8, big);
        putReal(out, 176, slope, 2, big);
        putReal(out, 184, inter, 2, big);
        std::memcpy(out.data() + 4, "n+2\0\r\n\032\n", 8);
    }
    for (double v : t.raw) appendBits(out, sampleBits(t, v), t.bytes, big);
    return out;
}

struct Scaling {
    const char* what;
    double slope, inter;  // as written; exact in float32
    bool active;
    // Expected storage type per datatype, in the order of datatypes().
    std::vector<VoxelType> types;
};

using VT = VoxelType;
const std::vector<Scaling>& scalings() {
    static const std::vector<Scaling> s = {
        // slope 0 means "no scaling" (nifti1.h): the intercept is ignored.
        {"slope 0",
         0,
         5,
         false,
         {VT::Int16, VT::UInt8, VT::Int16, VT::UInt16, VT::Float32, VT::Float32, VT::Float32,
          VT::Float32}},
        {"identity",
         1,
         0,
         false,
         {VT::Int16, VT::UInt8, VT::Int16, VT::UInt16, VT::Float32, VT::Float32, VT::Float32,
          VT::Float32}},
        // int8 + 128 is 0..255: a 1-byte type becomes uint8.
        {"shift by 128",
         1,
         128,
         true,
         {VT::UInt8, VT::Int16, VT::Float32, VT::Float32, VT::Float32, VT::Float32, VT::Float32,
          VT::Float32}},
        {"slope 2, intercept -3",
         2,
         -3,
         true,
         {VT::Int16, VT::Int16, VT::Float32, VT::Float32, VT::Float32, VT::Float32, VT::Float32,
          VT::Float32}},
        {"slope 0.5, intercept 0.25",
         0.5,
         0.25,
         true,
         {VT::Float32, VT::Float32, VT::Float32, VT::Float32, VT::Float32, VT::Float32, VT::Float32,
          VT::Float32}},
    };
    return s;
}

// What a voxel of `type` holds for the physical value v.
double stored(VoxelType type, double v) {
    if (type != VoxelType::Float32)
        return v;  // the expected types above hold every value exactly
    constexpr double kMax = std::numeric_limits<float>::max();
    if (std::abs(v) > kMax)
        return std::copysign(std::numeric_limits<double>::infinity(), v);
    return static_cast<double>(static_cast<float>(v));
}

void expectVolume(const Result<Volume>& r, const Datatype& t, const Scaling& s, VoxelType type) {
    ASSERT_TRUE(r) << r.error().describe();
    EXPECT_EQ(r->type(), type);
    for (std::size_t n = 0; n < t.raw.size(); ++n) {
        const double physical = s.active ? t.raw[n] * s.slope + s.inter : t.raw[n];
        const auto i = static_cast<std::int64_t>(n % 3), j = static_cast<std::int64_t>(n / 3);
        EXPECT_EQ(r->value(i, j, 0), stored(type, physical)) << "voxel " << n;
    }
}

TEST(NiftiSamples, EveryDatatypeByteOrderAndScaling) {
    for (std::size_t ti = 0; ti < datatypes().size(); ++ti) {
        const Datatype& t = datatypes()[ti];
        for (const Scaling& s : scalings()) {
            for (int version : {1, 2}) {
                for (bool big : {false, true}) {
                    SCOPED_TRACE(std::string(t.name) + ", " + s.what + ", NIfTI-" +
                                 std::to_string(version) + (big ? ", big" : ", little") +
                                 " endian");
                    const auto bytes = niftiFile(t, version, big, s.slope, s.inter);
                    expectVolume(readNiftiBytes(bytes, {}, "samples.nii"), t, s, s.types[ti]);
                }
            }
        }
    }
}

// The same through a file on disk (the streamed read, not the in-memory one).
TEST(NiftiSamples, FilesOnDiskConvertTheSame) {
    test::TempDir dir;
    for (std::size_t ti = 0; ti < datatypes().size(); ++ti) {
        const Datatype& t = datatypes()[ti];
        for (const Scaling& s : scalings()) {
            SCOPED_TRACE(std::string(t.name) + ", " + s.what);
            const auto bytes = niftiFile(t, 1, true, s.slope, s.inter);
            const auto path = dir / "samples.nii";
            {
                std::ofstream out(path, std::ios::binary);
                out.write(reinterpret_cast<const char*>(bytes.data()),
                          static_cast<std::streamsize>(bytes.size()));
            }
            expectVolume(readNifti(path), t, s, s.types[ti]);
        }
    }
}

}  // namespace
}  // namespace lucent::io
