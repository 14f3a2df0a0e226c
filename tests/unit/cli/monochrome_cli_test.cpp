// MONOCHROME1 through the CLI: `info` reports the photometric interpretation and the rescaled
// values unchanged, `slice` PNGs show the lowest value white unless --invert off.
#include <gtest/gtest.h>
#include <lucent/io/file_util.h>
#include <lucent/io/image_stack.h>

#include <algorithm>
#include <nlohmann/json.hpp>

#include "cli_run.h"
#include "support/dicom_slice_bytes.h"

namespace lucent::cli_test {
namespace {

namespace fs = std::filesystem;

// 4x4x3, slope 2, intercept -1024; the stored maximum 4095 (7166 HU) at (1,1,1), 0 at (2,2,0).
void writeSeries(const fs::path& dir) {
    for (int k = 0; k < 3; ++k) {
        test::DicomSliceSpec s;
        s.photometric = "MONOCHROME1";
        s.slope = 2;
        s.intercept = -1024;
        s.position = {0, 0, double(k)};
        s.instance = k + 1;
        for (int j = 0; j < 4; ++j)
            for (int i = 0; i < 4; ++i)
                s.stored.push_back(i == 1 && j == 1 && k == 1   ? 4095
                                   : i == 2 && j == 2 && k == 0 ? 0
                                                                : 500 + i);
        test::writeDicomSlice(dir / ("s" + std::to_string(k) + ".dcm"), s);
    }
}

std::vector<std::uint8_t> pngPixels(const fs::path& path) {
    auto bytes = io::readFile(path, 1 << 20);
    EXPECT_TRUE(bytes);
    if (!bytes)
        return {};
    auto image = io::decodeSliceImage(*bytes, path);
    EXPECT_TRUE(image);
    if (!image)
        return {};
    std::vector<std::uint8_t> out;
    for (std::byte b : image->pixels) out.push_back(std::to_integer<std::uint8_t>(b));
    return out;
}

TEST(Monochrome1Cli, InfoShowsThePhotometricAndTheRescaledRange) {
    test::TempDir tmp;
    writeSeries(tmp.path());
    const RunResult r = runLucent("info --json " + quote(tmp.path().string()));
    ASSERT_EQ(r.exitCode, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["photometric"], "MONOCHROME1");
    EXPECT_EQ(j["display_inverted"], true);
    EXPECT_EQ(j["range"][0].get<double>(), -1024.0);
    EXPECT_EQ(j["range"][1].get<double>(), 2.0 * 4095 - 1024);
    const RunResult text = runLucent("info " + quote(tmp.path().string()));
    EXPECT_NE(text.out.find("photometric  MONOCHROME1"), std::string::npos) << text.out;
}

TEST(Monochrome1Cli, SlicePngIsInvertedByDefault) {
    test::TempDir tmp, out;  // outputs never go into an input folder
    writeSeries(tmp.path());
    const std::string in = quote(tmp.path().string());
    const fs::path autoPng = out / "auto.png", offPng = out / "off.png", onPng = out / "on.png";
    ASSERT_EQ(runLucent("slice " + in + " --index 1 -o " + quote(autoPng.string())).exitCode, 0);
    ASSERT_EQ(
        runLucent("slice " + in + " --index 1 --invert off -o " + quote(offPng.string())).exitCode,
        0);
    ASSERT_EQ(
        runLucent("slice " + in + " --index 1 --invert on -o " + quote(onPng.string())).exitCode,
        0);
    const auto inverted = pngPixels(autoPng), plain = pngPixels(offPng), on = pngPixels(onPng);
    ASSERT_EQ(inverted.size(), 16u);
    ASSERT_EQ(plain.size(), 16u);
    EXPECT_EQ(on, inverted);
    // The full-range window puts the 7166 HU marker at the top of the ramp: white when plain,
    // black when inverted, at the same pixel; every other pixel is mirrored too.
    const auto brightest = std::max_element(plain.begin(), plain.end()) - plain.begin();
    EXPECT_EQ(plain[std::size_t(brightest)], 255);
    EXPECT_EQ(inverted[std::size_t(brightest)], 0);
    EXPECT_EQ(std::count(inverted.begin(), inverted.end(), 0), 1);
    for (std::size_t p = 0; p < 16; ++p) EXPECT_EQ(inverted[p], 255 - plain[p]) << p;
}

}  // namespace
}  // namespace lucent::cli_test
