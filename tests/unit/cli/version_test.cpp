// `lucent --version` prints the one version number, project(... VERSION) in CMakeLists.txt.
#include <gtest/gtest.h>

#include <regex>
#include <string>

#include "cli_run.h"

namespace lucent {
namespace {

using namespace cli_test;

TEST(CliVersion, IsTheProjectVersionFromCMakeLists) {
    const std::string cmake = slurp(test::sourceDir() / "CMakeLists.txt");
    std::smatch m;
    ASSERT_TRUE(std::regex_search(cmake, m, std::regex(R"(project\(lucent VERSION ([0-9.]+))")));
    const RunResult r = runLucent("--version");
    EXPECT_EQ(r.exitCode, 0) << r.err;
    EXPECT_EQ(r.out, "lucent " + m[1].str() + "\n");
}

}  // namespace
}  // namespace lucent
