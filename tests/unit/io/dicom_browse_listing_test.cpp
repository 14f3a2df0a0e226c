// listDicomSeries for the viewer's study browser: a folder's own files only (not below), the
// study of each series, its middle image along the slice normal, and patient fields only
// when asked for.
#include <gtest/gtest.h>
#include <lucent/io/dicom.h>

#include <filesystem>

#include "support/test_support.h"

namespace lucent::io {
namespace {

namespace fs = std::filesystem;

TEST(DicomBrowseListing, MiddleImageStudyAndPatientFieldsOnRequest) {
    LUCENT_REQUIRE_DATA(dir, "ct_head_phantom_philips_1mm_dicom");
    auto list = listDicomSeries(dir);
    ASSERT_TRUE(list) << list.error().describe();
    ASSERT_EQ(list->size(), 1u);
    const DicomSeriesSummary& s = list->front();
    EXPECT_FALSE(s.studyInstanceUid.empty());
    EXPECT_TRUE(s.patientFields.empty());  // not asked for
    // 140 slices 1 mm apart, z 694.21 .. 833.21: the middle one (index 70) is at 764.21.
    ReadOptions one;
    one.singleFile = true;
    auto middle = readDicom(s.middleFile, one);
    ASSERT_TRUE(middle) << middle.error().describe();
    EXPECT_NEAR(middle->originMm().z, 764.21, 0.02);
    EXPECT_EQ(s.middleFrame, 0);

    ReadOptions phi;
    phi.readPatientFields = true;
    auto withPhi = listDicomSeries(dir, phi);
    ASSERT_TRUE(withPhi);
    bool named = false;
    for (const auto& [k, v] : withPhi->front().patientFields) named = named || k == "PatientName";
    EXPECT_TRUE(named);
}

TEST(DicomBrowseListing, OwnFilesOnlyWhenNotRecursive) {
    LUCENT_REQUIRE_DATA(dir, "dicom_robustness/pydicom_test_files/dicomdirtests");
    // The root holds only DICOMDIR files: no series of its own, several below.
    auto own = listDicomSeries(dir, {}, /*recursive=*/false);
    ASSERT_TRUE(own) << own.error().describe();
    EXPECT_TRUE(own->empty());
    auto all = listDicomSeries(dir);
    ASSERT_TRUE(all);
    EXPECT_GE(all->size(), 5u);
    auto leaf = listDicomSeries(fs::path(dir) / "98892003" / "MR700", {}, false);
    ASSERT_TRUE(leaf);
    ASSERT_EQ(leaf->size(), 1u);
    EXPECT_EQ(leaf->front().imageCount, 7);
}

}  // namespace
}  // namespace lucent::io
