#include <gtest/gtest.h>
#include <lucent/io/open.h>
#include <lucent/segment/label_map.h>
#include <lucent/segment/slicer_segmentation.h>
#include <support/test_support.h>

#include <fstream>

namespace lucent::segment {
namespace {

// A .seg.nrrd as Slicer 5 writes one layer: a uint8 label volume, two segments in its header.
void writeSegNrrd(const std::filesystem::path& path, const std::string& extraFields = "") {
    std::ofstream out(path, std::ios::binary);
    out << "NRRD0004\n"
           "type: unsigned char\n"
           "dimension: 3\n"
           "space: left-posterior-superior\n"
           "sizes: 4 3 2\n"
           "space directions: (0.5,0,0) (0,0.5,0) (0,0,2)\n"
           "kinds: domain domain domain\n"
           "encoding: raw\n"
           "space origin: (10,20,30)\n"
           "Segment0_Color:=0.9 0.1 0.2\n"
           "Segment0_ID:=Segment_1\n"
           "Segment0_LabelValue:=1\n"
           "Segment0_Layer:=0\n"
           "Segment0_Name:=liver\n"
           "Segment1_Color:=0 0.5 1\n"
           "Segment1_ID:=Segment_2\n"
           "Segment1_LabelValue:=4\n"
           "Segment1_Layer:=0\n"
           "Segment1_Name:=tumour\n"
        << extraFields << "\n";
    std::string voxels(24, '\0');
    voxels[0] = 1;
    voxels[1] = 1;
    voxels[23] = 4;
    out << voxels;
}

TEST(SlicerSegmentation, TwoSegmentsInOneLayerReadBackWithNamesAndColours) {
    test::TempDir dir;
    const auto path = dir / "case.seg.nrrd";
    writeSegNrrd(path);
    EXPECT_TRUE(isSlicerSegmentation(path));
    EXPECT_FALSE(isSlicerSegmentation(dir / "case.nrrd"));

    const auto table = readSlicerSegmentTable(path);
    ASSERT_TRUE(table) << table.error().describe();
    EXPECT_EQ(table->labels(), (std::vector<int>{1, 4}));
    EXPECT_EQ(table->styleOf(1).name, "liver");
    EXPECT_EQ(table->styleOf(4).name, "tumour");
    EXPECT_EQ(table->styleOf(4).color, (Vec3f{0, 0.5f, 1}));

    // The voxels are an ordinary NRRD for io::open, with its geometry.
    auto volume = io::open(path);
    ASSERT_TRUE(volume) << volume.error().describe();
    const auto labels = LabelMap::fromVolume(std::move(volume).value(), path);
    ASSERT_TRUE(labels);
    EXPECT_EQ(labels->labels(), (std::vector<int>{1, 4}));
    EXPECT_EQ(labels->labelAt({10.5, 20, 30}), 1);
    EXPECT_EQ(labels->labelAt({11.5, 21, 32}), 4);
}

TEST(SlicerSegmentation, RefusesSeveralLayersAndBadFields) {
    test::TempDir dir;
    writeSegNrrd(dir / "a.seg.nrrd", "Segment2_Layer:=1\nSegment2_Name:=overlap\n");
    const auto layered = readSlicerSegmentTable(dir / "a.seg.nrrd");
    ASSERT_FALSE(layered);
    EXPECT_EQ(layered.error().code, ErrorCode::Unsupported);

    writeSegNrrd(dir / "b.seg.nrrd", "Segment2_Color:=red\n");
    const auto color = readSlicerSegmentTable(dir / "b.seg.nrrd");
    ASSERT_FALSE(color);
    EXPECT_NE(color.error().message.find("Segment2_Color"), std::string::npos);

    writeSegNrrd(dir / "c.seg.nrrd", "Segment3_LabelValue:=0\n");
    EXPECT_FALSE(readSlicerSegmentTable(dir / "c.seg.nrrd"));
}

}  // namespace
}  // namespace lucent::segment
