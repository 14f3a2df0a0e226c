// `lucent stats`: per-label volumes and values, against analytic results and the shared atlas.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "ball_case.h"
#include "cli_run.h"

namespace lucent {
namespace {

using cli_test::quote;
using cli_test::runLucent;

TEST(StatsCli, BallVolumeAndMeanMatchTheAnalyticValues) {
    cli_test::BallCase c;
    const auto r =
        runLucent("stats " + quote(c.anatomy) + " --segmentation " + quote(c.labels) + " --json");
    ASSERT_EQ(r.exitCode, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    ASSERT_EQ(j["segments"].size(), 1u);
    const auto& s = j["segments"][0];
    EXPECT_EQ(s["label"], 3);
    EXPECT_EQ(s["name"], "Segment 3");
    const double ballMl = 4.0 / 3.0 * M_PI * std::pow(cli_test::kRadiusMm, 3) / 1000.0;
    EXPECT_NEAR(s["volume_ml"].get<double>(), ballMl, 0.015 * ballMl);
    EXPECT_NEAR(s["mean"].get<double>(), 100 + c.centre.x, 0.1);
    EXPECT_NEAR(s["std"].get<double>(), cli_test::kRadiusMm / std::sqrt(5.0), 0.1);
    EXPECT_GT(s["voxels"].get<long>(), 0);
}

TEST(StatsCli, TextTableNamesLabelsFromTheColourTable) {
    cli_test::BallCase c;
    const auto colors = c.dir / "colors.json";
    std::ofstream(colors) << R"({"3": {"name": "lesion", "color": [1, 0, 0]},
                                "9": {"name": "absent"}})";
    const auto r = runLucent("stats " + quote(c.anatomy) + " --segmentation " + quote(c.labels) +
                             " --segment-colors " + quote(colors));
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(r.out.find("lesion"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("volume_ml"), std::string::npos);
    // A table entry for a label the map does not hold is ignored, with one warning line.
    EXPECT_NE(r.err.find("does not hold (ignored): 9"), std::string::npos) << r.err;
    EXPECT_EQ(cli_test::lineCount(r.err), 1) << r.err;
}

TEST(StatsCli, NonIntegerLabelMapIsRefusedWithOneLine) {
    cli_test::BallCase c;
    const auto r = runLucent("stats " + quote(c.labels) + " --segmentation " + quote(c.anatomy));
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_NE(r.err.find("is not a label map"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("anatomy.nii"), std::string::npos) << r.err;
    EXPECT_EQ(cli_test::lineCount(r.err), 1) << r.err;
}

TEST(StatsCli, LabelMapOutsideTheAnatomyWarnsAndReportsNoValues) {
    test::TempDir dir;
    VolumeGeometry g;
    g.dims = {16, 16, 16};
    ASSERT_TRUE(io::writeNifti(Volume::create(g, VoxelType::Int16).value(), dir / "a.nii"));
    const Vec3d far{500, 0, 0};
    const auto grid = test::rotatedGrid(far, 6, {1, 1, 1}, 0);
    ASSERT_TRUE(io::writeNifti(test::ballLabels(grid, far, 4, 1), dir / "l.nii"));
    const auto r = runLucent("stats " + quote(dir / "a.nii") + " --segmentation " +
                             quote(dir / "l.nii") + " --json");
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(r.err.find("does not overlap"), std::string::npos) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_TRUE(j["segments"][0]["mean"].is_null());
    EXPECT_EQ(j["segments"][0]["anatomy_voxels"], 0);
}

// SOURCES.md's independent check of the shared data: the MNI template's mean intensity is
// 598 in the grey-matter class of mni152_pveseg and 982 in the white-matter class, sampled
// through both files' affines (no file shares the template's grid).
TEST(StatsCli, TissueClassesOnTheMniTemplateMatchTheDatasetsOwnCheck) {
    LUCENT_REQUIRE_DATA(tmpl, "mri_mni152_2009_template_nifti/MNI152_2009_template.nii.gz");
    LUCENT_REQUIRE_DATA(seg, "mri_labels_fusion_mni/mni152_pveseg.nii.gz");
    const auto r = runLucent("stats " + quote(tmpl) + " --segmentation " + quote(seg) + " --json");
    ASSERT_EQ(r.exitCode, 0) << r.err;
    const auto segments = nlohmann::json::parse(r.out)["segments"];
    ASSERT_EQ(segments.size(), 3u);
    EXPECT_NEAR(segments[1]["mean"].get<double>(), 598, 0.01 * 598);
    EXPECT_NEAR(segments[2]["mean"].get<double>(), 982, 0.01 * 982);
    // ~0.7375 mm voxels (the header's float spacing is 0.73746): count * spacing^3 / 1000 mL.
    const double voxelMl = std::pow(0.7375, 3) / 1000;
    const double volumeMl = segments[2]["volume_ml"].get<double>();
    EXPECT_NEAR(volumeMl, segments[2]["voxels"].get<double>() * voxelMl, 5e-4 * volumeMl);
}

TEST(StatsCli, AalAtlasHasItsNamedRegions) {
    LUCENT_REQUIRE_DATA(tmpl, "mri_mni152_2009_template_nifti/MNI152_2009_template.nii.gz");
    LUCENT_REQUIRE_DATA(aal, "mri_labels_fusion_mni/aal.nii.gz");
    LUCENT_REQUIRE_DATA(colors, "mri_labels_fusion_mni/aal.json");
    const auto r = runLucent("stats " + quote(tmpl) + " --segmentation " + quote(aal) +
                             " --segment-colors " + quote(colors) + " --json");
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_TRUE(r.err.empty()) << r.err;
    const auto segments = nlohmann::json::parse(r.out)["segments"];
    ASSERT_EQ(segments.size(), 116u);
    EXPECT_EQ(segments[0]["name"], "Precentral_L");
    EXPECT_EQ(segments[115]["name"], "Vermis_10");
    // 1 mm voxels: a region's volume in mL is its voxel count / 1000.
    EXPECT_DOUBLE_EQ(segments[0]["volume_ml"].get<double>(),
                     segments[0]["voxels"].get<double>() / 1000);
}

}  // namespace
}  // namespace lucent

namespace lucent {
namespace {

// A Slicer .seg.nrrd names its segments in its header; --segment-colors overrides them.
TEST(StatsCli, SlicerSegmentationNamesItsSegments) {
    cli_test::BallCase c;
    const auto seg = c.dir / "case.seg.nrrd";
    {
        std::ofstream out(seg, std::ios::binary);
        out << "NRRD0004\ntype: unsigned char\ndimension: 3\nspace: left-posterior-superior\n"
               "sizes: 2 2 2\nspace directions: (1,0,0) (0,1,0) (0,0,1)\nkinds: domain domain "
               "domain\nencoding: raw\nspace origin: (4,-6,10)\n"
               "Segment0_Name:=cyst\nSegment0_LabelValue:=2\nSegment0_Color:=0 1 0\n"
               "Segment1_Name:=nodule\nSegment1_LabelValue:=5\nSegment1_Color:=1 0 0\n\n";
        out << std::string("\x02\x02\x05\x00\x00\x00\x00\x00", 8);
    }
    const auto r =
        runLucent("stats " + quote(c.anatomy) + " --segmentation " + quote(seg) + " --json");
    ASSERT_EQ(r.exitCode, 0) << r.err;
    const auto segments = nlohmann::json::parse(r.out)["segments"];
    ASSERT_EQ(segments.size(), 2u);
    EXPECT_EQ(segments[0]["name"], "cyst");
    EXPECT_EQ(segments[0]["voxels"], 2);
    EXPECT_EQ(segments[1]["name"], "nodule");

    const auto colors = c.dir / "colors.json";
    std::ofstream(colors) << R"({"5": {"name": "lesion"}})";
    const auto renamed = runLucent("stats " + quote(c.anatomy) + " --segmentation " + quote(seg) +
                                   " --segment-colors " + quote(colors) + " --json");
    ASSERT_EQ(renamed.exitCode, 0) << renamed.err;
    EXPECT_EQ(nlohmann::json::parse(renamed.out)["segments"][1]["name"], "lesion");
}

}  // namespace
}  // namespace lucent
