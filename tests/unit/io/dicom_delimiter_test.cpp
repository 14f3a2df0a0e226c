// Delimitation items (PS3.5 7.5) carry a zero length. GDCM reads a non-zero one as the length
// of a value and allocates it (fuzz_dicom: a 7790-byte file made it allocate 4 GB), so the
// structure check refuses such files before GDCM sees them.
#include <gtest/gtest.h>
#include <lucent/io/dicom.h>

#include <cstring>
#include <fstream>
#include <iterator>
#include <string>

#include "support/test_support.h"

namespace lucent::io {
namespace {

std::string corpusFile(const char* name) {
    std::ifstream in(test::sourceDir() / "tests/fuzz/corpus/dicom" / name, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

Result<Volume> read(const std::string& bytes) {
    ReadOptions options;
    options.maxBytes = 64ull << 20;
    return readDicomBuffer(std::as_bytes(std::span(bytes.data(), bytes.size())), options,
                           "rle.dcm");
}

TEST(DicomDelimiter, TheUnchangedRleFileReads) {
    EXPECT_TRUE(read(corpusFile("mr_small_rle.dcm")));
}

TEST(DicomDelimiter, SequenceDelimiterWithALengthIsRefusedBeforeDecoding) {
    std::string bytes = corpusFile("mr_small_rle.dcm");
    const std::size_t at = bytes.rfind(std::string("\xfe\xff\xdd\xe0\0\0\0\0", 8));
    ASSERT_NE(at, std::string::npos);
    const std::uint32_t huge = 0xfd000000u;  // what the fuzzer found: GDCM allocated this
    std::memcpy(bytes.data() + at + 4, &huge, 4);
    auto volume = read(bytes);
    ASSERT_FALSE(volume);
    EXPECT_EQ(volume.error().code, ErrorCode::InvalidFormat);
    EXPECT_NE(volume.error().message.find("sequence delimiter with a non-zero length"),
              std::string::npos)
        << volume.error().describe();
}

}  // namespace
}  // namespace lucent::io

namespace lucent::io {
namespace {

// Encapsulated (undefined-length) OB is PixelData's alone: GDCM asserts (aborts the process)
// on it under any other tag, as fuzz_dicom found for 18 tags from (0001,0800) to (FFFD,0010).
TEST(DicomDelimiter, UndefinedLengthObOutsidePixelDataIsRefused) {
    std::string bytes = corpusFile("mr_small_rle.dcm");
    const std::size_t at = bytes.rfind(std::string("\xe0\x7f\x10\x00OB\0\0\xff\xff\xff\xff", 12));
    ASSERT_NE(at, std::string::npos);
    bytes[at + 2] = '\x18';  // (7FE0,0018)
    auto volume = read(bytes);
    ASSERT_FALSE(volume);
    EXPECT_EQ(volume.error().code, ErrorCode::InvalidFormat);
    EXPECT_NE(volume.error().message.find("undefined length"), std::string::npos)
        << volume.error().describe();
}

}  // namespace
}  // namespace lucent::io
