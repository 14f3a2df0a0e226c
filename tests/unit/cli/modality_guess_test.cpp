// `lucent render` without --preset: the automatic preset comes from guessModality (the tag,
// else the values and the format). Oracle: what SOURCES.md says each dataset is.
#include <gtest/gtest.h>

#include "cli_run.h"

namespace lucent::cli_test {

namespace {
// The preset the saved scene records for an automatic render of `input`.
std::string automaticPreset(const std::filesystem::path& input) {
    test::TempDir tmp;
    const auto png = tmp / "out.png";
    const auto scene = tmp / "scene.json";
    RunResult r = runLucent("render " + quote(input.string()) + " -o " + quote(png.string()) +
                            " --size 48x48 --save-scene " + quote(scene.string()));
    EXPECT_EQ(r.exitCode, 0) << r.err;
    const std::string json = slurp(scene);
    const auto at = json.find("\"preset\"");
    if (at == std::string::npos)
        return {};
    const auto open = json.find('"', json.find(':', at) + 1);
    return json.substr(open + 1, json.find('"', open + 1) - open - 1);
}
}  // namespace

TEST(CliModalityGuess, NiftiMriGetsTheMrPreset) {
    LUCENT_REQUIRE_DATA(path, "mri_t1_head_chris_nifti/chris_t1.nii.gz");
    EXPECT_EQ(automaticPreset(path), "mr-default");
}

TEST(CliModalityGuess, MetaImageUltrasoundGetsTheUsPreset) {
    LUCENT_REQUIRE_DATA(path, "us_3d_spine_phantom_plus/SpinePhantomFreehandReconstructed.mha");
    EXPECT_EQ(automaticPreset(path), "us-fetal");
}

TEST(CliModalityGuess, NrrdFlairGetsTheMrPreset) {
    LUCENT_REQUIRE_DATA(path, "mri_flair_nrrd/FLAIR.nrrd");
    EXPECT_EQ(automaticPreset(path), "mr-default");
}

}  // namespace lucent::cli_test
