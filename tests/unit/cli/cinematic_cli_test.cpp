// `lucent render --mode cinematic`: bad values are one line naming the flag (exit 1, no file),
// bad environment images exit 2 naming the file, a saved scene renders the same bytes again
// (and flags override it), the image does not depend on --threads, and what the path tracer
// cannot draw yet is refused rather than left out.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "support/test_support.h"
#include "unit/cli/cli_run.h"

namespace lucent::cli_test {
namespace {

namespace fs = std::filesystem;

struct Cinematic : ::testing::Test {
    test::TempDir dir;
    std::string in, out;
    void SetUp() override {
        in = quote((dir / "head.nrrd").string());
        out = quote((dir / "x.png").string());
        ASSERT_EQ(runLucent("phantom " + in + " --dims 24,24,24").exitCode, 0);
    }
    RunResult render(const std::string& flags) {
        return runLucent("render " + in + " --mode cinematic --size 24x24 --spp 2 " + flags);
    }
};

TEST_F(Cinematic, BadValuesNameTheirFlag) {
    const std::vector<std::pair<std::string, std::string>> cases = {
        {"--spp", "0"},
        {"--spp", "70000"},
        {"--spp", "abc"},
        {"--bounces", "-1"},
        {"--bounces", "65"},
        {"--seed", "-1"},
        {"--seed", "4294967296"},
        {"--time-budget", "-1"},
        {"--time-budget", "nan"},
        {"--anisotropy", "1"},
        {"--anisotropy", "nan"},
        {"--exposure", "0"},
        {"--exposure", "inf"},
        {"--density-scale", "-2"},
        {"--surface-gradient", "-1"},
        {"--key-light", "0,0,0"},
        {"--key-light", "1,2"},
        {"--key-light", "1,1,1,-1"},
        {"--key-light", "1,1,1,1,91"},
        {"--environment-intensity", "-1"},
    };
    for (const auto& [flag, value] : cases) {
        const auto r = render(flag + " " + quote(value) + " -o " + out);
        EXPECT_EQ(r.exitCode, 1) << flag << " " << value << "\n" << r.err;
        EXPECT_NE(r.err.find(flag), std::string::npos) << flag << " " << value << "\n" << r.err;
        EXPECT_EQ(lineCount(r.err), 1) << r.err;
        EXPECT_FALSE(fs::exists(dir / "x.png"));
    }
}

TEST_F(Cinematic, BadEnvironmentImagesNameTheFile) {
    const auto cut = dir / "cut.pfm";
    std::ofstream(cut, std::ios::binary) << "PF\n8 8\n-1.0\n" << std::string(40, '\0');
    for (const fs::path& env : {cut, dir / "missing.pfm"}) {
        const auto r = render("--environment " + quote(env.string()) + " -o " + out);
        EXPECT_EQ(r.exitCode, 2) << r.err;
        EXPECT_NE(r.err.find(env.filename().string()), std::string::npos) << r.err;
        EXPECT_EQ(lineCount(r.err), 1) << r.err;
        EXPECT_FALSE(fs::exists(dir / "x.png"));
    }
    const auto good = dir / "sky.pfm";
    {
        std::ofstream f(good, std::ios::binary);
        f << "PF\n2 2\n-1.0\n";
        const float px[12] = {1, 1, 1, 1, 1, 1, 0.2f, 0.2f, 0.2f, 0.2f, 0.2f, 0.2f};
        f.write(reinterpret_cast<const char*>(px), sizeof px);
    }
    EXPECT_EQ(render("--environment " + quote(good.string()) + " -o " + out).exitCode, 0);
    // The environment image is an input: never the output (a PFM named .png).
    const auto png = dir / "sky.png";
    fs::copy_file(good, png);
    const auto same = render("--environment " + quote(png.string()) + " -o " + quote(png.string()));
    EXPECT_EQ(same.exitCode, 1) << same.err;
    EXPECT_EQ(slurp(png), slurp(good));
    // A folder is not an image.
    fs::create_directory(dir / "sub");
    const auto folder = render("--environment " + quote((dir / "sub").string()) + " -o " + out);
    EXPECT_EQ(folder.exitCode, 2) << folder.err;
    EXPECT_NE(folder.err.find("regular file"), std::string::npos) << folder.err;
}

TEST_F(Cinematic, SavedSceneRendersTheSameBytes) {
    const auto scene = quote((dir / "s.json").string());
    const auto first = runLucent("render " + in +
                                 " --mode cinematic --size 24x24 --spp 3 --bounces 2 --seed 9 "
                                 "--exposure 1.5 --key-light -1,1,1,3,6 -o " +
                                 out + " --save-scene " + scene);
    ASSERT_EQ(first.exitCode, 0) << first.err;
    const std::string text = slurp(dir / "s.json");
    EXPECT_NE(text.find("\"cinematic\""), std::string::npos) << text;
    EXPECT_NE(text.find("\"seed\": 9"), std::string::npos) << text;
    const auto again =
        runLucent("render --scene " + scene + " -o " + quote((dir / "y.png").string()));
    ASSERT_EQ(again.exitCode, 0) << again.err;
    EXPECT_EQ(slurp(dir / "x.png"), slurp(dir / "y.png"));
    // A flag overrides the scene's value; --mode composite drops the path tracing.
    ASSERT_EQ(
        runLucent("render --scene " + scene + " --seed 10 -o " + quote((dir / "z.png").string()))
            .exitCode,
        0);
    EXPECT_NE(slurp(dir / "x.png"), slurp(dir / "z.png"));
    const auto plain = runLucent("render --scene " + scene + " --mode composite -o " +
                                 quote((dir / "c.png").string()));
    ASSERT_EQ(plain.exitCode, 0) << plain.err;
    EXPECT_EQ(plain.err.find("cinematic:"), std::string::npos) << plain.err;
    // A scene with a bad value is refused naming the key.
    std::string broken = text;
    broken.replace(broken.find("\"seed\": 9"), 9, "\"seed\": -3");
    std::ofstream(dir / "bad.json") << broken;
    const auto bad = runLucent("render --scene " + quote((dir / "bad.json").string()) + " -o " +
                               quote((dir / "b.png").string()));
    EXPECT_EQ(bad.exitCode, 2) << bad.err;
    EXPECT_NE(bad.err.find("seed"), std::string::npos) << bad.err;
}

TEST_F(Cinematic, ImagesTooLargeForTheSumsAreRefusedNamingSize) {
    const auto r = runLucent("render " + in + " --mode cinematic --size 5000x5000 -o " + out);
    EXPECT_EQ(r.exitCode, 1) << r.err;
    EXPECT_NE(r.err.find("--size"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir / "x.png"));
}

TEST_F(Cinematic, ItsFlagsWithoutTheModeAreRefused) {
    // --spp on a composite render would be silently meaningless.
    for (const char* flags : {"--spp 64", "--filter-noise", "--mode mip --bounces 2"}) {
        const auto r =
            runLucent("render " + in + " --size 16x16 " + std::string(flags) + " -o " + out);
        EXPECT_EQ(r.exitCode, 1) << flags << "\n" << r.err;
        EXPECT_NE(r.err.find("needs --mode cinematic"), std::string::npos) << r.err;
        EXPECT_EQ(lineCount(r.err), 1) << r.err;
        EXPECT_FALSE(fs::exists(dir / "x.png"));
    }
}

TEST_F(Cinematic, SameBytesForAnyThreadCount) {
    ASSERT_EQ(render("--threads 1 -o " + out).exitCode, 0);
    ASSERT_EQ(render("--threads 3 -o " + quote((dir / "y.png").string())).exitCode, 0);
    EXPECT_EQ(slurp(dir / "x.png"), slurp(dir / "y.png"));
}

TEST_F(Cinematic, WhatItCannotDrawIsRefused) {
    const auto r = render("--planes -o " + out);
    EXPECT_EQ(r.exitCode, 1) << r.err;
    EXPECT_NE(r.err.find("cinematic"), std::string::npos) << r.err;
    const auto bench = runLucent("bench render " + in + " --mode cinematic --frames 1");
    EXPECT_EQ(bench.exitCode, 1) << bench.err;
    EXPECT_NE(bench.err.find("cinematic_convergence"), std::string::npos) << bench.err;
}

}  // namespace
}  // namespace lucent::cli_test
