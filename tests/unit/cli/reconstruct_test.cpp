// `lucent reconstruct` and `lucent info SEQ` run as a user would: the shared PLUS data with its
// config, a synthetic sequence with flags only, and bad input (one line, exit 2, no file).
#include <gtest/gtest.h>

#include <filesystem>

#include "support/test_support.h"
#include "unit/cli/cli_run.h"
#include "unit/ultrasound/sequence_fixture.h"

namespace lucent::cli_test {
namespace {

namespace fs = std::filesystem;
using ultrasound::test::SyntheticFrame;

const std::string kHalfMmProbe = "--image-to-probe 0.5,0,0,0,0,0.5,0,0,0,0,0.5,0,0,0,0,1";

std::vector<SyntheticFrame> frames(int count) {
    std::vector<SyntheticFrame> out;
    for (int f = 0; f < count; ++f) {
        SyntheticFrame frame{std::vector<std::uint8_t>(16 * 12, std::uint8_t(50 + f)), {}};
        frame.probeToTracker.translation = {0, 0, 0.5 * f};
        out.push_back(frame);
    }
    return out;
}

TEST(ReconstructCli, ThePlusConfigGivesPlussGrid) {
    LUCENT_REQUIRE_DATA(folder, "us_freehand_spine_plus");
    test::TempDir dir;
    const auto out = dir / "spine.nrrd";
    const auto r = runLucent(
        "reconstruct " + quote((folder / "SpinePhantomFreehand.igs.mha").string()) +
        " --plus-config " +
        quote(
            (folder / "PlusDeviceSet_VolumeReconstructionOnly_SpinePhantom_LN_MAXI.xml").string()) +
        " -o " + quote(out.string()));
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(r.out.find("147x106x105"), std::string::npos) << r.out;
    const auto info = runLucent("info " + quote(out.string()));
    EXPECT_NE(info.out.find("0.5 x 0.5 x 0.5"), std::string::npos) << info.out;
    EXPECT_NE(info.out.find("-74.52"), std::string::npos) << info.out;
}

TEST(ReconstructCli, InfoDescribesTheSequence) {
    LUCENT_REQUIRE_DATA(folder, "us_freehand_spine_plus");
    const auto r = runLucent("info " + quote((folder / "SpinePhantomFreehand.igs.mha").string()));
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(r.out.find("21 tracked frames of 820 x 616 pixels, orientation MFA"),
              std::string::npos)
        << r.out;
    EXPECT_NE(r.out.find("ProbeToTracker (status OK in 21 of 21 frames)"), std::string::npos);
    EXPECT_NE(r.out.find("StylusToTracker"), std::string::npos);
}

TEST(ReconstructCli, FlagsAloneReconstructASyntheticSweep) {
    test::TempDir dir;
    ultrasound::test::writeSequence(dir / "s.igs.mha", 16, 12, frames(5));
    const auto r =
        runLucent("reconstruct " + quote((dir / "s.igs.mha").string()) + " " + kHalfMmProbe +
                  " --spacing 0.5 --interpolation linear --compounding max -o " +
                  quote((dir / "v.mha").string()));
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(r.out.find("16x12x5"), std::string::npos) << r.out;
    EXPECT_TRUE(fs::exists(dir / "v.mha"));
}

TEST(ReconstructCli, AnUntrackedStackNeedsASweepAndSaysWhy) {
    LUCENT_REQUIRE_DATA(stack, "jpg_stack_mri_t1_axial");
    test::TempDir dir;
    const std::string out = quote((dir / "v.nrrd").string());
    const auto refused = runLucent("reconstruct " + quote(stack.string()) + " -o " + out);
    EXPECT_EQ(refused.exitCode, 2) << refused.err;
    EXPECT_NE(refused.err.find("--sweep linear --step MM"), std::string::npos) << refused.err;
    const auto swept = runLucent("reconstruct " + quote(stack.string()) +
                                 " --sweep fan --angle 40 --pixel-size 0.5 --spacing 1 -o " + out);
    ASSERT_EQ(swept.exitCode, 0) << swept.err;
    EXPECT_NE(swept.err.find("cannot be placed"), std::string::npos) << swept.err;
    EXPECT_TRUE(fs::exists(dir / "v.nrrd"));
}

TEST(ReconstructCli, BadInputIsOneLineExitTwoAndNoFile) {
    test::TempDir dir;
    ultrasound::test::writeSequence(dir / "s.igs.mha", 16, 12, frames(3));
    const std::string seq = quote((dir / "s.igs.mha").string());
    const std::string out = quote((dir / "v.mha").string());
    // No transforms at all: an ordinary MetaImage.
    ASSERT_EQ(
        runLucent("phantom " + quote((dir / "plain.mha").string()) + " --dims 16,16,16").exitCode,
        0);
    struct Case {
        std::string args, needle;
    };
    const std::vector<Case> cases = {
        {quote((dir / "plain.mha").string()) + " " + kHalfMmProbe, "not a tracked sequence"},
        {seq, "no stored transforms join Image to Reference"},  // no calibration
        {seq + " " + kHalfMmProbe + " --image-to Patient", "Patient"},
        {seq + " --image-to-probe 1,0,0,0,0,0,0,0,0,0,1,0,0,0,0,1", "singular"},
        {seq + " " + kHalfMmProbe + " --spacing 0.001 --max-memory 1", "memory"},
    };
    for (const Case& c : cases) {
        const auto r = runLucent("reconstruct " + c.args + " -o " + out);
        EXPECT_EQ(r.exitCode, 2) << c.args << "\n" << r.err;
        EXPECT_NE(r.err.find(c.needle), std::string::npos) << c.args << "\n" << r.err;
        EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
        EXPECT_FALSE(fs::exists(dir / "v.mha")) << c.args;
    }
    const auto same = runLucent("reconstruct " + seq + " " + kHalfMmProbe + " -o " + seq);
    EXPECT_NE(same.exitCode, 0);
    EXPECT_TRUE(fs::exists(dir / "s.igs.mha"));
    const auto usage =
        runLucent("reconstruct " + seq + " " + kHalfMmProbe + " --fill-holes magic -o " + out);
    EXPECT_EQ(usage.exitCode, 1) << usage.err;
}

}  // namespace
}  // namespace lucent::cli_test
