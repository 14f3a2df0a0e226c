// Spacings above 1e4 mm (issue 13): once reported as "not positive". Spacings up to the readers'
// limit (1e6 mm) are read, and one beyond it is refused with the value and the expected range.
#include <gtest/gtest.h>
#include <lucent/io/dicom.h>
#include <lucent/io/metaimage.h>

#include <cstring>
#include <string>
#include <vector>

#include "support/dicom_bytes.h"

namespace lucent::io {
namespace {

std::vector<std::byte> bytesOf(const std::string& s) {
    std::vector<std::byte> out(s.size());
    std::memcpy(out.data(), s.data(), s.size());
    return out;
}

Result<Volume> dicomWithPixelSpacing(const std::string& spacing) {
    test::DicomImage im;
    im.rows = im.columns = 4;
    im.pixelBytes = 4 * 4 * 2;
    im.pixelSpacing = spacing;
    return readDicomBuffer(bytesOf(test::dicomFile(im)), {}, "s.dcm");
}

Result<Volume> metaImageWithSpacing(const std::string& spacing) {
    return readMetaImageBytes(
        bytesOf("NDims = 3\nDimSize = 2 2 2\nElementSpacing = " + spacing +
                "\nElementType = MET_UCHAR\nElementDataFile = LOCAL\n" + std::string(8, '\0')),
        {}, "s.mha");
}

void expectSaysWhatIsWrong(const Result<Volume>& r, const std::string& field) {
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().code, ErrorCode::InvalidFormat);
    const std::string& m = r.error().message;
    EXPECT_NE(m.find(field), std::string::npos) << m;
    EXPECT_NE(m.find("2e+06"), std::string::npos) << m;
    EXPECT_NE(m.find("expected 1e-06 to 1e+06 mm"), std::string::npos) << m;
    EXPECT_EQ(m.find("positive"), std::string::npos) << m;
}

TEST(SpacingLimits, LargeDicomPixelSpacingReads) {
    auto v = dicomWithPixelSpacing("2e4\\3e4");
    ASSERT_TRUE(v) << v.error().describe();
    EXPECT_DOUBLE_EQ(v->spacingMm().x, 3e4);  // PixelSpacing is (row step, column step)
    EXPECT_DOUBLE_EQ(v->spacingMm().y, 2e4);
}

TEST(SpacingLimits, DicomPixelSpacingBeyondTheLimitSaysWhatIsWrong) {
    expectSaysWhatIsWrong(dicomWithPixelSpacing("2e6\\1"), "PixelSpacing");
}

TEST(SpacingLimits, LargeMetaImageSpacingReads) {
    auto v = metaImageWithSpacing("1 2e4 5e5");
    ASSERT_TRUE(v) << v.error().describe();
    EXPECT_DOUBLE_EQ(v->spacingMm().y, 2e4);
    EXPECT_DOUBLE_EQ(v->spacingMm().z, 5e5);
}

TEST(SpacingLimits, MetaImageSpacingBeyondTheLimitSaysWhatIsWrong) {
    expectSaysWhatIsWrong(metaImageWithSpacing("1 2e6 1"), "ElementSpacing of axis 1");
}

}  // namespace
}  // namespace lucent::io
