// MetaImage reader on the shared real datasets; expected figures from shared/data/SOURCES.md.
#include <gtest/gtest.h>
#include <lucent/io/metaimage.h>
#include <lucent/io/nrrd.h>
#include <lucent/io/open.h>
#include <support/test_support.h>

#include <cstdint>
#include <fstream>
#include <iterator>
#include <vector>

namespace lucent {
namespace {

std::vector<unsigned char> slurp(const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void expectSpacing(const Volume& v, double x, double y, double z) {
    EXPECT_NEAR(v.spacingMm().x, x, 1e-12);
    EXPECT_NEAR(v.spacingMm().y, y, 1e-12);
    EXPECT_NEAR(v.spacingMm().z, z, 1e-12);
}

TEST(MetaImageData, HeadsqList2d) {
    LUCENT_REQUIRE_DATA(path, "headsq_vtk/headsq.mhd");
    auto volume = io::readMetaImage(path);
    ASSERT_TRUE(volume) << volume.error().describe();
    EXPECT_EQ(volume->dims(), (Vec3i{64, 64, 93}));
    EXPECT_EQ(volume->type(), VoxelType::Int16);
    expectSpacing(*volume, 3.2, 3.2, 1.5);
    const ValueRange r = volume->range();
    EXPECT_EQ(r.min, 0);
    EXPECT_EQ(r.max, 3926);
    EXPECT_EQ(volume->info().sourceFormat, "metaimage");

    // The NRRD pattern header names the same files: the two readers must agree voxel for voxel.
    LUCENT_REQUIRE_DATA(nhdr, "headsq_vtk/quarter.nhdr");
    auto other = io::readNrrd(nhdr);
    ASSERT_TRUE(other) << other.error().describe();
    ASSERT_EQ(other->bytes().size(), volume->bytes().size());
    EXPECT_TRUE(std::equal(other->bytes().begin(), other->bytes().end(), volume->bytes().begin()));
}

TEST(MetaImageData, CtheadListBigEndian) {
    LUCENT_REQUIRE_DATA(path, "cthead_stanford_raw/CThead.mhd");
    auto volume = io::open(path);
    ASSERT_TRUE(volume) << volume.error().describe();
    EXPECT_EQ(volume->dims(), (Vec3i{256, 256, 113}));
    EXPECT_EQ(volume->type(), VoxelType::Int16);
    expectSpacing(*volume, 1, 1, 2);
    const ValueRange r = volume->range();
    EXPECT_EQ(r.min, 0);
    EXPECT_EQ(r.max, 3272);

    // Slice 56 is CThead.57, big-endian int16 decoded here by hand.
    const auto bytes = slurp(path.parent_path() / "CThead.57");
    ASSERT_EQ(bytes.size(), 256u * 256u * 2u);
    for (int idx : {0, 256 * 128 + 128, 256 * 100 + 60, 65535}) {
        const auto v = static_cast<std::int16_t>((bytes[2 * idx] << 8) | bytes[2 * idx + 1]);
        EXPECT_EQ(volume->value(idx % 256, idx / 256, 56), v);
    }
}

TEST(MetaImageData, HeadMrDetachedRaw) {
    LUCENT_REQUIRE_DATA(path, "mri_head_small_mhd/HeadMRVolume.mhd");
    auto volume = io::readMetaImage(path);
    ASSERT_TRUE(volume) << volume.error().describe();
    EXPECT_EQ(volume->dims(), (Vec3i{48, 62, 42}));
    EXPECT_EQ(volume->type(), VoxelType::UInt8);
    expectSpacing(*volume, 4, 4, 4);
    const ValueRange r = volume->range();
    EXPECT_EQ(r.min, 0);
    EXPECT_EQ(r.max, 255);
    const auto raw = slurp(path.parent_path() / "HeadMRVolume.raw");
    ASSERT_EQ(raw.size(), 48u * 62u * 42u);
    EXPECT_EQ(volume->value(20, 30, 21), raw[20 + 48 * (30 + 62 * 21)]);
}

TEST(MetaImageData, UltrasoundCompressedMha) {
    LUCENT_REQUIRE_DATA(path, "us_3d_spine_phantom_plus/SpinePhantomFreehandReconstructed.mha");
    auto volume = io::readMetaImage(path);
    ASSERT_TRUE(volume) << volume.error().describe();
    EXPECT_EQ(volume->dims(), (Vec3i{147, 106, 104}));
    EXPECT_EQ(volume->type(), VoxelType::UInt8);
    expectSpacing(*volume, 0.5, 0.5, 0.5);
    const ValueRange r = volume->range();
    EXPECT_EQ(r.min, 0);
    EXPECT_EQ(r.max, 251);
    EXPECT_NEAR(volume->originMm().x, -74.52, 0.01);
    EXPECT_NEAR(volume->originMm().y, 165.57, 0.01);
    EXPECT_NEAR(volume->originMm().z, 29.07, 0.01);
}

TEST(MetaImageData, UltrasoundWithExtraPlusFields) {
    LUCENT_REQUIRE_DATA(path,
                        "us_3d_spine_phantom_plus/vtkVolumeReconstructorTestNNMEANvolumeRef.mha");
    auto volume = io::open(path);
    ASSERT_TRUE(volume) << volume.error().describe();
    EXPECT_EQ(volume->dims(), (Vec3i{147, 106, 105}));
    EXPECT_EQ(volume->type(), VoxelType::UInt8);
    expectSpacing(*volume, 0.5, 0.5, 0.5);
    EXPECT_NEAR(volume->originMm().x, -74.52, 0.01);
}

TEST(MetaImageData, IronProtHeaderSizeIntoVtkFile) {
    LUCENT_REQUIRE_DATA(path, "classic_ironprot_vtk/ironProt.mhd");
    auto volume = io::readMetaImage(path);
    ASSERT_TRUE(volume) << volume.error().describe();
    EXPECT_EQ(volume->dims(), (Vec3i{68, 68, 68}));
    expectSpacing(*volume, 1, 1, 1);
    const ValueRange r = volume->range();
    EXPECT_EQ(r.min, 0);
    EXPECT_EQ(r.max, 255);
    // SOURCES.md: the binary data of ironProt.vtk start at byte 209.
    const auto vtk = slurp(path.parent_path() / "ironProt.vtk");
    ASSERT_GE(vtk.size(), 209u + 68u * 68u * 68u);
    EXPECT_EQ(volume->value(34, 34, 34), vtk[209 + 34 + 68 * (34 + 68 * 34)]);
    EXPECT_EQ(volume->value(67, 67, 67), vtk[209 + 68 * 68 * 68 - 1]);
}

}  // namespace
}  // namespace lucent
