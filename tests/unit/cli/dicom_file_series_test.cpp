// `lucent info one.dcm`: one file of a series reads the series beside it (with a note);
// --single-file reads only the file.
#include <gtest/gtest.h>

#include "cli_run.h"

namespace lucent::cli_test {
namespace {

TEST(CliDicomFile, OneFileReadsItsSeriesAndSingleFileReadsIt) {
    test::TempDir tmp;
    const auto dir = tmp / "series";
    auto made =
        runLucent("phantom " + quote(dir.string()) + " --dicom --dims 24,20,8 --spacing 2,2,3");
    ASSERT_EQ(made.exitCode, 0) << made.err;
    const std::string file = (dir / "IM00003.dcm").string();
    auto info = runLucent("info " + quote(file));
    ASSERT_EQ(info.exitCode, 0) << info.err;
    EXPECT_NE(info.out.find("dims         24 x 20 x 8"), std::string::npos) << info.out;
    EXPECT_NE(info.out.find("note         read the series of 8 files that IM00003.dcm belongs to"),
              std::string::npos)
        << info.out;
    auto single = runLucent("info " + quote(file) + " --single-file");
    ASSERT_EQ(single.exitCode, 0) << single.err;
    EXPECT_NE(single.out.find("dims         24 x 20 x 1"), std::string::npos) << single.out;
    EXPECT_EQ(single.out.find("series of"), std::string::npos) << single.out;
}

}  // namespace
}  // namespace lucent::cli_test
