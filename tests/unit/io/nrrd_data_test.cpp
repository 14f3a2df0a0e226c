// NRRD reader on the shared real datasets; the expected figures come from
// shared/data/SOURCES.md and from the header text itself.
#include <gtest/gtest.h>
#include <lucent/io/nrrd.h>
#include <lucent/io/open.h>
#include <support/test_support.h>

#include <cmath>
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

TEST(NrrdData, FlairAttachedGzipObliqueLps) {
    LUCENT_REQUIRE_DATA(path, "mri_flair_nrrd/FLAIR.nrrd");
    auto volume = io::readNrrd(path);
    ASSERT_TRUE(volume) << volume.error().describe();
    EXPECT_EQ(volume->dims(), (Vec3i{124, 160, 140}));
    EXPECT_EQ(volume->type(), VoxelType::UInt8);
    EXPECT_EQ(volume->info().sourceFormat, "nrrd");
    const ValueRange r = volume->range();
    EXPECT_EQ(r.min, 0);
    EXPECT_EQ(r.max, 255);

    // Copied from the header text (`head -c 600 FLAIR.nrrd`); space is left-posterior-superior.
    const double axes[3][3] = {
        {-0.99359200921208746, 0.04970492721885441, -0.10151029228632795},
        {-0.016005020190061219, -0.95093665139041228, -0.30897139733494045},
        {-0.11188725988575336, -0.30536684015686016, 0.94563858529983524},
    };
    for (int a = 0; a < 3; ++a) {
        const double norm =
            std::sqrt(axes[a][0] * axes[a][0] + axes[a][1] * axes[a][1] + axes[a][2] * axes[a][2]);
        EXPECT_NEAR(volume->spacingMm()[a], norm, 1e-12);
        EXPECT_NEAR(volume->spacingMm()[a], 1.0, 1e-3);  // SOURCES.md: 1 mm
        for (int c = 0; c < 3; ++c)
            EXPECT_NEAR(volume->direction().m[c][a], axes[a][c] / norm, 1e-12);
    }
    EXPECT_NEAR(volume->originMm().x, 64.898239135742202, 1e-9);
    EXPECT_NEAR(volume->originMm().y, 110.4311447143555, 1e-9);
    EXPECT_NEAR(volume->originMm().z, -27.92553901672364, 1e-9);
}

TEST(NrrdData, FlairDetectedByOpen) {
    LUCENT_REQUIRE_DATA(path, "mri_flair_nrrd/FLAIR.nrrd");
    auto format = io::detectFormat(path);
    ASSERT_TRUE(format) << format.error().describe();
    EXPECT_EQ(*format, io::Format::Nrrd);
}

TEST(NrrdData, HeadsqDetachedPattern) {
    LUCENT_REQUIRE_DATA(path, "headsq_vtk/quarter.nhdr");
    auto volume = io::readNrrd(path);
    ASSERT_TRUE(volume) << volume.error().describe();
    EXPECT_EQ(volume->dims(), (Vec3i{64, 64, 93}));
    EXPECT_EQ(volume->type(), VoxelType::Int16);
    EXPECT_NEAR(volume->spacingMm().x, 3.2, 1e-12);
    EXPECT_NEAR(volume->spacingMm().y, 3.2, 1e-12);
    EXPECT_NEAR(volume->spacingMm().z, 1.5, 1e-12);
    const ValueRange r = volume->range();
    EXPECT_EQ(r.min, 0);
    EXPECT_EQ(r.max, 3926);

    // Slice k is file quarter.(k+1): 64x64 little-endian int16, decoded here by hand.
    for (int k : {0, 46, 92}) {
        const auto bytes = slurp(path.parent_path() / ("quarter." + std::to_string(k + 1)));
        ASSERT_EQ(bytes.size(), 64u * 64u * 2u);
        for (int idx : {0, 2080, 4095}) {
            const auto v = static_cast<std::int16_t>(bytes[2 * idx] | (bytes[2 * idx + 1] << 8));
            EXPECT_EQ(volume->value(idx % 64, idx / 64, k), v) << "slice " << k << " voxel " << idx;
        }
    }
}

}  // namespace
}  // namespace lucent
