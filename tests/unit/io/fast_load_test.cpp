// Loading straight into the voxel buffer (issue 20, item 1): the parallel preads of plain
// files, the mapped NRRD/MetaImage copy and libdeflate's whole-buffer inflate give the voxels
// that were written, still refuse truncated files and gzip trailers that disagree with the
// header, and still report progress and cancellation.
#include <gtest/gtest.h>
#include <lucent/io/file_util.h>
#include <lucent/io/inflate.h>
#include <lucent/io/metaimage.h>
#include <lucent/io/nifti.h>
#include <lucent/io/nrrd.h>
#include <lucent/io/open.h>
#include <lucent/io/raw.h>
#include <lucent/volume/phantom.h>

#include <algorithm>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "support/test_support.h"

namespace lucent::io {
namespace {

namespace fs = std::filesystem;

Volume phantom(Vec3i dims) {
    HeadPhantomOptions o;
    o.dims = dims;
    auto v = makeHeadPhantom(o);
    LUCENT_CHECK(v.has_value());
    return std::move(v).value();
}

std::vector<std::byte> contentOf(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::vector<char> c((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::vector<std::byte> out(c.size());
    std::memcpy(out.data(), c.data(), c.size());
    return out;
}

void writeContent(const fs::path& path, std::span<const std::byte> bytes) {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(bytes.data()),
              static_cast<std::streamsize>(bytes.size()));
}

void writeText(const fs::path& path, const std::string& header, std::span<const std::byte> data) {
    std::vector<std::byte> all(header.size() + data.size());
    std::memcpy(all.data(), header.data(), header.size());
    std::memcpy(all.data() + header.size(), data.data(), data.size());
    writeContent(path, all);
}

::testing::AssertionResult sameVoxels(const Volume& expected, const Result<Volume>& got) {
    if (!got)
        return ::testing::AssertionFailure() << got.error().describe();
    if (got->type() != expected.type() || got->dims() != expected.dims())
        return ::testing::AssertionFailure() << "type or dims differ";
    const auto a = expected.bytes(), b = got->bytes();
    if (a.size() != b.size() || std::memcmp(a.data(), b.data(), a.size()) != 0)
        return ::testing::AssertionFailure() << "voxel bytes differ";
    return ::testing::AssertionSuccess();
}

// 128 x 128 x 72 int16: 2.25 MiB, above the size from which files are mapped.
const Vec3i kDims{128, 128, 72};

std::string nrrdHeader(const Vec3i& d, const std::string& endian) {
    return "NRRD0004\ntype: int16\ndimension: 3\nsizes: " + std::to_string(d.x) + " " +
           std::to_string(d.y) + " " + std::to_string(d.z) + "\nendian: " + endian +
           "\nencoding: raw\n\n";
}

std::string mhaHeader(const Vec3i& d, const std::string& dataFile) {
    return "ObjectType = Image\nNDims = 3\nBinaryData = True\nBinaryDataByteOrderMSB = False\n"
           "CompressedData = False\nDimSize = " +
           std::to_string(d.x) + " " + std::to_string(d.y) + " " + std::to_string(d.z) +
           "\nElementType = MET_SHORT\nElementDataFile = " + dataFile + "\n";
}

std::vector<std::byte> swapped(std::span<const std::byte> bytes) {
    std::vector<std::byte> out(bytes.begin(), bytes.end());
    swapBytesInPlace(out, 2);
    return out;
}

// Every format written by Lucent or by hand (raw NRRD, raw MetaImage attached and detached,
// raw files of either byte order).
struct Files {
    fs::path nii, niiGz, nrrdGz, nrrdRaw, nrrdBig, mhaCompressed, mhaRaw, mhdRaw, rawLittle, rawBig;
};

Files writeAll(const test::TempDir& tmp, const Volume& v) {
    Files f{tmp / "v.nii", tmp / "v.nii.gz", tmp / "v.nrrd",  tmp / "raw.nrrd",   tmp / "big.nrrd",
            tmp / "v.mha", tmp / "raw.mha",  tmp / "det.mhd", tmp / "little.raw", tmp / "big.raw"};
    LUCENT_CHECK(writeVolume(v, f.nii).has_value());
    LUCENT_CHECK(writeVolume(v, f.niiGz).has_value());
    LUCENT_CHECK(writeVolume(v, f.nrrdGz).has_value());
    LUCENT_CHECK(writeVolume(v, f.mhaCompressed).has_value());
    const auto big = swapped(v.bytes());
    writeText(f.nrrdRaw, nrrdHeader(v.dims(), "little"), v.bytes());
    writeText(f.nrrdBig, nrrdHeader(v.dims(), "big"), big);
    writeText(f.mhaRaw, mhaHeader(v.dims(), "LOCAL"), v.bytes());
    writeText(f.mhdRaw, mhaHeader(v.dims(), "det.raw"), {});
    writeContent(tmp / "det.raw", v.bytes());
    writeContent(f.rawLittle, v.bytes());
    writeContent(f.rawBig, big);
    return f;
}

ReadOptions rawOptions(const Vec3i& dims, Endian endian) {
    ReadOptions o;
    o.rawDims = dims;
    o.rawType = VoxelType::Int16;
    o.rawEndian = endian;
    o.spacingMm = Vec3d{1, 1, 1};
    return o;
}

TEST(FastLoad, EveryPathGivesTheWrittenVoxels) {
    test::TempDir tmp;
    const Volume v = phantom(kDims);
    const Files f = writeAll(tmp, v);
    for (const fs::path& p :
         {f.nii, f.niiGz, f.nrrdGz, f.nrrdRaw, f.nrrdBig, f.mhaCompressed, f.mhaRaw, f.mhdRaw}) {
        EXPECT_TRUE(sameVoxels(v, open(p))) << p;
    }
    EXPECT_TRUE(sameVoxels(v, readRaw(f.rawLittle, rawOptions(kDims, Endian::Little))));
    EXPECT_TRUE(sameVoxels(v, readRaw(f.rawBig, rawOptions(kDims, Endian::Big))));
    // The in-memory readers (the streaming paths) agree.
    EXPECT_TRUE(sameVoxels(v, readNiftiBytes(contentOf(f.nii), {}, f.nii)));
    EXPECT_TRUE(sameVoxels(v, readNiftiBytes(contentOf(f.niiGz), {}, f.niiGz)));
    // One thread or more than there are 16 MiB chunks: the same bytes.
    const Volume large = phantom({256, 256, 200});  // 25 MiB
    ASSERT_TRUE(writeVolume(large, tmp / "large.nii").has_value());
    for (int threads : {1, 2, 5}) {
        ReadOptions o;
        o.threads = threads;
        EXPECT_TRUE(sameVoxels(large, readNifti(tmp / "large.nii", o))) << threads;
    }
}

// The error names the file, and is the code the readers gave for a short file before.
void expectRefused(const Result<Volume>& r, const fs::path& file) {
    ASSERT_FALSE(r.has_value()) << file;
    EXPECT_EQ(r.error().code, ErrorCode::Truncated) << r.error().describe();
    const std::string text = r.error().describe();
    EXPECT_NE(text.find(file.filename().string()), std::string::npos) << text;
    EXPECT_EQ(text.find('\n'), std::string::npos) << text;
}

void truncateToHalf(const fs::path& p) {
    auto c = contentOf(p);
    c.resize(c.size() / 2);
    writeContent(p, c);
}

TEST(FastLoad, TruncatedFilesAreStillRefused) {
    test::TempDir tmp;
    const Volume v = phantom(kDims);
    const Files f = writeAll(tmp, v);
    for (const fs::path& p :
         {f.nii, f.niiGz, f.nrrdGz, f.nrrdRaw, f.mhaCompressed, f.mhaRaw, f.rawLittle}) {
        truncateToHalf(p);
    }
    truncateToHalf(tmp / "det.raw");
    for (const fs::path& p : {f.nii, f.niiGz, f.nrrdGz, f.nrrdRaw, f.mhaCompressed, f.mhaRaw})
        expectRefused(open(p), p);
    expectRefused(open(f.mhdRaw), f.mhdRaw);  // checked before reading: names the header
    expectRefused(readRaw(f.rawLittle, rawOptions(kDims, Endian::Little)), f.rawLittle);
    // A file that shrinks after its size was checked: the preads come short.
    std::vector<std::byte> out(4096);
    const auto shortRead = readFileInto(f.rawLittle, contentOf(f.rawLittle).size() - 100, out);
    ASSERT_FALSE(shortRead.has_value());
    EXPECT_EQ(shortRead.error().code, ErrorCode::Truncated);
    EXPECT_NE(shortRead.error().describe().find("little.raw"), std::string::npos);
}

// Rewrites byte `fromEnd` bytes before the end (the gzip trailer: CRC32 at -8, ISIZE at -4).
void bumpByte(const fs::path& p, std::size_t fromEnd) {
    auto c = contentOf(p);
    c[c.size() - fromEnd] = std::byte(std::to_integer<unsigned>(c[c.size() - fromEnd]) + 1);
    writeContent(p, c);
}

TEST(FastLoad, GzipTrailerThatDisagreesIsRefused) {
    test::TempDir tmp;
    const Volume v = phantom(kDims);
    for (const char* name : {"size.nii.gz", "size.nrrd", "crc.nii.gz", "crc.nrrd"}) {
        const fs::path p = tmp / name;
        ASSERT_TRUE(writeVolume(v, p).has_value());
        // ISIZE no longer the header's size (streamed, the trailer checked at the end), or
        // the right size with a bad CRC (inflated whole, then streamed for the message).
        bumpByte(p, std::string(name).starts_with("size") ? 4 : 8);
        const auto r = open(p);
        ASSERT_FALSE(r.has_value()) << name;
        EXPECT_EQ(r.error().code, ErrorCode::InvalidFormat) << r.error().describe();
        EXPECT_NE(r.error().describe().find(name), std::string::npos) << r.error().describe();
    }
}

TEST(FastLoad, GzipWithAnUnalignedVoxOffsetStreamsTheSameVoxels) {
    test::TempDir tmp;
    const Volume v = phantom(kDims);
    ASSERT_TRUE(writeVolume(v, tmp / "v.nii").has_value());
    auto c = contentOf(tmp / "v.nii");
    std::int32_t sizeofHdr = 0;
    std::memcpy(&sizeofHdr, c.data(), 4);
    // vox_offset + 4, four more bytes before the voxels: no longer a multiple of 16.
    std::size_t voxOffset = 0;
    if (sizeofHdr == 348) {
        float f = 0;
        std::memcpy(&f, c.data() + 108, 4);
        voxOffset = static_cast<std::size_t>(f);
        f += 4;
        std::memcpy(c.data() + 108, &f, 4);
    } else {
        std::int64_t i = 0;
        std::memcpy(&i, c.data() + 168, 8);
        voxOffset = static_cast<std::size_t>(i);
        i += 4;
        std::memcpy(c.data() + 168, &i, 8);
    }
    c.insert(c.begin() + static_cast<std::ptrdiff_t>(voxOffset), 4, std::byte{0});
    writeContent(tmp / "odd.nii.gz", deflate(c, CompressFormat::Gzip));
    EXPECT_TRUE(sameVoxels(v, readNifti(tmp / "odd.nii.gz")));
}

TEST(FastLoad, InflateIntoAgreesWithTheStreamingInflater) {
    std::vector<std::byte> data(3 << 20);
    for (std::size_t i = 0; i < data.size(); ++i) data[i] = std::byte((i * 7 + i / 1000) & 0xff);
    for (CompressFormat format : {CompressFormat::Gzip, CompressFormat::Zlib}) {
        const auto packed = deflate(data, format);
        std::vector<std::byte> out(data.size());
        const auto more = inflateInto(packed, out, "x");
        ASSERT_TRUE(more.has_value()) << more.error().describe();
        EXPECT_FALSE(*more);
        EXPECT_EQ(out, data);
        // Fewer bytes wanted than the stream holds: the stream continues past them.
        std::vector<std::byte> part(data.size() - 10);
        const auto partial = inflateInto(packed, part, "x");
        ASSERT_TRUE(partial.has_value()) << partial.error().describe();
        EXPECT_TRUE(*partial);
        EXPECT_TRUE(std::equal(part.begin(), part.end(), data.begin()));
        // More wanted than it holds.
        std::vector<std::byte> tooMany(data.size() + 1);
        const auto refused = inflateInto(packed, tooMany, "x");
        ASSERT_FALSE(refused.has_value());
        EXPECT_EQ(refused.error().code, ErrorCode::Truncated);
    }
    // Two gzip members make one stream.
    const std::size_t half = data.size() / 2;
    auto two = deflate(std::span(data).first(half), CompressFormat::Gzip);
    const auto second = deflate(std::span(data).subspan(half), CompressFormat::Gzip);
    two.insert(two.end(), second.begin(), second.end());
    std::vector<std::byte> out(data.size());
    ASSERT_TRUE(inflateInto(two, out, "x").has_value());
    EXPECT_EQ(out, data);
}

TEST(FastLoad, ProgressAndCancellationOfEveryPath) {
    test::TempDir tmp;
    // 64 MiB and more: inflated whole on a helper thread while progress is reported.
    const Volume v = phantom({256, 256, 520});
    ASSERT_TRUE(writeVolume(v, tmp / "v.nii.gz").has_value());
    ASSERT_TRUE(writeVolume(v, tmp / "v.nii").has_value());
    writeContent(tmp / "v.raw", v.bytes());
    std::vector<double> seen;
    for (const char* name : {"v.nii.gz", "v.nii", "v.raw"}) {
        seen.clear();
        const fs::path p = tmp / name;
        ReadOptions o =
            p.extension() == ".raw" ? rawOptions(v.dims(), Endian::Little) : ReadOptions{};
        o.progress = [&](double f) {
            seen.push_back(f);
            return true;
        };
        EXPECT_TRUE(sameVoxels(v, open(p, o))) << name;
        ASSERT_FALSE(seen.empty()) << name;
        EXPECT_TRUE(std::is_sorted(seen.begin(), seen.end())) << name;
        EXPECT_DOUBLE_EQ(seen.back(), 1.0) << name;
        ReadOptions cancel = o;
        cancel.progress = [](double) { return false; };
        const auto cancelled = open(p, cancel);
        ASSERT_FALSE(cancelled.has_value()) << name;
        EXPECT_EQ(cancelled.error().code, ErrorCode::Cancelled) << name;
    }
}

}  // namespace
}  // namespace lucent::io
