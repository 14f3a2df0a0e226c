// `--segmentation` repeated: an organ and a tumour in two files of their own grids, measured by
// `stats`, meshed by `surface`, drawn on a slice and in 3D, recorded in a scene file; the
// option mistakes that come with repetition.
#include <gtest/gtest.h>
#include <lucent/io/png_reader.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "ball_case.h"
#include "cli_run.h"

namespace lucent {
namespace {

using cli_test::quote;
using cli_test::runLucent;

constexpr double kOrganMm = 12, kTumourMm = 5;

// BallCase's anatomy; organ.nii (label 1, a ball of 12 mm at the centre) and tumour.nii
// (label 1, 5 mm, 8 mm to the right of it), each in a grid of its own.
struct TwoLayers : cli_test::BallCase {
    std::filesystem::path organ = dir / "organ.nii", tumour = dir / "tumour.nii";
    Vec3d tumourCentre = centre + Vec3d{8, 0, 0};
    TwoLayers() {
        EXPECT_TRUE(
            io::writeNifti(test::ballLabels(test::rotatedGrid(centre, 15, {0.7, 0.8, 0.9}, 20),
                                            centre, kOrganMm, 1),
                           organ));
        EXPECT_TRUE(
            io::writeNifti(test::ballLabels(test::rotatedGrid(tumourCentre, 8, {0.5, 0.6, 0.5}, 70),
                                            tumourCentre, kTumourMm, 1),
                           tumour));
    }
    std::string layers() const {
        return " --segmentation " + quote(organ) + " --segmentation " + quote(tumour);
    }
};

double ballMl(double r) {
    return 4.0 / 3.0 * M_PI * r * r * r / 1000.0;
}

TEST(SegmentLayersCli, StatsListsEveryFileNamedAfterIt) {
    TwoLayers c;
    const auto r = runLucent("stats " + quote(c.anatomy) + c.layers() + " --json");
    ASSERT_EQ(r.exitCode, 0) << r.err;
    const auto s = nlohmann::json::parse(r.out)["segments"];
    ASSERT_EQ(s.size(), 2u);
    EXPECT_EQ(s[0]["name"], "organ");
    EXPECT_EQ(s[1]["name"], "tumour");
    EXPECT_EQ(s[0]["segmentation"], c.organ.string());
    EXPECT_EQ(s[1]["segmentation"], c.tumour.string());
    EXPECT_NEAR(s[0]["volume_ml"].get<double>(), ballMl(kOrganMm), 0.02 * ballMl(kOrganMm));
    EXPECT_NEAR(s[1]["volume_ml"].get<double>(), ballMl(kTumourMm), 0.03 * ballMl(kTumourMm));
    // The anatomy is 100 + x: the mean inside each ball is 100 + its centre's x.
    EXPECT_NEAR(s[0]["mean"].get<double>(), 100 + c.centre.x, 0.1);
    EXPECT_NEAR(s[1]["mean"].get<double>(), 100 + c.tumourCentre.x, 0.1);

    // A colour table goes with the label map in the same place: the second one here.
    const auto colors = c.dir / "t.json";
    std::ofstream(colors) << R"({"1": {"name": "lesion", "color": [1, 0, 0]}})";
    const auto named = runLucent(
        "stats " + quote(c.anatomy) + " --segmentation " + quote(c.organ) + " --segmentation " +
        quote(c.tumour) + " --segment-colors '' --segment-colors " + quote(colors) + " --json");
    ASSERT_EQ(named.exitCode, 0) << named.err;
    const auto n = nlohmann::json::parse(named.out)["segments"];
    EXPECT_EQ(n[0]["name"], "organ");
    EXPECT_EQ(n[1]["name"], "lesion");
}

TEST(SegmentLayersCli, SurfaceWritesEachFilesMeshesUnderItsNumber) {
    TwoLayers c;
    const auto out = c.dir / "meshes";
    const auto r = runLucent("surface " + quote(c.anatomy) + c.layers() + " -o " + quote(out));
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_TRUE(std::filesystem::is_regular_file(out / "1-1_organ.stl")) << r.out;
    EXPECT_TRUE(std::filesystem::is_regular_file(out / "2-1_tumour.stl")) << r.out;
    EXPECT_EQ(std::distance(std::filesystem::directory_iterator(out), {}), 2);
}

TEST(SegmentLayersCli, SliceDrawsBothLayersLaterOverEarlier) {
    TwoLayers c;
    const auto red = c.dir / "red.json", blue = c.dir / "blue.json";
    std::ofstream(red) << R"({"1": {"name": "organ", "color": [1, 0, 0]}})";
    std::ofstream(blue) << R"({"1": {"name": "tumour", "color": [0, 0, 1]}})";
    const auto png = c.dir / "s.png";
    const auto r =
        runLucent("slice " + quote(c.anatomy) + " --plane axial --position " +
                  std::to_string(c.centre.z) + c.layers() + " --segment-colors " + quote(red) +
                  " --segment-colors " + quote(blue) + " --segment-opacity 1 -o " + quote(png));
    ASSERT_EQ(r.exitCode, 0) << r.err;
    const auto img = io::readPng(png).value();
    std::size_t reds = 0, blues = 0;
    for (std::size_t p = 0; p + 3 < img.rgba.size(); p += 4) {
        reds += img.rgba[p] == 255 && img.rgba[p + 2] == 0;
        blues += img.rgba[p] == 0 && img.rgba[p + 2] == 255;
    }
    // 0.8 mm pixels: the tumour's disc (5 mm) is blue, over the organ's red one (12 mm).
    const double px = 0.8 * 0.8;
    EXPECT_NEAR(double(blues) * px, M_PI * kTumourMm * kTumourMm, 0.1 * M_PI * 25);
    const double organOnly = M_PI * kOrganMm * kOrganMm - M_PI * kTumourMm * kTumourMm;
    EXPECT_NEAR(double(reds) * px, organOnly, 0.08 * organOnly);
}

TEST(SegmentLayersCli, ShowSegmentsGoesWithTheLayerInTheSamePlace) {
    TwoLayers c;
    const auto png = c.dir / "s.png";
    // The second list names a label the tumour's file does not hold: that layer shows nothing.
    const auto r = runLucent(
        "slice " + quote(c.anatomy) + " --plane axial --position " + std::to_string(c.centre.z) +
        c.layers() + " --show-segments 1 --show-segments 5 --segment-opacity 1 -o " + quote(png));
    ASSERT_EQ(r.exitCode, 0) << r.err;
    const auto organOnly = c.dir / "o.png";
    ASSERT_EQ(
        runLucent("slice " + quote(c.anatomy) + " --plane axial --position " +
                  std::to_string(c.centre.z) + " --segmentation " + quote(c.organ) +
                  " --segmentation " + quote(c.tumour) +
                  " --show-segments 1 --show-segments 9 --segment-opacity 1 -o " + quote(organOnly))
            .exitCode,
        0);
    EXPECT_EQ(io::readPng(png).value().rgba, io::readPng(organOnly).value().rgba);
    const auto plain = c.dir / "p.png";
    ASSERT_EQ(runLucent("slice " + quote(c.anatomy) + " --plane axial --position " +
                        std::to_string(c.centre.z) + c.layers() + " --segment-opacity 1 -o " +
                        quote(plain))
                  .exitCode,
              0);
    EXPECT_NE(io::readPng(png).value().rgba, io::readPng(plain).value().rgba);
    const auto three = runLucent("slice " + quote(c.anatomy) + c.layers() +
                                 " --show-segments 1 --show-segments 1 --show-segments 1 -o " +
                                 quote(c.dir / "t.png"));
    EXPECT_EQ(three.exitCode, 1) << three.err;
    EXPECT_NE(three.err.find("--show-segments is given 3 times"), std::string::npos) << three.err;
}

TEST(SegmentLayersCli, RenderSavesEveryLayerInTheScene) {
    TwoLayers c;
    const std::string render = "render " + quote(c.anatomy) + " --size 64x64" + c.layers();
    const auto a = runLucent(render + " --save-scene " + quote(c.dir / "s.json") + " -o " +
                             quote(c.dir / "a.png"));
    ASSERT_EQ(a.exitCode, 0) << a.err;
    const auto scene = nlohmann::json::parse(cli_test::slurp(c.dir / "s.json"));
    ASSERT_EQ(scene["segmentations"].size(), 2u);
    EXPECT_EQ(scene["segmentations"][1]["path"], c.tumour.string());
    const auto b =
        runLucent("render --scene " + quote(c.dir / "s.json") + " -o " + quote(c.dir / "b.png"));
    ASSERT_EQ(b.exitCode, 0) << b.err;
    EXPECT_EQ(io::readPng(c.dir / "a.png").value().rgba, io::readPng(c.dir / "b.png").value().rgba);
    // Without the tumour's layer the image differs (it is drawn, not only recorded).
    const auto organ = runLucent("render " + quote(c.anatomy) + " --size 64x64 --segmentation " +
                                 quote(c.organ) + " -o " + quote(c.dir / "o.png"));
    ASSERT_EQ(organ.exitCode, 0) << organ.err;
    EXPECT_NE(io::readPng(c.dir / "a.png").value().rgba, io::readPng(c.dir / "o.png").value().rgba);
}

TEST(SegmentLayersCli, RepetitionMistakesAreOneLineUsageErrors) {
    TwoLayers c;
    const std::string stats = "stats " + quote(c.anatomy);
    // More colour tables than label maps.
    const auto tables = runLucent(stats + " --segmentation " + quote(c.organ) +
                                  " --segment-colors a.json --segment-colors b.json");
    EXPECT_EQ(tables.exitCode, 1) << tables.err;
    EXPECT_NE(tables.err.find("--segment-colors is given 2 times"), std::string::npos)
        << tables.err;
    EXPECT_EQ(cli_test::lineCount(tables.err), 1) << tables.err;
    // One flag, two files: each file needs its own --segmentation.
    const auto two = runLucent(stats + " --segmentation " + quote(c.organ) + " " + quote(c.tumour));
    EXPECT_EQ(two.exitCode, 1) << two.err;
    // More than 32 layers.
    std::string many;
    for (int n = 0; n < 33; ++n) many += " --segmentation " + quote(c.organ);
    const auto tooMany = runLucent(stats + many);
    EXPECT_EQ(tooMany.exitCode, 1) << tooMany.err;
    EXPECT_NE(tooMany.err.find("at most 32"), std::string::npos) << tooMany.err;
    // The output may not be any of the label maps.
    const auto over =
        runLucent("slice " + quote(c.anatomy) + c.layers() + " -o " + quote(c.tumour));
    EXPECT_EQ(over.exitCode, 1) << over.err;
}

// The label maps share --max-memory: three copies of the AAL atlas (7 MiB each) do not fit in
// what 18 MiB leaves after the MNI template (17 MiB of anatomy is loaded under its own limit).
TEST(SegmentLayersCli, LabelMapsShareTheMemoryLimit) {
    LUCENT_REQUIRE_DATA(tmpl, "mri_mni152_2009_template_nifti/MNI152_2009_template.nii.gz");
    LUCENT_REQUIRE_DATA(aal, "mri_labels_fusion_mni/aal.nii.gz");
    const std::string stats = "stats " + quote(tmpl) + " --max-memory 18";
    const std::string one = " --segmentation " + quote(aal);
    EXPECT_EQ(runLucent(stats + one).exitCode, 0);
    const auto three = runLucent(stats + one + one + one);
    EXPECT_EQ(three.exitCode, 2) << three.err;
    EXPECT_NE(three.err.find("--max-memory"), std::string::npos) << three.err;
    EXPECT_EQ(cli_test::lineCount(three.err), 1) << three.err;
}

}  // namespace
}  // namespace lucent
