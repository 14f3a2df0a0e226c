// The command-line forms of `lucent render`'s values, parsed in the CLI (apps/cli/render_flags.h).
#include "render_flags.h"

#include <gtest/gtest.h>

namespace lucent::cli {
namespace {

TEST(RenderFlags, ParseTheCommandLineForms) {
    EXPECT_FALSE(parseSize("512"));
    EXPECT_FALSE(parseSize("0x5"));
    EXPECT_EQ(parseSize("640x480").value(), (std::pair<int, int>{640, 480}));
    EXPECT_FALSE(parseBackground("1,2"));
    EXPECT_EQ(parseBackground("255,0,51").value()[2], 0.2);
    EXPECT_EQ(parseBackground("0.5,0,1").value()[0], 0.5);
    EXPECT_FALSE(parseCrop("0,10,0,10,5"));
    EXPECT_FALSE(parseCrop("0,10,0,10,5,2"));
    EXPECT_FALSE(parseNumberList("1,,2", "--iso"));
    EXPECT_EQ(parseNumberList("-400, 350", "--iso").value().size(), 2u);
    EXPECT_EQ(parseMode("minip").value(), render::RenderMode::MinIp);
    EXPECT_NE(parseMode("xray").error().message.find("--mode"), std::string::npos);
    EXPECT_EQ(parseView("left").value(), render::StandardView::Left);
    EXPECT_NE(parseView("up").error().message.find("--view"), std::string::npos);
}

TEST(RenderFlags, MessagesNameTheFlag) {
    render::RenderOptions o;
    o.zoom = 0;
    EXPECT_NE(checkRenderFlags(o).error().message.find("--zoom"), std::string::npos);
    o = {};
    o.specular = -1;
    EXPECT_NE(checkRenderFlags(o).error().message.find("--specular"), std::string::npos);
    VolumeGeometry g;
    g.dims = {4, 4, 4};
    const auto v = Volume::create(g, VoxelType::Int16).value();
    o = {};
    o.sampleDistanceMm = 1e-6;
    EXPECT_NE(checkSampleDistance(v, o).error().message.find("--sample-distance"),
              std::string::npos);
    o.sampleDistanceMm = 0.5;
    EXPECT_TRUE(checkSampleDistance(v, o));
}

}  // namespace
}  // namespace lucent::cli
