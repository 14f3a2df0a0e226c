// Hostile headers the readers must refuse (or warn about) with a message naming the field:
// NIfTI quaternions that are not rotations, bitpix/datatype mismatches, out-of-range voxel
// sizes and offsets, unknown transform codes; repeated MetaImage keys; wrapped raw header
// sizes; DICOM headers promising more pixels than PixelData holds; --spacing on a format
// with its own spacing. Files are built byte by byte from the public format definitions.
#include <gtest/gtest.h>
#include <lucent/io/dicom.h>
#include <lucent/io/metaimage.h>
#include <lucent/io/nifti.h>
#include <lucent/io/nrrd.h>
#include <lucent/io/open.h>
#include <lucent/io/raw.h>
#include <zlib.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "support/dicom_bytes.h"
#include "support/test_support.h"

namespace lucent::io {
namespace {

namespace fs = std::filesystem;

// A little-endian NIfTI-1 (348-byte header, nifti1.h offsets) or NIfTI-2 (540) file.
struct Nifti {
    int version = 1;
    std::vector<unsigned char> bytes;
    explicit Nifti(int v = 1) : version(v) {
        const std::size_t header = v == 1 ? 348 : 540;
        bytes.assign(header + 4, 0);
        put<std::int32_t>(0, std::int32_t(header));
        if (v == 1) {
            std::memcpy(bytes.data() + 344, "n+1", 4);
            put<float>(108, float(header + 4));
        } else {
            std::memcpy(bytes.data() + 4, "n+2\0\r\n\032\n", 8);
            put<std::int64_t>(168, std::int64_t(header + 4));
        }
        dims(2, 2, 2);
        datatype(4, 16);
        pixdim(1, 1, 1);
    }
    template <class T>
    void put(std::size_t off, T value) {
        std::memcpy(bytes.data() + off, &value, sizeof value);
    }
    void real(std::size_t off1, std::size_t off2, int i, double v) {
        if (version == 1) {
            put<float>(off1 + 4 * i, float(v));
        } else {
            put<double>(off2 + 8 * i, v);
        }
    }
    Nifti& dims(std::int64_t x, std::int64_t y, std::int64_t z) {
        const std::int64_t d[8] = {3, x, y, z, 1, 1, 1, 1};
        for (int i = 0; i < 8; ++i) {
            if (version == 1) {
                put<std::int16_t>(40 + 2 * i, std::int16_t(d[i]));
            } else {
                put<std::int64_t>(16 + 8 * i, d[i]);
            }
        }
        return *this;
    }
    Nifti& datatype(std::int16_t code, std::int16_t bitpix) {
        put<std::int16_t>(version == 1 ? 70 : 12, code);
        put<std::int16_t>(version == 1 ? 72 : 14, bitpix);
        return *this;
    }
    Nifti& pixdim(double x, double y, double z, double qfac = 1) {
        const double p[4] = {qfac, x, y, z};
        for (int i = 0; i < 4; ++i) real(76, 104, i, p[i]);
        return *this;
    }
    Nifti& qform(int code, double b, double c, double d) {
        if (version == 1) {
            put<std::int16_t>(252, std::int16_t(code));
        } else {
            put<std::int32_t>(344, code);
        }
        const double q[3] = {b, c, d};
        for (int i = 0; i < 3; ++i) real(256, 352, i, q[i]);
        return *this;
    }
    Nifti& sform(int code, double scale) {
        if (version == 1) {
            put<std::int16_t>(254, std::int16_t(code));
        } else {
            put<std::int32_t>(348, code);
        }
        for (int r = 0; r < 3; ++r) real(280, 400, r * 4 + r, scale);
        return *this;
    }
    Nifti& scaling(double slope, double inter) {
        real(112, 176, 0, slope);
        real(112, 176, 1, inter);
        return *this;
    }
    template <class T>
    Nifti& data(const std::vector<T>& values) {
        const std::size_t off = bytes.size();
        bytes.resize(off + values.size() * sizeof(T));
        std::memcpy(bytes.data() + off, values.data(), values.size() * sizeof(T));
        return *this;
    }
    Nifti& int16Data() { return data(std::vector<std::int16_t>(8, 7)); }
    std::vector<std::byte> span() const {
        std::vector<std::byte> out(bytes.size());
        std::memcpy(out.data(), bytes.data(), bytes.size());
        return out;
    }
};

struct Warnings {
    std::vector<std::string> lines;
    ReadOptions options() {
        ReadOptions o;
        o.warn = [this](const std::string& w) { lines.push_back(w); };
        return o;
    }
    bool any(const std::string& text) const {
        for (const auto& l : lines)
            if (l.find(text) != std::string::npos)
                return true;
        return false;
    }
};

Result<Volume> readNii(const Nifti& n, const ReadOptions& options = {}) {
    const auto bytes = n.span();
    return readNiftiBytes(bytes, options, "hostile.nii");
}

void expectError(const Result<Volume>& r, ErrorCode code, const std::string& text) {
    ASSERT_FALSE(r) << "accepted; expected: " << text;
    EXPECT_EQ(r.error().code, code) << r.error().describe();
    EXPECT_NE(r.error().message.find(text), std::string::npos) << r.error().describe();
}

TEST(ReaderSafety, NiftiQuaternionWhoseSquaresExceedOneIsRefused) {
    expectError(readNii(Nifti().qform(1, 1, 1, 1).int16Data()), ErrorCode::InvalidFormat,
                "quatern_b");
    // A 180-degree rotation stored in float32 rounds to a hair above 1: still read.
    const double h = std::sqrt(0.5) * (1 + 1e-7);
    auto ok = readNii(Nifti().qform(1, 0, h, h).int16Data());
    ASSERT_TRUE(ok) << ok.error().describe();
}

TEST(ReaderSafety, NiftiBitpixMustMatchDatatype) {
    expectError(readNii(Nifti().datatype(4, 8).int16Data()), ErrorCode::InvalidFormat, "bitpix=8");
}

TEST(ReaderSafety, NiftiBinaryDatatypeIsUnsupported) {
    expectError(readNii(Nifti().datatype(1, 1).int16Data()), ErrorCode::Unsupported, "datatype 1");
}

TEST(ReaderSafety, NiftiVoxelSizesOutsideTheRangeAreRefusedNamingTheField) {
    for (double p : {1e30, 1e-38}) {
        expectError(readNii(Nifti().pixdim(p, 1, 1).int16Data()), ErrorCode::InvalidFormat,
                    "pixdim[1]");
        expectError(readNii(Nifti().sform(1, p).int16Data()), ErrorCode::InvalidFormat, "sform");
    }
}

TEST(ReaderSafety, NiftiUnknownTransformCodesWarnSayingWhichWasUsed) {
    Warnings w;
    auto r = readNii(Nifti().qform(9, 0, 0, 0).int16Data(), w.options());
    ASSERT_TRUE(r) << r.error().describe();
    EXPECT_TRUE(w.any("qform_code=9")) << (w.lines.empty() ? "" : w.lines[0]);
    EXPECT_TRUE(w.any("from the qform"));
    Warnings w2;
    ASSERT_TRUE(readNii(Nifti().sform(-3, 1).qform(1, 0, 0, 0).int16Data(), w2.options()));
    EXPECT_TRUE(w2.any("sform_code=-3"));
    EXPECT_TRUE(w2.any("from the qform"));
}

TEST(ReaderSafety, Nifti2HugeVoxOffsetSaysItIsBeyondTheFile) {
    Nifti n(2);
    n.int16Data();
    n.put<std::int64_t>(168, std::int64_t(1) << 60);
    expectError(readNii(n), ErrorCode::InvalidFormat, "beyond the end of the file");
    n.put<std::int64_t>(168, 1 << 20);
    expectError(readNii(n), ErrorCode::InvalidFormat, "beyond the end of the file");
}

std::vector<std::byte> gzip(const std::vector<unsigned char>& in) {
    uLongf size = compressBound(uLong(in.size())) + 64;
    std::vector<unsigned char> out(size);
    z_stream zs{};
    deflateInit2(&zs, 6, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY);
    zs.next_in = const_cast<unsigned char*>(in.data());
    zs.avail_in = uInt(in.size());
    zs.next_out = out.data();
    zs.avail_out = uInt(out.size());
    deflate(&zs, Z_FINISH);
    out.resize(zs.total_out);
    deflateEnd(&zs);
    std::vector<std::byte> b(out.size());
    std::memcpy(b.data(), out.data(), out.size());
    return b;
}

TEST(ReaderSafety, NiftiFilesStreamIntoTheVolumeAcrossChunks) {
    // 1500x800x1 int16 (more than one conversion chunk), values i - 700, slope 0.5, inter 10.
    test::TempDir dir;
    const std::int64_t nx = 1500, ny = 800;
    std::vector<std::int16_t> values(std::size_t(nx * ny));
    for (std::size_t i = 0; i < values.size(); ++i) values[i] = std::int16_t(int(i % 3000) - 700);
    Nifti scaled;
    scaled.dims(nx, ny, 1).scaling(0.5, 10).data(values);
    Nifti plain;
    plain.dims(nx, ny, 1).data(values);
    for (bool gz : {false, true}) {
        for (const Nifti* n : {&scaled, &plain}) {
            const fs::path p = dir / (gz ? "v.nii.gz" : "v.nii");
            std::ofstream out(p, std::ios::binary);
            if (gz) {
                const auto packed = gzip(n->bytes);
                out.write(reinterpret_cast<const char*>(packed.data()),
                          std::streamsize(packed.size()));
            } else {
                out.write(reinterpret_cast<const char*>(n->bytes.data()),
                          std::streamsize(n->bytes.size()));
            }
            out.close();
            auto v = readNifti(p);
            ASSERT_TRUE(v) << v.error().describe();
            const bool isScaled = n == &scaled;
            for (std::int64_t idx : {std::int64_t(0), std::int64_t(1) << 20, nx * ny - 1}) {
                const double raw = values[std::size_t(idx)];
                EXPECT_EQ(v->value(idx % nx, idx / nx, 0), isScaled ? raw * 0.5 + 10 : raw) << idx;
            }
            // Cut the file short: truncated, not a crash or a partial volume.
            fs::resize_file(p, fs::file_size(p) * 3 / 4);
            auto cut = readNifti(p);
            ASSERT_FALSE(cut);
            EXPECT_EQ(cut.error().code, ErrorCode::Truncated) << cut.error().describe();
        }
    }
}

TEST(ReaderSafety, MetaImageRepeatedKeyIsRefusedNamingIt) {
    const std::string text =
        "NDims = 3\nDimSize = 2 2 2\nElementSpacing = 1 1 1\nElementSpacing = 2 2 2\n"
        "ElementType = MET_UCHAR\nElementDataFile = LOCAL\n" +
        std::string(8, 'x');
    std::vector<std::byte> bytes(text.size());
    std::memcpy(bytes.data(), text.data(), text.size());
    expectError(readMetaImageBytes(bytes, {}, "dup.mha"), ErrorCode::InvalidFormat,
                "ElementSpacing");
}

TEST(ReaderSafety, TextHeaderSpacingsOutsideTheRangeAreRefused) {
    for (const char* s : {"1e30", "1e-38"}) {
        const std::string mha = std::string("NDims = 3\nDimSize = 2 2 2\nElementSpacing = 1 ") + s +
                                " 1\nElementType = MET_UCHAR\nElementDataFile = LOCAL\n" +
                                std::string(8, 'x');
        std::vector<std::byte> a(mha.size());
        std::memcpy(a.data(), mha.data(), mha.size());
        expectError(readMetaImageBytes(a, {}, "s.mha"), ErrorCode::InvalidFormat, "ElementSpacing");
        const std::string nrrd =
            std::string("NRRD0004\ntype: uint8\ndimension: 3\nsizes: 2 2 2\nspacings: 1 1 ") + s +
            "\nencoding: raw\n\n" + std::string(8, 'x');
        std::vector<std::byte> b(nrrd.size());
        std::memcpy(b.data(), nrrd.data(), nrrd.size());
        expectError(readNrrdBytes(b, {}, "s.nrrd"), ErrorCode::InvalidFormat, "spacing");
    }
}

TEST(ReaderSafety, RawHeaderLargerThanTheFileSaysSo) {
    test::TempDir dir;
    const fs::path p = dir / "v.raw";
    std::ofstream(p, std::ios::binary) << std::string(16, 'x');
    ReadOptions o;
    o.rawDims = Vec3i{2, 2, 2};
    o.rawType = VoxelType::UInt8;
    o.rawHeaderBytes = std::numeric_limits<std::uint64_t>::max() - 3;
    auto r = readRaw(p, o);
    expectError(r, ErrorCode::InvalidFormat, "more than the file's 16 bytes");
    o.rawHeaderBytes = 12;
    expectError(readRaw(p, o), ErrorCode::Truncated, "4 bytes after the 12 header bytes");
}

TEST(ReaderSafety, SpacingOptionOnAFormatWithItsOwnSpacingWarns) {
    test::TempDir dir;
    const fs::path p = dir / "v.nii";
    const Nifti n = Nifti().int16Data();
    std::ofstream(p, std::ios::binary)
        .write(reinterpret_cast<const char*>(n.bytes.data()), std::streamsize(n.bytes.size()));
    Warnings w;
    ReadOptions o = w.options();
    o.spacingMm = Vec3d{3, 3, 3};
    auto v = open(p, o);
    ASSERT_TRUE(v) << v.error().describe();
    EXPECT_EQ(v->spacingMm().x, 1);
    EXPECT_TRUE(w.any("--spacing is ignored"));
}

Result<Volume> readDicomImage(const test::DicomImage& im) {
    const std::string file = test::dicomFile(im);
    std::vector<std::byte> bytes(file.size());
    std::memcpy(bytes.data(), file.data(), file.size());
    ReadOptions o;
    o.maxBytes = 1ull << 30;  // without the PixelData check the million frames fail only on size
    return readDicomBuffer(bytes, o, "hostile.dcm");
}

TEST(ReaderSafety, DicomFramesBeyondPixelDataAreRefusedBeforeAllocating) {
    test::DicomImage im;
    im.frames = "1000000";
    expectError(readDicomImage(im), ErrorCode::Truncated, "PixelData holds 8192 bytes");
    im.frames = "1";
    auto ok = readDicomImage(im);
    ASSERT_TRUE(ok) << ok.error().describe();
}

TEST(ReaderSafety, DicomHeaderValuesOutOfRange) {
    test::DicomImage rows0;
    rows0.rows = 0;
    expectError(readDicomImage(rows0), ErrorCode::InvalidFormat, "Rows is 0");
    test::DicomImage spacing;
    spacing.pixelSpacing = "1e-38\\1";
    expectError(readDicomImage(spacing), ErrorCode::InvalidFormat, "PixelSpacing");
    test::DicomImage far;
    far.zText = "1e300";
    expectError(readDicomImage(far), ErrorCode::InvalidFormat, "ImagePositionPatient");
    test::DicomImage ts;
    ts.transferSyntax = "1.2.3.4.5.6.7.8.9";
    expectError(readDicomImage(ts), ErrorCode::Unsupported, "1.2.3.4.5.6.7.8.9");
}

TEST(ReaderSafety, DicomMemoryLimitCountsTheDecodingBuffers) {
    // 64x64x100 frames of 32-bit samples go through GDCM, which holds the pixel data and the
    // decoded frames besides the 1.6 MB volume: 3 MiB is not enough for the peak.
    test::DicomImage im;
    im.frames = "100";
    im.bitsAllocated = 32;
    im.pixelBytes = 64 * 64 * 4 * 100;
    const std::string file = test::dicomFile(im);
    std::vector<std::byte> bytes(file.size());
    std::memcpy(bytes.data(), file.data(), file.size());
    ReadOptions o;
    o.threads = 1;
    o.maxBytes = 3 << 20;
    expectError(readDicomBuffer(bytes, o, "wide.dcm"), ErrorCode::TooLarge, "decoding buffers");
    o.maxBytes = 16 << 20;
    auto ok = readDicomBuffer(bytes, o, "wide.dcm");
    ASSERT_TRUE(ok) << ok.error().describe();
    EXPECT_EQ(ok->dims().z, 100);
}

}  // namespace
}  // namespace lucent::io
