// Conversions in Volume that used to lose or invent values (issue 13, item 5).
#include <gtest/gtest.h>
#include <lucent/volume/volume.h>

#include <cmath>
#include <cstdint>
#include <limits>

namespace lucent {
namespace {

Volume oneVoxel(VoxelType type) {
    auto v = Volume::create({{1, 1, 1}}, type);
    EXPECT_TRUE(v);
    return std::move(v).value();
}

double stored(VoxelType type, double v) {
    Volume volume = oneVoxel(type);
    volume.setValue(0, 0, 0, v);
    return volume.value(0, 0, 0);
}

// A double outside the voxel type's range was undefined to convert (x86 stored 1e9 in an
// int16 voxel as -13824); it saturates now, and in-range values still truncate toward zero.
TEST(VolumeSetValue, SaturatesAtTheVoxelTypesLimits) {
    EXPECT_EQ(stored(VoxelType::Int16, 1e9), 32767);
    EXPECT_EQ(stored(VoxelType::Int16, -1e9), -32768);
    EXPECT_EQ(stored(VoxelType::Int16, -2.7), -2);
    EXPECT_EQ(stored(VoxelType::UInt16, 70000), 65535);
    EXPECT_EQ(stored(VoxelType::UInt16, -5), 0);
    EXPECT_EQ(stored(VoxelType::UInt8, 300), 255);
    EXPECT_EQ(stored(VoxelType::UInt8, 254.9), 254);
    EXPECT_EQ(stored(VoxelType::UInt8, std::nan("")), 0);
    EXPECT_EQ(stored(VoxelType::Int16, std::numeric_limits<double>::infinity()), 32767);
    EXPECT_EQ(stored(VoxelType::Float32, 0.1), double(0.1f));
}

// With a memory limit near 2^64 the size check passed and std::vector threw
// std::length_error; the request is now refused as too large.
TEST(VolumeCreate, RefusesMoreThanOneBufferHoldsWithoutThrowing) {
    const std::int64_t side = std::int64_t(1) << 21;  // side^3 = 2^63 bytes of uint8
    Result<Volume> v = makeError(ErrorCode::Internal, "not run");
    ASSERT_NO_THROW(v = Volume::create({{side, side, side}}, VoxelType::UInt8,
                                       std::numeric_limits<std::uint64_t>::max()));
    ASSERT_FALSE(v);
    EXPECT_EQ(v.error().code, ErrorCode::TooLarge);
}

}  // namespace
}  // namespace lucent
