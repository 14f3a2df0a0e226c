#include <gtest/gtest.h>
#include <lucent/core/result.h>

#include <string>

namespace lucent {
namespace {

Result<int> parsePositive(int value) {
    if (value <= 0) {
        return makeError(ErrorCode::InvalidArgument, "not positive");
    }
    return value;
}

Result<std::string> describeDouble(int value) {
    LUCENT_ASSIGN_OR_RETURN(const int checked, parsePositive(value));
    LUCENT_ASSIGN_OR_RETURN(const int again, parsePositive(checked * 2));
    return std::to_string(again);
}

Result<void> checkTwice(int value) {
    LUCENT_TRY(parsePositive(value));
    int reassigned = 0;
    LUCENT_ASSIGN_OR_RETURN(reassigned, parsePositive(value + 1));
    EXPECT_EQ(reassigned, value + 1);
    return {};
}

TEST(Result, AssignOrReturnYieldsTheValue) {
    const auto text = describeDouble(21);
    ASSERT_TRUE(text);
    EXPECT_EQ(*text, "42");
}

TEST(Result, AssignOrReturnPropagatesTheError) {
    const auto text = describeDouble(-1);
    ASSERT_FALSE(text);
    EXPECT_EQ(text.error().code, ErrorCode::InvalidArgument);
    EXPECT_EQ(text.error().message, "not positive");
}

TEST(Result, AssignOrReturnInAVoidFunction) {
    EXPECT_TRUE(checkTwice(3));
    const auto failed = checkTwice(0);
    ASSERT_FALSE(failed);
    EXPECT_EQ(failed.error().code, ErrorCode::InvalidArgument);
}

}  // namespace
}  // namespace lucent
