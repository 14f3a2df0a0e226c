// NIfTI writer round trips: dims, geometry (1e-6 mm), voxels, atomic output, version choice.
#include <gtest/gtest.h>
#include <lucent/io/file_util.h>
#include <lucent/io/inflate.h>
#include <lucent/io/nifti.h>
#include <lucent/io/open.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "support/test_support.h"

namespace lucent::io {
namespace {

namespace fs = std::filesystem;

Mat3 rotation(double ax, double ay, double az) {
    const Mat3 rx = Mat3::fromColumns({1, 0, 0}, {0, std::cos(ax), std::sin(ax)},
                                      {0, -std::sin(ax), std::cos(ax)});
    const Mat3 ry = Mat3::fromColumns({std::cos(ay), 0, -std::sin(ay)}, {0, 1, 0},
                                      {std::sin(ay), 0, std::cos(ay)});
    const Mat3 rz = Mat3::fromColumns({std::cos(az), std::sin(az), 0},
                                      {-std::sin(az), std::cos(az), 0}, {0, 0, 1});
    return rz * ry * rx;
}

VolumeGeometry obliqueGeometry() {
    VolumeGeometry g;
    g.dims = {7, 5, 4};
    g.spacingMm = {0.7123456789, 0.8, 1.3};
    g.originMm = {-83.123456789, 12.3456789, 100.987654321};
    g.direction = rotation(0.3, -0.2, 0.5);
    return g;
}

Volume filledVolume(const VolumeGeometry& g, VoxelType type) {
    auto v = Volume::create(g, type);
    LUCENT_CHECK(v.has_value());
    for (std::int64_t k = 0; k < g.dims.z; ++k) {
        for (std::int64_t j = 0; j < g.dims.y; ++j) {
            for (std::int64_t i = 0; i < g.dims.x; ++i) {
                const double n = static_cast<double>(i + 7 * j + 35 * k);
                double value = n;
                switch (type) {
                    case VoxelType::UInt8:
                        value = std::fmod(n * 37, 256);
                        break;
                    case VoxelType::Int16:
                        value = n * 211 - 30000;
                        break;
                    case VoxelType::UInt16:
                        value = n * 463;
                        break;
                    case VoxelType::Float32:
                        value = n * 0.37 - 12.125;
                        break;
                }
                v->setValue(i, j, k, value);
            }
        }
    }
    return std::move(v).value();
}

void expectSameGeometry(const VolumeGeometry& a, const VolumeGeometry& b, double tol) {
    EXPECT_EQ(a.dims, b.dims);
    for (int c = 0; c < 3; ++c) {
        EXPECT_NEAR(a.originMm[c], b.originMm[c], tol) << "origin " << c;
        EXPECT_NEAR(a.spacingMm[c], b.spacingMm[c], tol) << "spacing " << c;
        for (int r = 0; r < 3; ++r)
            EXPECT_NEAR(a.direction.m[r][c], b.direction.m[r][c], tol) << r << "," << c;
    }
}

std::vector<std::byte> fileBytes(const fs::path& path) {
    auto bytes = readFile(path, 1 << 30);
    LUCENT_CHECK(bytes.has_value());
    if (!isGzip(*bytes))
        return std::move(bytes).value();
    auto plain = inflateAll(*bytes, 1 << 30, path);
    LUCENT_CHECK(plain.has_value());
    return std::move(plain).value();
}

std::int32_t sizeofHdr(const std::vector<std::byte>& bytes) {
    std::int32_t v = 0;
    std::memcpy(&v, bytes.data(), 4);
    return v;
}

std::size_t countFiles(const fs::path& dir) {
    std::size_t n = 0;
    for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++n;
    return n;
}

TEST(NiftiWriter, RoundTripsEveryVoxelTypeWithObliqueGeometry) {
    for (VoxelType type :
         {VoxelType::UInt8, VoxelType::Int16, VoxelType::UInt16, VoxelType::Float32}) {
        for (const char* name : {"out.nii", "out.nii.gz"}) {
            SCOPED_TRACE(std::string(toString(type)) + " " + name);
            test::TempDir dir;
            const Volume original = filledVolume(obliqueGeometry(), type);
            const fs::path path = dir / name;
            auto w = writeNifti(original, path);
            ASSERT_TRUE(w) << w.error().describe();
            EXPECT_EQ(countFiles(dir.path()), 1u) << "temporary file left behind";
            const bool gz = std::string(name).ends_with(".gz");
            auto raw = readFile(path, 1 << 30);
            ASSERT_TRUE(raw);
            EXPECT_EQ(isGzip(*raw), gz);
            // This origin does not survive float32: the writer must choose NIfTI-2.
            EXPECT_EQ(sizeofHdr(fileBytes(path)), 540);

            auto back = readNifti(path);
            ASSERT_TRUE(back) << back.error().describe();
            EXPECT_EQ(back->type(), type);
            expectSameGeometry(back->geometry(), original.geometry(), 1e-6);
            ASSERT_EQ(back->bytes().size(), original.bytes().size());
            EXPECT_EQ(
                std::memcmp(back->bytes().data(), original.bytes().data(), original.bytes().size()),
                0);
        }
    }
}

TEST(NiftiWriter, WritesNifti1WhenFloat32HoldsTheGeometry) {
    test::TempDir dir;
    VolumeGeometry g;
    g.dims = {4, 3, 2};
    g.spacingMm = {0.5, 2, 1.25};
    g.originMm = {10.5, -20.25, 0};
    g.direction = Mat3::fromColumns({-1, 0, 0}, {0, -1, 0}, {0, 0, 1});
    const Volume original = filledVolume(g, VoxelType::Int16);
    const fs::path path = dir / "simple.nii";
    ASSERT_TRUE(writeNifti(original, path));
    const auto bytes = fileBytes(path);
    EXPECT_EQ(sizeofHdr(bytes), 348);
    EXPECT_EQ(bytes.size(), 352 + original.bytes().size());
    EXPECT_EQ(std::memcmp(bytes.data() + 344, "n+1", 4), 0);
    auto back = readNifti(path);
    ASSERT_TRUE(back) << back.error().describe();
    expectSameGeometry(back->geometry(), g, 0);
    EXPECT_EQ(back->geometry().orientationCode(), "RAS");
}

// The qform must describe the same (orthogonal) geometry: clear sform_code and read again.
TEST(NiftiWriter, QformMatchesSformForOrthogonalDirections) {
    for (bool leftHanded : {false, true}) {
        SCOPED_TRACE(leftHanded ? "left-handed" : "right-handed");
        test::TempDir dir;
        VolumeGeometry g = obliqueGeometry();
        if (leftHanded)
            g.direction.setCol(2, -g.direction.col(2));
        const Volume original = filledVolume(g, VoxelType::UInt8);
        const fs::path path = dir / "q.nii";
        ASSERT_TRUE(writeNifti(original, path));
        auto bytes = fileBytes(path);
        ASSERT_EQ(sizeofHdr(bytes), 540);
        const std::int32_t zero = 0;
        std::memcpy(bytes.data() + 348, &zero, 4);  // NIfTI-2 sform_code
        auto fromQform = readNiftiBytes(bytes, {}, "q.nii");
        ASSERT_TRUE(fromQform) << fromQform.error().describe();
        expectSameGeometry(fromQform->geometry(), g, 1e-9);
    }
}

TEST(NiftiWriter, ShearedDirectionSurvivesThroughTheSform) {
    test::TempDir dir;
    VolumeGeometry g = obliqueGeometry();
    g.direction.setCol(1, normalize(g.direction.col(1) + g.direction.col(0) * 0.3));
    ASSERT_TRUE(g.validate());
    const Volume original = filledVolume(g, VoxelType::Float32);
    for (const char* name : {"shear.nii", "shear.nii.gz"}) {
        const fs::path path = dir / name;
        ASSERT_TRUE(writeNifti(original, path));
        auto back = readNifti(path);
        ASSERT_TRUE(back) << back.error().describe();
        expectSameGeometry(back->geometry(), g, 1e-6);
    }
}

TEST(NiftiWriter, RefusesOtherExtensionsAndLeavesNothingBehind) {
    test::TempDir dir;
    const Volume v = filledVolume(obliqueGeometry(), VoxelType::UInt8);
    auto w = writeNifti(v, dir / "out.nrrd");
    ASSERT_FALSE(w);
    EXPECT_EQ(w.error().code, ErrorCode::InvalidArgument);
    auto missingDir = writeNifti(v, dir / "no" / "such" / "dir.nii");
    ASSERT_FALSE(missingDir);
    EXPECT_EQ(missingDir.error().code, ErrorCode::Io);
    EXPECT_EQ(countFiles(dir.path()), 0u);
}

TEST(NiftiWriter, IoOpenFindsTheWrittenFiles) {
    test::TempDir dir;
    const Volume original = filledVolume(obliqueGeometry(), VoxelType::Int16);
    for (const char* name : {"viaopen.nii", "viaopen.nii.gz"}) {
        ASSERT_TRUE(writeVolume(original, dir / name));
        auto format = detectFormat(dir / name);
        ASSERT_TRUE(format) << format.error().describe();
        EXPECT_EQ(*format, Format::Nifti) << name;
        auto back = open(dir / name);
        ASSERT_TRUE(back) << back.error().describe();
        EXPECT_EQ(back->info().sourceFormat, "nifti");
        expectSameGeometry(back->geometry(), original.geometry(), 1e-6);
    }
}

TEST(NiftiWriter, RealFileRoundTripStaysNifti1) {
    LUCENT_REQUIRE_DATA(path, "mri_t1_head_chris_nifti/chris_t1.nii.gz");
    auto original = readNifti(path);
    ASSERT_TRUE(original) << original.error().describe();
    test::TempDir dir;
    const fs::path out = dir / "chris_copy.nii.gz";
    ASSERT_TRUE(writeNifti(*original, out));
    EXPECT_EQ(sizeofHdr(fileBytes(out)), 348);
    auto back = readNifti(out);
    ASSERT_TRUE(back) << back.error().describe();
    expectSameGeometry(back->geometry(), original->geometry(), 0);
    ASSERT_EQ(back->bytes().size(), original->bytes().size());
    EXPECT_EQ(std::memcmp(back->bytes().data(), original->bytes().data(), back->bytes().size()), 0);
}

}  // namespace
}  // namespace lucent::io
