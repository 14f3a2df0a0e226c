// Transfer-function calls that take data from outside must not throw (issue 13, item 6).
#include <gtest/gtest.h>
#include <lucent/transfer/appearance.h>

#include <string>

namespace lucent::transfer {
namespace {

// A name set in code is not checked for UTF-8 (a file name on Linux is any bytes);
// nlohmann::json::dump threw type_error 316 on it.
TEST(AppearanceToJson, WritesNamesThatAreNotUtf8) {
    Appearance a;
    a.name = "scan \xff\xfe.json";
    a.description = "ok \xc3";  // a truncated two-byte sequence
    a.scalarOpacity = PiecewiseFunction({{0, 0}, {100, 1}});
    std::string text;
    ASSERT_NO_THROW(text = appearanceToJson(a));
    auto back = appearanceFromJson(text);
    ASSERT_TRUE(back) << back.error().describe();
    EXPECT_EQ(back->name, "scan \xef\xbf\xbd\xef\xbf\xbd.json");  // U+FFFD per bad byte
    EXPECT_EQ(back->description, "ok \xef\xbf\xbd");
    EXPECT_EQ(back->scalarOpacity, a.scalarOpacity);
}

// Numbers nlohmann would keep as 64-bit integers, and ones beyond double, are read or refused
// without an exception.
TEST(AppearanceFromJson, HugeNumbersAreErrorsNotExceptions) {
    for (const char* text : {R"({"scalarOpacity": [[0, 0], [1e400, 1]]})",
                             R"({"scalarOpacity": [[0, 0]], "referenceStepMm": -1e400})"}) {
        Result<Appearance> a = makeError(ErrorCode::Internal, "not run");
        ASSERT_NO_THROW(a = appearanceFromJson(text, "tf.json")) << text;
        EXPECT_FALSE(a) << text;
    }
    const char* extremes =
        R"({"scalarOpacity": [[0, 0], [9223372036854775807, 0.5], [18446744073709551615, 1]]})";
    Result<Appearance> big = makeError(ErrorCode::Internal, "not run");
    ASSERT_NO_THROW(big = appearanceFromJson(extremes));
    ASSERT_TRUE(big) << big.error().describe();
    EXPECT_DOUBLE_EQ(big->scalarOpacity.maxX(), 18446744073709551615.0);
}

}  // namespace
}  // namespace lucent::transfer
