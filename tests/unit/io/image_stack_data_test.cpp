// Image-stack reader on the shared datasets: the JPEG export of chris_t1 against the NIfTI it
// came from, and the wxgl PNG stack (natural order, RGBA -> gray).
#include <gtest/gtest.h>
#include <lucent/io/image_stack.h>
#include <lucent/io/nifti.h>
#include <lucent/io/open.h>
#include <png.h>
#include <support/test_support.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <iostream>
#include <vector>

namespace lucent::io {
namespace {

namespace fs = std::filesystem;

// Decodes a PNG with libpng's simplified API, independently of the reader under test.
struct RgbaImage {
    int width = 0, height = 0;
    std::vector<std::uint8_t> rgba;
};
RgbaImage readPngRgba(const fs::path& path) {
    png_image image;
    std::memset(&image, 0, sizeof image);
    image.version = PNG_IMAGE_VERSION;
    RgbaImage out;
    if (!png_image_begin_read_from_file(&image, path.c_str()))
        return out;
    image.format = PNG_FORMAT_RGBA;
    out.rgba.resize(PNG_IMAGE_SIZE(image));
    if (!png_image_finish_read(&image, nullptr, out.rgba.data(), 0, nullptr))
        return {};
    out.width = int(image.width);
    out.height = int(image.height);
    return out;
}

TEST(ImageStackData, PngStackIsInNaturalOrderAndGrayIsExact) {
    LUCENT_REQUIRE_DATA(dir, "png_stack_mri_head_wxgl");
    ReadOptions options;
    options.spacingMm = Vec3d{1, 1, 1};
    auto volume = readImageStack(dir, options);
    ASSERT_TRUE(volume) << volume.error().describe();
    EXPECT_EQ(volume->dims(), (Vec3i{256, 256, 109}));  // SOURCES.md
    EXPECT_EQ(volume->type(), VoxelType::UInt8);

    // Slice k must be head<k>.png, decoded here independently, with gray = R (R = G = B).
    for (int k : {0, 1, 2, 9, 10, 11, 54, 100, 108}) {
        const RgbaImage png = readPngRgba(dir / ("head" + std::to_string(k) + ".png"));
        ASSERT_EQ(png.width, 256) << k;
        ASSERT_EQ(png.height, 256) << k;
        int mismatches = 0, notGray = 0;
        for (int y = 0; y < 256; ++y) {
            for (int x = 0; x < 256; ++x) {
                const std::uint8_t* p = &png.rgba[std::size_t(4 * (y * 256 + x))];
                notGray += p[0] != p[1] || p[1] != p[2];
                mismatches += volume->value(x, y, k) != p[0];
            }
        }
        EXPECT_EQ(notGray, 0) << "head" << k << ".png is not R=G=B as SOURCES.md says";
        EXPECT_EQ(mismatches, 0) << "slice " << k;
    }
    // Lexicographic order would put head100 at k = 3; the slices must differ.
    const RgbaImage head100 = readPngRgba(dir / "head100.png");
    int differ = 0;
    for (int i = 0; i < 256 * 256; ++i)
        differ += volume->value(i % 256, i / 256, 10) != head100.rgba[std::size_t(4 * i)];
    EXPECT_GT(differ, 1000);
}

TEST(ImageStackData, JpegStackGeometry) {
    LUCENT_REQUIRE_DATA(dir, "jpg_stack_mri_t1_axial");
    ReadOptions options;
    options.spacingMm = Vec3d{0.88, 0.88, 0.88};
    auto stack = open(dir, options);  // detected as an image stack by content
    ASSERT_TRUE(stack) << stack.error().describe();
    EXPECT_EQ(stack->info().sourceFormat, "image-stack");
    EXPECT_EQ(stack->dims(), (Vec3i{188, 256, 190}));  // SOURCES.md; LICENSE.niivue.txt ignored
    EXPECT_EQ(stack->type(), VoxelType::UInt8);
    EXPECT_EQ(stack->spacingMm(), (Vec3d{0.88, 0.88, 0.88}));
    EXPECT_EQ(stack->geometry().orientationCode(), "LPS");
}

// For each stack axis, the NIfTI axis pointing the same or the opposite way in LPS world.
struct AxisMap {
    int axis[3] = {0, 1, 2};
    bool flip[3] = {false, false, false};
};
std::optional<AxisMap> mapAxes(const Mat3& stackDir, const Mat3& niftiDir) {
    AxisMap m;
    for (int a = 0; a < 3; ++a) {
        bool found = false;
        for (int b = 0; b < 3; ++b) {
            const double d = dot(stackDir.col(a), niftiDir.col(b));
            if (std::abs(std::abs(d) - 1) < 1e-3) {
                m.axis[a] = b;
                m.flip[a] = d < 0;
                found = true;
            }
        }
        if (!found)
            return std::nullopt;
    }
    return m;
}

struct ErrorStats {
    double mean = 0;
    int p99 = 0;
    int max = 0;
};
ErrorStats compare(const Volume& stack, const Volume& nifti, const AxisMap& map) {
    const Vec3i d = stack.dims();
    std::vector<int> absDiff;
    absDiff.reserve(std::size_t(stack.voxelCount()));
    double sum = 0;
    for (std::int64_t k = 0; k < d.z; ++k) {
        for (std::int64_t j = 0; j < d.y; ++j) {
            for (std::int64_t i = 0; i < d.x; ++i) {
                const std::int64_t s[3] = {i, j, k};
                std::int64_t n[3] = {0, 0, 0};
                for (int a = 0; a < 3; ++a) n[map.axis[a]] = map.flip[a] ? d[a] - 1 - s[a] : s[a];
                const int diff = int(
                    std::lround(std::abs(stack.value(i, j, k) - nifti.value(n[0], n[1], n[2]))));
                absDiff.push_back(diff);
                sum += diff;
            }
        }
    }
    ErrorStats st;
    st.mean = sum / double(absDiff.size());
    const auto at = std::ptrdiff_t(absDiff.size() * 99 / 100);
    std::nth_element(absDiff.begin(), absDiff.begin() + at, absDiff.end());
    st.p99 = absDiff[std::size_t(at)];
    st.max = *std::max_element(absDiff.begin(), absDiff.end());
    return st;
}

TEST(ImageStackData, JpegStackMatchesTheNiftiItCameFrom) {
    LUCENT_REQUIRE_DATA(dir, "jpg_stack_mri_t1_axial");
    LUCENT_REQUIRE_DATA(niiPath, "mri_t1_head_chris_nifti/chris_t1.nii.gz");
    auto nifti = readNifti(niiPath);
    if (!nifti && nifti.error().code == ErrorCode::Unsupported) {
        GTEST_SKIP() << "NIfTI reader not available yet: " << nifti.error().describe();
    }
    ASSERT_TRUE(nifti) << nifti.error().describe();
    ReadOptions options;
    options.spacingMm = Vec3d{0.88, 0.88, 0.88};
    auto stack = readImageStack(dir, options);
    ASSERT_TRUE(stack) << stack.error().describe();

    // Geometry: the stack layout is LPS (column 0 right, row 0 anterior, files inferior to
    // superior); the NIfTI is RAS-stored. Match axes through the LPS directions.
    auto map = mapAxes(stack->direction(), nifti->direction());
    ASSERT_TRUE(map) << "the NIfTI axes are not aligned with the stack axes";
    for (int a = 0; a < 3; ++a) {
        EXPECT_EQ(stack->dims()[a], nifti->dims()[map->axis[a]]) << "axis " << a;
        EXPECT_NEAR(stack->spacingMm()[a], nifti->spacingMm()[map->axis[a]], 1e-4) << "axis " << a;
    }
    if (HasFailure())
        return;

    // Values within JPEG error: each stack voxel against the NIfTI voxel at the same place.
    const ErrorStats stats = compare(*stack, *nifti, *map);
    std::cout << "[ measured ] JPEG stack vs NIfTI: mean |diff| " << stats.mean << ", p99 "
              << stats.p99 << ", max " << stats.max << "\n";
    RecordProperty("mean_abs_diff", std::to_string(stats.mean));
    RecordProperty("p99_abs_diff", std::to_string(stats.p99));
    EXPECT_LT(stats.mean, 3.0);
    EXPECT_LT(stats.p99, 20);

    // Control: the same comparison mirrored left-right must be far off, so the check above
    // really tells the orientations apart.
    AxisMap mirrored = *map;
    mirrored.flip[0] = !mirrored.flip[0];
    const ErrorStats wrong = compare(*stack, *nifti, mirrored);
    std::cout << "[ measured ] mirrored L/R control: mean |diff| " << wrong.mean << "\n";
    EXPECT_GT(wrong.mean, 3 * stats.mean);
}

}  // namespace
}  // namespace lucent::io
