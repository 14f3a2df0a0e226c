// MetaImage NDims (issue 13): the message said "expected 2 or 3" while 1..16 passed the check.
// A volume reader takes 2D and 3D images, and more axes only when those past the third have
// size 1; the messages now say exactly that.
#include <gtest/gtest.h>
#include <lucent/io/metaimage.h>

#include <cstring>
#include <string>
#include <vector>

namespace lucent::io {
namespace {

Result<Volume> readHeader(const std::string& ndims, const std::string& dims, std::size_t bytes) {
    const std::string text = "ObjectType = Image\nNDims = " + ndims + "\nDimSize = " + dims +
                             "\nElementType = MET_UCHAR\nElementDataFile = LOCAL\n" +
                             std::string(bytes, '\1');
    std::vector<std::byte> data(text.size());
    std::memcpy(data.data(), text.data(), text.size());
    return readMetaImageBytes(data, {}, "n.mha");
}

void expectRefused(const Result<Volume>& r, ErrorCode code, const std::string& fragment) {
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().code, code) << r.error().describe();
    EXPECT_NE(r.error().message.find(fragment), std::string::npos) << r.error().message;
    EXPECT_EQ(r.error().path, "n.mha");
}

TEST(MetaImageNDims, TwoAndThreeAxesRead) {
    auto two = readHeader("2", "3 2", 6);
    ASSERT_TRUE(two) << two.error().describe();
    EXPECT_EQ(two->dims(), (Vec3i{3, 2, 1}));
    auto three = readHeader("3", "3 2 2", 12);
    ASSERT_TRUE(three) << three.error().describe();
    EXPECT_EQ(three->dims(), (Vec3i{3, 2, 2}));
}

TEST(MetaImageNDims, MoreAxesReadWhenThosePastTheThirdHaveSizeOne) {
    auto four = readHeader("4", "3 2 2 1", 12);
    ASSERT_TRUE(four) << four.error().describe();
    EXPECT_EQ(four->dims(), (Vec3i{3, 2, 2}));
    expectRefused(readHeader("4", "3 2 2 2", 24), ErrorCode::Unsupported,
                  "axes past the third must have size 1");
}

TEST(MetaImageNDims, OneAxisIsNotAVolume) {
    expectRefused(readHeader("1", "8", 8), ErrorCode::Unsupported, "only 2D and 3D images");
}

TEST(MetaImageNDims, TooManyAxesSayTheLimit) {
    expectRefused(readHeader("17", "2 2 2 1 1 1 1 1 1 1 1 1 1 1 1 1 1", 8), ErrorCode::Unsupported,
                  "up to 16 axes");
}

TEST(MetaImageNDims, NotANumberOfAxesIsInvalid) {
    for (const char* bad : {"0", "-3", "three", "2.5"}) {
        auto r = readHeader(bad, "2 2 2", 8);
        expectRefused(r, ErrorCode::InvalidFormat, "expected a number of axes");
        if (!r) {
            EXPECT_EQ(r.error().message.find("expected 2 or 3\""), std::string::npos);
        }
    }
}

}  // namespace
}  // namespace lucent::io
