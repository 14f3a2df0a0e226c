#include <gtest/gtest.h>
#include <lucent/overlay/colormap.h>

#include <cmath>

namespace lucent::overlay {
namespace {

TEST(Colormap, NamesRoundTripAndEndsAreTheDocumentedColours) {
    for (const Colormap map : allColormaps()) {
        EXPECT_EQ(colormapFromString(toString(map)), map);
    }
    EXPECT_FALSE(colormapFromString("rainbow"));
    EXPECT_EQ(colorAt(Colormap::Gray, 0.25f), (Vec3f{0.25f, 0.25f, 0.25f}));
    EXPECT_EQ(colorAt(Colormap::Hot, 0), (Vec3f{0, 0, 0}));
    EXPECT_EQ(colorAt(Colormap::Hot, 1), (Vec3f{1, 1, 1}));
    EXPECT_EQ(colorAt(Colormap::Hot, 2), (Vec3f{1, 1, 1}));  // clamped
    const Vec3f warm = colorAt(Colormap::TwoSided, 0.5f);
    const Vec3f cool = colorAt(Colormap::TwoSided, -0.5f);
    EXPECT_GT(warm.x, warm.z);  // positive: red side
    EXPECT_GT(cool.z, cool.x);  // negative: blue side
}

TEST(Colormap, ValuesBelowTheRangeAreTransparent) {
    OverlayStyle s{Colormap::Hot, 3, 8, 0.6f};
    EXPECT_TRUE(validate(s));
    EXPECT_EQ(classify(s, 2.9).alpha, 0);
    EXPECT_EQ(classify(s, std::nan("")).alpha, 0);
    EXPECT_FLOAT_EQ(classify(s, 3).alpha, 0.6f);
    EXPECT_EQ(classify(s, 100).color, colorAt(Colormap::Hot, 1));
    EXPECT_EQ(classify(s, -5).alpha, 0);  // one-sided: negative values are below the range

    OverlayStyle two{Colormap::TwoSided, 3, 8, 1};
    EXPECT_EQ(classify(two, -2).alpha, 0);
    EXPECT_EQ(classify(two, -8).color, colorAt(Colormap::TwoSided, -1));
    EXPECT_EQ(classify(two, 5.5).color, colorAt(Colormap::TwoSided, 0.5f));
}

TEST(Colormap, RefusesBadStyles) {
    EXPECT_FALSE(validate({Colormap::Hot, 5, 5, 0.5f}));
    EXPECT_FALSE(validate({Colormap::Hot, 0, std::nan(""), 0.5f}));
    EXPECT_FALSE(validate({Colormap::TwoSided, -1, 5, 0.5f}));
    EXPECT_FALSE(validate({Colormap::Gray, 0, 1, 1.5f}));
}

}  // namespace
}  // namespace lucent::overlay
