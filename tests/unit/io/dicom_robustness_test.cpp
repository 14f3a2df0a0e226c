// DICOM edge cases from /work/shared/data/dicom_robustness: every transfer syntax decodes to
// the same pixels, known files have the documented geometry, and nothing crashes.
#include <gtest/gtest.h>
#include <lucent/io/dicom.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <set>

#include "support/test_support.h"

namespace lucent::io {
namespace {

namespace fs = std::filesystem;

std::string codeName(const Result<Volume>& r) {
    return r ? std::string("ok") : std::string(toString(r.error().code));
}

// Same dims and identical physical values.
void expectSameVoxels(const Volume& a, const Volume& b, const std::string& what) {
    ASSERT_EQ(a.dims(), b.dims()) << what;
    std::int64_t differing = 0;
    for (std::int64_t k = 0; k < a.dims().z; ++k) {
        for (std::int64_t j = 0; j < a.dims().y; ++j) {
            for (std::int64_t i = 0; i < a.dims().x; ++i) {
                if (a.value(i, j, k) != b.value(i, j, k))
                    ++differing;
            }
        }
    }
    EXPECT_EQ(differing, 0) << what;
}

TEST(DicomRobustness, AllNineTransferSyntaxesDecodeToIdenticalPixels) {
    LUCENT_REQUIRE_DATA(dir, "dicom_robustness/dcm_qa_ts");
    auto ref = readDicom(dir / "1.dcm");
    ASSERT_TRUE(ref) << ref.error().describe();
    // README.dcm_qa_ts.md: one MR slice of 384x384, 16 bit.
    EXPECT_EQ(ref->dims(), (Vec3i{384, 384, 1}));
    EXPECT_GT(ref->range().max, ref->range().min);
    for (int n = 2; n <= 9; ++n) {
        const fs::path file = dir / (std::to_string(n) + ".dcm");
        auto r = readDicom(file);
        ASSERT_TRUE(r) << r.error().describe();
        EXPECT_EQ(r->geometry().spacingMm, ref->geometry().spacingMm) << file;
        EXPECT_EQ(r->geometry().originMm, ref->geometry().originMm) << file;
        expectSameVoxels(*ref, *r, file.string());
    }
}

TEST(DicomRobustness, PydicomSmallFilesHaveTheirDocumentedGeometry) {
    LUCENT_REQUIRE_DATA(dir, "dicom_robustness/pydicom_test_files");
    auto ct = readDicom(dir / "CT_small.dcm");
    ASSERT_TRUE(ct) << ct.error().describe();
    EXPECT_EQ(ct->dims(), (Vec3i{128, 128, 1}));
    EXPECT_EQ(ct->info().modality, "CT");
    EXPECT_EQ(ct->info().sourceFormat, "dicom");

    // MR_small in every encoding pydicom ships: 64x64, identical pixels.
    auto mr = readDicom(dir / "MR_small.dcm");
    ASSERT_TRUE(mr) << mr.error().describe();
    EXPECT_EQ(mr->dims(), (Vec3i{64, 64, 1}));
    EXPECT_EQ(mr->info().modality, "MR");
    for (const char* name :
         {"MR_small_implicit.dcm", "MR_small_bigendian.dcm", "MR_small_expb.dcm",
          "MR_small_RLE.dcm", "MR_small_jp2klossless.dcm", "MR_small_jpeg_ls_lossless.dcm"}) {
        auto r = readDicom(dir / name);
        ASSERT_TRUE(r) << r.error().describe();
        expectSameVoxels(*mr, *r, name);
    }
    // CT_small: RescaleIntercept -1024 with 16 bits stored; every value is an integer HU, so
    // the volume is stored as int16.
    EXPECT_EQ(ct->type(), VoxelType::Int16);

    // Pixel data shorter than declared must fail cleanly.
    auto truncated = readDicom(dir / "MR_truncated.dcm");
    ASSERT_FALSE(truncated);
    EXPECT_TRUE(truncated.error().code == ErrorCode::Truncated ||
                truncated.error().code == ErrorCode::InvalidFormat)
        << truncated.error().describe();
    EXPECT_NE(truncated.error().describe().find("MR_truncated.dcm"), std::string::npos);
}

TEST(DicomRobustness, EnhancedMultiFrameUsesPerFramePositions) {
    LUCENT_REQUIRE_DATA(dir, "dicom_robustness/pydicom_data");
    // pydicom-data: enhanced MR, 10 frames of 64x64, in several encodings.
    auto plain = readDicom(dir / "emri_small.dcm");
    ASSERT_TRUE(plain) << plain.error().describe();
    EXPECT_EQ(plain->dims(), (Vec3i{64, 64, 10}));
    EXPECT_GT(plain->spacingMm().z, 0.0);
    for (const char* name :
         {"emri_small_RLE.dcm", "emri_small_big_endian.dcm", "emri_small_jpeg_2k_lossless.dcm",
          "emri_small_jpeg_ls_lossless.dcm"}) {
        auto r = readDicom(dir / name);
        ASSERT_TRUE(r) << name << ": " << r.error().describe();
        expectSameVoxels(*plain, *r, name);
    }
    auto shortFile = readDicom(dir / "emri_small_jpeg_2k_lossless_too_short.dcm");
    EXPECT_FALSE(shortFile);
}

TEST(DicomRobustness, EveryFileLoadsOrFailsWithAnAllowedCode) {
    LUCENT_REQUIRE_DATA(dir, "dicom_robustness");
    const std::set<ErrorCode> allowed = {ErrorCode::InvalidFormat, ErrorCode::Truncated,
                                         ErrorCode::Unsupported, ErrorCode::TooLarge};
    std::vector<fs::path> files;
    for (const auto& e : fs::recursive_directory_iterator(dir)) {
        if (e.is_regular_file())
            files.push_back(e.path());
    }
    std::sort(files.begin(), files.end());
    ReadOptions options;
    options.maxBytes = 256ull << 20;
    int ok = 0;
    for (const fs::path& f : files) {
        auto r = readDicom(f, options);
        const std::string rel = fs::relative(f, dir).string();
        if (r) {
            ++ok;
            std::printf("  %-70s ok %lldx%lldx%lld %s\n", rel.c_str(), (long long)r->dims().x,
                        (long long)r->dims().y, (long long)r->dims().z, toString(r->type()));
        } else {
            std::printf("  %-70s %s\n", rel.c_str(), r.error().describe().c_str());
            EXPECT_TRUE(allowed.count(r.error().code))
                << codeName(r) << ": " << r.error().describe();
            EXPECT_EQ(r.error().describe().find('\n'), std::string::npos);
        }
    }
    std::printf("%d of %zu files loaded\n", ok, files.size());
    EXPECT_GT(ok, 40);
}

TEST(DicomRobustness, DicomdirFolderListsSeriesAndSkipsDirectoryFiles) {
    LUCENT_REQUIRE_DATA(dir, "dicom_robustness/pydicom_test_files/dicomdirtests");
    auto list = listDicomSeries(dir);
    ASSERT_TRUE(list) << list.error().describe();
    ASSERT_FALSE(list->empty());
    // README.txt: the largest series has 7 images (MR700); the DICOMDIR files are skipped.
    EXPECT_EQ(list->front().imageCount, 7);
    int total = 0;
    for (const auto& s : *list) total += s.imageCount;
    // 31 image files under 77654033/ and 98892*/; the TINY_ALPHA files have no pixel data.
    EXPECT_EQ(total, 31);
    // MR700 is a radial set of slices with 7 different orientations: a clear refusal.
    auto radial = readDicom(dir / "98892003" / "MR700");
    ASSERT_FALSE(radial);
    EXPECT_EQ(radial.error().code, ErrorCode::Unsupported) << radial.error().describe();
    EXPECT_NE(radial.error().message.find("orientation"), std::string::npos);
    auto ct = readDicom(dir / "98892001" / "CT5N");
    ASSERT_TRUE(ct) << ct.error().describe();
    EXPECT_EQ(ct->dims(), (Vec3i{16, 16, 5}));
}

}  // namespace
}  // namespace lucent::io
