// The one inflate facility (issue 13, item 4): bounded output, truncation and corruption as
// errors naming the file, concatenated gzip members, raw deflate, file input, and the
// deflated-DICOM check bounded by the memory limit instead of a fixed 1 GiB.
#include <gtest/gtest.h>
#include <lucent/io/dicom.h>
#include <lucent/io/file_util.h>
#include <lucent/io/inflate.h>
#include <zlib.h>

#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "support/dicom_bytes.h"
#include "support/test_support.h"

namespace lucent::io {
namespace {

std::vector<std::byte> pattern(std::size_t n) {
    std::vector<std::byte> v(n);
    for (std::size_t i = 0; i < n; ++i) v[i] = std::byte((i * 7 + i / 251) & 0xff);
    return v;
}

std::vector<std::byte> rawDeflate(std::span<const std::byte> data) {
    z_stream zs{};
    deflateInit2(&zs, 6, Z_DEFLATED, -15, 8, Z_DEFAULT_STRATEGY);
    std::vector<std::byte> out(deflateBound(&zs, uLong(data.size())) + 64);
    zs.next_in = reinterpret_cast<Bytef*>(const_cast<std::byte*>(data.data()));
    zs.avail_in = uInt(data.size());
    zs.next_out = reinterpret_cast<Bytef*>(out.data());
    zs.avail_out = uInt(out.size());
    deflate(&zs, Z_FINISH);
    out.resize(zs.total_out);
    deflateEnd(&zs);
    return out;
}

void expectError(const Result<std::vector<std::byte>>& r, ErrorCode code, const char* path) {
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().code, code) << r.error().describe();
    EXPECT_EQ(r.error().path, path);
}

TEST(Inflate, RoundTripsGzipAndZlib) {
    const auto plain = pattern(300000);
    for (auto format : {CompressFormat::Gzip, CompressFormat::Zlib}) {
        auto out = inflateAll(deflate(plain, format), 1 << 20, "a.gz");
        ASSERT_TRUE(out) << out.error().describe();
        EXPECT_EQ(*out, plain);
    }
}

TEST(Inflate, OutputBeyondTheLimitIsTooLarge) {
    const auto packed = deflate(std::vector<std::byte>(1 << 20), CompressFormat::Gzip);
    expectError(inflateAll(packed, 1 << 19, "bomb.gz"), ErrorCode::TooLarge, "bomb.gz");
    // Exactly the limit is fine.
    auto exact = inflateAll(packed, 1 << 20, "bomb.gz");
    ASSERT_TRUE(exact) << exact.error().describe();
    EXPECT_EQ(exact->size(), std::size_t(1) << 20);
}

TEST(Inflate, TruncatedAndCorruptStreamsAreErrorsNamingTheFile) {
    const auto packed = deflate(pattern(100000), CompressFormat::Gzip);
    const std::vector<std::byte> cut(packed.begin(), packed.begin() + packed.size() / 2);
    expectError(inflateAll(cut, 1 << 20, "cut.gz"), ErrorCode::Truncated, "cut.gz");
    auto corrupt = packed;
    for (std::size_t i = 20; i < 60; ++i) corrupt[i] = std::byte{0xff};
    expectError(inflateAll(corrupt, 1 << 20, "bad.gz"), ErrorCode::InvalidFormat, "bad.gz");
    // A wrong checksum is corruption too.
    auto badCrc = packed;
    badCrc[badCrc.size() - 6] ^= std::byte{0x01};
    expectError(inflateAll(badCrc, 1 << 20, "crc.gz"), ErrorCode::InvalidFormat, "crc.gz");
}

TEST(Inflate, ConcatenatedGzipMembersContinueTheStream) {
    const auto a = pattern(5000), b = pattern(7000);
    auto packed = deflate(a, CompressFormat::Gzip);
    const auto second = deflate(b, CompressFormat::Gzip);
    packed.insert(packed.end(), second.begin(), second.end());
    auto out = inflateAll(packed, 1 << 20, "two.gz");
    ASSERT_TRUE(out) << out.error().describe();
    ASSERT_EQ(out->size(), a.size() + b.size());
    EXPECT_TRUE(std::equal(b.begin(), b.end(), out->begin() + std::ptrdiff_t(a.size())));
}

TEST(Inflate, IntoExactlyTheWantedSize) {
    const auto plain = pattern(4096);
    const auto packed = deflate(plain, CompressFormat::Zlib);
    std::vector<std::byte> out(4096);
    auto all = inflateInto(packed, out, "x.raw.gz");
    ASSERT_TRUE(all) << all.error().describe();
    EXPECT_FALSE(*all);
    EXPECT_EQ(out, plain);
    std::vector<std::byte> part(1000);
    auto some = inflateInto(packed, part, "x.raw.gz");
    ASSERT_TRUE(some);
    EXPECT_TRUE(*some);  // the stream continues past the wanted bytes
    std::vector<std::byte> more(5000);
    auto tooFew = inflateInto(packed, more, "x.raw.gz");
    ASSERT_FALSE(tooFew);
    EXPECT_EQ(tooFew.error().code, ErrorCode::Truncated);
    EXPECT_EQ(tooFew.error().path, "x.raw.gz");
}

TEST(Inflate, PrefixStopsAtTheLimitAndToleratesAShortStream) {
    const auto plain = pattern(100000);
    const auto packed = deflate(plain, CompressFormat::Gzip);
    auto head = inflatePrefix(packed, 540, "h.nii.gz");
    ASSERT_TRUE(head);
    EXPECT_EQ(*head, std::vector<std::byte>(plain.begin(), plain.begin() + 540));
    const std::vector<std::byte> cut(packed.begin(), packed.begin() + 200);
    auto shortHead = inflatePrefix(cut, 100000, "h.nii.gz");
    ASSERT_TRUE(shortHead);
    EXPECT_LT(shortHead->size(), plain.size());
    int calls = 0;
    auto cancelled = inflatePrefix(packed, plain.size(), "h.nii.gz", [&](double) {
        ++calls;
        return false;
    });
    ASSERT_FALSE(cancelled);
    EXPECT_EQ(cancelled.error().code, ErrorCode::Cancelled);
    EXPECT_EQ(calls, 1);
}

TEST(Inflate, RawDeflateFromAFileOffset) {
    test::TempDir dir;
    const auto plain = pattern(400000);  // several 128 KiB input chunks
    const auto packed = rawDeflate(plain);
    const auto file = dir / "raw.bin";
    {
        std::ofstream out(file, std::ios::binary);
        out << "HEADER";
        out.write(reinterpret_cast<const char*>(packed.data()), std::streamsize(packed.size()));
    }
    auto in = Inflater::fromFile(file, 6, DeflateWrapper::Raw);
    ASSERT_TRUE(in) << in.error().describe();
    auto text = inflateAllToString(*in, 1 << 20, "data");
    ASSERT_TRUE(text) << text.error().describe();
    ASSERT_EQ(text->size(), plain.size());
    EXPECT_EQ(std::memcmp(text->data(), plain.data(), plain.size()), 0);
    auto small = Inflater::fromFile(file, 6, DeflateWrapper::Raw);
    ASSERT_TRUE(small);
    auto refused = inflateAllToString(*small, 1000, "deflated data set");
    ASSERT_FALSE(refused);
    EXPECT_EQ(refused.error().code, ErrorCode::TooLarge);
    EXPECT_EQ(refused.error().path, file);
}

// A Deflated Explicit VR Little Endian file: the meta group as is, the data set raw-deflated
// (enough for the structural check that runs before GDCM reads the file).
std::string deflatedDicom(std::size_t privateBytes) {
    test::DicomImage im;
    im.transferSyntax = "1.2.840.10008.1.2.1.99";
    std::string file = test::dicomFile(im);
    const std::size_t dataSet = file.find(std::string("\x08\x00\x16\x00UI", 6));
    LUCENT_CHECK(dataSet != std::string::npos);
    std::string body = file.substr(dataSet);
    if (privateBytes > 0) {
        // A large private OB element before PixelData (elements stay in tag order).
        test::DicomBytes p;
        p.element(0x0009, 0x1010, "OB", std::string(privateBytes, '\0'));
        const std::size_t at = body.find(std::string("\x20\x00\x0e\x00UI", 6));
        body.insert(at, p.data);
    }
    const auto packed = rawDeflate(std::as_bytes(std::span(body.data(), body.size())));
    return file.substr(0, dataSet) +
           std::string(reinterpret_cast<const char*>(packed.data()), packed.size());
}

TEST(Inflate, DeflatedDicomReads) {
    LUCENT_REQUIRE_DATA(file, "dicom_robustness/pydicom_test_files/image_dfl.dcm");
    auto v = readDicom(file);
    ASSERT_TRUE(v) << v.error().describe();
    EXPECT_EQ(v->dims(), (Vec3i{512, 512, 1}));
}

TEST(Inflate, DeflatedDicomIsBoundedByTheMemoryLimit) {
    // 4 MiB of zeros deflate to a few KB; the image itself is 8 KB. The check used to inflate
    // up to a fixed 1 GiB whatever the limit.
    const std::string file = deflatedDicom(std::size_t(4) << 20);
    ReadOptions options;
    options.maxBytes = std::size_t(1) << 20;
    auto v = readDicomBuffer(std::as_bytes(std::span(file.data(), file.size())), options, "d.dcm");
    ASSERT_FALSE(v);
    EXPECT_EQ(v.error().code, ErrorCode::TooLarge) << v.error().describe();
    EXPECT_EQ(v.error().path, "d.dcm");
    EXPECT_NE(v.error().message.find("deflated data set"), std::string::npos) << v.error().message;
}

}  // namespace
}  // namespace lucent::io
