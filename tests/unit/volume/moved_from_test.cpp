// A volume whose voxels follow scratch bytes (createForOverwrite's lead, used by the one-piece
// .nii.gz inflate) keeps its lead when moved from; its storage is then empty, and bytes() must
// be an empty span rather than one past the end.
#include <gtest/gtest.h>
#include <lucent/volume/volume.h>

#include <utility>

namespace lucent {
namespace {

TEST(VolumeMovedFrom, HasNoBytesWhateverItsLead) {
    VolumeGeometry geometry;
    geometry.dims = {4, 3, 2};
    auto made = Volume::createForOverwrite(geometry, VoxelType::Int16, kDefaultMaxVolumeBytes, 352);
    ASSERT_TRUE(made);
    Volume source = std::move(*made);
    ASSERT_EQ(source.bytes().size(), 4u * 3u * 2u * 2u);
    ASSERT_EQ(source.leadAndBytes().size(), 352u + 48u);
    const Volume moved = std::move(source);
    EXPECT_EQ(moved.bytes().size(), 48u);
    EXPECT_TRUE(source.bytes().empty());  // NOLINT(bugprone-use-after-move): the point
    EXPECT_TRUE(std::as_const(source).bytes().empty());
}

}  // namespace
}  // namespace lucent
