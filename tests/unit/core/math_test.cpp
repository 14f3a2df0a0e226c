#include <gtest/gtest.h>
#include <lucent/core/math.h>
#include <lucent/core/result.h>

namespace lucent {

TEST(Mat3, InverseTimesMatrixIsIdentity) {
    Mat3 m = Mat3::fromColumns({2, 0.5, 0}, {0.1, 3, 0.2}, {0, -1, 1.5});
    Mat3 p = m * m.inverse();
    for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(p.m[r][c], r == c ? 1.0 : 0.0, 1e-12);
    }
}

TEST(Affine3, InverseRoundTrip) {
    Affine3 a{Mat3::fromColumns({0, 1, 0}, {-1, 0, 0}, {0, 0, 2}), {10, -5, 3}};
    Vec3d p{1.5, -2, 7};
    Vec3d q = a.inverse().apply(a.apply(p));
    EXPECT_NEAR(q.x, p.x, 1e-12);
    EXPECT_NEAR(q.y, p.y, 1e-12);
    EXPECT_NEAR(q.z, p.z, 1e-12);
}

TEST(Result, CarriesValueOrError) {
    Result<int> ok = 3;
    ASSERT_TRUE(ok);
    EXPECT_EQ(*ok, 3);
    Result<int> bad = makeError(ErrorCode::Truncated, "ends early", "a.nii", 12);
    ASSERT_FALSE(bad);
    EXPECT_EQ(bad.error().code, ErrorCode::Truncated);
    EXPECT_EQ(bad.error().describe(), "a.nii: ends early (at byte 12)");
    EXPECT_EQ(exitCodeFor(ErrorCode::Truncated), 2);
    EXPECT_EQ(exitCodeFor(ErrorCode::Unsupported), 3);
    EXPECT_EQ(exitCodeFor(ErrorCode::InvalidArgument), 1);
}

}  // namespace lucent
