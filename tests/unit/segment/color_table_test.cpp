#include <gtest/gtest.h>
#include <lucent/segment/color_table.h>
#include <support/test_support.h>

namespace lucent::segment {
namespace {

TEST(ColorTable, ReadsLucentJson) {
    const auto table = parseColorTable(
        R"({"7": {"name": "tumour", "color": [1, 0, 0], "opacity": 0.5},
            "12": {"name": "liver", "visible": false}})",
        "t.json");
    ASSERT_TRUE(table) << table.error().describe();
    EXPECT_EQ(table->labels(), (std::vector<int>{7, 12}));
    const SegmentStyle tumour = table->styleOf(7);
    EXPECT_EQ(tumour.name, "tumour");
    EXPECT_EQ(tumour.color, (Vec3f{1, 0, 0}));
    EXPECT_FLOAT_EQ(tumour.opacity, 0.5f);
    EXPECT_FALSE(table->styleOf(12).visible);
    EXPECT_EQ(table->styleOf(12).color, defaultStyle(12).color);  // colour not given
    EXPECT_EQ(table->styleOf(3).name, "Segment 3");               // no entry
}

TEST(ColorTable, RefusesBadLucentJson) {
    for (const char* text : {R"({"0": {"name": "background"}})", R"({"x": {}})",
                             R"({"7": {"color": [1, 2, 0]}})", R"({"7": {"opacity": -1}})",
                             R"({"7": {"name": 3}})", R"([1, 2])", R"({"7": {}, "7": {}})"}) {
        const auto table = parseColorTable(text, "bad.json");
        ASSERT_FALSE(table) << text;
        EXPECT_EQ(table.error().code, ErrorCode::InvalidFormat) << text;
        EXPECT_NE(table.error().describe().find("bad.json"), std::string::npos);
    }
}

TEST(ColorTable, ReadsNiivueArraysWithAndWithoutExplicitValues) {
    const auto implicit = parseColorTable(
        R"({"R": [0, 255, 0], "G": [0, 0, 255], "B": [0, 0, 0], "labels": ["Air", "a", "b"]})",
        "n.json");
    ASSERT_TRUE(implicit) << implicit.error().describe();
    EXPECT_EQ(implicit->labels(), (std::vector<int>{1, 2}));  // value 0 is background
    EXPECT_EQ(implicit->styleOf(2).name, "b");
    EXPECT_EQ(implicit->styleOf(2).color, (Vec3f{0, 1, 0}));

    const auto sparse = parseColorTable(
        R"({"I": [5, 40], "R": [255, 0], "G": [0, 0], "B": [0, 255], "A": [255, 51]})", "n.json");
    ASSERT_TRUE(sparse) << sparse.error().describe();
    EXPECT_EQ(sparse->labels(), (std::vector<int>{5, 40}));
    EXPECT_NEAR(sparse->styleOf(40).opacity, 0.2f, 1e-6);
    EXPECT_FALSE(parseColorTable(R"({"R": [0, 1], "G": [0], "B": [0, 1]})", "n.json"));
}

TEST(ColorTable, ReadsTheSharedAalTable) {
    LUCENT_REQUIRE_DATA(path, "mri_labels_fusion_mni/aal.json");
    const auto table = readColorTable(path);
    ASSERT_TRUE(table) << table.error().describe();
    EXPECT_EQ(table->labels().size(), 116u);
    EXPECT_EQ(table->styleOf(1).name, "Precentral_L");
    EXPECT_EQ(table->styleOf(116).name, "Vermis_10");
}

TEST(ColorTable, ReadsItkSnapLabelDescriptions) {
    const auto table = parseColorTable(R"(################################################
# ITK-SnAP Label Description File
# IDX   -R-  -G-  -B-  -A--  VIS MSH  LABEL
################################################
    0     0    0    0        0  0  0    "Clear Label"
    1   255    0    0        1  1  1    "Left ventricle"
   17     0   51  255      0.5  0  1    "Label 17"
)",
                                       "labels.txt");
    ASSERT_TRUE(table) << table.error().describe();
    EXPECT_EQ(table->labels(), (std::vector<int>{1, 17}));
    EXPECT_EQ(table->styleOf(1).name, "Left ventricle");
    EXPECT_EQ(table->styleOf(17).color, (Vec3f{0, 0.2f, 1}));
    EXPECT_FLOAT_EQ(table->styleOf(17).opacity, 0.5f);
    EXPECT_FALSE(table->styleOf(17).visible);
    EXPECT_FALSE(parseColorTable("1 255 0 0 1 1 1 no-quotes\n", "labels.txt"));
    EXPECT_FALSE(parseColorTable("nothing here\n", "labels.txt"));
}

}  // namespace
}  // namespace lucent::segment
